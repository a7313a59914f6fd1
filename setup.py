"""The build of subtraj's compiled kernels (everything else is in pyproject.toml).

numba's ahead-of-time compiler (``numba.pycc.CC``, its public API: ``export``, ``compile``,
``output_dir``, ``output_file``) compiles the kernels listed in ``core/kernel_table.py`` into
the extension module ``subtraj.core._kernels``, which needs neither numba nor LLVM at run
time.  The kernels' modules are read from the source tree by path (they import only ``math``,
``typing`` and numpy).

The extension is optional, as ezdxf's are: whatever stops its build (no numba or no
``numba.pycc``, no C compiler, a C compiler but no C++ one, a kernel that does not compile, a
link that fails) is caught and said in one line, on stderr (``pip install -v`` shows it) and
on the terminal (pip shows a build's output only when the build fails).  The reason is also
written into the package (``subtraj/cli/kernel_build.txt``), so that ``subtraj --version``
says why the kernels run as ``jit``: numba compiles them at run time instead
(``core/jit.py``).  The package installs either way.

The build also writes the parsed copy of each shipped profile beside its YAML
(``gcode/profile_cache.py``), so that a conversion needs no YAML parser for them; without
PyYAML at build time the copies are left out and the YAML is read at run time.
"""

from __future__ import annotations

import importlib.util
import os
import signal
import sys
import tempfile
import warnings
from pathlib import Path
from types import ModuleType
from typing import Any

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext
from setuptools.command.build_py import build_py

ROOT = Path(__file__).resolve().parent
FOLDERS = {"subtraj.core": "core", "subtraj.gcode": "gcode", "subtraj.cli": "cli"}
#: Where the reason the kernels were not built goes, inside the built package (read by
#: ``subtraj.cli.version``).
NOTE = ("subtraj", "cli", "kernel_build.txt")
#: A reason is cut to this many characters (a compiler's message can be pages long).
REASON_CHARS = 200


def source_module(name: str) -> ModuleType:
    """The module ``name`` (``subtraj.core.walk.kernel``, say) loaded from its source file, as
    ``_subtraj_build.<name>`` in packages whose path is the source folder, so that a kernel's
    relative import of another kernel's module finds it there."""
    package = next(p for p in FOLDERS if name == p or name.startswith(p + "."))
    folder = ROOT / FOLDERS[package]
    parts = name[len(package) + 1:].split(".")
    # every package of the folder, empty but for __path__ (a kernel may import another
    # package's kernel relatively: ``from ..curves.fit_kernel import fit_open``)
    for init in sorted(folder.rglob("__init__.py")):
        inner = init.parent.relative_to(folder).parts
        dotted = ".".join([f"_subtraj_build.{package}", *inner])
        if dotted not in sys.modules:
            stub = ModuleType(dotted)
            stub.__path__ = [str(init.parent)]
            sys.modules[dotted] = stub
    path = folder / Path(*parts).with_suffix(".py")
    spec = importlib.util.spec_from_file_location(f"_subtraj_build.{name}", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


class NotBuilt(Exception):
    """The kernels cannot be built here; the message says why, in a few words."""


def check_c_compiler(compiler: Any) -> None:
    """Compile an empty C function with the compiler the build would use (``CC`` honoured):
    a missing or broken compiler is told in a few words, not in numba's page of advice."""
    with tempfile.TemporaryDirectory(prefix="subtraj-cc-") as folder:
        source = os.path.join(folder, "probe.c")
        with open(source, "w", encoding="ascii") as handle:
            handle.write("int subtraj_probe(void) { return 0; }\n")
        try:
            compiler.compile([source], output_dir=folder)
        except Exception:  # noqa: BLE001 - setuptools' CompileError, OSError, ...
            used = os.environ.get("CC") and f"CC={os.environ['CC']}"
            used = used or " ".join(getattr(compiler, "compiler_so", [])[:1]) or "none found"
            raise NotBuilt(f"no working C compiler ({used}): an empty C file did not "
                           "compile") from None


def tell(line: str) -> None:
    """``line`` on stderr, and on the terminal where stderr is not one: pip keeps a build's
    output to itself unless it fails (or ``pip install -v``), and the user should see this."""
    print(line, file=sys.stderr, flush=True)
    if sys.stderr.isatty():
        return
    blocked = {signal.SIGTTOU} if hasattr(signal, "SIGTTOU") else set()
    before = signal.pthread_sigmask(signal.SIG_BLOCK, blocked)  # a background job may write
    try:
        tty = os.open("/dev/tty", os.O_WRONLY | os.O_NOCTTY | os.O_NONBLOCK)
        try:
            os.write(tty, ("\n" + line + "\n").encode("utf-8", "replace"))
        finally:
            os.close(tty)
    except OSError:  # no terminal (CI, a container): stderr and the note say it
        pass
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, before)


def kernels_compiler(output: str) -> Any:
    """numba's ``CC`` with every kernel of ``core/kernel_table.py`` exported, writing the
    extension module to the file ``output``."""
    try:
        with warnings.catch_warnings():  # pycc is pending deprecation: docs/method.md's plan
            warnings.simplefilter("ignore")
            from numba import njit, types
            from numba.pycc import CC
    except ImportError as error:
        raise NotBuilt(f"numba's ahead-of-time compiler is missing ({error})") from None
    table = source_module("subtraj.core.kernel_table")
    scalars = {"i8": types.int64, "f8": types.float64, "b1": types.boolean}
    dtypes = {"i8": types.int64, "f8": types.float64, "u1": types.uint8}

    def param(text: str) -> Any:
        if "[" not in text:
            return scalars[text]
        dtype, rank = text.split("[")
        return types.Array(dtypes[dtype], int(rank[0]), "C", readonly=rank.endswith("r"))

    try:
        cc = CC(table.EXTENSION.rsplit(".", 1)[-1])
    except RuntimeError:  # numba's toolchain probe: it compiles a C and a C++ file
        used = ", ".join(f"{key}={os.environ[key]}" for key in ("CC", "CXX")
                         if os.environ.get(key))
        raise NotBuilt("no working C++ compiler: numba's toolchain needs a C and a C++ "
                       f"compiler{f' ({used})' if used else ''}") from None
    cc.output_dir, cc.output_file = os.path.split(output)
    for module_name, function, result, params in table.KERNELS:
        signature = eval(result, {}, vars(types))(*(param(p) for p in params))  # numba's types
        kernel = table.with_helpers(getattr(source_module(module_name), function), njit)
        cc.export(table.export_name(module_name, function), signature)(kernel)
    return cc


def _first_line(error: BaseException) -> str:
    text = " ".join(str(error).split()) or type(error).__name__
    text = text if len(text) <= REASON_CHARS else text[: REASON_CHARS - 3] + "..."
    return f"{type(error).__name__}: {text}" if not isinstance(error, NotBuilt) else text


class BuildKernels(build_ext):
    """Builds the optional extension of compiled kernels with numba's public API, and
    installs the package without it, saying why, where that fails."""

    def build_extension(self, ext: Extension) -> None:
        output = self.get_ext_fullpath(ext.name)
        note = None if self.inplace else os.path.join(self.build_lib, *NOTE)
        try:
            check_c_compiler(self.compiler)
            os.makedirs(os.path.dirname(output), exist_ok=True)
            kernels_compiler(output).compile()
        except Exception as error:  # noqa: BLE001 - any failure: install without them
            if os.path.exists(output):  # an earlier build's, in a reused build folder
                os.remove(output)
            reason = _first_line(error)
            if not isinstance(error, NotBuilt):
                reason = f"a kernel did not compile or link: {reason}"
            tell(f"subtraj: the compiled kernels were not built ({reason}); numba compiles "
                 "them at run time instead ('subtraj --version' says 'kernels: jit')")
            if note is not None:
                os.makedirs(os.path.dirname(note), exist_ok=True)
                with open(note, "w", encoding="utf-8") as handle:
                    handle.write(reason + "\n")
            return
        if note is not None and os.path.exists(note):
            os.remove(note)


class BuildProfiles(build_py):
    """build_py, then the parsed copy of each shipped profile beside its YAML."""

    def run(self) -> None:
        super().run()
        try:
            import yaml
        except ImportError:
            tell("subtraj: PyYAML is not installed for the build: the shipped profiles are "
                 "parsed at run time")
            return
        cache = source_module("subtraj.gcode.profile_cache")
        folder = Path(self.build_lib, "subtraj", "gcode", "builtin_profiles")
        for profile in sorted(folder.glob("*.yaml")):
            text = profile.read_text(encoding="utf-8")
            target = profile.with_name(profile.name + cache.CACHE_SUFFIX)
            target.write_text(cache.cache_text(text, yaml.safe_load(text)), encoding="utf-8")


if __name__ == "__main__":  # as setuptools runs it (the tests import it to test its parts)
    # the extension is built by BuildKernels from the kernels' Python source, not from C
    setup(ext_modules=[Extension(source_module("subtraj.core.kernel_table").EXTENSION,
                                 sources=[])],
          cmdclass={"build_ext": BuildKernels, "build_py": BuildProfiles})
