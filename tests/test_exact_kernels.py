"""The compiled fit, adaptive refinement, band pairing and graded spacing give the numpy forms'
numbers, bit for bit: the output of a conversion does not depend on which form ran."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from subtraj.core.certify import frechet
from subtraj.core.curves import adaptive, nonuniform
from subtraj.core.curves.adaptive_kernel import adaptive_loop
from subtraj.core.curves.fit_kernel import FIT_SOLVED, fit_open
from subtraj.core.jit import compiled

FIELDS = ("level", "paper_need", "tolerance_need", "is_data", "segment_mm", "bound_mm",
          "walked_mm", "arc_mm")


def _points(seed: int, count: int, dims: int, closed: bool) -> np.ndarray:
    """A random walk with steps of very different lengths (no two points equal)."""
    rng = np.random.default_rng(seed)
    steps = rng.standard_normal((count, dims)) * rng.uniform(0.001, 20.0, size=(count, 1))
    points = np.cumsum(steps, axis=0)
    if closed:
        points -= points.mean(axis=0)
    return points


def _both(call, *args, **kwargs):  # type: ignore[no-untyped-def]
    """``call`` with the numpy forms, then with the compiled kernels."""
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("SUBTRAJ_JIT", "0")
        numpy_form = call(*args, **kwargs)
        patch.setenv("SUBTRAJ_JIT", "1")
        return numpy_form, call(*args, **kwargs)


def _same_refinement(a: adaptive.AdaptiveRefinement, b: adaptive.AdaptiveRefinement) -> None:
    for field in FIELDS:
        x, y = getattr(a, field), getattr(b, field)
        assert x.dtype == y.dtype and x.shape == y.shape, field
        assert np.array_equal(x, y), field
    assert np.array_equal(a.spline.knots, b.spline.knots)
    assert np.array_equal(a.spline.control_mm, b.spline.control_mm)
    assert a.spline.closed == b.spline.closed and a.capped == b.capped


@settings(max_examples=80, deadline=None)
@given(st.integers(min_value=0, max_value=2**32 - 1), st.integers(min_value=2, max_value=40),
       st.sampled_from([2, 3]), st.booleans(), st.floats(min_value=1e-3, max_value=2.0),
       st.floats(min_value=1e-4, max_value=0.05))
def test_adaptive_refinement_compiled_and_numpy_agree_exactly(
        seed: int, count: int, dims: int, closed: bool, chord: float, tolerance: float) -> None:
    closed = closed and count >= 3
    spline = nonuniform.fit(_points(seed, count, dims, closed), closed)
    numpy_form, kernel_form = _both(adaptive.refine_adaptive, spline, min_chord_mm=chord,
                                    tolerance_mm=tolerance)
    _same_refinement(numpy_form, kernel_form)
    assert numpy_form.bound_mm.max() <= tolerance or numpy_form.capped


def test_adaptive_refinement_retries_with_more_room(monkeypatch: pytest.MonkeyPatch) -> None:
    """Where the first guess of the output's size is too small the kernel says how much it
    needs, and the second call gives the same result."""
    spline = nonuniform.fit(_points(4, 12, 3, False), False)
    numpy_form, roomy = _both(adaptive.refine_adaptive, spline, min_chord_mm=0.01,
                              tolerance_mm=1e-4)
    assert len(roomy.level) > 8 * 11  # deeper than three levels: the retry is needed
    monkeypatch.setattr(adaptive, "capacity", lambda intervals: 1)
    monkeypatch.setenv("SUBTRAJ_JIT", "1")
    _same_refinement(numpy_form, adaptive.refine_adaptive(spline, min_chord_mm=0.01,
                                                          tolerance_mm=1e-4))


def test_adaptive_refinement_stops_at_the_size_cap(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(adaptive, "MAX_VERTICES", 40)
    spline = nonuniform.fit(_points(9, 10, 2, True), True)
    numpy_form, kernel_form = _both(adaptive.refine_adaptive, spline, min_chord_mm=1e-3,
                                    tolerance_mm=1e-6)
    assert numpy_form.capped and len(numpy_form.walked_mm) <= 40
    _same_refinement(numpy_form, kernel_form)


def test_the_adaptive_kernel_runs_as_plain_python() -> None:
    """The kernel is plain Python that numba compiles unchanged: both give the same."""
    spline = nonuniform.fit(_points(2, 9, 3, False), False)
    loop = compiled(adaptive_loop)
    assert loop is not None
    results = []
    for kernel in (loop, adaptive_loop):
        room = 5000
        outputs = (np.zeros(room + 7), np.zeros((room + 3, 3)), np.zeros(room, dtype=np.int64),
                   np.zeros(room, dtype=np.int64), np.zeros(room, dtype=np.int64),
                   np.zeros(room + 1, dtype=np.uint8), np.zeros(room), np.zeros(room),
                   np.zeros((room + 1, 3)), np.zeros(room + 1))
        count, capped = kernel(spline.knots, spline.control_mm, False, 1.0, 1e-3,
                               adaptive.MAX_LEVEL, adaptive.MAX_VERTICES, *outputs)
        assert 0 < count <= room and capped == 0
        results.append(outputs)
    for x, y in zip(*results, strict=True):
        assert np.array_equal(x, y)


@settings(max_examples=120, deadline=None)
@given(st.integers(min_value=0, max_value=2**32 - 1), st.integers(min_value=2, max_value=60),
       st.sampled_from([2, 3]), st.sampled_from([1.0, 0.5]))
def test_open_fit_compiled_and_numpy_agree_exactly(seed: int, count: int, dims: int,
                                                   alpha: float) -> None:
    """Segment (2 points), parabola (3), not-a-knot (4 and more); chord-length and
    centripetal parameters."""
    numpy_form, kernel_form = _both(nonuniform.fit, _points(seed, count, dims, False), False,
                                    alpha)
    assert np.array_equal(numpy_form.knots, kernel_form.knots)
    assert np.array_equal(numpy_form.control_mm, kernel_form.control_mm)


def test_the_fit_kernel_interpolates_as_plain_python() -> None:
    points = np.array([[0.0, 0.0], [1.0, 0.5], [2.0, 0.0], [3.5, -1.0], [4.0, 0.0]])
    u = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
    loop = compiled(fit_open)
    assert loop is not None
    outs = []
    for kernel in (loop, fit_open):
        control = np.empty((7, 2))
        assert kernel(u, points, control) == FIT_SOLVED
        outs.append(control)
    assert np.array_equal(outs[0], outs[1])
    spline = nonuniform.NonUniformSpline(
        knots=np.concatenate([[0.0] * 3, u, [u[-1]] * 3]), control_mm=outs[0], closed=False)
    from subtraj.core.curves.spline import evaluate

    assert np.abs(evaluate(spline, u) - points).max() < 1e-12


@settings(max_examples=150, deadline=None)
@given(st.integers(min_value=0, max_value=2**32 - 1), st.integers(min_value=2, max_value=25),
       st.integers(min_value=0, max_value=40), st.sampled_from([2, 3]),
       st.sampled_from([0.0, 1e-6, 1e-3, 0.3]), st.integers(min_value=1, max_value=2))
def test_band_pairing_compiled_and_numpy_agree_exactly(seed: int, count: int, extra: int,
                                                       dims: int, noise: float,
                                                       window: int) -> None:
    """The output follows the reference through every vertex and more points between them,
    off it by ``noise``: pairs that run forwards (a finite bound) and ones that step back
    (inf over the intervals where they do)."""
    rng = np.random.default_rng(seed)
    reference = np.cumsum(rng.standard_normal((count, dims)), axis=0)
    along = np.unique(np.concatenate([np.arange(count), rng.uniform(0, count - 1, extra)]))
    seg = np.minimum(along.astype(np.int64), count - 2)
    output = reference[seg] + (along - seg)[:, None] * (reference[seg + 1] - reference[seg])
    output[1:-1] += rng.normal(0.0, noise, size=(len(output) - 2, dims)) if noise else 0.0
    hint_ref = np.searchsorted(along, np.arange(count), side="right") - 1
    numpy_form, kernel_form = _both(frechet.band_bound, output, reference, seg, hint_ref,
                                    window=window)
    assert numpy_form.distance_mm == kernel_form.distance_mm
    assert np.array_equal(numpy_form.interval_mm, kernel_form.interval_mm)
    if noise == 0.0:
        assert numpy_form.distance_mm < 1e-9


@settings(max_examples=300, deadline=None)
@given(st.floats(min_value=1e-4, max_value=1e3), st.floats(min_value=1e-5, max_value=1e3),
       st.one_of(st.just(float("inf")), st.floats(min_value=1e-5, max_value=1e3)))
def test_graded_breaks_grow_from_the_short_neighbours(length: float, left: float,
                                                      right: float) -> None:
    from subtraj.core.prepare.spacing import GROWTH, graded_breaks

    breaks = graded_breaks(length, left, right)
    edges = [0.0, *breaks, length]
    pieces = np.diff(edges)
    assert (pieces > 0).all()
    if not length > GROWTH * min(left, right):
        assert not breaks  # not needed: none
    if breaks:  # from either neighbour the pieces grow by at most GROWTH at a time
        assert pieces[0] <= GROWTH * left * (1 + 1e-9)
        assert pieces[-1] <= GROWTH * right * (1 + 1e-9) + 1e-10 * length  # sums round
        ratio = np.maximum(pieces[1:] / pieces[:-1], pieces[:-1] / pieces[1:])
        assert ratio.max() <= GROWTH**2 * (1 + 1e-9)  # the even middle: up to GROWTH more


@settings(max_examples=150, deadline=None)
@given(st.integers(min_value=0, max_value=2**32 - 1), st.integers(min_value=3, max_value=40),
       st.sampled_from([2, 3]))
def test_graded_points_compiled_and_numpy_agree_exactly(seed: int, count: int,
                                                        dims: int) -> None:
    """Segments of lengths over eleven orders of magnitude: long ones among short ones."""
    from subtraj.core.prepare import spacing

    rng = np.random.default_rng(seed)
    steps = rng.standard_normal((count, dims)) * np.exp(rng.uniform(-6, 5, (count, 1)))
    points = np.cumsum(steps, axis=0)
    lines = np.arange(count, dtype=np.int64) * 3 + 1
    numpy_form, kernel_form = _both(spacing.graded_points, points, lines)
    for x, y in zip(numpy_form, kernel_form, strict=True):
        assert x.dtype == y.dtype and np.array_equal(x, y)
    grown, _, index = kernel_form
    assert np.array_equal(grown[index], points)  # the old points, in order, unchanged


@settings(max_examples=150, deadline=None)
@given(st.integers(min_value=0, max_value=2**32 - 1), st.integers(min_value=2, max_value=30),
       st.integers(min_value=2, max_value=40), st.sampled_from([2, 3]),
       st.sampled_from([0.0, 1e-7, 1e-3, 0.2]))
def test_chord_deviation_compiled_and_numpy_agree_exactly(seed: int, vertices: int,
                                                          steps: int, dims: int,
                                                          noise: float) -> None:
    """Steps along a polyline, each passing the vertices between its ends: their distance from
    the chord, and inf where the vertices' projections go back (noise makes some do)."""
    from subtraj.core.certify import check

    rng = np.random.default_rng(seed)
    polyline = np.cumsum(rng.standard_normal((vertices, dims)), axis=0)
    along = np.sort(rng.uniform(0.0, vertices - 1, steps))
    along[0], along[-1] = 0.0, vertices - 1
    segment = np.minimum(along.astype(np.int64), vertices - 2)
    points = polyline[segment] + (along - segment)[:, None] * (
        polyline[segment + 1] - polyline[segment])
    points += rng.normal(0.0, noise, size=points.shape) if noise else 0.0
    chunk = check._Output(points, segment, along, np.full(steps - 1, 600.0))
    numpy_form, kernel_form = _both(check._chord_deviation, polyline, chunk)
    assert numpy_form.shape == (steps - 1,)
    assert np.array_equal(numpy_form, kernel_form)
