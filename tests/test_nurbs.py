"""The NURBS baseline: A9.1 fit, de Boor evaluation, Newton and Taylor walks, pipeline."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from subtraj.core.baseline import nurbs_walk
from subtraj.core.baseline.nurbs_fit import fit_nurbs
from subtraj.core.baseline.nurbs_sampler import compiled_nurbs, sample_nurbs, walk_nurbs
from subtraj.core.curves import build_curve
from subtraj.core.errors import GeometryError, UsageError
from subtraj.core.job import make_job
from subtraj.core.toolpath import Run
from subtraj.core.walk.sampler import sample_fixed_chord

from curves import curve_options, stream_of


def _basis(t: np.ndarray, i: int, p: int, u: float) -> float:
    """N_{i,p}(u) by the Cox-de Boor recursion (The NURBS Book, Eq. 2.5), u = 1 included."""
    if p == 0:
        if t[i] <= u < t[i + 1]:
            return 1.0
        # the last non-empty span is closed on the right, so that N(1) is defined
        return 1.0 if u == t[-1] and t[i] < t[i + 1] == t[-1] else 0.0
    left = 0.0
    if t[i + p] > t[i]:
        left = (u - t[i]) / (t[i + p] - t[i]) * _basis(t, i, p - 1, u)
    right = 0.0
    if t[i + p + 1] > t[i + 1]:
        right = (t[i + p + 1] - u) / (t[i + p + 1] - t[i + 1]) * _basis(t, i + 1, p - 1, u)
    return left + right


def _a91(q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Algorithm A9.1 written out: chord-length u, averaged knots, dense collocation solve."""
    n = len(q) - 1
    d = sum(float(np.linalg.norm(q[k] - q[k - 1])) for k in range(1, n + 1))
    u = [0.0]
    for k in range(1, n):
        u.append(u[-1] + float(np.linalg.norm(q[k] - q[k - 1])) / d)
    u.append(1.0)
    knots = [0.0] * 4 + [sum(u[j : j + 3]) / 3.0 for j in range(1, n - 2)] + [1.0] * 4
    t = np.array(knots)
    a = np.array([[_basis(t, i, 3, uk) for i in range(n + 1)] for uk in u])
    return np.array(u), t, np.linalg.solve(a, q)


def _jittered(count: int, closed: bool, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    top = 2.0 * np.pi if closed else 1.5 * np.pi
    th = np.sort(np.linspace(0.0, top, count) + rng.uniform(-0.2, 0.2, count) * top / count)
    th[0], th[-1] = 0.0, top
    r = 2.0 + 0.3 * np.cos(3.0 * th)
    pts = np.column_stack([r * np.cos(th), r * np.sin(th)])
    if closed:
        pts[-1] = pts[0]
    return pts


@pytest.mark.parametrize("closed", [False, True])
def test_control_points_match_an_independent_a91(closed: bool) -> None:
    pts = _jittered(23, closed, seed=3)
    curve = fit_nurbs(pts, closed)
    u, t, ctrl = _a91(pts)  # closed: the list with its end point repeated, as documented
    np.testing.assert_allclose(curve.params, u, atol=1e-14)
    np.testing.assert_allclose(curve.knots, t, atol=1e-14)
    np.testing.assert_allclose(curve.control_mm, ctrl, atol=1e-10)
    np.testing.assert_allclose(curve.evaluate(curve.params), pts, atol=1e-10)


def test_short_runs_get_the_natural_cubic() -> None:
    line = fit_nurbs(np.array([[0.0, 0.0], [3.0, 1.5]]), False)
    mid = line.evaluate(np.linspace(0.0, 1.0, 9))
    np.testing.assert_allclose(mid[:, 1], mid[:, 0] / 2.0, atol=1e-12)
    three = fit_nurbs(np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]]), False)
    np.testing.assert_allclose(three.evaluate(three.params), [[0, 0], [1, 1], [2, 0]], atol=1e-12)
    with pytest.raises(GeometryError):
        fit_nurbs(np.array([[0.0, 0.0], [0.0, 0.0]]), False)


def test_de_boor_matches_scipy_with_derivatives() -> None:
    curve = fit_nurbs(_jittered(30, False, seed=5), False)
    t, ctrl = curve.knots, curve.control_mm
    c, d1, d2 = np.empty(2), np.empty(2), np.empty(2)
    span = 3
    for u in np.linspace(0.0, 1.0, 301):
        span = nurbs_walk.span_at(t, span, float(u), len(ctrl) - 1)
        assert t[span] <= u <= t[span + 1]
        nurbs_walk.deboor(t, ctrl, span, float(u), 2, c, d1, d2)
        for nu, got in ((0, c), (1, d1), (2, d2)):
            want = curve.evaluate(np.array([u]), nu=nu)[0]
            np.testing.assert_allclose(got, want, rtol=1e-10, atol=1e-9 * (1 + abs(want).max()))


@pytest.mark.parametrize("closed", [False, True])
def test_newton_converges_to_1e9_of_the_chord(closed: bool) -> None:
    curve = fit_nurbs(_jittered(60, closed, seed=7), closed)
    chord = 0.0123
    points, params, _spans = walk_nurbs(curve, chord, "newton", kernel=nurbs_walk.newton_walk)
    steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
    assert np.abs(steps[:-1] - chord).max() <= 1e-9 * chord * (1 + 1e-6)
    assert steps[-1] <= chord * (1 + 1e-9)
    assert (np.diff(params) > 0).all()
    np.testing.assert_allclose(points[0], curve.control_mm[0])
    np.testing.assert_allclose(points[-1], curve.control_mm[-1])
    np.testing.assert_allclose(points, curve.evaluate(params), atol=1e-12)


def test_compiled_kernels_give_the_python_points() -> None:
    kernels = compiled_nurbs()
    assert kernels is not None
    curve = fit_nurbs(_jittered(40, True, seed=11), True)
    for method, kernel, plain in (
        ("newton", kernels[0], nurbs_walk.newton_walk),
        ("taylor1", kernels[1], nurbs_walk.taylor_walk),
        ("taylor2", kernels[1], nurbs_walk.taylor_walk),
    ):
        fast = walk_nurbs(curve, 0.02, method, kernel=kernel)  # type: ignore[arg-type]
        slow = walk_nurbs(curve, 0.02, method, kernel=plain)  # type: ignore[arg-type]
        np.testing.assert_allclose(fast[0], slow[0], atol=1e-13)
        np.testing.assert_array_equal(fast[2], slow[2])


def test_newton_compensates_from_the_measured_position() -> None:
    curve = fit_nurbs(_jittered(50, False, seed=13), False)
    chord = 0.02
    rng = np.random.default_rng(1)
    steps = 200
    offsets = rng.uniform(-0.1, 0.1, (steps, 2)) * chord  # a 10 % bubble, as the paper's
    out_p = np.empty((steps, 2))
    out_u = np.empty(steps)
    out_span = np.empty(steps, dtype=np.int64)
    n, done = nurbs_walk.newton_walk(
        curve.knots, curve.control_mm, chord, 0.0, curve.control_mm[0].copy(), offsets, True,
        steps, out_p, out_u, out_span,
    )
    assert n == steps and not done
    prev = np.vstack([curve.control_mm[:1], out_p[:-1]])
    dist = np.linalg.norm(out_p - (prev + offsets), axis=1)
    np.testing.assert_allclose(dist, chord, rtol=1.001e-9)
    assert (np.diff(out_u) > 0).all()


def test_taylor_second_order_beats_first_order() -> None:
    curve = fit_nurbs(_jittered(60, True, seed=17), True)
    errors = {}
    for method in ("taylor1", "taylor2"):
        points, params, _ = walk_nurbs(curve, 0.01, method, kernel=nurbs_walk.taylor_walk)  # type: ignore[arg-type]
        chords = np.linalg.norm(np.diff(points, axis=0), axis=1)[:-1]
        errors[method] = np.abs(chords - 0.01).max()
        assert (np.diff(params) > 0).all()
        np.testing.assert_allclose(points[-1], points[0], atol=1e-12)  # closed: ends at start
    assert errors["taylor2"] < errors["taylor1"] / 5


@given(chord=st.floats(0.003, 0.2), seed=st.integers(0, 1000))
@settings(max_examples=25, deadline=None)
def test_newton_steps_never_go_back_and_keep_the_chord(chord: float, seed: int) -> None:
    curve = fit_nurbs(_jittered(25, seed % 2 == 0, seed), seed % 2 == 0)
    points, params, _ = walk_nurbs(curve, chord, "newton", kernel=nurbs_walk.newton_walk)
    steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
    assert (np.diff(params) > 0).all()
    assert np.abs(steps[:-1] - chord).max(initial=0.0) <= 1.000001e-9 * chord


@pytest.mark.parametrize("closed", [False, True])
def test_subdivision_and_nurbs_samplers_agree_on_the_same_data(closed: bool) -> None:
    radius, count, chord = 2.0, 126, 0.01
    top = 2.0 * np.pi if closed else np.pi
    th = np.linspace(0.0, top, count + (1 if closed else 0))
    pts = np.column_stack([radius * np.cos(th), radius * np.sin(th)])
    sub = build_curve(pts, closed, curve_options(), min_chord_mm=chord, tolerance_mm=1e-7)
    nurbs = fit_nurbs(pts, closed)
    a = sample_fixed_chord(sub, chord)
    b = sample_nurbs(nurbs, chord, "newton")
    # each curve's own distance from the circle they both interpolate
    dev_a = np.abs(np.linalg.norm(sub.vertices_mm, axis=1) - radius).max()
    dev_b = np.abs(np.linalg.norm(nurbs.dense(64), axis=1) - radius).max()
    assert a.steps == b.steps
    # a radial offset e changes each step's angle by about e L / R^2: the drift over the run
    tol = (dev_a + dev_b) * (1.0 + a.steps * chord / radius) + 1e-12
    assert np.linalg.norm(a.points_mm - b.points_mm, axis=1).max() <= tol


def test_pipeline_nurbs_stream_looks_like_a_subdivision_stream() -> None:
    run = Run.from_points(_jittered(40, False, 19), closed=False, feed_mm_min=600.0)
    for method in ("nurbs-newton", "nurbs-taylor1", "nurbs-taylor2"):
        stream = stream_of(run, period_s=0.001, method=method)
        assert stream.nurbs is not None
        assert stream.points_mm.shape[1] == 2
        assert stream.feed_mm_min.shape == (stream.steps,)
        assert (stream.feed_mm_min == 600.0).all()
        assert (np.diff(stream.samples.arc_mm) > 0).all()
    base = stream_of(run, period_s=0.001)
    assert base.nurbs is None
    assert abs(base.steps - stream.steps) <= 2
    with pytest.raises(UsageError):
        make_job("points", method="nurbs-newton", chord_error_mm=0.001)
    with pytest.raises(UsageError):
        make_job("points", method="spline")  # type: ignore[arg-type]


def test_convert_curve_nurbs_writes_fixed_chord_rows(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from click.testing import CliRunner

    from subtraj.cli.main import cli

    src = tmp_path / "arc.csv"
    pts = _jittered(30, False, seed=23)
    src.write_text("x,y\n" + "".join(f"{x:.6f},{y:.6f}\n" for x, y in pts))
    out = tmp_path / "out.csv"
    result = CliRunner().invoke(cli, ["convert", str(src), "--feed", "6mm/s", "--period", "1ms",
                                      "--curve", "nurbs", "--decimals", "9", "-o", str(out)])
    assert result.exit_code == 0, result.output
    rows = np.loadtxt(out, delimiter=",", skiprows=1, usecols=range(8))
    chords = np.linalg.norm(np.diff(rows[:, 1:3], axis=0), axis=1)
    np.testing.assert_allclose(chords[:-1], 0.006, atol=2e-9)
    bad = CliRunner().invoke(cli, ["convert", str(src), "--feed", "6mm/s", "--curve", "nurbs",
                                   "--chord-error", "1um"])
    assert bad.exit_code == 2
    assert "no feed limit" in bad.output
