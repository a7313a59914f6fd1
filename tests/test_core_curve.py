"""The paper's uniform curve: interpolation, subdivision, the tensor M, limit points and the
level rules."""

from __future__ import annotations

import numpy as np
import pytest

from subtraj.core.curves import build_curve
from subtraj.core.curves.uniform import (
    control_points,
    limit_points,
    polyline_bound,
    refined_count,
    second_difference_max,
    subdivide,
    subdivide_once,
)
from subtraj.core.errors import GeometryError
from subtraj.core.geometry import drop_repeats
from subtraj.core.paper.tensor import subdivision_matrix
from subtraj.core.paper.tensor import uniform_tensor as tensor

from curves import curve_options, uniform_bspline

RNG = np.random.default_rng(7)


@pytest.mark.parametrize("closed", [False, True])
def test_interpolation_puts_limit_points_on_the_data(closed: bool) -> None:
    q = RNG.normal(size=(40, 3))
    c = control_points(q, closed)
    assert np.abs(limit_points(c, closed) - q).max() < 1e-12
    spline, _, _ = uniform_bspline(c, closed)
    assert np.abs(spline(np.arange(len(q))) - q).max() < 1e-12


def test_open_interpolation_pins_the_end_points() -> None:
    q = RNG.normal(size=(9, 2))
    c = control_points(q, closed=False)
    assert np.array_equal(c[0], q[0]) and np.array_equal(c[-1], q[-1])


def test_two_points_give_the_straight_segment() -> None:
    q = np.array([[0.0, 0.0], [1.0, 2.0]])
    curve = build_curve(q, False, curve_options(scheme="uniform"),
                        min_chord_mm=0.1, tolerance_mm=1e-3)
    direction = curve.vertices_mm - q[0]
    cross = direction[:, 0] * 2.0 - direction[:, 1] * 1.0
    assert np.abs(cross).max() < 1e-12
    assert curve.length_mm == pytest.approx(np.sqrt(5.0), rel=1e-12)


def test_consecutive_duplicates_are_dropped() -> None:
    q = np.array([[0, 0], [1, 0], [1, 0], [2, 1], [2, 1], [2, 1], [3, 0.0]])
    assert drop_repeats(q, closed=False).tolist() == [0, 1, 3, 6]
    closing = np.vstack([q[:4], q[:1]])
    assert drop_repeats(closing, closed=True).tolist() == [0, 1, 3]
    curve = build_curve(q, False, curve_options(scheme="uniform"),
                        min_chord_mm=0.05, tolerance_mm=1e-3)
    assert np.isfinite(curve.vertices_mm).all()
    assert (np.diff(curve.arc_mm) > 0).all()


def test_too_few_points_is_an_error() -> None:
    with pytest.raises(GeometryError, match="at least 2 distinct"):
        build_curve(np.array([[1.0, 1.0], [1.0, 1.0]]), False, curve_options(),
                    min_chord_mm=1, tolerance_mm=1)
    with pytest.raises(GeometryError, match="at least 3 distinct"):
        build_curve(np.array([[0.0, 0], [1, 0]]), True, curve_options(),
                    min_chord_mm=1, tolerance_mm=1)


@pytest.mark.parametrize("closed", [False, True])
def test_subdivision_rules_one_level(closed: bool) -> None:
    c = RNG.normal(size=(6, 2))
    x = subdivide_once(c, closed)
    assert len(x) == refined_count(6, closed, 1)
    i = 2
    assert np.allclose(x[2 * i], (c[i - 1] + 6 * c[i] + c[i + 1]) / 8, atol=1e-15)
    assert np.allclose(x[2 * i + 1], (c[i] + c[i + 1]) / 2, atol=1e-15)
    if closed:
        assert np.allclose(x[0], (c[-1] + 6 * c[0] + c[1]) / 8, atol=1e-15)
        assert np.allclose(x[-1], (c[-1] + c[0]) / 2, atol=1e-15)
    else:
        assert np.array_equal(x[0], c[0]) and np.array_equal(x[-1], c[-1])


@pytest.mark.parametrize("closed", [False, True])
@pytest.mark.parametrize("level", [0, 1, 3, 5])
def test_tensor_equals_repeated_subdivision(closed: bool, level: int) -> None:
    c = RNG.normal(size=(11, 3))
    m = tensor(11, level, closed)
    assert m.shape == (refined_count(11, closed, level), 11)
    assert np.abs(m @ c - subdivide(c, closed, level)).max() < 1e-13
    m_limit = tensor(11, level, closed, limit=True)
    expected = limit_points(subdivide(c, closed, level), closed)
    assert np.abs(m_limit @ c - expected).max() < 1e-13
    assert tensor(11, level, closed) is m  # cached, and not to be changed by its users
    assert not m.data.flags.writeable


def test_one_level_matrix_is_banded() -> None:
    s = subdivision_matrix(8, closed=False).toarray()
    assert (np.count_nonzero(s, axis=1) <= 3).all()


@pytest.mark.parametrize("closed", [False, True])
def test_limit_points_lie_on_the_spline(closed: bool) -> None:
    q = RNG.normal(size=(15, 2))
    c = control_points(q, closed)
    spline, _, _ = uniform_bspline(c, closed)
    for level in (1, 2, 4):
        x = limit_points(subdivide(c, closed, level), closed)
        count = len(x)
        span = len(q) if closed else len(q) - 1
        params = np.arange(count) * span / (count if closed else count - 1)
        assert np.abs(spline(params) - x).max() < 1e-12


@pytest.mark.parametrize("closed", [False, True])
def test_bound_holds_and_falls_fourfold(closed: bool) -> None:
    q = RNG.normal(size=(12, 2))
    c = control_points(q, closed)
    spline, t0, t1 = uniform_bspline(c, closed)
    previous = None
    for level in range(1, 6):
        ck = subdivide(c, closed, level)
        bound = polyline_bound(ck, closed)
        x = limit_points(ck, closed)
        per = 2**level
        t = np.linspace(t0, t1, len(q) * per * 20 + 1)
        curve = spline(t)
        seg = np.minimum((t * per).astype(int), len(x) - (1 if not closed else 0) - 1)
        a = x[seg % len(x)]
        b = x[(seg + 1) % len(x)]
        u = t * per - seg
        gap = np.linalg.norm(curve - (a + u[:, None] * (b - a)), axis=1).max()
        assert gap <= bound * (1 + 1e-9)
        if previous is not None:
            assert second_difference_max(ck, closed) <= previous / 4 * (1 + 1e-12)
        previous = second_difference_max(ck, closed)


def test_level_choice_meets_both_rules() -> None:
    t = np.linspace(0, 2 * np.pi, 120, endpoint=False)
    q = np.column_stack([2 * np.cos(t), 2 * np.sin(t)])
    for chord, tol in [(0.01, 1e-3), (0.2, 1e-7), (0.002, 1e-2)]:
        curve = build_curve(q, True, curve_options(scheme="uniform"),
                            min_chord_mm=chord, tolerance_mm=tol)
        choice = curve.choice
        assert choice.level == max(choice.paper_level, choice.tolerance_level)
        assert choice.max_segment_mm < chord
        assert choice.bound_mm <= tol
        if choice.level > 0:
            coarser = build_curve(q, True, curve_options(level=choice.level - 1, scheme="uniform"),
                                  min_chord_mm=chord, tolerance_mm=tol)
            assert coarser.choice.max_segment_mm >= chord or coarser.choice.bound_mm > tol


def test_closed_polyline_repeats_its_start() -> None:
    t = np.linspace(0, 2 * np.pi, 30, endpoint=False)
    q = np.column_stack([np.cos(t), np.sin(t)])
    curve = build_curve(q, True, curve_options(scheme="uniform"),
                        min_chord_mm=0.05, tolerance_mm=1e-3)
    assert np.array_equal(curve.vertices_mm[0], curve.vertices_mm[-1])
    assert np.abs(curve.vertices_mm[curve.data_index] - q).max() < 1e-12
