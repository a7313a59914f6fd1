"""The fixed-chord walk: exact chords, ends, no backtracking, no branch jumps, both kernels."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from subtraj.core.curves import build_curve
from subtraj.core.curves.nonuniform import fit, refine
from subtraj.core.curves.spline import evaluate
from subtraj.core.curves.uniform import control_points
from subtraj.core.errors import GeometryError
from subtraj.core.geometry import drop_repeats
from subtraj.core.walk.jit import compiled
from subtraj.core.walk.kernel import empty_offsets, walk
from subtraj.core.walk.sampler import StepSampler, sample_fixed_chord

from curves import curve_options, hairpin, trefoil_like, uniform_bspline


def circle(radius: float, count: int) -> np.ndarray:
    t = np.linspace(0, 2 * np.pi, count, endpoint=False)
    return np.column_stack([radius * np.cos(t), radius * np.sin(t)])


def chords(points: np.ndarray) -> np.ndarray:
    return np.linalg.norm(np.diff(points, axis=0), axis=1)


def test_circle_with_known_chord() -> None:
    radius, chord = 5.0, 0.01
    curve = build_curve(circle(radius, 400), True, curve_options(),
                        min_chord_mm=chord, tolerance_mm=1e-6)
    samples = sample_fixed_chord(curve, chord)
    lengths = chords(samples.points_mm)
    assert np.abs(lengths[:-1] / chord - 1).max() < 1e-12
    # points on the circle, one chord apart: the angle per step is 2 asin(L / 2R)
    angle = np.unwrap(np.arctan2(samples.points_mm[:, 1], samples.points_mm[:, 0]))
    step = 2 * np.arcsin(chord / (2 * radius))
    assert np.abs(np.diff(angle)[:-1] - step).max() < 1e-6 * step
    assert np.abs(np.linalg.norm(samples.points_mm, axis=1) - radius).max() < 1e-6
    expected_steps = int(np.ceil(2 * np.pi / step))
    assert samples.steps in (expected_steps, expected_steps + 1)


def test_closed_run_ends_at_its_start() -> None:
    curve = build_curve(circle(1.0, 50), True, curve_options(),
                        min_chord_mm=0.03, tolerance_mm=1e-4)
    samples = sample_fixed_chord(curve, 0.03)
    assert np.array_equal(samples.points_mm[0], samples.points_mm[-1])
    assert 0 < chords(samples.points_mm)[-1] <= 0.03


def test_open_run_ends_exactly_on_its_end_point() -> None:
    q = np.column_stack([np.linspace(0, 3, 31), np.sin(np.linspace(0, 3, 31))])
    curve = build_curve(q, False, curve_options(), min_chord_mm=0.007, tolerance_mm=1e-4)
    samples = sample_fixed_chord(curve, 0.007)
    assert np.array_equal(samples.points_mm[-1], q[-1])
    assert np.array_equal(samples.points_mm[0], q[0])


def test_paper_interpolation_is_short() -> None:
    q = circle(0.5, 40)
    curve = build_curve(q, True, curve_options(), min_chord_mm=0.02, tolerance_mm=1e-5)
    exact = chords(sample_fixed_chord(curve, 0.02, interp="exact").points_mm)[:-1]
    paper = chords(sample_fixed_chord(curve, 0.02, interp="paper").points_mm)[:-1]
    assert np.abs(exact - 0.02).max() < 1e-14
    assert (paper <= 0.02 * (1 + 1e-12)).all() and paper.min() < 0.02 * (1 - 1e-9)


def test_variable_chord_per_vertex() -> None:
    q = circle(2.0, 100)
    curve = build_curve(q, True, curve_options(), min_chord_mm=0.01, tolerance_mm=1e-4)
    chord_v = np.where(curve.vertices_mm[:, 0] > 0, 0.02, 0.01)
    samples = sample_fixed_chord(curve, chord_v)
    lengths = chords(samples.points_mm)[:-1]
    assert np.abs(lengths - samples.chord_mm[:-1]).max() < 1e-12
    assert {0.01, 0.02} <= set(np.round(samples.chord_mm, 12))
    with pytest.raises(GeometryError):
        sample_fixed_chord(curve, 0.0)


def test_hairpin_with_legs_closer_than_the_chord() -> None:
    t = np.linspace(0, 1, 401)
    q = hairpin(t)
    chord = 0.05  # legs are 0.02 apart
    curve = build_curve(q, False, curve_options(), min_chord_mm=chord, tolerance_mm=1e-5)
    samples = sample_fixed_chord(curve, chord)
    assert (np.diff(samples.arc_mm) > 0).all()
    # a jump to the other leg would cover far more arc than chord in one step
    assert np.diff(samples.arc_mm).max() < 1.6 * chord
    assert np.array_equal(samples.points_mm[-1], q[-1])


def test_self_crossing_curve_is_followed_through_the_crossings() -> None:
    t = np.linspace(0, 2 * np.pi, 300, endpoint=False)
    q = trefoil_like(t)
    chord = 0.04
    curve = build_curve(q, True, curve_options(), min_chord_mm=chord, tolerance_mm=1e-5)
    samples = sample_fixed_chord(curve, chord)
    arc_steps = np.diff(samples.arc_mm)
    assert (arc_steps > 0).all() and arc_steps.max() < 1.2 * chord
    assert samples.arc_mm[-1] == pytest.approx(curve.length_mm)


@pytest.mark.skipif(compiled(walk) is None, reason="numba is not installed")
def test_compiled_and_python_kernels_agree() -> None:
    q = trefoil_like(np.linspace(0, 2 * np.pi, 120, endpoint=False))
    curve = build_curve(q, True, curve_options(), min_chord_mm=0.02, tolerance_mm=1e-4)
    x, s = curve.vertices_mm, curve.arc_mm
    chord_v = np.full(len(x), 0.02)
    results = []
    for kernel in (walk, compiled(walk)):
        n_max = int(s[-1] / 0.02) + 3
        out = (np.empty((n_max, 2)), np.empty(n_max, dtype=np.int64), np.empty(n_max))
        n, done = kernel(x, s, chord_v, True, 0, 0.0, x[0].copy(), empty_offsets(2), False,
                         n_max, *out)
        results.append((n, done, out[0][:n].copy()))
    assert results[0][0] == results[1][0] and results[0][1] and results[1][1]
    assert np.abs(results[0][2] - results[1][2]).max() < 1e-12


def test_step_sampler_matches_the_walk_without_errors() -> None:
    curve = build_curve(circle(1.0, 60), True, curve_options(),
                        min_chord_mm=0.05, tolerance_mm=1e-4)
    whole = sample_fixed_chord(curve, 0.05).points_mm
    stepper = StepSampler(curve, 0.05)
    targets = [stepper.target_mm]
    while not stepper.done:
        target, trajectory = stepper.step()
        assert np.allclose(trajectory, target - targets[-1])
        targets.append(target)
    assert np.abs(np.array(targets) - whole).max() < 1e-12
    with pytest.raises(GeometryError):
        stepper.step()


def test_step_sampler_compensates_from_the_measured_position() -> None:
    curve = build_curve(circle(1.0, 60), True, curve_options(),
                        min_chord_mm=0.05, tolerance_mm=1e-4)
    rng = np.random.default_rng(3)
    stepper = StepSampler(curve, 0.05)
    measured = stepper.target_mm
    arcs = [0.0]
    while not stepper.done:
        target, trajectory = stepper.step(measured)
        if not stepper.done:
            assert np.linalg.norm(trajectory) == pytest.approx(0.05, rel=1e-9)
        assert np.linalg.norm(target) == pytest.approx(1.0, abs=1e-4)  # on the curve
        arcs.append(stepper.arc_mm)
        measured = target + rng.uniform(-0.005, 0.005, 2)  # following error
    assert (np.diff(arcs) > 0).all()


@st.composite
def smooth_runs(draw: st.DrawFn) -> tuple[np.ndarray, bool, float]:
    """(points, closed, chord): a rough closed ring or an open random walk, every coordinate
    drawn by hypothesis (a failure shrinks)."""
    closed = draw(st.booleans())
    count = draw(st.integers(min_value=4, max_value=40))
    unit = st.floats(min_value=0.0, max_value=1.0)
    if closed:
        t = np.sort(np.array(draw(st.lists(unit, min_size=count, max_size=count)))) * 2 * np.pi
        r = 1.0 + 0.3 * np.array(draw(st.lists(unit, min_size=count, max_size=count)))
        q = np.column_stack([r * np.cos(t), r * np.sin(t)])
    else:
        step = st.tuples(st.floats(-0.2, 0.4), st.floats(-0.2, 0.2))
        steps = np.array(draw(st.lists(step, min_size=count, max_size=count)))
        # a step under a micrometre is a repeat (exactly): a 2 nm reversal is a cusp that
        # no spline through the points follows (the CLI refuses such a curve by its size)
        steps[np.linalg.norm(steps, axis=1) < 1e-3] = 0.0
        q = np.cumsum(steps, axis=0)
    if len(np.unique(q, axis=0)) < (3 if closed else 2):
        q = q + np.arange(len(q))[:, None] * 1e-3
    chord = draw(st.floats(min_value=1e-3, max_value=0.2))
    return q, closed, chord


def on_spline(q: np.ndarray, closed: bool, scheme: str, level: int, segment: np.ndarray,
              frac: np.ndarray) -> np.ndarray:
    """The spline (of the scheme) at the parameter of fraction ``frac`` along polyline segment
    ``segment`` of the level-``level`` limit polyline: (K, D)."""
    kept = q[drop_repeats(q, closed)]
    if scheme == "uniform":
        spline, _, _ = uniform_bspline(control_points(kept, closed), closed)
        return np.asarray(spline((segment + frac) / 2.0**level))
    ns = fit(kept, closed)
    for _ in range(level):
        ns = refine(ns)
    u = ns.breakpoints
    return np.asarray(evaluate(ns, u[segment] + frac * (u[segment + 1] - u[segment])))


@settings(max_examples=60, deadline=None)
@given(smooth_runs(), st.sampled_from(["nonuniform", "uniform"]))
def test_walk_properties(run: tuple[np.ndarray, bool, float], scheme: str) -> None:
    """On the default scheme and the paper's: chords of L, forward, the end reached, and no
    point farther from the spline than the guaranteed bound."""
    q, closed, chord = run
    tolerance = 1e-4
    curve = build_curve(q, closed, curve_options(scheme=scheme),
                        min_chord_mm=chord, tolerance_mm=tolerance)
    samples = sample_fixed_chord(curve, chord)
    pts = samples.points_mm
    lengths = chords(pts)
    # every chord but the last equals L
    assert np.abs(lengths[:-1] / chord - 1).max(initial=0) < 1e-9
    assert lengths[-1] <= chord * (1 + 1e-9)
    # a closed curve that never leaves the ball of one chord around its start is one step
    # back to its start (no chord of length L fits in it)
    reach = float(np.linalg.norm(curve.vertices_mm - curve.vertices_mm[0], axis=1).max())
    assert lengths[-1] > 0 or (closed and reach <= chord * (1 + 1e-9))
    # monotone progress along the polyline, whole path covered, end reached
    assert (np.diff(samples.arc_mm) > 0).all()
    assert samples.arc_mm[-1] == pytest.approx(curve.length_mm, rel=1e-12, abs=1e-12)
    end = curve.vertices_mm[-1]
    assert np.array_equal(pts[-1], end)
    # every point within the bound of the spline at the same affine parameter (what the bound,
    # the remainder of linear interpolation, is about)
    seg = np.minimum(samples.segment, len(curve.vertices_mm) - 2)
    x0, x1 = curve.vertices_mm[seg], curve.vertices_mm[seg + 1]
    d = x1 - x0
    frac = np.clip(((pts - x0) * d).sum(axis=1) / np.maximum((d * d).sum(axis=1), 1e-300), 0, 1)
    miss = np.linalg.norm(pts - on_spline(q, closed, scheme, curve.level, seg, frac), axis=1)
    assert miss.max() <= curve.choice.bound_mm * (1 + 1e-6) + 1e-9
