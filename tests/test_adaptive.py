"""Adaptive subdivision levels: every interval meets both rules, the walk is seamless."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import given, settings
from hypothesis import strategies as st

from subtraj.cli.main import cli
from subtraj.core.curves import build_curve
from subtraj.core.curves.adaptive import refine_adaptive
from subtraj.core.curves.nonuniform import fit
from subtraj.core.curves.spline import breakpoints, evaluate, limit_points
from subtraj.core.errors import UsageError
from subtraj.core.job import make_job
from subtraj.core.walk.sampler import StepSampler, sample_fixed_chord

from curves import curve_options, ellipse, smooth_points, uneven_samples


def spiral(t: np.ndarray) -> np.ndarray:
    """Open spiral, radius 0.3 to 2.5 mm: the curvature varies eleven-fold."""
    a = 6.0 * np.pi * t
    r = 0.3 + 2.2 * t
    return np.column_stack([r * np.cos(a), r * np.sin(a)])


def spiral_points(seed: int = 5) -> np.ndarray:
    return uneven_samples(spiral, 0.0, 1.0, 0.1, 0.15, seed)


def ellipse_points(seed: int = 6) -> np.ndarray:
    return uneven_samples(ellipse, 0.0, 2 * np.pi, 0.1, 0.15, seed)[:-1]


@pytest.mark.parametrize(("q", "closed"), [(spiral_points(), False), (ellipse_points(), True)])
def test_every_interval_meets_both_rules_and_vertices_lie_on_the_spline(
    q: np.ndarray, closed: bool
) -> None:
    chord, tol = 0.1, 1e-5
    spline0 = fit(q, closed)
    result = refine_adaptive(spline0, min_chord_mm=chord, tolerance_mm=tol)
    assert (result.bound_mm <= tol).all() and (result.segment_mm < chord).all()
    assert result.level.min() < result.level.max()
    u = breakpoints(result.spline)
    at = u[:-1] if closed else u
    # knot insertion leaves the curve alone: the vertices are the fit's curve at the knots
    assert np.abs(limit_points(result.spline) - evaluate(spline0, at)).max() < 1e-12
    assert np.array_equal(u[result.is_data], breakpoints(spline0))
    curve = build_curve(q, closed, curve_options(scheme="nonuniform", adaptive=True),
                        min_chord_mm=chord, tolerance_mm=tol)
    choice = curve.choice
    assert choice.adaptive and choice.min_level == result.level.min()
    assert choice.max_level == choice.level == result.level.max()
    assert choice.bound_mm <= tol and choice.max_segment_mm < chord
    assert np.abs(curve.vertices_mm[curve.data_index] - q).max() < 1e-12
    if closed:
        assert np.array_equal(curve.vertices_mm[-1], curve.vertices_mm[0])
    else:
        assert np.array_equal(curve.vertices_mm[0], q[0])
        assert np.array_equal(curve.vertices_mm[-1], q[-1])


def test_adaptive_needs_fewer_vertices_at_the_same_tolerance() -> None:
    q = spiral_points()
    fixed = build_curve(q, False, curve_options(scheme="nonuniform"),
                        min_chord_mm=0.1, tolerance_mm=1e-5)
    adaptive = build_curve(q, False, curve_options(scheme="nonuniform", adaptive=True),
                           min_chord_mm=0.1, tolerance_mm=1e-5)
    assert adaptive.choice.bound_mm <= 1e-5 and fixed.choice.bound_mm <= 1e-5
    assert len(fixed.vertices_mm) >= 2 * len(adaptive.vertices_mm)


def test_short_chord_decides_everywhere() -> None:
    """Where the paper's rule dominates (10 µm chord, 1 µm tolerance) no span can stay coarse."""
    q = ellipse_points()
    fixed = build_curve(q, True, curve_options(scheme="nonuniform"),
                        min_chord_mm=0.01, tolerance_mm=1e-3)
    adaptive = build_curve(q, True, curve_options(scheme="nonuniform", adaptive=True),
                           min_chord_mm=0.01, tolerance_mm=1e-3)
    assert adaptive.choice.paper_level == fixed.choice.paper_level
    assert len(adaptive.vertices_mm) >= 0.9 * len(fixed.vertices_mm)


@settings(max_examples=20, deadline=None)
@given(
    data=smooth_points(),
    chord=st.floats(min_value=0.02, max_value=0.3),
    tolerance=st.sampled_from([1e-4, 1e-5, 1e-6]),
)
def test_mixed_level_walk_is_seamless(data: tuple[np.ndarray, bool], chord: float,
                                      tolerance: float) -> None:
    q, closed = data
    spline0 = fit(q, closed)
    result = refine_adaptive(spline0, min_chord_mm=chord, tolerance_mm=tolerance)
    curve = build_curve(q, closed, curve_options(scheme="nonuniform", adaptive=True),
                        min_chord_mm=chord, tolerance_mm=tolerance)
    samples = sample_fixed_chord(curve, chord)
    steps = np.linalg.norm(np.diff(samples.points_mm, axis=0), axis=1)
    assert np.abs(steps[:-1] / chord - 1.0).max(initial=0.0) < 1e-9
    assert (np.diff(samples.arc_mm) > 0).all() and (np.diff(samples.segment) >= 0).all()
    assert np.array_equal(samples.points_mm[-1], curve.vertices_mm[-1])
    u = breakpoints(result.spline)
    seg = np.minimum(samples.segment, len(u) - 2)
    x0, x1 = curve.vertices_mm[seg], curve.vertices_mm[seg + 1]
    d = x1 - x0
    frac = np.clip(((samples.points_mm - x0) * d).sum(axis=1) / (d * d).sum(axis=1), 0.0, 1.0)
    on_curve = evaluate(spline0, u[seg] + frac * (u[seg + 1] - u[seg]))
    miss = np.linalg.norm(samples.points_mm - on_curve, axis=1)
    assert (miss <= result.bound_mm[seg] * (1 + 1e-9) + 1e-12).all()
    assert (result.bound_mm <= tolerance).all()


def test_step_sampler_walks_the_adaptive_curve_like_the_whole_run_walk() -> None:
    q = spiral_points()
    curve = build_curve(q, False, curve_options(scheme="nonuniform", adaptive=True),
                        min_chord_mm=0.05, tolerance_mm=1e-5)
    whole = sample_fixed_chord(curve, 0.05)
    sampler = StepSampler(curve, 0.05)
    points = [sampler.target_mm]
    while not sampler.done:
        points.append(sampler.step()[0])
    assert np.abs(np.array(points) - whole.points_mm).max() < 1e-12


def test_checks_and_cli(tmp_path: Path) -> None:
    q = spiral_points()
    with pytest.raises(UsageError):
        make_job("points", scheme="uniform", adaptive=True)
    with pytest.raises(UsageError):
        make_job("points", scheme="uniform", adaptive=True)
    forced = build_curve(q, False, curve_options(scheme="nonuniform", adaptive=True, level=2),
                         min_chord_mm=0.05, tolerance_mm=1e-3)
    assert not forced.choice.adaptive and forced.level == 2
    source = tmp_path / "spiral.csv"
    source.write_text("".join(f"{x:.9f} {y:.9f}\n" for x, y in q))
    result = CliRunner().invoke(
        cli, ["convert", str(source), "--feed", "6000mm/min", "--tolerance", "0.01um",
              "--adaptive", "-o", str(tmp_path / "out.ngc")]
    )
    assert result.exit_code == 0, result.output
    assert "(curve: subdivision nonuniform adaptive)" in (tmp_path / "out.ngc").read_text()
    bad = CliRunner().invoke(cli, ["convert", str(source), "--feed", "600mm/min",
                                   "--adaptive", "--scheme", "uniform"])
    assert bad.exit_code == 2
