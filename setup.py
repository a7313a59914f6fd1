"""The build of subtraj's compiled kernels (everything else is in pyproject.toml).

numba's ahead-of-time compiler (``numba.pycc``) compiles the kernels listed in
``core/kernel_table.py`` into the extension module ``subtraj.core._kernels``, which needs
neither numba nor LLVM at run time.  The kernels' modules are read from the source tree by
path (they import only ``math``, ``typing`` and numpy).  Where the build fails (no C compiler,
say), the package installs without the extension and compiles the kernels with numba at run
time instead (see ``core/jit.py``); the build says so.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

from setuptools import setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent
FOLDERS = {"subtraj.core": "core", "subtraj.gcode": "gcode", "subtraj.cli": "cli"}


def source_module(name: str) -> ModuleType:
    """The module ``name`` (``subtraj.core.walk.kernel``, say) loaded from its source file, as
    ``_subtraj_build.<name>`` in packages whose path is the source folder, so that a kernel's
    relative import of another kernel's module finds it there."""
    package = next(p for p in FOLDERS if name == p or name.startswith(p + "."))
    folder = ROOT / FOLDERS[package]
    parts = name[len(package) + 1:].split(".")
    for depth in range(len(parts)):  # the packages above the module, empty but for __path__
        dotted = ".".join([f"_subtraj_build.{package}", *parts[:depth]])
        if dotted not in sys.modules:
            stub = ModuleType(dotted)
            stub.__path__ = [str(folder.joinpath(*parts[:depth]))]
            sys.modules[dotted] = stub
    path = folder / Path(*parts).with_suffix(".py")
    spec = importlib.util.spec_from_file_location(f"_subtraj_build.{name}", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def kernel_extensions() -> list:
    """The extension of compiled kernels, or none where numba is missing."""
    try:
        from numba import njit
        from numba.core import types
        from numba.pycc import CC
    except ImportError as error:
        print(f"subtraj: building without the compiled kernels ({error})", file=sys.stderr)
        return []
    table = source_module("subtraj.core.kernel_table")
    scalars = {"i8": types.int64, "f8": types.float64, "b1": types.boolean}
    dtypes = {"i8": types.int64, "f8": types.float64, "u1": types.uint8}

    def param(text: str) -> types.Type:
        if "[" not in text:
            return scalars[text]
        dtype, rank = text.split("[")
        return types.Array(dtypes[dtype], int(rank[0]), "C", readonly=rank.endswith("r"))

    cc = CC(table.EXTENSION.rsplit(".", 1)[-1])
    for module_name, function, result, params in table.KERNELS:
        signature = eval(result, {}, vars(types))(*(param(p) for p in params))  # numba's types
        kernel = table.with_helpers(getattr(source_module(module_name), function), njit)
        cc.export(table.export_name(module_name, function), signature)(kernel)
    extension = cc.distutils_extension()
    extension.name = table.EXTENSION
    return [extension]


class BuildKernels(build_ext):
    """Compiles the kernels' object code before the extension is linked, and installs the
    package without them where that fails."""

    def build_extension(self, ext) -> None:  # noqa: ANN001 - setuptools' Extension
        prepare = getattr(ext, "_prepare_object_files", None)
        if prepare is None:
            super().build_extension(ext)
            return
        try:
            prepare(self)
            super().build_extension(ext)
        except Exception as error:  # noqa: BLE001 - any failure: install without them
            print(f"subtraj: the compiled kernels were not built ({error}); numba will "
                  "compile them at run time", file=sys.stderr)


setup(ext_modules=kernel_extensions(), cmdclass={"build_ext": BuildKernels})
