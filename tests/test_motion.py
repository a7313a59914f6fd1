"""Motion within per-axis limits: the limits' factory, the checker, the speed planner and the
servo stream, with exact expectations (straight moves in closed form) and properties over
random curves, polylines and limits (every written row within the limits, from rest to rest).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from subtraj.core.curves import build_curve
from subtraj.core.errors import GeometryError, UsageError
from subtraj.core.geometry import cumulative_length
from subtraj.core.motion import (
    axis_limits,
    decimals_for,
    limit_ratios,
    path_grid,
    rounding_allowance,
    servo_stream,
    sharp_vertices,
    time_parameterise,
)
from subtraj.core.motion.corners import (
    corner_arc,
    fillet_corners,
    fillet_radius_mm,
    round_corner,
)
from subtraj.core.motion.profile import kink_allowance, polyline_tolerance_mm
from subtraj.core.motion.servo import ACCEL_SHARE, ServoStream

from curves import curve_options, smooth_points

PERIOD = 1e-3


def line(*points: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray]:
    x = np.array(points, dtype=np.float64)
    return x, cumulative_length(x)


def planned_accel(accel: float, period_s: float = PERIOD, decimals: int = 6) -> float:
    """The acceleration the stream plans with: the limit less the rounding allowance, times
    the share."""
    return (accel - rounding_allowance(decimals, period_s)[1]) * ACCEL_SHARE


def trapezoid_s(length: float, speed: float, accel: float) -> float:
    """Rest to rest along a straight line: trapezoid, or triangle when too short."""
    if length >= speed * speed / accel:
        return length / speed + speed / accel
    return 2.0 * math.sqrt(length / accel)


# -- limits ---------------------------------------------------------------------------------

def test_limits_broadcast_and_refuse_what_is_broken() -> None:
    limits = axis_limits(100.0, [1000.0, 500.0, 200.0], axes=3)
    assert limits.velocity_mm_s.tolist() == [100.0] * 3
    assert limits.accel_mm_s2.tolist() == [1000.0, 500.0, 200.0]
    assert limits.jerk_mm_s3 is None and not limits.accel_mm_s2.flags.writeable
    with pytest.raises(UsageError, match=r"maximum acceleration of axis Y must be finite and "
                                         r"greater than zero, got -5\.0 mm/s\^2"):
        axis_limits(100.0, [1000.0, -5.0], axes=2)
    with pytest.raises(UsageError, match="maximum velocity of axis X .* got nan"):
        axis_limits(float("nan"), 1000.0, axes=2)
    with pytest.raises(UsageError, match=r"maximum jerk needs one value or one per axis \(2\)"):
        axis_limits(100.0, 1000.0, [1.0, 2.0, 3.0], axes=2)


def test_rounding_allowance_and_decimals() -> None:
    v, a, j = rounding_allowance(6, 1e-3)
    assert (v, a, j) == pytest.approx((1e-3, 2.0, 4e3), rel=1e-12)
    limits = axis_limits(100.0, 1000.0, axes=2)
    assert decimals_for(limits, 1e-3) == 6  # rounding takes 2 mm/s^2 of 1000
    assert decimals_for(limits, 250e-6) == 7
    assert decimals_for(axis_limits(100.0, 50.0, axes=2), 1e-3) == 7
    for period in (1e-3, 250e-6, 2e-3):
        digits = decimals_for(limits, period)
        assert rounding_allowance(digits, period)[1] <= 0.005 * 1000.0 * (1 + 1e-9)
        assert rounding_allowance(digits - 1, period)[1] > 0.005 * 1000.0


# -- the checker ----------------------------------------------------------------------------

def test_ratios_count_the_rest_before_and_after() -> None:
    limits = axis_limits([10.0, 20.0], [1250.0, 500.0], axes=2)
    rows = np.array([[0.0, 0.0], [0.0005, 0.0], [0.002, 0.0001], [0.0035, 0.0001],
                     [0.004, 0.0001]])
    ratios = limit_ratios(rows, 1e-3, limits)
    # x: steps 0.5, 1.5, 1.5, 0.5 um; second differences 0.5 (from rest), 1, 0, -1, -0.5
    assert ratios.velocity.tolist() == pytest.approx([1.5e-3 / 1e-3 / 10.0,
                                                      1e-4 / 1e-3 / 20.0])
    assert ratios.accel.tolist() == pytest.approx([1e-3 / 1e-6 / 1250.0,
                                                   1e-4 / 1e-6 / 500.0])
    assert ratios.velocity_row.tolist() == [2, 2] and ratios.accel_row.tolist() == [1, 1]
    moving = limit_ratios(rows, 1e-3, limits, start_at_rest=False, end_at_rest=False)
    assert moving.accel[0] == pytest.approx(0.8)  # no rest: the largest is inside
    assert ratios.within and ratios.worst == pytest.approx(0.8)


def test_a_jump_from_rest_is_seen() -> None:
    limits = axis_limits(100.0, 1000.0, axes=1)
    ratios = limit_ratios(np.array([[0.0], [0.1], [0.2]]), 1e-3, limits)
    assert ratios.accel[0] == pytest.approx(0.1 / 1e-6 / 1000.0)  # 100 times the limit
    assert ratios.accel_row[0] in (0, 2) and not ratios.within


# -- the speed profile ----------------------------------------------------------------------

@pytest.mark.parametrize("length", [0.5, 4.0, 10.0, 80.0])
def test_straight_line_in_closed_form(length: float) -> None:
    x, s = line((0.0, 0.0), (length, 0.0))
    limits = axis_limits(100.0, 1000.0, axes=2)
    grid = path_grid(x, s, 60.0, spacing_mm=0.05)
    profile = time_parameterise(grid, limits)
    assert profile.duration_s == pytest.approx(trapezoid_s(length, 60.0, 1000.0), rel=1e-9)
    assert profile.speed_mm_s[0] == 0.0 and profile.speed_mm_s[-1] == 0.0


def test_diagonal_takes_each_axis_share() -> None:
    """Along (3, 4)/5 the Y axis limits: path speed 100 / 0.8, path acceleration 1000 / 0.8."""
    x, s = line((0.0, 0.0), (30.0, 40.0))
    limits = axis_limits(100.0, 1000.0, axes=2)
    profile = time_parameterise(path_grid(x, s, 1e6, spacing_mm=0.25), limits)  # 6.25 on it
    assert profile.duration_s == pytest.approx(trapezoid_s(50.0, 125.0, 1250.0), rel=1e-9)


def test_circle_at_the_centripetal_limit() -> None:
    """On a circle of radius R the axis that points at the centre takes all of v^2 / R."""
    t = np.linspace(0.0, 2.0 * np.pi, 4001)
    x = np.column_stack([10.0 * np.cos(t), 10.0 * np.sin(t)])
    s = cumulative_length(x)
    limits = axis_limits(1000.0, 250.0, axes=2)
    profile = time_parameterise(path_grid(x, s, 1e6, spacing_mm=1.0, closed=True), limits)
    # where the normal is an axis (here a quarter and a half turn) v = sqrt(A R) exactly
    assert profile.speed_mm_s[[1000, 2000]] == pytest.approx(math.sqrt(250.0 * 10.0), rel=1e-6)
    # at 45 degrees each axis takes v^2 / R / sqrt(2): never faster than that
    assert profile.speed_mm_s.max() < math.sqrt(250.0 * 10.0 * math.sqrt(2.0))


def test_stops_come_to_rest() -> None:
    x, s = line((0.0, 0.0), (10.0, 0.0), (10.0, 10.0))
    limits = axis_limits(100.0, 1000.0, axes=2)
    profile = time_parameterise(path_grid(x, s, 100.0, spacing_mm=0.1, stops=np.array([1])),
                                limits)
    assert profile.duration_s == pytest.approx(2 * trapezoid_s(10.0, 100.0, 1000.0), rel=1e-9)
    corner = int(np.flatnonzero(profile.grid.arc_mm == 10.0)[0])
    assert profile.speed_mm_s[corner] == 0.0


def test_kink_allowance_is_twice_the_sagitta() -> None:
    """A polyline of segments h on a circle of radius R: the kinks can add k h^2 / (4 Ts^2),
    which is 2 delta / Ts^2 for its sagitta delta = h^2 / (8 R)."""
    t = np.linspace(0.0, np.pi, 181)
    x = np.column_stack([5.0 * np.cos(t), 5.0 * np.sin(t)])
    s = cumulative_length(x)
    grid = path_grid(x, s, 100.0, spacing_mm=1.0)
    limits = axis_limits(100.0, 1e6, axes=2)
    allowance = kink_allowance(grid, limits, PERIOD, np.full(len(grid.arc_mm), 100.0))
    h = s[1]
    sagitta = 5.0 * (1.0 - math.cos(math.pi / 360.0))
    assert np.linalg.norm(allowance[90]) == pytest.approx(2.0 * sagitta / PERIOD**2, rel=1e-3)
    assert polyline_tolerance_mm(axis_limits(100.0, 1000.0, axes=2), PERIOD) == \
        pytest.approx(5e-6)
    assert h > 0


# -- the servo stream -----------------------------------------------------------------------

def steps_of(stream: ServoStream) -> np.ndarray:
    return np.linalg.norm(np.diff(stream.points_mm, axis=0), axis=1)


def test_line_stream_in_closed_form() -> None:
    x, s = line((0.0, 0.0, 0.0), (20.0, 0.0, 0.0))
    limits = axis_limits(100.0, 1000.0, axes=3)
    stream = servo_stream(x, s, limits, period_s=PERIOD, feed_cap_mm_s=50.0)
    accel = planned_accel(1000.0)
    expected = trapezoid_s(20.0, 50.0, accel)
    assert stream.steps == math.ceil(expected / PERIOD)
    assert np.array_equal(stream.points_mm[0], x[0]) and np.array_equal(stream.points_mm[-1],
                                                                        x[-1])
    # from rest at constant acceleration: s(n Ts) = a (n Ts)^2 / 2
    n = np.arange(10)
    assert stream.points_mm[:10, 0] == pytest.approx(accel * (n * PERIOD) ** 2 / 2, abs=1e-12)
    chords = steps_of(stream)
    cruise = chords[60:-60]
    assert np.abs(cruise / (50.0 * PERIOD) - 1.0).max() < 1e-9
    assert stream.feed_mm_min[100] == pytest.approx(3000.0, rel=1e-9)
    assert stream.ratios.within and stream.repairs == 0


def test_triangle_stream() -> None:
    x, s = line((0.0, 0.0), (0.0, 0.3))
    stream = servo_stream(x, s, axis_limits(100.0, 1000.0, axes=2), period_s=PERIOD,
                          feed_cap_mm_s=100.0)
    assert stream.steps == math.ceil(2.0 * math.sqrt(0.3 / planned_accel(1000.0)) / PERIOD)
    assert stream.ratios.accel.max() <= 1.0


def test_cruise_chords_on_a_curve_are_exact() -> None:
    """On a large circle at a modest feed the stream cruises: every chord is F Ts."""
    t = np.linspace(0.0, 1.5 * np.pi, 2001)
    x = np.column_stack([200.0 * np.cos(t), 200.0 * np.sin(t)])
    s = cumulative_length(x)
    stream = servo_stream(x, s, axis_limits(100.0, 1000.0, axes=2), period_s=PERIOD,
                          feed_cap_mm_s=40.0)
    chords = steps_of(stream)
    cruise = chords[100:-100]
    assert np.abs(cruise / (40.0 * PERIOD) - 1.0).max() < 1e-9


def test_corners_are_rows_reached_at_rest() -> None:
    x, s = line((0.0, 0.0), (5.0, 0.0), (5.0, 3.0), (1.0, 1.0))
    limits = axis_limits(80.0, 700.0, axes=2)
    stream = servo_stream(x, s, limits, period_s=PERIOD, feed_cap_mm_s=60.0,
                          stops=sharp_vertices(x, 10.0))
    for corner in x[1:3]:
        at = np.flatnonzero((stream.points_mm == corner).all(axis=1))
        assert len(at) == 1  # the corner is one row, exactly
        row = int(at[0])
        before = stream.points_mm[row] - stream.points_mm[row - 1]
        after = stream.points_mm[row + 1] - stream.points_mm[row]
        # at rest there: each step at most half a period of full acceleration
        assert np.abs(before).max() <= 0.5 * 700.0 * PERIOD**2 + 1e-12
        assert np.abs(after).max() <= 0.5 * 700.0 * PERIOD**2 + 1e-12
    assert stream.ratios.within and len(stream.profiles) == 3


def test_pieces_join_with_speed_and_phase() -> None:
    """A line streamed in two pieces, the first ending at the speed the second starts with,
    the second's first row one period after the first's last: one stream within the limits
    that lasts as long as the line streamed whole."""
    x, s = line((0.0, 0.0), (30.0, 0.0))
    limits = axis_limits(100.0, 1000.0, axes=2)
    whole = servo_stream(x, s, limits, period_s=PERIOD, feed_cap_mm_s=80.0)
    first = servo_stream(np.array([[0.0, 0.0], [12.0, 0.0]]), np.array([0.0, 12.0]), limits,
                         period_s=PERIOD, feed_cap_mm_s=80.0, end_mm_s=80.0)
    assert first.leftover_s > 0.0
    second = servo_stream(np.array([[12.0, 0.0], [30.0, 0.0]]), np.array([0.0, 18.0]), limits,
                          period_s=PERIOD, feed_cap_mm_s=80.0, start_mm_s=80.0,
                          phase_s=PERIOD - first.leftover_s)
    rows = np.vstack([first.points_mm, second.points_mm])
    assert limit_ratios(np.round(rows, 6), PERIOD, limits).within
    assert len(rows) - 1 == whole.steps
    assert np.array_equal(rows[-1], x[-1])


@pytest.mark.parametrize("sides", [360, 90, 12])
def test_a_coarse_polygon_is_slowed_at_its_kinks(sides: int) -> None:
    """A polygon streamed as it is (not fitted, no stops): rows straddling a vertex see its
    whole turn in one period; the kinks' speed cap and the repairs keep every row within the
    limits, at a price in time against the smooth circle."""
    t = np.linspace(0.0, 2.0 * np.pi, sides + 1)
    x = np.column_stack([10.0 * np.cos(t), 10.0 * np.sin(t)])
    s = cumulative_length(x)
    limits = axis_limits(100.0, 1000.0, axes=2)
    stream = servo_stream(x, s, limits, period_s=PERIOD, feed_cap_mm_s=100.0, closed=True)
    assert limit_ratios(stream.rounded(), PERIOD, limits).within
    assert stream.duration_s > 2.0 * np.pi * 10.0 / 100.0


def test_refuses_what_it_cannot_keep() -> None:
    x, s = line((0.0, 0.0), (1.0, 0.0))
    with pytest.raises(UsageError, match="3 decimals are too few"):
        servo_stream(x, s, axis_limits(100.0, 1000.0, axes=2), period_s=PERIOD,
                     feed_cap_mm_s=10.0, decimals=3)
    with pytest.raises(UsageError, match="a jerk limit is not supported"):
        servo_stream(x, s, axis_limits(100.0, 1000.0, 1e5, axes=2), period_s=PERIOD,
                     feed_cap_mm_s=10.0)
    with pytest.raises(GeometryError, match="strictly increasing"):
        servo_stream(np.array([[0.0, 0.0], [0.0, 0.0], [1.0, 0.0]]), np.array([0.0, 0.0, 1.0]),
                     axis_limits(100.0, 1000.0, axes=2), period_s=PERIOD, feed_cap_mm_s=10.0)


def test_compiled_and_python_give_the_same_rows(monkeypatch: pytest.MonkeyPatch) -> None:
    t = np.linspace(0.0, 2.0 * np.pi, 60, endpoint=False)
    points = np.column_stack([3.0 * np.cos(t) + 0.3 * np.cos(5 * t), 2.0 * np.sin(t)])
    curve = build_curve(points, True, curve_options(), min_chord_mm=0.05, tolerance_mm=5e-6)
    limits = axis_limits(100.0, 1000.0, axes=2)
    runs = []
    for choice in ("0", "1"):
        monkeypatch.setenv("SUBTRAJ_JIT", choice)
        runs.append(servo_stream(curve.vertices_mm, curve.arc_mm, limits, period_s=PERIOD,
                                 feed_cap_mm_s=100.0, closed=True))
    assert np.array_equal(runs[0].points_mm, runs[1].points_mm)
    assert np.array_equal(runs[0].profiles[0].speed_mm_s, runs[1].profiles[0].speed_mm_s)


# -- corners --------------------------------------------------------------------------------

def test_fillet_stays_in_the_band_both_ways() -> None:
    x, _ = line((0.0, 0.0), (4.0, 0.0), (4.0, 4.0))
    band = 0.01
    rounded, arc = fillet_corners(x, np.array([1]), band, sagitta_mm=1e-6)
    radius = fillet_radius_mm(math.pi / 2, band)
    half = math.cos(math.pi / 4)
    assert radius == pytest.approx(band * half / (1.0 - half))
    # the corner is the band away from the arc's middle; the arc's middle is band cos(45)
    # from the two segments (the vertex nearest it within half an angular step of it)
    corner = np.linalg.norm(rounded - x[1], axis=1).min()
    step = 2.0 * math.acos(1.0 - 1e-6 / radius)
    assert band * (1 - 1e-12) <= corner <= band + radius * step
    away = np.minimum(np.abs(rounded[:, 1]), np.abs(rounded[:, 0] - 4.0))
    assert band * half - radius * step <= away.max() <= band * half * (1 + 1e-12)
    assert np.array_equal(rounded[0], x[0]) and np.array_equal(rounded[-1], x[-1])
    assert np.all(np.diff(arc) > 0)


def test_a_corner_arc_fits_its_segments_and_skips_reversals() -> None:
    short = corner_arc(np.array([-0.001, 0.0]), np.zeros(2), np.array([0.0, 1.0]), 0.01,
                       sagitta_mm=1e-7)
    assert short is not None and np.allclose(short[0], [-0.001, 0.0])  # lowered to fit
    assert corner_arc(np.array([-1.0, 0.0]), np.zeros(2), np.array([-1.0, 0.01]), 0.01,
                      sagitta_mm=1e-7) is None  # a turn of 179.4 degrees
    assert corner_arc(np.array([-1.0, 0.0]), np.zeros(2), np.array([1.0, 0.0]), 0.01,
                      sagitta_mm=1e-7) is None  # straight


def test_a_rounded_corner_onto_an_arc_joins_inside_a_segment() -> None:
    # a line into a small clockwise arc (r = 0.275 mm): the corner arc meets the head's chord,
    # not its tangent, so the two polylines must meet past that kink, on a straight segment
    centre, radius = np.array([0.165, -0.22]), 0.275
    start = math.atan2(-centre[1], -centre[0])
    angles = start - np.linspace(0.0, 1.1, 200)
    head = centre + radius * np.column_stack([np.cos(angles), np.sin(angles)])
    head[0] = 0.0
    tail = np.column_stack([np.linspace(-2.73, 0.0, 50), np.linspace(-8.58, 0.0, 50)])
    reference = np.vstack([tail, head[1:]])
    rounded = round_corner(tail, head, reference, 0.01, sagitta_mm=1e-6)
    assert rounded is not None
    assert np.array_equal(rounded.tail_mm[-1], rounded.head_mm[0])
    assert rounded.head_cut_mm > rounded.cut_mm > 0.0
    last = rounded.tail_mm[-1] - rounded.tail_mm[-2]
    first = rounded.head_mm[1] - rounded.head_mm[0]
    cos = float(last @ first) / float(np.linalg.norm(last) * np.linalg.norm(first))
    assert cos == pytest.approx(1.0, abs=1e-12)  # no turn where they meet
    assert rounded.bound_mm <= 0.01


def test_a_rounded_right_angle_has_the_band_s_radius() -> None:
    tail = np.column_stack([np.linspace(-5.0, 0.0, 11), np.zeros(11)])
    head = np.column_stack([np.zeros(11), np.linspace(0.0, 5.0, 11)])
    rounded = round_corner(tail, head, np.vstack([tail, head[1:]]), 0.01, sagitta_mm=1e-7)
    assert rounded is not None
    # the first band tried: 95 % of it, R = delta cos 45 / (1 - cos 45)
    assert rounded.radius_mm == pytest.approx(fillet_radius_mm(math.pi / 2, 0.0095), rel=1e-6)
    assert rounded.cut_mm == pytest.approx(rounded.radius_mm, rel=1e-6)  # t = R tan 45


def test_a_corner_held_slow_gets_the_radius_its_speed_needs() -> None:
    """A corner held to 1.667 mm/s (F100) at 1000 mm/s^2 needs R = v^2 / A = 2.78 um, not
    the band's 22.9 um: the arc is that much shorter, nearer the corner, and proven."""
    tail = np.column_stack([np.linspace(-5.0, 0.0, 11), np.zeros(11)])
    head = np.column_stack([np.zeros(11), np.linspace(0.0, 5.0, 11)])
    reference = np.vstack([tail, head[1:]])
    wide = round_corner(tail, head, reference, 0.01, sagitta_mm=1e-7)
    speed = 100.0 / 60.0
    held = round_corner(tail, head, reference, 0.01, sagitta_mm=1e-7,
                        max_radius_mm=speed ** 2 / 1000.0)
    assert wide is not None and held is not None
    assert held.radius_mm == pytest.approx(speed ** 2 / 1000.0, rel=1e-6)
    assert held.cut_mm == pytest.approx(held.radius_mm, rel=1e-6)
    assert held.bound_mm < wide.bound_mm <= 0.01
    assert len(held.tail_mm) > 2



def test_a_corner_into_a_ring_is_not_held_by_the_ring_s_closing_edge() -> None:
    """A plunge into a closed 24-gon of r 0.6 mm: the ring's last edge comes back to the
    corner, but it is not on the way through it (its own stretch proves it), so the corner
    gets the band's radius rather than a quarter of it; the rule that says so is also the one
    that finds the ring's closing edge far from the joined path."""
    plunge = np.column_stack([np.zeros(11), np.zeros(11), np.linspace(0.5, 0.0, 11)])
    angles = np.linspace(0.0, 2.0 * np.pi, 25)
    ring = np.column_stack([0.6 * np.cos(angles) - 0.6, 0.6 * np.sin(angles),
                            np.zeros(25)])
    ring[0] = ring[-1] = 0.0
    reference = np.vstack([plunge, ring[1:]])
    rounded = round_corner(plunge, ring, reference, 0.01, sagitta_mm=1e-7, corner_at=10)
    assert rounded is not None
    assert rounded.radius_mm == pytest.approx(fillet_radius_mm(math.pi / 2, 0.0095), rel=1e-3)
    assert rounded.bound_mm <= 0.01
    nearest = round_corner(plunge, ring, reference, 0.01, sagitta_mm=1e-7)
    assert nearest is not None and nearest.radius_mm == rounded.radius_mm  # found the same


# -- properties -----------------------------------------------------------------------------

LIMIT = st.floats(min_value=5.0, max_value=300.0)
ACCEL = st.floats(min_value=100.0, max_value=8000.0)
PERIODS = st.sampled_from([2.5e-4, 5e-4, 1e-3, 2e-3])


def check_stream(stream: ServoStream, x: np.ndarray, s: np.ndarray, limits, period: float,
                 cap: float) -> None:  # type: ignore[no-untyped-def]
    rows = stream.rounded()
    ratios = limit_ratios(rows, period, limits)  # the written rows, from rest to rest
    assert ratios.within, ratios
    assert np.array_equal(stream.points_mm[0], x[0])
    assert np.array_equal(stream.points_mm[-1], x[-1])  # the end, exactly
    assert np.all(np.diff(stream.arc_mm) >= 0.0)  # progress never goes back
    assert stream.arc_mm[-1] == s[-1]
    chords = np.linalg.norm(np.diff(stream.points_mm, axis=0), axis=1)
    assert np.all(chords <= cap * period * (1 + 1e-9))
    # where the profile cruises at the cap all along a step, the chord is F Ts
    if len(stream.profiles) == 1:
        profile = stream.profiles[0]
        grid_arc = profile.grid.arc_mm
        below = np.concatenate([[0], np.cumsum(profile.speed_mm_s < cap * (1 - 1e-12))])
        lo = np.maximum(np.searchsorted(grid_arc, stream.arc_mm[:-1], side="right") - 1, 0)
        hi = np.minimum(np.searchsorted(grid_arc, stream.arc_mm[1:], side="left") + 1,
                        len(grid_arc))
        cruise = below[hi] - below[lo] == 0
        if cruise.any():
            assert np.abs(chords[cruise] / (cap * period) - 1.0).max() < 1e-9


@settings(max_examples=25, deadline=None)
@given(smooth_points(), LIMIT, ACCEL, ACCEL, LIMIT, PERIODS)
def test_smooth_curves_stream_within_the_limits(
        curve: tuple[np.ndarray, bool], velocity: float, accel_x: float, accel_y: float,
        feed: float, period: float) -> None:
    points, closed = curve
    limits = axis_limits(velocity, [accel_x, accel_y], axes=2)
    built = build_curve(points, closed, curve_options(paper_rule=False), min_chord_mm=1.0,
                        tolerance_mm=max(polyline_tolerance_mm(limits, period), 1e-7))
    x, s = built.vertices_mm, built.arc_mm
    stream = servo_stream(x, s, limits, period_s=period, feed_cap_mm_s=feed, closed=closed)
    check_stream(stream, x, s, limits, period, feed)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.floats(-20, 20), st.floats(-20, 20), st.floats(-5, 5)),
                min_size=2, max_size=8),
       LIMIT, ACCEL, LIMIT, PERIODS)
def test_polylines_with_corners_stream_within_the_limits(
        corners: list[tuple[float, float, float]], velocity: float, accel: float, feed: float,
        period: float) -> None:
    x = np.array(corners)
    keep = np.concatenate([[True], np.linalg.norm(np.diff(x, axis=0), axis=1) > 0.05])
    x = x[keep]
    if len(x) < 2:
        return
    s = cumulative_length(x)
    limits = axis_limits([velocity, velocity * 0.7, velocity * 0.3], [accel, accel, accel / 4],
                         axes=3)
    stream = servo_stream(x, s, limits, period_s=period, feed_cap_mm_s=feed,
                          stops=np.arange(1, len(x) - 1))
    check_stream(stream, x, s, limits, period, feed)
    for corner in x[1:-1]:  # every corner is a row
        assert (stream.points_mm == corner).all(axis=1).any()
