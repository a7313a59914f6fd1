"""The package as it is built and declared: the compiled kernels are optional (every way
their build fails is caught, said in one line, and the package installs), ``--version``
names the form the kernels run in, the lowest versions declared are the ones
``make test-min`` tests, and the licence is declared."""

from __future__ import annotations

import importlib.metadata
import importlib.util
import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path
from types import ModuleType

import pytest
from packaging.version import Version

try:
    import tomllib
except ImportError:  # Python 3.10: pytest's own TOML reader
    import tomli as tomllib  # type: ignore[no-redef]

from subtraj.cli import version
from subtraj.core import jit

ROOT = Path(__file__).resolve().parent.parent
SUBTRAJ = Path(sys.executable).parent / "subtraj"
#: What a copy of the source tree leaves out.
NOT_SOURCE = shutil.ignore_patterns(".venv*", "build", ".git", "*.egg-info", "__pycache__",
                                    ".hypothesis", ".pytest_cache", ".mypy_cache",
                                    ".ruff_cache", "out")


def setup_module_of(root: Path = ROOT) -> ModuleType:
    """setup.py as a module (its ``setup()`` runs only as a script)."""
    spec = importlib.util.spec_from_file_location("subtraj_setup", root / "setup.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def normal(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


# -- the declared versions and the licence -------------------------------------------------------


def test_the_lowest_versions_declared_are_the_ones_tested() -> None:
    """Every ``>=`` bound in pyproject.toml (the dependencies, the plot and test extras, the
    build) is the version constraints-min.txt pins, which ``make test-min`` installs."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())
    declared = [*project["project"]["dependencies"], *project["build-system"]["requires"]]
    for extra in ("plot", "test"):
        declared += project["project"]["optional-dependencies"][extra]
    text = (ROOT / "constraints-min.txt").read_text()
    lowest_block = text.split("# resolved")[0]
    pinned = dict(normal_pin(line) for line in lowest_block.splitlines()
                  if line and not line.startswith("#"))
    assert declared
    for requirement in declared:
        found = re.fullmatch(r"([A-Za-z0-9_.\-]+)>=([0-9.]+)", requirement)
        assert found is not None, f"{requirement}: no lower bound"
        name, bound = found.groups()
        pin = pinned.get(normal(name))
        assert pin is not None and Version(pin) == Version(bound), (requirement, pin)


def normal_pin(line: str) -> tuple[str, str]:
    name, pin = line.split("==")
    return normal(name), pin.strip()


def test_the_licence_is_declared() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert project["license"] == "MIT" and project["license-files"] == ["LICENSE"]
    assert (ROOT / "LICENSE").read_text().startswith("MIT License\n")
    assert importlib.metadata.metadata("subtraj")["License-Expression"] == "MIT"


# -- the build's parts -------------------------------------------------------------------------


def test_a_build_without_numba_pycc_says_so(monkeypatch: pytest.MonkeyPatch,
                                            tmp_path: Path) -> None:
    """The day numba.pycc goes: the build says so in a few words (and installs)."""
    build = setup_module_of()
    monkeypatch.setitem(sys.modules, "numba.pycc", None)  # import numba.pycc fails
    with pytest.raises(build.NotBuilt, match="numba's ahead-of-time compiler is missing"):
        build.kernels_compiler(str(tmp_path / "_kernels.so"))


def test_a_missing_c_compiler_is_said_in_a_few_words(monkeypatch: pytest.MonkeyPatch) -> None:
    build = setup_module_of()

    class Broken:
        compiler_so = ["/bin/false", "-O2"]

        def compile(self, *_args: object, **_kwargs: object) -> None:
            raise OSError("command '/bin/false' failed with exit code 1")

    monkeypatch.setenv("CC", "/bin/false")
    with pytest.raises(build.NotBuilt) as refused:
        build.check_c_compiler(Broken())
    assert str(refused.value) == ("no working C compiler (CC=/bin/false): an empty C file did "
                                  "not compile")


def test_a_reason_is_one_short_line() -> None:
    build = setup_module_of()
    long = RuntimeError("first\n\nsecond " + "x" * 500)
    line = build._first_line(long)
    assert "\n" not in line and line.startswith("RuntimeError: first second x")
    assert len(line) <= build.REASON_CHARS + len("RuntimeError: ")


def built_wheel(tmp_path: Path, env: dict[str, str],
                change: dict[str, tuple[str, str]] | None = None) -> tuple[str, zipfile.ZipFile]:
    """Build a wheel of a copy of the source tree (``change``: file -> (old, new) text) as
    pip does, with the build tools installed here: (pip's output, the wheel)."""
    source = tmp_path / "source"
    shutil.copytree(ROOT, source, ignore=NOT_SOURCE)
    for name, (old, new) in (change or {}).items():
        text = (source / name).read_text()
        assert old in text
        (source / name).write_text(text.replace(old, new, 1))
    wheels = tmp_path / "wheels"
    done = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-v",
         "--no-cache-dir", "-w", str(wheels), str(source)],
        capture_output=True, text=True, timeout=900, check=False,
        env={**os.environ, **env, "PIP_DISABLE_PIP_VERSION_CHECK": "1"})
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    (wheel,) = wheels.glob("subtraj-*.whl")
    return done.stdout + done.stderr, zipfile.ZipFile(wheel)


def assert_installs_without_kernels(output: str, wheel: zipfile.ZipFile, reason: str) -> None:
    said = [line.strip() for line in output.splitlines()
            if "subtraj: the compiled kernels were not built" in line]
    assert len(said) == 1, output[-3000:]
    assert reason in said[0] and "kernels: jit" in said[0]
    names = wheel.namelist()
    assert not [name for name in names if "_kernels" in name]
    assert "subtraj/cli/main.py" in names
    note = wheel.read("subtraj/cli/kernel_build.txt").decode()
    assert reason in note and note.count("\n") == 1
    assert any(name.endswith(".dist-info/licenses/LICENSE") for name in names)


needs_build_tools = pytest.mark.skipif(
    importlib.util.find_spec("numba") is None or importlib.util.find_spec("setuptools") is None,
    reason="needs numba and setuptools installed here (the test extra)")


@pytest.mark.slow
@needs_build_tools
def test_no_c_compiler_installs_without_the_kernels(tmp_path: Path) -> None:
    output, wheel = built_wheel(tmp_path, {"CC": "/bin/false"})
    assert_installs_without_kernels(output, wheel, "no working C compiler (CC=/bin/false)")


#: The lexer, the first kernel the build compiles, with a line numba cannot type.
LEX_BODY = ("    means the tables are too small for the next line (grow words or comments).\n"
            '    """\n')
#: A build that gets past the C compiler's probe and fails after it: (environment, changed
#: source file -> (old, new), the reason said).
LATER_FAILURES = {
    "no C++ compiler": ({"CXX": "/bin/false"}, {}, "no working C++ compiler"),
    "a kernel that does not compile": (
        {}, {"gcode/lex_kernel.py": (LEX_BODY, LEX_BODY + "    pos += len(object())\n")},
        "a kernel did not compile or link: TypingError"),
}


@pytest.mark.slow
@needs_build_tools
@pytest.mark.parametrize("case", list(LATER_FAILURES))
def test_a_later_build_failure_installs_without_the_kernels(case: str, tmp_path: Path) -> None:
    """numba's toolchain probe compiles a C and a C++ file (RuntimeError without C++); a
    kernel may fail to type."""
    if shutil.which("cc") is None and shutil.which("gcc") is None:
        pytest.skip("no C compiler here: the build fails before this point")
    env, change, reason = LATER_FAILURES[case]
    output, wheel = built_wheel(tmp_path, env, change)
    assert_installs_without_kernels(output, wheel, reason)


# -- what --version says -----------------------------------------------------------------------


def version_of(**env: str) -> str:
    base = {k: v for k, v in os.environ.items() if k not in ("SUBTRAJ_AOT", "SUBTRAJ_JIT")}
    done = subprocess.run([str(SUBTRAJ), "--version"], capture_output=True, text=True,
                          env={**base, **env}, timeout=120, check=False)
    assert done.returncode == 0 and done.stderr == "", done.stderr
    return done.stdout


@pytest.mark.skipif(not SUBTRAJ.exists(), reason="the subtraj command is not installed")
def test_version_names_the_form_the_kernels_run_in() -> None:
    lines = version_of().splitlines()
    assert lines[0] == f"subtraj, version {version.VERSION}"
    form = "built" if jit.ahead_of_time() else "jit"
    assert lines[1].startswith(f"kernels: {form} (")
    assert lines[2].startswith("Python (CPython) 3.")
    assert version_of(SUBTRAJ_AOT="0").splitlines()[1].startswith(
        "kernels: jit (numba compiles them at run time")
    assert version_of(SUBTRAJ_JIT="0").splitlines()[1] == (
        "kernels: python (plain Python, as SUBTRAJ_JIT=0 asks)")


def test_version_says_why_the_install_did_not_build_them(monkeypatch: pytest.MonkeyPatch,
                                                         tmp_path: Path) -> None:
    note = tmp_path / "kernel_build.txt"
    note.write_text("no working C compiler (CC=/bin/false): an empty C file did not compile\n")
    monkeypatch.setattr(version, "BUILD_NOTE", str(note))
    monkeypatch.setattr(jit, "kernel_form", lambda: "jit")
    monkeypatch.delenv("SUBTRAJ_AOT", raising=False)
    line = version.version_text().splitlines()[1]
    assert line == ("kernels: jit (numba compiles them at run time for big jobs, small ones run "
                    "plain Python; not built at the install: no working C compiler "
                    "(CC=/bin/false): an empty C file did not compile)")
    monkeypatch.setattr(version, "BUILD_NOTE", str(tmp_path / "none.txt"))
    assert version.build_note() is None


def test_the_form_without_numba_is_python(monkeypatch: pytest.MonkeyPatch) -> None:
    """No extension and no numba that imports: the kernels run as the Python they are."""
    monkeypatch.delenv("SUBTRAJ_JIT", raising=False)
    monkeypatch.setattr(jit, "ahead_of_time", lambda: False)
    monkeypatch.setitem(sys.modules, "numba", None)  # import numba fails
    assert jit.kernel_form() == "python"
    assert version.version_text().splitlines()[1].startswith(
        "kernels: python (plain Python: numba cannot be imported")
