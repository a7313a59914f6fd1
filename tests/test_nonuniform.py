"""Non-uniform (chord-length) subdivision: exact expectations, properties, the done-when check."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import BSpline, make_interp_spline

from subtraj.cli.main import cli
from subtraj.core.curves import build_curve
from subtraj.core.curves.nonuniform import fit, refine
from subtraj.core.curves.spline import (
    NonUniformSpline,
    breakpoints,
    evaluate,
    interval_bounds,
    limit_points,
    parameters,
    scipy_form,
)
from subtraj.core.errors import UsageError
from subtraj.core.job import make_job
from subtraj.core.motion import axis_limits, limit_ratios
from subtraj.core.paper.tensor import limit_matrix, refinement_matrix
from subtraj.core.paper.tensor import nonuniform_tensor as tensor
from subtraj.core.walk.sampler import sample_fixed_chord

from curves import (
    curve_options,
    dense,
    distance_to,
    ellipse,
    open_wave,
    smooth_points,
    uneven_samples,
)


def jittered_ellipse(count: int, seed: int) -> np.ndarray:
    q = uneven_samples(ellipse, 0.0, 2 * np.pi, 2 * np.pi * 2.5 / count, 0.15, seed)
    return q[:-1]  # the last point repeats the first


def wave(seed: int = 4) -> np.ndarray:
    return uneven_samples(open_wave, 0.0, 1.0, 0.1, 0.15, seed)


def as_bspline(spline: NonUniformSpline) -> BSpline:
    t, c = scipy_form(spline)
    return BSpline(t, c, 3)


CASES = [(jittered_ellipse(40, 1), True), (wave(), False)]


@pytest.mark.parametrize(("q", "closed"), CASES)
def test_fit_interpolates_and_equals_scipy_chord_length_spline(q: np.ndarray, closed: bool) -> None:
    spline = fit(q, closed)
    u = parameters(q, closed)
    assert np.array_equal(breakpoints(spline), u)
    assert np.abs(limit_points(spline) - q).max() < 1e-12
    ring = np.vstack([q, q[:1]]) if closed else q
    ref = make_interp_spline(u, ring, k=3, bc_type="periodic" if closed else None)
    x = np.linspace(u[0], u[-1], 2001)
    assert np.abs(as_bspline(spline)(x) - ref(x)).max() < 1e-11


@pytest.mark.parametrize(("q", "closed"), CASES)
def test_refinement_keeps_the_curve_and_rows_have_at_most_three_points(
    q: np.ndarray, closed: bool
) -> None:
    spline = fit(q, closed)
    u = breakpoints(spline)
    x = np.linspace(u[0], u[-1], 3001)
    before = as_bspline(spline)(x)
    current = spline
    for _ in range(3):
        matrix = refinement_matrix(current)
        assert np.diff(matrix.indptr).max() <= 3
        assert np.allclose(matrix.sum(axis=1), 1.0, atol=1e-14, rtol=0)  # affine
        current = refine(current)
        assert np.abs(as_bspline(current)(x) - before).max() < 1e-12
    count = len(q) * 8 if closed else (len(q) - 1) * 8 + 3
    assert len(current.control_mm) == count


@pytest.mark.parametrize(("q", "closed"), CASES)
def test_closed_form_rules_equal_the_general_oslo_rows(q: np.ndarray, closed: bool) -> None:
    spline = refine(fit(q, closed))
    everywhere = np.ones(len(breakpoints(spline)) - 1, dtype=bool)
    fast, general = refine(spline), refine(spline, everywhere)
    assert np.array_equal(fast.knots, general.knots)
    assert np.abs(fast.control_mm - general.control_mm).max() < 1e-13
    assert np.abs(limit_points(spline) - limit_matrix(spline) @ spline.control_mm).max() < 1e-13


@pytest.mark.parametrize(("q", "closed"), CASES)
def test_tensor_equals_repeated_single_level_refinement(q: np.ndarray, closed: bool) -> None:
    spline = fit(q, closed)
    level3 = refine(refine(refine(spline)))
    m3 = tensor(spline, 3)
    assert m3.shape == (len(level3.control_mm), len(spline.control_mm))
    assert np.abs(m3 @ spline.control_mm - level3.control_mm).max() < 1e-12
    step = refinement_matrix(spline)
    assert np.abs((step @ spline.control_mm) - refine(spline).control_mm).max() < 1e-14
    limit3 = tensor(spline, 3, limit=True)
    assert np.abs(limit3 @ spline.control_mm - limit_points(level3)).max() < 1e-12
    assert np.diff(limit_matrix(level3).indptr).max() <= 3


@pytest.mark.parametrize(("q", "closed"), CASES)
def test_limit_points_lie_on_the_spline(q: np.ndarray, closed: bool) -> None:
    spline = refine(refine(fit(q, closed)))
    u = breakpoints(spline)
    at = u[:-1] if closed else u
    assert np.abs(limit_points(spline) - as_bspline(spline)(at)).max() < 1e-12
    x = np.random.default_rng(0).uniform(u[0], u[-1], 500)
    assert np.abs(evaluate(spline, x) - as_bspline(spline)(x)).max() < 1e-12


@pytest.mark.parametrize(("q", "closed"), CASES)
def test_interval_bound_is_rigorous_and_quarters(q: np.ndarray, closed: bool) -> None:
    spline = fit(q, closed)
    b0 = interval_bounds(spline)
    for level in range(3):
        u = breakpoints(spline)
        verts = np.vstack([limit_points(spline), limit_points(spline)[:1]]) if closed else (
            limit_points(spline)
        )
        bounds = interval_bounds(spline)
        frac = np.linspace(0.0, 1.0, 33)
        for i in range(len(u) - 1):
            x = u[i] + frac * (u[i + 1] - u[i])
            chord = verts[i] + frac[:, None] * (verts[i + 1] - verts[i])
            miss = np.linalg.norm(evaluate(spline, x) - chord, axis=1).max()
            assert miss <= bounds[i] * (1 + 1e-9) + 1e-15
        assert bounds.max() <= b0.max() / 4**level * (1 + 1e-12)
        spline = refine(spline)


def test_small_runs_and_repeats() -> None:
    line = fit(np.array([[0.0, 0.0], [1.0, 2.0]]), False)
    x = evaluate(line, np.linspace(0, np.sqrt(5), 7))
    assert np.abs(x[:, 1] - 2 * x[:, 0]).max() < 1e-14
    three = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]])
    para = refine(refine(fit(three, False)))
    assert np.abs(limit_points(para)[[0, 4, 8]] - three).max() < 1e-14
    with pytest.raises(Exception, match="coincide"):
        parameters(np.array([[0.0, 0.0], [0.0, 0.0], [1.0, 0.0]]), False)


@pytest.mark.parametrize(("q", "closed"), CASES)
def test_build_curve_nonuniform(q: np.ndarray, closed: bool) -> None:
    curve = build_curve(q, closed, curve_options(scheme="nonuniform"),
                        min_chord_mm=0.01, tolerance_mm=1e-4)
    choice = curve.choice
    assert choice.scheme == "nonuniform" and choice.min_level == choice.max_level == curve.level
    assert choice.bound_mm <= 1e-4 and choice.max_segment_mm < 0.01
    assert choice.level == max(choice.paper_level, choice.tolerance_level)
    assert np.abs(curve.vertices_mm[curve.data_index] - q).max() < 1e-12
    if closed:
        assert np.array_equal(curve.vertices_mm[-1], curve.vertices_mm[0])
    else:  # open runs end exactly on their end points
        assert np.array_equal(curve.vertices_mm[0], q[0])
        assert np.array_equal(curve.vertices_mm[-1], q[-1])
    samples = sample_fixed_chord(curve, 0.01)
    assert np.array_equal(samples.points_mm[0], curve.vertices_mm[0])
    assert np.array_equal(samples.points_mm[-1], curve.vertices_mm[-1])
    forced = build_curve(q, closed, curve_options(scheme="nonuniform", level=2),
                         min_chord_mm=0.01, tolerance_mm=1e-4)
    assert forced.level == 2
    assert len(forced.vertices_mm) == (len(q) * 4 + 1 if closed else (len(q) - 1) * 4 + 1)


def test_scheme_checks() -> None:
    q = wave()
    with pytest.raises(UsageError):
        make_job("points", scheme="bogus")  # type: ignore[arg-type]
    assert make_job("points").curve.scheme == "nonuniform"  # the one default
    assert build_curve(q, False, curve_options(),
                       min_chord_mm=0.01, tolerance_mm=1e-3).choice.scheme == (
        "nonuniform")
    uniform = build_curve(q, False, curve_options(scheme="uniform"),
                          min_chord_mm=0.01, tolerance_mm=1e-3)
    assert uniform.choice.scheme == "uniform"


def refined(q: np.ndarray, closed: bool, level: int) -> NonUniformSpline:
    spline = fit(q, closed)
    for _ in range(level):
        spline = refine(spline)
    return spline


@settings(max_examples=25, deadline=None)
@given(
    data=smooth_points(),
    chord=st.floats(min_value=0.02, max_value=0.3),
    tolerance=st.sampled_from([1e-3, 1e-4, 1e-5]),
)
def test_walk_properties(data: tuple[np.ndarray, bool], chord: float, tolerance: float) -> None:
    """The default scheme's walk: chords of L, forward, within the bound of the spline."""
    q, closed = data
    curve = build_curve(q, closed, curve_options(), min_chord_mm=chord, tolerance_mm=tolerance)
    samples = sample_fixed_chord(curve, chord)
    steps = np.linalg.norm(np.diff(samples.points_mm, axis=0), axis=1)
    assert np.abs(steps[:-1] / chord - 1.0).max(initial=0.0) < 1e-9
    assert steps[-1] <= chord * (1 + 1e-9)
    assert (np.diff(samples.arc_mm) > 0).all() and (np.diff(samples.segment) >= 0).all()
    # every sample is within the interval's bound of the spline at the same affine parameter
    spline = refined(q, closed, curve.level)
    u = breakpoints(spline)
    bounds = interval_bounds(spline)
    seg = np.minimum(samples.segment, len(u) - 2)
    x0, x1 = curve.vertices_mm[seg], curve.vertices_mm[seg + 1]
    d = x1 - x0
    frac = np.clip(((samples.points_mm - x0) * d).sum(axis=1) / (d * d).sum(axis=1), 0.0, 1.0)
    on_curve = evaluate(spline, u[seg] + frac * (u[seg + 1] - u[seg]))
    miss = np.linalg.norm(samples.points_mm - on_curve, axis=1)
    assert (miss <= bounds[seg] * (1 + 1e-9) + 1e-12).all()
    assert curve.choice.bound_mm <= tolerance


def limacon(t: np.ndarray) -> np.ndarray:
    r = 2.0 + np.cos(t)
    return np.column_stack([r * np.cos(t), r * np.sin(t)])


def skew_oval(t: np.ndarray) -> np.ndarray:
    x = 2.5 * np.cos(t) + 0.3 * np.cos(3 * t)
    return np.column_stack([x, 1.8 * np.sin(t) - 0.2 * np.sin(2 * t)])


# Smooth curves, not in the project's samples.  (Tight loops such as tests/curves.trefoil_like,
# radius of curvature ~0.1 mm, cannot be resolved to 0.5 µm at 0.1 mm spacing by any cubic
# interpolant: scipy's chord-length spline misses it by 0.74 µm too.)
TRUE_CURVES = [
    ("ellipse", ellipse, 2 * np.pi, True),
    ("limacon", limacon, 2 * np.pi, True),
    ("skew-oval", skew_oval, 2 * np.pi, True),
    ("wave", open_wave, 1.0, False),
]


@pytest.mark.parametrize("feed", [600.0, 3000.0, 6000.0])
@pytest.mark.parametrize(("name", "curve", "t1", "closed"), TRUE_CURVES)
def test_default_convert_stays_within_half_a_micron(
    name: str, curve: Callable[[np.ndarray], np.ndarray], t1: float, closed: bool, feed: float,
    tmp_path: Path,
) -> None:
    """Done when: the default convert on unevenly spaced (+-15 %, 0.1 mm) analytic curves."""
    q = uneven_samples(curve, 0.0, t1, 0.1, 0.15, seed=17)
    if closed:
        q[-1] = q[0]
    source = tmp_path / f"{name}.csv"
    source.write_text("x,y\n" + "".join(f"{x:.9f},{y:.9f}\n" for x, y in q))
    out = tmp_path / "out.csv"
    result = CliRunner().invoke(cli, ["convert", str(source), "--feed", f"{feed}mm/min",
                                      "-o", str(out)])
    assert result.exit_code == 0, result.output
    table = np.loadtxt(out, delimiter=",", skiprows=1, usecols=range(8))
    points = table[:, 1:3]
    chords = np.linalg.norm(np.diff(points, axis=0), axis=1)
    chord = feed / 60.0 * 1e-3
    cruise = np.abs(table[1:, 7] - feed) <= 1e-6 * feed  # at the feed (slower: ramps, turns)
    assert np.abs(chords[cruise] - chord).max(initial=0.0) < 1e-3 * chord  # to the rounding
    assert chords.max() < chord * (1 + 1e-3)
    assert limit_ratios(points, 1e-3, axis_limits(100.0, 1000.0, axes=2)).within
    assert np.array_equal(points[0], points[-1]) if closed else chords[-1] <= chord
    deviation = distance_to(dense(curve, 0.0, t1), points)
    assert deviation.max() < 0.5e-3
    uniform = tmp_path / "uniform.csv"
    result = CliRunner().invoke(cli, ["convert", str(source), "--feed", f"{feed}mm/min",
                                      "--scheme", "uniform", "-o", str(uniform)])
    assert result.exit_code == 0, result.output
    old = np.loadtxt(uniform, delimiter=",", skiprows=1, usecols=range(8))[:, 1:3]
    assert distance_to(dense(curve, 0.0, t1), old).max() > deviation.max()
