"""Which walk kernel runs: the one rule of core.walk.jit, and a preload (run in a thread by
the CLI for big inputs, where the kernels are compiled at run time) gives the same compiled
kernel that later walks use."""

from __future__ import annotations

import os
import threading
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from subtraj.core import jit as core_jit
from subtraj.core.curves import build_curve
from subtraj.core.walk import jit, kernel
from subtraj.core.walk.sampler import sample_fixed_chord

from curves import curve_options

needs_numba = pytest.mark.skipif(jit.compiled(kernel.walk) is None, reason="numba is missing")


@pytest.fixture
def at_run_time(monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    """The kernels as numba compiles them at run time: the build's are ignored."""
    monkeypatch.setenv("SUBTRAJ_AOT", "0")
    core_jit._built.cache_clear()
    yield
    monkeypatch.delenv("SUBTRAJ_AOT")
    core_jit._built.cache_clear()


@needs_numba
def test_the_rule(monkeypatch: pytest.MonkeyPatch, at_run_time: None) -> None:
    monkeypatch.setenv("SUBTRAJ_JIT", "0")
    assert jit.walk_function(10 * jit.JIT_MIN_STEPS) is kernel.walk
    monkeypatch.setenv("SUBTRAJ_JIT", "1")
    assert jit.walk_function(10) is jit.compiled(kernel.walk)
    monkeypatch.delenv("SUBTRAJ_JIT")
    assert jit.walk_function(jit.JIT_MIN_STEPS) is jit.compiled(kernel.walk)
    assert jit.loaded()  # once loaded, every walk runs compiled
    assert jit.walk_function(10) is jit.compiled(kernel.walk)


def test_built_ahead_of_time_every_job_runs_compiled(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("SUBTRAJ_JIT", raising=False)
    if not jit.ahead_of_time():
        pytest.skip("the kernels were not built ahead of time (test_aot says why)")
    assert jit.walk_function(10) is jit.compiled(kernel.walk)
    assert jit.use_compiled(1) and jit.loaded()
    monkeypatch.setenv("SUBTRAJ_JIT", "0")
    assert jit.walk_function(10 * jit.JIT_MIN_STEPS) is kernel.walk


@needs_numba
def test_preload_in_a_thread_then_the_same_points(monkeypatch: pytest.MonkeyPatch,
                                                   at_run_time: None) -> None:
    monkeypatch.delenv("SUBTRAJ_JIT", raising=False)
    loader = threading.Thread(target=core_jit.preload, args=(jit.warm_up,))
    loader.start()
    t = np.linspace(0.0, 6.0, 200)
    curve = build_curve(np.column_stack([np.cos(t), np.sin(t), 0.1 * t]), False, curve_options(),
                        min_chord_mm=0.01, tolerance_mm=1e-4)
    loader.join()
    compiled = sample_fixed_chord(curve, 0.01)
    monkeypatch.setenv("SUBTRAJ_JIT", "0")
    python = sample_fixed_chord(curve, 0.01)
    assert np.array_equal(compiled.points_mm, python.points_mm)
    assert np.array_equal(compiled.arc_mm, python.arc_mm)


@settings(max_examples=40, deadline=None)
@given(st.integers(min_value=1, max_value=3), st.integers(min_value=2, max_value=30),
       st.integers(min_value=1, max_value=25), st.integers(min_value=0, max_value=3),
       st.integers(min_value=0, max_value=2**32 - 1), st.booleans())
def test_nearest_compiled_and_vectorised_agree_exactly(dims: int, path_points: int,
                                                       count: int, window: int, seed: int,
                                                       repeat: bool) -> None:
    """The compiled point-by-point search gives the vectorised search's numbers, bit for bit
    (ties, zero-length segments and hints off the ends included)."""
    from subtraj.core.geometry import nearest_loop, nearest_vectorised
    from subtraj.core.jit import compiled

    loop = compiled(nearest_loop)
    assert loop is not None
    rng = np.random.default_rng(seed)
    path = np.round(rng.normal(size=(path_points, dims)), 1)
    if repeat:
        path[path_points // 2] = path[path_points // 2 - 1]  # a zero-length segment
    points = np.round(rng.normal(size=(count, dims)), 1)
    hint = rng.integers(-2, path_points + 2, size=count)
    want_d, want_p = nearest_vectorised(points, path, hint, window)
    for kernel_ in (loop, nearest_loop):
        dist, param = np.empty(count), np.empty(count)
        kernel_(points, path, hint.astype(np.int64), window, dist, param)
        assert np.array_equal(dist, want_d) and np.array_equal(param, want_p)


@pytest.mark.parametrize("form", ["ahead of time", "run time"])
def test_a_big_point_list_runs_compiled(tmp_path: Path, form: str) -> None:
    """Compiled at run time, a point list big enough for the rule loads numba and the kernels
    (the block planner among them) as a big G-code program does, and a small one does not;
    built ahead of time, both run compiled and neither imports numba."""
    import subprocess
    import sys

    if form == "ahead of time" and not jit.ahead_of_time():
        pytest.skip("the kernels were not built ahead of time (test_aot says why)")
    code = ("import sys; from subtraj.cli.main import main; from subtraj.core import jit\n"
            "sys.argv[0] = 'subtraj'\n"
            "try:\n    main()\nexcept SystemExit:\n    pass\n"
            "print('compiled' if jit.loaded() else 'plain', 'numba' in sys.modules)")
    t = np.linspace(0.0, 40.0 * np.pi, 30_000)
    env = {k: v for k, v in os.environ.items() if k not in ("SUBTRAJ_JIT", "SUBTRAJ_AOT")}
    if form == "run time":
        env["SUBTRAJ_AOT"] = "0"
        cases = ((30_000, "compiled True"), (300, "plain False"))
    else:
        cases = ((30_000, "compiled False"), (300, "compiled False"))
    for count, wanted in cases:
        points = tmp_path / f"p{count}.csv"
        np.savetxt(points, np.column_stack([np.cos(t), np.sin(t)])[:count] * 5.0, fmt="%.5f",
                   delimiter=",")
        done = subprocess.run([sys.executable, "-c", code, "convert", str(points), "--feed",
                               "6000mm/min", "-o", str(tmp_path / "o.ngc")],
                              capture_output=True, text=True, timeout=300, env=env)
        assert done.returncode == 0, done.stderr
        assert done.stdout.strip() == wanted


def test_a_big_input_loads_its_kernels_first(monkeypatch: pytest.MonkeyPatch,
                                             at_run_time: None) -> None:
    """The program API's preload by the input's size: G-code starts with its lexer, a point
    list (no lexer) with the walk; SUBTRAJ_JIT=0 loads nothing."""
    from subtraj.core import geometry
    from subtraj.core.curves import banded_solve
    from subtraj.gcode import formatting, lexer, program

    loaded: list[tuple[object, ...]] = []
    monkeypatch.setattr(program, "preload", lambda *warm_ups: loaded.append(warm_ups))
    monkeypatch.delenv("SUBTRAJ_JIT", raising=False)
    big = 100 * jit.JIT_MIN_STEPS
    for kind in ("gcode", "points"):
        loader = program._load_kernels(big, kind)
        assert loader is not None
        loader.join()
    after = (jit.warm_up, geometry.warm_up, formatting.warm_up, banded_solve.warm_up)
    assert loaded == [(lexer.warm_up, *after), after]
    monkeypatch.setenv("SUBTRAJ_JIT", "0")
    assert program._load_kernels(big, "points") is None


def test_built_kernels_need_no_loading(monkeypatch: pytest.MonkeyPatch) -> None:
    from subtraj.gcode import program

    if not jit.ahead_of_time():
        pytest.skip("the kernels were not built ahead of time (test_aot says why)")
    monkeypatch.delenv("SUBTRAJ_JIT", raising=False)
    assert program._load_kernels(100 * jit.JIT_MIN_STEPS, "gcode") is None


@settings(max_examples=60, deadline=None)
@given(st.integers(min_value=1, max_value=12), st.integers(min_value=1, max_value=30),
       st.integers(min_value=0, max_value=2**32 - 1), st.booleans())
def test_blossoms_compiled_and_vectorised_agree_exactly(pieces: int, count: int, seed: int,
                                                        on_knots: bool) -> None:
    """The compiled row-by-row blossoms give the vectorised ones' numbers, bit for bit:
    arguments on knots, off the ends (clipped to the first and last piece) and repeated."""
    from subtraj.core.curves import spline
    from subtraj.core.curves.blossom_kernel import blossom_loop
    from subtraj.core.jit import compiled

    loop = compiled(blossom_loop)
    assert loop is not None
    rng = np.random.default_rng(seed)
    inner = np.cumsum(rng.integers(1, 20, size=pieces + 1)) * 0.1  # no empty interval
    knots = np.concatenate([np.repeat(inner[0], 3), inner, np.repeat(inner[-1], 3)])
    args = np.sort(np.round(rng.uniform(-1.0, inner[-1] + 1.0, size=(count, 3)), 1), axis=1)
    if on_knots:
        args[:, 1] = rng.choice(knots, size=count)
        args = np.sort(args, axis=1)
    span = (3, len(knots) - 5)
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("SUBTRAJ_JIT", "0")  # the vectorised form
        want_cols, want_weights = spline.blossom_rows(knots, args, span)
    for kernel_ in (loop, blossom_loop):
        cols, weights = np.empty((count, 4), dtype=np.int64), np.empty((count, 4))
        kernel_(knots, args, span[0], span[1], cols, weights)
        assert np.array_equal(cols, want_cols) and np.array_equal(weights, want_weights)
