"""The kernels built ahead of time: the build made them, their modules compile from the source
tree alone, every call is checked against the signature, and the three forms (built ahead of
time, compiled by numba at run time, plain Python) write the same bytes."""

from __future__ import annotations

import ast
import importlib
import inspect
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from subtraj.core import jit
from subtraj.core.kernel_table import EXTENSION, KERNELS, export_name

SAMPLES = Path(__file__).resolve().parent.parent / "samples"
#: What a kernel's module may import: the build loads it from its file, without the package.
PURE_IMPORTS = {"__future__", "math", "typing", "numpy"}


def test_the_build_compiled_the_kernels() -> None:
    """The installed package carries the extension (setup.py builds it; where it cannot, the
    package falls back to numba at run time, which this test reports as a failure)."""
    assert importlib.util.find_spec(EXTENSION) is not None, (
        "the compiled kernels were not built: look for 'subtraj: the compiled kernels were "
        "not built' in the output of pip install")
    assert jit.ahead_of_time()


@pytest.mark.parametrize("module,function", [(m, f) for m, f, _, _ in KERNELS])
def test_each_kernel_is_pure_and_exported(module: str, function: str) -> None:
    kernel = getattr(importlib.import_module(module), function)
    tree = ast.parse(inspect.getsource(importlib.import_module(module)))
    imported = {alias.name.split(".")[0] for node in ast.walk(tree)
                if isinstance(node, ast.Import) for alias in node.names}
    imported |= {(node.module or "").split(".")[0] for node in ast.walk(tree)
                 if isinstance(node, ast.ImportFrom) and node.level == 0}
    assert imported <= PURE_IMPORTS, f"{module} imports {sorted(imported - PURE_IMPORTS)}"
    # relative imports: only of other kernels' modules (the build loads them from the tree),
    # of this package (``.x``) or of another one of the same folder (``..curves.x``)
    kernel_modules = {m for m, _, _, _ in KERNELS}
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level > 0:
            package = module.rsplit(".", node.level)[0]
            assert package.count(".") >= 1 and f"{package}.{node.module}" in kernel_modules, (
                f"{module} imports {'.' * node.level}{node.module}, not a kernel's module")
    if jit.ahead_of_time():
        assert hasattr(importlib.import_module(EXTENSION), export_name(module, function))
        assert jit.compiled(kernel) is not kernel
        assert jit.compiled(kernel) is jit.compiled(kernel)  # one checked wrapper


def _checked_nearest():  # type: ignore[no-untyped-def]
    from subtraj.core.nearest_kernel import nearest_loop

    built = jit.compiled(nearest_loop)
    if not jit.ahead_of_time() or built is None:
        pytest.skip("the kernels were not built ahead of time")
    return built


def test_a_call_is_checked_against_the_signature() -> None:
    loop = _checked_nearest()
    path = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]])
    points = np.array([[0.5, 1.0], [1.5, -2.0]])
    dist, param = np.empty(2), np.empty(2)
    loop(points, path, np.array([0, 1]), 1, dist, param)
    assert dist.tolist() == [1.0, 2.0] and param.tolist() == [0.5, 1.5]
    readonly = points.copy()
    readonly.flags.writeable = False  # an input the kernel only reads may be read-only
    loop(readonly, path, np.array([0, 1]), 1, dist, param)
    bad = [
        ((points[:, ::-1], path, np.array([0, 1]), 1, dist, param),
         "argument 0 must be a C-contiguous 2-D float64 array, got a strided"),
        ((points, path.astype(np.float32), np.array([0, 1]), 1, dist, param),
         "argument 1 must be a C-contiguous 2-D float64 array, got a C-contiguous 2-D float32"),
        ((points, path, np.array([0.0, 1.0]), 1, dist, param), "argument 2 must be"),
        ((points, path, np.array([0, 1]), 1.0, dist, param), "argument 3 must be an int, got"),
        ((points, path, np.array([0, 1]), True, dist, param), "argument 3 must be an int, got"),
        ((points, path, np.array([0, 1]), 1, np.empty(2)[None, :], param),
         "argument 4 must be a C-contiguous writable 1-D"),
        ((points, path, np.array([0, 1]), 1, dist), "takes 6 arguments, got 5"),
    ]
    readonly_out = np.empty(2)
    readonly_out.flags.writeable = False
    bad.append(((points, path, np.array([0, 1]), 1, dist, readonly_out),
                "argument 5 must be a C-contiguous writable 1-D float64 array, got a "
                "C-contiguous read-only"))
    for args, message in bad:
        with pytest.raises(TypeError) as refused:
            loop(*args)
        assert str(refused.value).startswith("subtraj.core.nearest_kernel.nearest_loop")
        assert message in str(refused.value), str(refused.value)


def test_the_unchecked_form_is_the_built_function() -> None:
    """A hot caller that makes its arrays itself takes the built function without the check:
    the same numbers, no wrapper (a strided array would be misread there, not refused)."""
    from subtraj.core.nearest_kernel import nearest_loop

    checked_loop = _checked_nearest()
    raw = jit.compiled(nearest_loop, check=False)
    extension = importlib.import_module(EXTENSION)
    assert raw is getattr(extension, export_name("subtraj.core.nearest_kernel", "nearest_loop"))
    assert raw is not checked_loop and checked_loop.__wrapped__ is raw
    path = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]])
    points = np.array([[0.5, 1.0], [1.5, -2.0]])
    got = []
    for loop in (checked_loop, raw):
        dist, param = np.empty(2), np.empty(2)
        loop(points, path, np.array([0, 1]), 1, dist, param)
        got.append((dist.tolist(), param.tolist()))
    assert got[0] == got[1] == ([1.0, 2.0], [0.5, 1.5])


def _convert(env: dict[str, str], source: Path, out: Path, *extra: str) -> bytes:
    done = subprocess.run([sys.executable, "-m", "subtraj.cli.main", "convert", str(source),
                           "-o", str(out), *extra], capture_output=True, env=env, timeout=600,
                          check=False)
    assert done.returncode == 0, done.stderr.decode()
    return out.read_bytes()


@pytest.mark.slow
def test_the_three_forms_write_the_same_bytes(tmp_path: Path) -> None:
    """A program big enough to load numba at run time (a 30,000-line contour with arcs), and a
    point list: built ahead of time, compiled at run time and plain Python agree byte for byte,
    the G-code blocks and the servo table alike."""
    program = tmp_path / "contour.ngc"
    t = np.linspace(0.0, 12.0 * np.pi, 30_000)
    xy = np.column_stack([30.0 * np.cos(t) + 3.0 * np.cos(7.0 * t), 30.0 * np.sin(t)])
    lines = ["G21 G90 G17", "G0 X33 Y0", "G1 F900"]
    lines += [f"X{x:.4f} Y{y:.4f}" for x, y in xy]
    lines += ["G2 X43 Y0 I5 J0", "G3 X33 Y0 I-5 J0", "M2"]
    program.write_text("\n".join(lines) + "\n")
    points = tmp_path / "spiral.csv"
    np.savetxt(points, np.column_stack([t * np.cos(t), t * np.sin(t)])[:3000], fmt="%.5f",
               delimiter=",")
    base = {k: v for k, v in os.environ.items() if k not in ("SUBTRAJ_JIT", "SUBTRAJ_AOT")}
    forms = {"ahead of time": {}, "run time": {"SUBTRAJ_AOT": "0", "SUBTRAJ_JIT": "1"},
             "plain Python": {"SUBTRAJ_JIT": "0"}}
    cases = [(program, ".ngc", ()), (points, ".ngc", ("--feed", "3000mm/min")),
             (points, ".csv", ("--feed", "3000mm/min"))]
    for source, suffix, extra in cases:
        written = {name: _convert({**base, **env}, source, tmp_path / f"{name}{suffix}", *extra)
                   for name, env in forms.items()}
        assert written["run time"] == written["ahead of time"], (source.name, suffix)
        assert written["plain Python"] == written["ahead of time"], (source.name, suffix)


def test_a_small_conversion_imports_neither_numba_nor_scipy(tmp_path: Path) -> None:
    code = ("import sys; from subtraj.cli.main import main\n"
            "sys.argv[0] = 'subtraj'\n"
            "try:\n    main()\nexcept SystemExit:\n    pass\n"
            "print(sorted(m for m in ('numba', 'llvmlite', 'scipy') if m in sys.modules))")
    for sample, extra in (("gears.csv", ("--feed", "600mm/min")), ("fusion_flower.nc", ())):
        done = subprocess.run([sys.executable, "-c", code, "convert", str(SAMPLES / sample),
                               *extra, "-o", str(tmp_path / "o.ngc")], capture_output=True,
                              text=True, timeout=300, check=False,
                              env={k: v for k, v in os.environ.items() if k != "SUBTRAJ_JIT"})
        assert done.returncode == 0, done.stderr
        assert done.stdout.strip() == "[]", sample
