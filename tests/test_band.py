"""Core geometry for G-code runs: arc sampling, the band bound, graded spacing, banded streams."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import cKDTree

from subtraj.core.certify.frechet import band_bound
from subtraj.core.errors import GeometryError, UsageError
from subtraj.core.geometry import point_segment_distance
from subtraj.core.prepare import WINDOW_POINTS
from subtraj.core.prepare.arcs import ArcMove, arc_sweep, sample_arc
from subtraj.core.prepare.spacing import GROWTH, graded_points
from subtraj.core.toolpath import Run

from curves import pieces_of


def dense(polyline: np.ndarray, step: float) -> np.ndarray:
    out = [polyline[:1]]
    for a, b in zip(polyline[:-1], polyline[1:], strict=True):
        n = max(1, math.ceil(np.linalg.norm(b - a) / step))
        t = np.linspace(0, 1, n + 1)[1:, None]
        out.append(a + t * (b - a))
    return np.vstack(out)


def hausdorff(a: np.ndarray, b: np.ndarray, step: float) -> float:
    da, db = dense(a, step), dense(b, step)
    return max(cKDTree(db).query(da)[0].max(), cKDTree(da).query(db)[0].max())


XY = (0, 1, 2)


def test_full_circle_sweep_and_turns() -> None:
    s, c = np.array([10.0, 0, 0]), np.array([5.0, 0, 0])
    assert arc_sweep(ArcMove(s, s, c, XY, clockwise=False)) == pytest.approx(2 * math.pi)
    assert arc_sweep(ArcMove(s, s, c, XY, clockwise=True)) == pytest.approx(-2 * math.pi)
    assert arc_sweep(ArcMove(s, s, c, XY, True, turns=3)) == pytest.approx(-6 * math.pi)
    half = np.array([0.0, 0, 0])
    assert arc_sweep(ArcMove(s, half, c, XY, clockwise=False)) == pytest.approx(math.pi)


@pytest.mark.parametrize("clockwise", [False, True])
@pytest.mark.parametrize("axes", [(0, 1, 2), (2, 0, 1), (1, 2, 0)])
def test_sampled_arc_is_within_its_bound(clockwise: bool, axes: tuple[int, int, int]) -> None:
    u, v, w = axes
    start, centre, end = np.zeros(3), np.zeros(3), np.zeros(3)
    start[u], centre[u] = 3.0, 1.0
    end[u], end[v], end[w] = 1.0, 2.0, -1.5  # a quarter (or three quarters) and a helix
    pts, err = sample_arc(ArcMove(start, end, centre, axes, clockwise), max_error_mm=0.001)
    assert err <= 0.001
    assert np.array_equal(pts[-1], end)
    poly = np.vstack([start, pts])
    # exact helix, densely: the polyline is within err of it (and it of the polyline)
    sweep = arc_sweep(ArcMove(start, end, centre, axes, clockwise))
    t = np.linspace(0, 1, 20001)
    exact = np.zeros((len(t), 3))
    exact[:, u] = centre[u] + 2.0 * np.cos(sweep * t)
    exact[:, v] = centre[v] + 2.0 * np.sin(sweep * t)
    exact[:, w] = -1.5 * t
    assert hausdorff(poly, exact, 1e-4) <= err + 1e-4
    assert err > 0.001 / 8  # not absurdly over-sampled


def test_arc_rejects_zero_radius() -> None:
    with pytest.raises(GeometryError):
        sample_arc(ArcMove(np.zeros(3), np.ones(3), np.zeros(3), XY, False), max_error_mm=0.001)


def test_point_segment_distance() -> None:
    d, t = point_segment_distance(
        np.array([[0.5, 1.0], [2.0, 0.0]]), np.array([[0.0, 0.0]] * 2), np.array([[1.0, 0.0]] * 2)
    )
    assert d.tolist() == [1.0, 1.0] and t.tolist() == [0.5, 1.0]


def _hints(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    sa = np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(a, axis=0), axis=1))])
    sb = np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(b, axis=0), axis=1))])
    sa *= sb[-1] / sa[-1]
    return np.searchsorted(sb, sa, "right") - 1, np.searchsorted(sa, sb, "right") - 1


@st.composite
def _noisy(draw: st.DrawFn) -> tuple[int, np.ndarray]:
    """(n, out): n reference points and an output polyline of m points near the same curve,
    every offset drawn by hypothesis (failures shrink to small offsets)."""
    n = draw(st.integers(3, 30))
    m = draw(st.integers(3, 60))
    offsets = draw(st.lists(st.tuples(*[st.floats(-0.05, 0.05)] * 3), min_size=m - 2,
                            max_size=m - 2))
    s = np.linspace(0, 1, m)
    out = np.column_stack([10 * s, np.sin(3 * s), np.zeros(m)])
    out[1:-1] += np.asarray(offsets).reshape(m - 2, 3)
    return n, out


@settings(max_examples=40, deadline=None)
@given(_noisy())
def test_band_bound_is_an_upper_bound(case: tuple[int, np.ndarray]) -> None:
    n, out = case
    t = np.linspace(0, 1, n)
    ref = np.column_stack([10 * t, np.sin(3 * t), np.zeros(n)])
    out[0], out[-1] = ref[0], ref[-1]
    ho, hr = _hints(out, ref)
    check = band_bound(out, ref, ho, hr)
    truth = hausdorff(out, ref, 1e-3)
    assert check.distance_mm >= truth - 1e-3
    assert check.interval_mm.shape == (n - 1,)


def test_band_bound_is_tight_for_a_parallel_offset() -> None:
    x = np.linspace(0, 10, 11)
    ref = np.column_stack([x, np.zeros(11), np.zeros(11)])
    out = np.column_stack([np.linspace(0, 10, 37), np.full(37, 0.003), np.zeros(37)])
    out[0], out[-1] = ref[0], ref[-1]
    ho, hr = _hints(out, ref)
    check = band_bound(out, ref, ho, hr)
    assert 0.003 <= check.distance_mm < 0.0031 + 1e-9 or check.distance_mm == pytest.approx(
        math.hypot(0.003, 10 / 36), rel=1e-6
    )


def test_band_bound_refuses_a_path_that_runs_backwards() -> None:
    ref = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]])
    out = np.array([[0.0, 0, 0], [2.0, 0, 0], [1.0, 0, 0], [3.0, 0, 0]])
    check = band_bound(out, ref, np.array([0, 2, 1, 2]), np.array([0, 1, 1, 2]))
    assert check.distance_mm == math.inf
    assert np.isinf(check.interval_mm).any()


def test_graded_points_keep_the_polyline_and_even_the_spacing() -> None:
    pts = np.array([[0, 0, 0], [0.1, 0, 0], [0.2, 0.01, 0], [20, 0.5, 0], [20.1, 0.5, 0]], float)
    lines = np.arange(5, dtype=np.int64)
    new, new_lines, index = graded_points(pts, lines)
    assert np.array_equal(new[index], pts)
    assert len(new) > len(pts) and len(new_lines) == len(new)
    # every new point is on the old polyline, every old point is kept, in order
    d, _ = point_segment_distance(new[:, None, :], pts[None, :-1], pts[None, 1:])
    assert d.min(axis=1).max() < 1e-12
    assert [i for i, p in enumerate(new) if any((p == pts).all(axis=1))] == sorted(
        int(np.flatnonzero((new == q).all(axis=1))[0]) for q in pts
    )
    seg = np.linalg.norm(np.diff(new, axis=0), axis=1)
    ratio = np.maximum(seg[1:] / seg[:-1], seg[:-1] / seg[1:])
    assert ratio.max() <= 2 * GROWTH


def _band_of(streams: list, ref: np.ndarray) -> float:
    out = np.vstack([streams[0].points_mm[:1]] + [b.points_mm[1:] for b in streams])
    return hausdorff(out, ref, 2e-4)


@pytest.mark.parametrize("budget", [0.002, 0.0005])
def test_streams_in_band_hold_a_hard_case(budget: float) -> None:
    # short segments, a very long one, short again: the spline would overshoot
    pts = np.array(
        [[0, 0, 0], [0.1, 0.01, 0], [0.2, 0.03, 0], [0.3, 0.06, 0], [12, 0.5, 0],
         [12.1, 0.52, 0], [12.2, 0.56, 0], [12.3, 0.62, 0]], float
    )
    run = Run.from_points(pts, feed_mm_min=1200.0)
    result = pieces_of(run, tolerance_mm=budget, period_s=0.001)
    assert all(b.bound_mm <= budget for b in result)
    assert _band_of(result, pts) <= budget + 2e-4
    assert np.array_equal(result[-1].points_mm[-1], pts[-1, :3])


def test_two_point_run_is_straight_fixed_chord_steps() -> None:
    """A servo table walks a straight move in fixed chords; G-code writes it as one block."""
    pts = np.array([[0.0, 0, 0], [1.0, 1.0, 0.5]])
    run = Run.from_points(pts, feed_mm_min=600.0)
    (block,) = pieces_of(run, tolerance_mm=1e-3)
    assert np.array_equal(block.points_mm, pts)
    result = pieces_of(run, tolerance_mm=1e-3, blocks=False)
    assert len(result) == 1
    p = result[0].points_mm
    steps = np.linalg.norm(np.diff(p, axis=0), axis=1)
    assert np.allclose(steps[:-1], 0.01, rtol=1e-9)
    assert 0 < steps[-1] <= 0.01 + 1e-12
    assert np.array_equal(p[-1], pts[1])
    direction = (pts[1] - pts[0]) / np.linalg.norm(pts[1] - pts[0])
    off = (p - pts[0]) - ((p - pts[0]) @ direction)[:, None] * direction
    assert np.abs(off).max() < 1e-12


def test_no_budget_left_is_an_error() -> None:
    run = Run.from_points([[0, 0, 0], [1, 0, 0]], feed_mm_min=600.0)
    with pytest.raises(UsageError, match="is too small for the arc sampling"):
        pieces_of(run, tolerance_mm=1e-7)


def test_long_runs_are_fitted_in_windows_that_join_exactly() -> None:
    t = np.linspace(0, 40 * np.pi, 3 * WINDOW_POINTS)
    pts = np.column_stack([t, np.sin(t), 0.1 * np.cos(0.5 * t)])
    run = Run.from_points(pts, feed_mm_min=6000.0)
    pieces = pieces_of(run, tolerance_mm=0.002)
    assert len(pieces) == 3
    for left, right in zip(pieces[:-1], pieces[1:], strict=True):
        assert np.array_equal(left.points_mm[-1], right.points_mm[0])
        joint = left.points_mm[-1]
        assert any(np.array_equal(joint, p) for p in pts)  # a data point
    out = np.vstack([pieces[0].points_mm[:1]] + [p.points_mm[1:] for p in pieces])
    steps = np.linalg.norm(np.diff(out, axis=0), axis=1)
    assert np.count_nonzero(steps < 0.1 * 0.999) <= 2 * len(pieces)  # short steps at joints
    assert all(p.bound_mm <= 0.002 for p in pieces)
