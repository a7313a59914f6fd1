"""The servo table of the command and the program API: every row within the machine's axis
limits as a consumer counts them (the written, rounded rows, from rest to rest), from the
profile or from --max-velocity and --max-accel; one chord F Ts a period where the feed is
reached; --blocks chord as one G1 block a period; a table for a machine without known
limits refused."""

from __future__ import annotations

import io
import re
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import given, settings
from hypothesis import strategies as st

from subtraj.cli.main import cli
from subtraj.core.errors import UsageError
from subtraj.core.motion import axis_limits, limit_ratios, servo_stream
from subtraj.gcode.program import convert_text

from curves import smooth_points

SAMPLES = Path(__file__).resolve().parent.parent / "samples"


def _rows(csv_text: str) -> np.ndarray:
    return np.loadtxt(io.StringIO(csv_text), delimiter=",", skiprows=1, usecols=range(8), ndmin=2)


def test_options_set_the_limits_the_table_keeps() -> None:
    text = (SAMPLES / "flower.csv").read_text()
    table = _rows(convert_text(text, kind="points", to="csv", feed_mm_min=6000.0,
                               max_velocity_mm_s=40.0, max_accel_mm_s2=300.0))
    xy = table[:, 1:3]
    slow = limit_ratios(xy, 0.001, axis_limits(40.0, 300.0, axes=2))
    assert slow.within and slow.worst > 0.95  # within, and using what it may
    assert not limit_ratios(xy, 0.001, axis_limits(40.0, 200.0, axes=2)).within
    default = _rows(convert_text(text, kind="points", to="csv", feed_mm_min=6000.0))
    assert len(default) < len(table)  # the profile's 100 mm/s and 1000 mm/s^2 are faster
    assert limit_ratios(default[:, 1:3], 0.001, axis_limits(100.0, 1000.0, axes=2)).within


def test_a_table_for_a_machine_without_limits_is_refused() -> None:
    with pytest.raises(UsageError, match="give --max-velocity and --max-accel"):
        convert_text("0,0\n1,0\n1,1\n", kind="points", to="csv", feed_mm_min=600.0,
                     profile="generic")
    text = convert_text("0,0\n1,0\n1,1\n", kind="points", to="csv", feed_mm_min=600.0,
                        profile="generic", max_velocity_mm_s=50.0, max_accel_mm_s2=500.0)
    assert limit_ratios(_rows(text)[:, 1:3], 0.001, axis_limits(50.0, 500.0, axes=2)).within


def test_chord_blocks_are_one_period_each(tmp_path: Path) -> None:
    feed = 1200.0
    out = tmp_path / "spiral.ngc"
    result = CliRunner().invoke(cli, ["convert", str(SAMPLES / "spiral.csv"), "--feed",
                                      f"{feed}mm/min", "--blocks", "chord", "-o", str(out)])
    assert result.exit_code == 0, result.output
    text = out.read_text()
    assert "(blocks: one per servo period [a chord of the servo stream], within the axis " \
           "limits)" in text
    points, feeds, now = [], [], None
    for line in text.splitlines():
        if line.startswith("G1 "):
            words = dict(re.findall(r"([XYF])(-?[0-9.]+)", line))
            now = float(words["F"]) if "F" in words else now
            points.append([float(words["X"]), float(words["Y"])])
            feeds.append(now)
    chords = np.linalg.norm(np.diff(np.array(points), axis=0), axis=1)
    block_feeds = np.array(feeds[1:])
    # each block is one period at its F: its chord is F Ts (F is exact to 1e-6, the
    # coordinates to their 6 decimals); the feed itself where the turns allow it
    expected = block_feeds / 60.0 * 0.001
    assert np.all(np.abs(chords - expected) <= 1e-6 * expected + 1.5e-6)
    assert block_feeds.max() == feed and chords.max() <= feed / 60.0 * 0.001 + 1.5e-6


@settings(max_examples=25, deadline=None)
@given(smooth_points(), st.floats(20.0, 150.0), st.floats(200.0, 3000.0),
       st.sampled_from([600.0, 3000.0, 9000.0]), st.sampled_from([0.001, 0.0005]))
def test_random_curves_stream_within_the_limits(curve: tuple[np.ndarray, bool],
                                                velocity: float, accel: float, feed: float,
                                                period: float) -> None:
    points, closed = curve
    ring = np.vstack([points, points[:1]]) if closed else points
    text = "".join(f"{x:.9f},{y:.9f}\n" for x, y in ring)
    ring = np.loadtxt(io.StringIO(text), delimiter=",")  # the points as given (9 decimals)
    written = convert_text(text, kind="points", to="csv", feed_mm_min=feed, period_s=period,
                           max_velocity_mm_s=velocity, max_accel_mm_s2=accel)
    table = _rows(written)
    rows = table[:, 1:3]
    decimals = len(written.splitlines()[1].split(",")[1].split(".")[1])
    rounding = 2.0 * np.sqrt(2.0) * 0.5 * 10.0**-decimals
    assert limit_ratios(rows, period, axis_limits(velocity, accel, axes=2)).within
    last_digit = 0.5 * 10.0**-decimals + 1e-12  # the ends, as written (a tie, in floats)
    assert np.abs(rows[0] - ring[0]).max() <= last_digit
    assert np.abs(rows[-1] - ring[-1]).max() <= last_digit
    steps = np.linalg.norm(np.diff(rows, axis=0), axis=1)
    assert steps.max() <= feed / 60.0 * period * (1 + 1e-6) + rounding
    assert np.allclose(table[:, 0], np.arange(len(table)) * period)


def _polygon_program(points: np.ndarray, feed: float) -> str:
    lines = ["G21 G90 G17", f"G0 X{points[0, 0]:.4f} Y{points[0, 1]:.4f}",
             f"G1 X{points[1, 0]:.4f} Y{points[1, 1]:.4f} F{feed:.1f}"]
    lines += [f"G1 X{x:.4f} Y{y:.4f}" for x, y in points[2:]]
    return "\n".join([*lines, "M2", ""])


def _distance_to_polyline(points: np.ndarray, polyline: np.ndarray) -> np.ndarray:
    """(N,) each point's distance from the polyline (M, D)."""
    step = np.linalg.norm(np.diff(polyline, axis=0), axis=1)
    polyline = polyline[np.concatenate([[True], step > 0.0])]
    a, b = polyline[None, :-1, :], polyline[None, 1:, :]
    ab = b - a
    out = []
    for lo in range(0, len(points), 256):
        p = points[lo:lo + 256, None, :]
        t = np.clip(((p - a) * ab).sum(-1) / (ab * ab).sum(-1), 0.0, 1.0)
        out.append(np.linalg.norm(p - (a + t[..., None] * ab), axis=-1).min(axis=1))
    return np.concatenate(out)


def _turns(count: int) -> np.ndarray:
    angles = np.linspace(0.0, 2.0 * np.pi, count + 1)
    return np.round(np.c_[5.0 * np.cos(angles), 5.0 * np.sin(angles)], 4)


CORNER_PATHS = {
    "square": np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0], [0.0, 0.0]]),
    "hexagon": _turns(6),
    "zigzag": np.array([[0.0, 0.0], [2.0, 1.0], [4.0, 0.0], [6.0, 1.0], [8.0, 0.0]]),
    "hairpins": np.array([[0.0, 0.0], [5.0, 0.0], [0.0, 0.2], [5.0, 0.4], [0.0, 0.6]]),
}


def test_a_corner_into_a_small_arc_streams_within_the_limits() -> None:
    """A line into a small arc (r = 0.275 mm) at one feed: the corner between them is rounded
    (the arc leaves the head's chord, not its tangent) and streamed within the limits."""
    program = ("G21 G90 G17 G94\nG1 X2.73 Y8.58 F1200\n"
               "G2 X3.0162 Y8.6068 I0.1650 J-0.2200\nM2\n")
    table = _rows(convert_text(program, kind="gcode", to="csv", tolerance_mm=0.01,
                               max_velocity_mm_s=80.0, max_accel_mm_s2=800.0))
    assert limit_ratios(table[:, 1:4], 0.001, axis_limits(80.0, 800.0, axes=3)).within
    near = int(np.linalg.norm(table[:, 1:3] - [2.73, 8.58], axis=1).argmin())
    assert np.linalg.norm(table[near + 1, 1:3] - table[near, 1:3]) > 0.002  # moving there


def test_rows_round_a_corner_on_the_lines_of_their_moves() -> None:
    """A rapid into a feed move, rounded moving: the rows before the corner are the rapid's
    line, those past it the move's (the line column follows the tool, not the join)."""
    program = "G21 G90 G17 G94\nG0 X10\nG1 X10 Y10 F1200\nM2\n"
    written = convert_text(program, kind="gcode", to="csv", tolerance_mm=0.01,
                           max_velocity_mm_s=100.0, max_accel_mm_s2=1000.0)
    table = np.loadtxt(io.StringIO(written), delimiter=",", skiprows=1, usecols=range(9))
    xy, lines = table[:, 1:3], table[:, 8].astype(int)
    moving = np.linalg.norm(np.diff(xy, axis=0), axis=1) > 0
    corner = int(np.linalg.norm(xy - [10.0, 0.0], axis=1).argmin())
    assert moving[corner - 1] and moving[corner]  # the corner is taken moving
    assert set(lines[1:corner - 1]) == {2}  # (row 0 is the start: its events' line)
    assert set(lines[corner + 2:]) == {3}
    before = xy[1:corner - 1]
    assert np.all(before[:, 0] <= 10.0 + 1e-9) and np.all(before[:, 1] <= 0.01)


@pytest.mark.parametrize("name", sorted(CORNER_PATHS))
def test_corners_are_rounded_inside_the_band_not_stopped_at(name: str) -> None:
    """Each sharp corner is taken moving on an arc inside the band (a hairpin, nearly a
    reversal, is a stop): the rows stay within the band of the program, the program within
    the band of the rows (both ways), within the limits, faster than stopping."""
    points, band, feed = CORNER_PATHS[name], 0.01, 1200.0
    table = _rows(convert_text(_polygon_program(points, feed), kind="gcode", to="csv",
                               tolerance_mm=band, max_velocity_mm_s=100.0,
                               max_accel_mm_s2=1000.0, corner_angle_deg=20.0))
    rows = table[:, 1:3]
    assert limit_ratios(rows, 0.001, axis_limits(100.0, 1000.0, axes=2)).within
    path = np.vstack([np.zeros((1, 2)), points])  # the rapid from the machine's start
    assert _distance_to_polyline(rows, path).max() <= band
    dense = np.vstack([a + np.linspace(0, 1, 2001)[:, None] * (b - a)
                       for a, b in zip(path[:-1], path[1:], strict=True)])
    assert _distance_to_polyline(dense, rows).max() <= band
    start = int(np.flatnonzero(np.linalg.norm(rows - points[0], axis=1) <= band)[0])
    cut = rows[start:]  # from the rapid's end (the rapid goes on into the first move)
    speed = np.linalg.norm(np.diff(cut, axis=0), axis=1) / 0.001
    near = [np.linalg.norm(cut - corner, axis=1).argmin() for corner in points[1:-1]]
    at_corner = np.array([speed[max(k - 1, 0):k + 1].max() for k in near])
    if name == "hairpins":
        assert at_corner.max() < 1.0  # turns of about 175 degrees: stops
        return
    assert at_corner.min() > 2.0  # moving through every corner
    vertices = np.asarray(points, dtype=np.float64)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(vertices, axis=0), axis=1))])
    stopped = servo_stream(vertices, arc, axis_limits(100.0, 1000.0, axes=2), period_s=0.001,
                           feed_cap_mm_s=feed / 60.0,
                           stops=np.arange(1, len(vertices) - 1, dtype=np.int64))
    assert len(cut) - 1 < stopped.steps


def test_a_corner_whose_rounding_collapses_stays_a_stop(tmp_path: Path) -> None:
    """At a 2 um band a corner of ocode_parts.ngc's spiral rounds to an arc indistinguishable
    from its corner (start, arc and end one point): the corner stays a stop, the program is
    converted (it was an internal error)."""
    program = SAMPLES / "ocode_parts.ngc"
    result = CliRunner().invoke(cli, ["convert", str(program), "-o", str(tmp_path / "t.csv"),
                                      "--to", "csv", "--tolerance", "0.002mm",
                                      "--max-velocity", "100mm/s", "--max-accel",
                                      "1000mm/s^2"])
    assert result.exit_code == 0, result.output
