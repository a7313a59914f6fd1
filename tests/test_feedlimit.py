"""The feed limit of Eq. (1): chords within delta_max of the true curve, chord = f Ts,
continuous feed within the acceleration limit, the level rule, tool sides, bad input."""

from __future__ import annotations

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import cKDTree

from subtraj.cli.main import cli
from subtraj.core.curves.nonuniform import fit
from subtraj.core.curves.spline import evaluate
from subtraj.core.curves.uniform import control_points
from subtraj.core.feed.curvature import vertex_curvature, window_max
from subtraj.core.feed.limit import accel_passes, chord_limit_mm
from subtraj.core.geometry import drop_repeats
from subtraj.core.stream import Stream
from subtraj.core.toolpath import Run

from curves import distance_to, open_wave, stream_of, uneven_samples, uniform_bspline

PERIOD_S = 0.001
FEED = 6000.0
DELTA = 0.001


def flat_ellipse(t: np.ndarray) -> np.ndarray:
    """Radius of curvature from 0.21 mm (ends) to 11 mm (flanks)."""
    return np.column_stack([3.0 * np.cos(t), 0.8 * np.sin(t)])


def limacon(t: np.ndarray) -> np.ndarray:
    """A dimpled limacon: curvature from about 0.25 to 9 /mm, both signs."""
    r = 1.0 + 1.6 * np.cos(t)
    return np.column_stack([r * np.cos(t), r * np.sin(t)])


def helix_wave(t: np.ndarray) -> np.ndarray:
    """An open 3-D curve (t in [0, 1])."""
    a = 4.0 * np.pi * t
    return np.column_stack([np.cos(a), 0.6 * np.sin(a), 0.3 * np.sin(3 * a) + t])


CURVES = {
    "ellipse": (flat_ellipse, 0.0, 2 * np.pi, True),
    "limacon": (limacon, 0.0, 2 * np.pi, True),
    "wave": (open_wave, 0.0, 1.0, False),
    "helix": (helix_wave, 0.0, 1.0, False),
}


def true_curve(points: np.ndarray, closed: bool, scheme: str, per_span: int = 256) -> np.ndarray:
    """Dense evaluation of the run's spline, independent of subdivision: (K, D), in order."""
    q = points[drop_repeats(points, closed)]
    if scheme == "uniform":
        spline, t0, t1 = uniform_bspline(control_points(q, closed), closed)
        return np.asarray(spline(np.linspace(t0, t1, int(t1 - t0) * per_span + 1)))
    ns = fit(q, closed)
    u = ns.breakpoints
    dense = np.concatenate(
        [np.linspace(a, b, per_span, endpoint=False) for a, b in zip(u[:-1], u[1:], strict=True)]
        + [u[-1:]]
    )
    return np.asarray(evaluate(ns, dense))


def chord_deviation(points: np.ndarray, dense: np.ndarray, closed: bool) -> np.ndarray:
    """For each chord p_i p_{i+1}: the largest distance from it of the dense curve between its
    ends (the dense samples strictly between the ends' nearest samples, and the ends' own
    distances from the curve)."""
    index = cKDTree(dense).query(points)[1]
    index[0] = 0  # a closed curve's start is also its end: take the start
    if closed:
        index[-1] = len(dense) - 1  # and the closing point is the end
    assert np.all(np.diff(index) >= 0), "the walk must move forward"
    ends = distance_to(dense, points)
    out = np.maximum(ends[:-1], ends[1:])
    for i in range(len(points) - 1):
        seg = dense[index[i] + 1 : index[i + 1]]
        if len(seg) == 0:
            continue
        a, b = points[i], points[i + 1]
        d = b - a
        t = np.clip(((seg - a) @ d) / (d @ d), 0.0, 1.0)
        out[i] = max(out[i], np.linalg.norm(a + t[:, None] * d - seg, axis=1).max())
    return out


def make_run(name: str) -> Run:
    f, t0, t1, closed = CURVES[name]
    pts = uneven_samples(f, t0, t1, 0.1, 0.2, seed=7)
    if closed:
        pts = pts[:-1]
    return Run.from_points(pts, closed=closed, feed_mm_min=FEED)


def limited(run: Run, **extra: object) -> Stream:
    """The run's stream with the feed limit on (delta DELTA) at FEED and PERIOD_S."""
    options: dict[str, object] = {"period_s": PERIOD_S, "feed_mm_min": FEED,
                                  "chord_error_mm": DELTA, **extra}
    return stream_of(run, **options)


@pytest.mark.parametrize("scheme", ["uniform", "nonuniform"])
@pytest.mark.parametrize("name", sorted(CURVES))
def test_every_chord_within_delta_of_the_true_curve(name: str, scheme: str) -> None:
    run = make_run(name)
    stream = limited(run, scheme=scheme)
    p = stream.points_mm
    dense = true_curve(run.points_mm[:, : run.dims], run.closed, scheme)
    deviation = chord_deviation(p, dense, run.closed)
    assert deviation.max() <= DELTA, f"{name}: {deviation.max():.3e} mm"
    # the limiter acts here (the programmed feed would stray more), and not everywhere
    assert stream.feed_mm_min.min() < 0.8 * FEED
    unlimited = stream_of(run, period_s=PERIOD_S, feed_mm_min=FEED, scheme=scheme)
    assert chord_deviation(unlimited.points_mm, dense, run.closed).max() > DELTA
    # and the budget is used: the worst chord is not far below delta
    assert deviation.max() > 0.5 * DELTA


@pytest.mark.parametrize("name", sorted(CURVES))
def test_every_chord_is_its_feed_times_the_period(name: str) -> None:
    stream = limited(make_run(name))
    lengths = np.linalg.norm(np.diff(stream.points_mm, axis=0), axis=1)
    expected = stream.feed_mm_min / 60.0 * PERIOD_S
    assert np.abs(lengths[:-1] / expected[:-1] - 1.0).max() < 1e-9
    assert lengths[-1] <= expected[-1] * (1 + 1e-9)  # the last step lands on the end
    assert stream.feed_mm_min.max() <= FEED * (1 + 1e-12)


def test_level_rule_holds_for_the_smallest_chord() -> None:
    """With one level for the whole curve the paper's rule holds for the smallest chord the
    limiter asks for (per-interval levels need no such rule: the exact walk does not)."""
    stream = limited(make_run("limacon"), adaptive=False)
    assert stream.curve.choice.max_segment_mm < stream.samples.chord_mm.min()


@pytest.mark.parametrize("name", ["limacon", "wave"])
def test_feed_is_continuous_within_the_acceleration(name: str) -> None:
    accel = 500.0
    stream = limited(make_run(name), max_accel_mm_s2=accel)
    v = stream.feed_mm_min / 60.0
    chord = v * PERIOD_S
    step_accel = np.diff(v**2) / (2.0 * chord[:-1])
    assert np.abs(step_accel).max() <= accel * 1.02
    free = limited(make_run(name))
    assert np.abs(np.diff((free.feed_mm_min / 60.0) ** 2) / (2 * free.samples.chord_mm[:-1])).max(
    ) > 2 * accel  # without the limit the feed jumps faster
    assert np.all(stream.profile is not None and stream.profile.feed_mm_min <= FEED)


def test_machine_maximum_caps_the_feed() -> None:
    stream = limited(make_run("ellipse"), max_feed_mm_min=1000.0)
    assert stream.feed_mm_min.max() <= 1000.0 * (1 + 1e-12)


def test_chord_limit_is_the_sagitta_formula() -> None:
    radius = np.array([0.05, 0.5, 5.0, np.inf])
    chord = chord_limit_mm(radius, 0.001)
    sagitta = radius[:3] - np.sqrt(radius[:3] ** 2 - chord[:3] ** 2 / 4)
    assert np.allclose(sagitta, 0.001, rtol=1e-9)
    assert chord[3] == np.inf
    assert chord_limit_mm(np.array([0.0004]), 0.001)[0] == pytest.approx(0.0008)


def test_circle_feed_matches_eq1() -> None:
    t = np.linspace(0, 2 * np.pi, 200, endpoint=False)
    radius = 0.4
    run = Run.from_points(np.column_stack([radius * np.cos(t), radius * np.sin(t)]), closed=True)
    stream = limited(run)
    expected = 2 * np.sqrt(radius**2 - (radius - 0.98 * (DELTA - stream.curve.choice.bound_mm))**2)
    assert np.allclose(stream.samples.chord_mm, expected, rtol=2e-3)


@given(
    st.lists(st.floats(1.0, 100.0), min_size=3, max_size=40),
    st.lists(st.floats(0.01, 2.0), min_size=3, max_size=40),
    st.floats(10.0, 5000.0),
    st.booleans(),
)
@settings(max_examples=60, deadline=None)
def test_accel_passes_are_feasible_and_maximal(
    speeds: list[float], gaps: list[float], accel: float, closed: bool
) -> None:
    n = min(len(speeds), len(gaps))
    v = np.array(speeds[:n])
    s = np.concatenate([[0.0], np.cumsum(gaps[: n - 1])])
    if closed:
        v[-1] = v[0]
    out = accel_passes(v, s, accel, closed)
    assert np.all(out <= v * (1 + 1e-12))
    pairs = np.abs(out[:, None] ** 2 - out[None, :] ** 2)
    dist = np.abs(s[:, None] - s[None, :])
    if closed:
        dist = np.minimum(dist, s[-1] - dist)
    assert np.all(pairs <= 2 * accel * dist * (1 + 1e-9) + 1e-9)
    # maximal: every value is pinned by some vertex's own speed
    bound = np.min(np.sqrt(v[None, :] ** 2 + 2 * accel * dist), axis=1)
    assert np.allclose(out, bound, rtol=1e-9)


def test_curvature_of_a_circle_and_its_sign() -> None:
    t = np.linspace(0, 2 * np.pi, 300, endpoint=False)
    ccw = np.column_stack([2.0 * np.cos(t), 2.0 * np.sin(t)])
    walked = np.vstack([ccw, ccw[:1]])
    assert np.allclose(vertex_curvature(walked, True), 0.5, rtol=1e-4)
    assert np.allclose(vertex_curvature(walked, True, signed=True), 0.5, rtol=1e-4)
    assert np.allclose(vertex_curvature(walked[::-1], True, signed=True), -0.5, rtol=1e-4)


@st.composite
def _profile(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(values, arc, half widths) of a profile along a polyline, all drawn."""
    n = draw(st.integers(2, 60))
    unit = st.floats(0.0, 1.0)
    values = np.array(draw(st.lists(unit, min_size=n, max_size=n)))
    gaps = np.array(draw(st.lists(unit, min_size=n - 1, max_size=n - 1))) + 0.01
    arc = np.concatenate([[0.0], np.cumsum(gaps)])
    half = np.array(draw(st.lists(unit, min_size=n, max_size=n))) * arc[-1] * 0.7
    return values, arc, half


@given(_profile(), st.booleans())
@settings(max_examples=40, deadline=None)
def test_window_max_matches_brute_force(
    profile: tuple[np.ndarray, np.ndarray, np.ndarray], closed: bool
) -> None:
    values, arc, half = profile
    n = len(values)
    if closed:
        values[-1] = values[0]
    got = window_max(values, arc, half, closed)
    total = arc[-1]
    for i in range(n):
        d = np.abs(arc - arc[i])
        if closed:
            d = np.minimum(d, total - d)
        assert got[i] == pytest.approx(values[d <= half[i] + 1e-12].max())


def _circle_file(tmp_path, radius: float = 1.0) -> str:  # type: ignore[no-untyped-def]
    t = np.linspace(0, 2 * np.pi, 80, endpoint=False)
    path = tmp_path / "circle.csv"
    rows = [f"{radius * np.cos(a):.6f},{radius * np.sin(a):.6f}" for a in t]
    rows.append(rows[0])
    path.write_text("x,y\n" + "\n".join(rows) + "\n")
    return str(path)


def test_tool_side_changes_the_radius(tmp_path) -> None:  # type: ignore[no-untyped-def]
    t = np.linspace(0, 2 * np.pi, 120, endpoint=False)
    run = Run.from_points(np.column_stack([np.cos(t), np.sin(t)]), closed=True)
    inside = limited(run, tool_radius_mm=0.5, tool_side="inside")
    outside = limited(run, tool_radius_mm=0.5, tool_side="outside")
    assert inside.profile is not None and outside.profile is not None
    assert np.allclose(inside.profile.radius_mm, 0.5, rtol=1e-3)
    assert np.allclose(outside.profile.radius_mm, 1.5, rtol=1e-3)
    assert inside.feed_mm_min.mean() < outside.feed_mm_min.mean()


def test_tool_larger_than_the_radius_warns_or_refuses(tmp_path) -> None:  # type: ignore[no-untyped-def]
    path = _circle_file(tmp_path)
    out = str(tmp_path / "out.ngc")
    args = ["convert", path, "--feed", "600", "--chord-error", "1um", "--tool-radius", "1.2mm",
            "--tool-side", "inside", "-o", out]
    result = CliRunner().invoke(cli, args)
    assert result.exit_code == 0, result.output
    assert "would gouge" in result.output and "circle.csv:" in result.output
    strict = CliRunner().invoke(cli, [*args[:-2], "--strict", "-o", str(tmp_path / "s.ngc")])
    assert strict.exit_code == 2
    assert "would gouge" in strict.output
    assert not (tmp_path / "s.ngc").exists()
    fine = CliRunner().invoke(cli, [*args[:9], "outside", "-o", out])
    assert fine.exit_code == 0 and "gouge" not in fine.output


@pytest.mark.parametrize(
    "extra",
    [
        ["--chord-error", "0"],
        ["--chord-error", "-1um"],
        ["--simulate-error", "100%"],
        ["--simulate-error", "-1%"],
        ["--simulate-error", "1.5"],
        ["--max-accel", "0"],
        ["--max-accel", "5furlong/s^2"],
        ["--tool-radius", "0.5mm"],
        ["--chord-error", "1um", "--tool-radius", "0.5mm"],
        ["--tool-radius", "-1mm"],
    ],
)
def test_bad_options_exit_2(tmp_path, extra: list[str]) -> None:  # type: ignore[no-untyped-def]
    path = _circle_file(tmp_path)
    result = CliRunner().invoke(cli, ["convert", path, "--feed", "600", *extra,
                                      "-o", str(tmp_path / "o.ngc")])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert not (tmp_path / "o.ngc").exists()


def test_convert_with_limit_writes_chords_of_the_feed(tmp_path) -> None:  # type: ignore[no-untyped-def]
    path = _circle_file(tmp_path, radius=0.3)
    out = tmp_path / "o.csv"
    result = CliRunner().invoke(cli, ["convert", path, "--feed", "6000", "--chord-error", "1um",
                                      "-o", str(out)])
    assert result.exit_code == 0, result.output
    table = np.loadtxt(out, delimiter=",", skiprows=1, usecols=range(8))
    step = np.linalg.norm(table[1:, 4:6], axis=1)
    feed = table[1:, 7]
    assert feed.max() < 6000.0
    assert np.abs(step[:-1] / (feed[:-1] / 60 * PERIOD_S) - 1).max() < 2e-3  # rounding
