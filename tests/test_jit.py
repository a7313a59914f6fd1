"""Which walk kernel runs: the one rule of core.walk.jit, and a preload (run in a thread by
the CLI for big inputs) gives the same compiled kernel that later walks use."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from subtraj.core.curves import build_curve
from subtraj.core.walk import jit, kernel
from subtraj.core.walk.sampler import sample_fixed_chord

needs_numba = pytest.mark.skipif(jit.compiled(kernel.walk) is None, reason="numba is missing")


@needs_numba
def test_the_rule(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("SUBTRAJ_JIT", "0")
    assert jit.walk_function(10 * jit.JIT_MIN_STEPS) is kernel.walk
    monkeypatch.setenv("SUBTRAJ_JIT", "1")
    assert jit.walk_function(10) is jit.compiled(kernel.walk)
    monkeypatch.delenv("SUBTRAJ_JIT")
    assert jit.walk_function(jit.JIT_MIN_STEPS) is jit.compiled(kernel.walk)
    assert jit.loaded()  # once loaded, every walk runs compiled
    assert jit.walk_function(10) is jit.compiled(kernel.walk)


@needs_numba
def test_preload_in_a_thread_then_the_same_points(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("SUBTRAJ_JIT", raising=False)
    loader = threading.Thread(target=jit.preload)
    loader.start()
    t = np.linspace(0.0, 6.0, 200)
    curve = build_curve(np.column_stack([np.cos(t), np.sin(t), 0.1 * t]), False,
                        min_chord_mm=0.01, tolerance_mm=1e-4)
    loader.join()
    compiled = sample_fixed_chord(curve, 0.01)
    monkeypatch.setenv("SUBTRAJ_JIT", "0")
    python = sample_fixed_chord(curve, 0.01)
    assert np.array_equal(compiled.points_mm, python.points_mm)
    assert np.array_equal(compiled.arc_mm, python.arc_mm)


def test_a_big_input_loads_its_kernels_first(monkeypatch: pytest.MonkeyPatch) -> None:
    """The CLI's preload by the input's size: G-code starts with its lexer, a point list (no
    lexer) with the walk; SUBTRAJ_JIT=0 loads nothing."""
    from subtraj.cli import conversion
    from subtraj.gcode import formatting, lexer

    loaded: list[tuple[object, ...]] = []
    monkeypatch.setattr(conversion, "preload", lambda *warm_ups: loaded.append(warm_ups))
    monkeypatch.delenv("SUBTRAJ_JIT", raising=False)
    big = 100 * jit.JIT_MIN_STEPS * conversion.BYTES_PER_STEP
    for kind in ("gcode", "points"):
        loader = conversion._preload(big, kind)
        assert loader is not None
        loader.join()
    assert loaded == [(lexer.warm_up, jit.warm_up, formatting.warm_up),
                      (jit.warm_up, formatting.warm_up)]
    monkeypatch.setenv("SUBTRAJ_JIT", "0")
    assert conversion._preload(big, "points") is None
