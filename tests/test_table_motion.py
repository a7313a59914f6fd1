"""A table of a program holds every motion LinuxCNC makes, in its order: the moves run inside
O-word subs, loops and ifs (each time they run, with the line of the text that made them),
the rapids, feeds and dwells of canned cycles (G73, G81, G82, G83, G85, G89 with G98/G99, R,
Q, P and L), the arcs LinuxCNC makes of a G5.2 NURBS curve; what it cannot follow (a probe,
tapping) is refused at its line.

The unit tests read programs as a table reads them (:func:`scan_gcode` with a start: the
fresh machine) and compare the motions with the ones worked out by hand from rs274ngc's
rules.  The real-client tests run LinuxCNC's ``rs274 -g`` on ``samples/ocode_parts.ngc``
and ``samples/drill_cycles.ngc``: every STRAIGHT_TRAVERSE, STRAIGHT_FEED and ARC_FEED it
prints (offsets added: machine coordinates) is reached by the table's rows in order, the
rows between stay on it within the band, each DWELL is rows at rest as long, and the written
rows keep the axis limits.
"""

from __future__ import annotations

import io
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from rs274_client import arc_points
from scipy.spatial import cKDTree
from test_rs274 import SAMPLES, needs_rs274, run_rs274

from subtraj.core.errors import InputError
from subtraj.core.motion import axis_limits, limit_ratios
from subtraj.core.toolpath import Item, Move, Run
from subtraj.gcode.nurbs import nurbs_steps
from subtraj.gcode.program import convert_text
from subtraj.gcode.scan import scan_gcode

TOOLS = {1: 0.0, 2: 0.0, 3: 0.0}


def _items(text: str) -> list[Item]:
    """The items of ``text`` as a table reads them (a fresh machine at machine 0)."""
    kept: list[Item] = []
    scan = scan_gcode(io.BytesIO(text.encode()), name="t.ngc", keep=kept.append,
                      start_mm=(0.0, 0.0, 0.0), tool_lengths=TOOLS)
    if scan.first is not None:
        raise scan.first
    return kept


def _motions(items: list[Item]) -> list[tuple[str, int, tuple[float, ...]]]:
    """Every motion of ``items`` in order: (kind, line, end); a run's moves as 'feed', a
    dwell's end is its time (s)."""
    out: list[tuple[str, int, tuple[float, ...]]] = []
    for item in items:
        if isinstance(item, Run):
            offset = np.asarray(item.offset_mm)
            for point, line in zip(item.points_mm[1:], item.lines[1:], strict=True):
                out.append(("feed", int(line), tuple(np.round(point + offset, 9).tolist())))
            continue
        moves: tuple[Move | None, ...] = item.path if item.path is not None else (item.move,)
        if item.dwell_s:
            out.append(("dwell", item.line, (item.dwell_s,)))
        for move in moves:
            if move is None:
                continue
            end = (move.dwell_s,) if move.kind == "dwell" else tuple(
                round(v, 9) for v in move.end_mm)
            out.append((move.kind, item.line, end))
    return out


def _table(text: str, **options: object) -> tuple[np.ndarray, list[str]]:
    """The CSV table of ``text``: its rows (R, 9) and each row's event text."""
    written = convert_text(text, kind="gcode", to="csv", tool_lengths=TOOLS,
                           **options)  # type: ignore[arg-type]
    lines = written.splitlines()[1:]
    rows = np.array([[float(v) for v in line.split(",")[:9]] for line in lines])
    events = [line.split(",", 9)[9].strip('"') if line.count(",") >= 9 else "" for line in lines]
    return rows, events


# ------------------------------------------------------------------ canned cycles
TWO_HOLES = """G21 G90 G17
G0 X0 Y0 Z10
G98 G81 X10 Y5 Z-2 R2 F100
G99 X20
X30
G80
M2
"""


def test_g81_at_holes_with_g98_then_g99_makes_these_moves() -> None:
    """G98: the tool rises back to the initial level (Z10); G99: to R (Z2); the first
    hole's approach comes down from the level the tool is at."""
    assert _motions(_items(TWO_HOLES)) == [
        ("rapid", 2, (0.0, 0.0, 10.0)),
        ("rapid", 3, (10.0, 5.0, 10.0)), ("rapid", 3, (10.0, 5.0, 2.0)),
        ("line", 3, (10.0, 5.0, -2.0)), ("rapid", 3, (10.0, 5.0, 10.0)),
        ("rapid", 4, (20.0, 5.0, 10.0)), ("rapid", 4, (20.0, 5.0, 2.0)),
        ("line", 4, (20.0, 5.0, -2.0)), ("rapid", 4, (20.0, 5.0, 2.0)),
        ("rapid", 5, (30.0, 5.0, 2.0)),
        ("line", 5, (30.0, 5.0, -2.0)), ("rapid", 5, (30.0, 5.0, 2.0)),
    ]


def test_pecks_dwells_and_boring_cycles() -> None:
    """G83 rapids out to R after each peck and back to 0.254 mm short of the last depth
    (LinuxCNC 2.9's 0.010 in); G73 backs off 0.254 mm; G82 and G89 dwell P seconds; G85
    and G89 feed out.  The initial level (Z1, latched by the first cycle) is below R, so
    every cycle block first rises straight to R where the tool is (a zero move once it is
    there)."""
    text = "\n".join(["G21 G90 G17", "G0 X0 Y0 Z1", "F60",
                      "G99 G83 X1 Y1 Z-7 R2 Q3",     # pecks to -1, -4, then -7
                      "G73 X2 Y1 Z-4 R2 Q2.5",       # pecks to -0.5, -3, then -4
                      "G82 X3 Y1 Z-1 R2 P0.25",
                      "G85 X4 Y1 Z-1 R2",
                      "G98 G89 X5 Y1 Z-1 R3 P0.5",   # G98: clear at max(1, R3)
                      "G80", "M2", ""])
    up = 0.254
    assert _motions(_items(text)) == [
        ("rapid", 2, (0.0, 0.0, 1.0)),
        ("rapid", 4, (0.0, 0.0, 2.0)), ("rapid", 4, (1.0, 1.0, 2.0)),
        ("line", 4, (1.0, 1.0, -1.0)), ("rapid", 4, (1.0, 1.0, 2.0)),
        ("rapid", 4, (1.0, 1.0, -1.0 + up)),
        ("line", 4, (1.0, 1.0, -4.0)), ("rapid", 4, (1.0, 1.0, 2.0)),
        ("rapid", 4, (1.0, 1.0, -4.0 + up)),
        ("line", 4, (1.0, 1.0, -7.0)), ("rapid", 4, (1.0, 1.0, 2.0)),
        ("rapid", 5, (1.0, 1.0, 2.0)), ("rapid", 5, (2.0, 1.0, 2.0)),
        ("line", 5, (2.0, 1.0, -0.5)), ("rapid", 5, (2.0, 1.0, -0.5 + up)),
        ("line", 5, (2.0, 1.0, -3.0)), ("rapid", 5, (2.0, 1.0, -3.0 + up)),
        ("line", 5, (2.0, 1.0, -4.0)), ("rapid", 5, (2.0, 1.0, 2.0)),
        ("rapid", 6, (2.0, 1.0, 2.0)), ("rapid", 6, (3.0, 1.0, 2.0)),
        ("line", 6, (3.0, 1.0, -1.0)), ("dwell", 6, (0.25,)), ("rapid", 6, (3.0, 1.0, 2.0)),
        ("rapid", 7, (3.0, 1.0, 2.0)), ("rapid", 7, (4.0, 1.0, 2.0)),
        ("line", 7, (4.0, 1.0, -1.0)), ("line", 7, (4.0, 1.0, 2.0)),
        ("rapid", 7, (4.0, 1.0, 2.0)),
        ("rapid", 8, (4.0, 1.0, 3.0)), ("rapid", 8, (5.0, 1.0, 3.0)),
        ("line", 8, (5.0, 1.0, -1.0)), ("dwell", 8, (0.5,)), ("line", 8, (5.0, 1.0, 3.0)),
    ]


def test_a_g20_peck_cycle_backs_off_a_hundredth_of_an_inch() -> None:
    """In a G20 program the pecks are counted in inches and G73 backs off 0.010 in
    (0.254 mm): the motions come out in mm."""
    text = "G20 G90 G17\nG0 X0 Y0 Z0.5\nG99 G73 X1 Y0 Z-0.25 R0.1 Q0.1 F10\nG80\nM2\n"
    inch = 25.4
    motions = _motions(_items(text))
    assert [kind for kind, _, _ in motions] == ["rapid", "rapid", "rapid", *(
        ["line", "rapid"] * 4)]
    depths = [end[2] / inch for kind, line, end in motions if line == 3]
    assert depths == pytest.approx([0.5, 0.1, 0.0, 0.01, -0.1, -0.09, -0.2, -0.19, -0.25,
                                    0.1])


def test_a_tapping_cycle_a_probe_and_rigid_tapping_are_refused_at_their_line() -> None:
    """What a stream of positions cannot follow stays refused, at its line, saying why."""
    cases = {
        "G0 Z5\nS500 M3\nG98 G84 X1 Y1 Z-2 R1 F100\nG80\nM2\n":
            (3, "the spindle reverses at the bottom (tapping)"),
        "G0 Z5\nG38.2 Z-10 F50\nM2\n": (2, "a probe move (G38.2)"),
        "G0 Z5\nS500 M3\nG33.1 Z-2 K1\nM2\n": (3, "G33.1"),
        "G0 Z5\nG18\nG98 G81 X1 Z-2 R1 F100\nM2\n": (3, "in the G18 plane"),
        "G0 Z5\nG81 X1 Y1 Z-2 R1 F100\nM2\n": (2, "before G98 or G99"),
    }
    for text, (line, why) in cases.items():
        with pytest.raises(InputError) as caught:
            _table("G21 G90 G17\n" + text)
        assert caught.value.line == line + 1, (text, str(caught.value))
        assert why in str(caught.value), (text, str(caught.value))


# ------------------------------------------------------------------ O-word blocks
SUB_IN_A_LOOP = """G21 G90 G17
G0 X0 Y0 Z1
o<hole> sub
  G0 X#1 Y0
  G1 Z-1 F100
  M8
  G0 Z1
o<hole> endsub
#<i> = 1
o10 while [#<i> LE 2]
  o<hole> call [#<i> * 10]
  #<i> = [#<i> + 1]
o10 endwhile
M2
"""


def test_the_moves_of_a_sub_called_from_a_loop_each_time_they_run() -> None:
    """Each call runs the sub's lines again: their moves come out each time, in order,
    with the sub's own line numbers; a line that acts (M8) is an event each time, an
    O-word line or an assignment none."""
    moves = [(kind, line, end) for kind, line, end in _motions(_items(SUB_IN_A_LOOP))]
    assert moves == [
        ("rapid", 2, (0.0, 0.0, 1.0)),
        ("rapid", 4, (10.0, 0.0, 1.0)), ("feed", 5, (10.0, 0.0, -1.0)),
        ("rapid", 7, (10.0, 0.0, 1.0)),
        ("rapid", 4, (20.0, 0.0, 1.0)), ("feed", 5, (20.0, 0.0, -1.0)),
        ("rapid", 7, (20.0, 0.0, 1.0)),
    ]
    rows, events = _table(SUB_IN_A_LOOP)
    written = [event for event in events if event]
    assert [e for event in written for e in event.split(" | ")].count("M8") == 2
    assert not any("o10" in event or "#<i>" in event or "o<hole>" in event
                   for event in written)
    assert rows[:, 1].max() == pytest.approx(20.0)


PLUNGE_THEN_FEED = """G21 G90 G17
G0 X0 Y0 Z1
G1 Z-0.05 F100
F300
G1 X1
G1 X1 Y1
G0 Z1
M2
"""


def test_a_line_that_only_sets_the_feed_is_no_stop() -> None:
    """The plunge goes on into the cut moving through ``F300`` (its corner rounded): the
    event sits on the last row of the plunge's line before the cut's rows, in order; no
    row is faster than its line's feed, and the rows keep the limits."""
    limits = dict(tolerance_mm=0.01, period_s=0.001, max_velocity_mm_s=100.0,
                  max_accel_mm_s2=1000.0)
    rows, events = _table(PLUNGE_THEN_FEED, **limits)
    stopped, _ = _table(PLUNGE_THEN_FEED.replace("F300", "M8"), **limits)
    assert len(rows) < len(stopped) - 3
    at = [k for k, event in enumerate(events) if event == "F300"]
    assert len(at) == 1
    row = at[0]
    assert rows[row, 8] == 3 and rows[row + 1, 8] == 5  # the plunge's line, then the cut's
    steps = np.linalg.norm(np.diff(rows[:, 1:4], axis=0), axis=1) / 0.001
    assert steps[row - 1] > 0.5 and steps[row] > 0.5  # moving through it (mm/s)
    feed = {3: 100.0, 5: 300.0, 6: 300.0}
    for k, step in enumerate(steps):
        line = int(rows[k + 1, 8])
        if line in feed:
            assert step * 60.0 <= feed[line] + 0.1, (k, line, step)
    assert limit_ratios(rows[:, 1:4], 0.001, axis_limits(100.0, 1000.0, axes=3)).within
    assert abs(rows[row, 3] + 0.05) < 0.01 and abs(rows[row, 1]) < 0.01  # at the corner


def test_g_code_output_of_blocks_and_cycles_is_written_back_as_it_was() -> None:
    """A G-code output writes O-word blocks and canned cycles back exactly as they are."""
    out = convert_text(SUB_IN_A_LOOP + TWO_HOLES.replace("M2\n", ""), kind="gcode")
    for line in (SUB_IN_A_LOOP + TWO_HOLES).splitlines()[:-1]:
        if line.strip() and not line.startswith("M2"):
            assert line in out


# ------------------------------------------------------------------ NURBS
def _basis(i: int, k: int, u: float, knots: list[float]) -> float:
    """Cox-de Boor: the i-th B-spline basis function of order k at u (the last span closed
    at its end)."""
    if k == 1:
        last = knots[i + 1] == knots[-1] and knots[i] < knots[i + 1]
        return 1.0 if knots[i] <= u < knots[i + 1] or (last and u == knots[-1]) else 0.0
    out = 0.0
    if knots[i + k - 1] > knots[i]:
        out += (u - knots[i]) / (knots[i + k - 1] - knots[i]) * _basis(i, k - 1, u, knots)
    if knots[i + k] > knots[i + 1]:
        out += (knots[i + k] - u) / (knots[i + k] - knots[i + 1]) * _basis(i + 1, k - 1, u,
                                                                           knots)
    return out


def _nurbs(points: list[tuple[float, float, float]], order: int, count: int) -> np.ndarray:
    """(count, 2) the rational curve of ``points`` (x, y, weight), clamped uniform knots."""
    n = len(points) - 1
    top = n - order + 2
    knots = [0.0] * order + [float(v) for v in range(1, top)] + [float(top)] * order
    out = []
    for u in np.linspace(0.0, top, count):
        basis = np.array([_basis(i, order, float(u), knots) * w
                          for i, (_, _, w) in enumerate(points)])
        xy = np.array([(x, y) for x, y, _ in points])
        out.append(basis @ xy / basis.sum())
    return np.array(out)


#: How far the biarcs of :data:`NURBS_POINTS` stray from their curve (4.33 um measured).
NURBS_ARCS_MM = 0.005
NURBS_POINTS = [(100.0, 0.0, 1.0), (100.0, 10.0, 1.0), (110.0, 10.0, 1.0), (110.0, 0.0, 2.0),
                (120.0, 0.0, 1.0)]  # samples/ocode_parts.ngc's G5.2 block, order 3


def _steps_polyline(steps: tuple, start: tuple[float, float]) -> np.ndarray:
    """The arcs and lines of ``steps`` sampled finely, (K, 2)."""
    here = np.array(start)
    out = [here[None, :]]
    for step in steps:
        end = np.array(step.end_mm[:2])
        if step.kind == "arc":
            centre = np.array(step.centre_mm[:2])
            a0 = math.atan2(*(here - centre)[::-1])
            a1 = math.atan2(*(end - centre)[::-1])
            sweep = -((a0 - a1) % (2 * math.pi)) if step.clockwise else (a1 - a0) % (2 * math.pi)
            t = np.linspace(0.0, 1.0, 50)[:, None]
            radius = float(np.linalg.norm(here - centre))
            out.append(centre + radius * np.hstack([np.cos(a0 + sweep * t),
                                                    np.sin(a0 + sweep * t)]))
        else:
            out.append(here + np.linspace(0.0, 1.0, 50)[:, None] * (end - here))
        here = end
    return np.vstack(out)


def test_the_arcs_of_a_nurbs_curve_are_tangent_biarcs_on_the_curve() -> None:
    """4 (n + 1) biarcs (two pieces each), ending where the curve does, each piece leaving
    where the last ended, and the arcs within :data:`NURBS_ARCS_MM` of the rational curve
    both ways (how far LinuxCNC's own arcs stray from the curve they approximate)."""
    steps, why = nurbs_steps(NURBS_POINTS, 3, -0.2)
    assert why == "" and steps is not None
    assert len(steps) == 2 * 4 * len(NURBS_POINTS)
    assert steps[-1].end_mm == pytest.approx((120.0, 0.0, -0.2))
    assert all(step.end_mm[2] == -0.2 for step in steps)
    curve = _nurbs(NURBS_POINTS, 3, 1001)
    arcs = _steps_polyline(steps, (100.0, 0.0))
    ends = np.array([step.end_mm[:2] for step in steps[1::2]])
    assert cKDTree(curve).query(ends)[0].max() < 1e-3  # each biarc ends on the curve
    flat = np.column_stack([curve, np.zeros(len(curve))])
    arcs = np.column_stack([arcs, np.zeros(len(arcs))])
    assert _distance(arcs, flat).max() < NURBS_ARCS_MM
    assert _distance(flat, arcs).max() < NURBS_ARCS_MM
    here = np.array([100.0, 0.0])
    for step in steps:  # an arc's start and end are as far from its centre
        end = np.array(step.end_mm[:2])
        if step.kind == "arc":
            assert step.centre_mm is not None
            centre = np.array(step.centre_mm[:2])
            assert np.linalg.norm(here - centre) == pytest.approx(
                np.linalg.norm(end - centre), rel=1e-9)
        here = end


# ------------------------------------------------------------------ LinuxCNC's rs274
BAND_MM, PERIOD_S = 0.01, 0.001
_LIMITS = (100.0, 1000.0)  # every axis's velocity (mm/s) and acceleration (mm/s^2)
_CANON_LINE = re.compile(r"^\s*\d+\s+N\S*\s+([A-Z_0-9]+)\((.*)\)\s*$")
_AXES = {"CANON_PLANE_XY": (0, 1, 2), "CANON_PLANE_XZ": (2, 0, 1),
         "CANON_PLANE_YZ": (1, 2, 0)}


@dataclass
class Motion:
    """One canon motion in machine coordinates (mm): its path sampled from where it starts
    to where it ends, (K, 3); a dwell's time (s, its path the point where it stands)."""

    name: str
    path: np.ndarray
    seconds: float = 0.0


def _numbers(text: str) -> list[float]:
    return [float(v) for v in re.findall(r"-?\d+\.?\d*(?:e-?\d+)?", text)]


def canon_motions(text: str, nurbs: np.ndarray | None = None) -> list[Motion]:
    """The motions rs274 printed, in mm, offsets (G5x, G92, tool length) added; a NURBS_FEED
    (rs274 prints no more of it) is ``nurbs``, (K, 2) the curve in program coordinates."""
    g5x, g92, tool = np.zeros(3), np.zeros(3), np.zeros(3)
    here = np.zeros(3)  # machine coordinates, mm
    axes = _AXES["CANON_PLANE_XY"]
    scale = 1.0  # mm per program unit
    out: list[Motion] = []
    for raw in text.splitlines():
        match = _CANON_LINE.match(raw)
        if match is None:
            continue
        name, args = match.groups()
        offset = g5x + g92 + tool
        if name == "USE_LENGTH_UNITS":
            scale = 25.4 if "INCHES" in args else 1.0
        elif name == "SET_G5X_OFFSET":
            g5x = np.array(_numbers(args)[1:4]) * scale
        elif name == "SET_G92_OFFSET":
            g92 = np.array(_numbers(args)[:3]) * scale
        elif name == "USE_TOOL_LENGTH_OFFSET":
            tool = np.array(_numbers(args)[:3]) * scale
        elif name == "SELECT_PLANE":
            axes = _AXES[args.strip()]
        elif name == "DWELL":
            out.append(Motion(name, here[None, :].copy(), _numbers(args)[0]))
        elif name in ("STRAIGHT_TRAVERSE", "STRAIGHT_FEED"):
            end = np.array(_numbers(args)[:3]) * scale + offset
            out.append(Motion(name, np.vstack([here, end])))
            here = end
        elif name == "ARC_FEED":
            path = arc_points((here - offset) / scale, _numbers(args), axes,
                              0.01 / scale) * scale + offset
            out.append(Motion(name, path))
            here = path[-1]
        elif name == "NURBS_FEED":
            assert nurbs is not None, "a NURBS curve the test was not told of"
            path = np.column_stack([nurbs, np.full(len(nurbs), here[2] - offset[2])]) + offset
            out.append(Motion(name, path))
            here = path[-1]
    return out


def _distance(points: np.ndarray, polyline: np.ndarray) -> np.ndarray:
    """(N,) each point's distance from the polyline (M, 3)."""
    if len(polyline) == 1:
        return np.linalg.norm(points - polyline[0], axis=1)
    a, b = polyline[None, :-1], polyline[None, 1:]
    ab = b - a
    length2 = np.maximum((ab * ab).sum(-1), 1e-30)
    out = [np.zeros(0)]
    for lo in range(0, len(points), 256):
        p = points[lo:lo + 256, None]
        t = np.clip(((p - a) * ab).sum(-1) / length2, 0.0, 1.0)
        out.append(np.linalg.norm(p - (a + t[..., None] * ab), axis=-1).min(axis=1))
    return np.concatenate(out)


def _reach(rows: np.ndarray, start: int, point: np.ndarray, allowed: float) -> int | None:
    """Where the rows from ``start`` on first come to ``point``: of the first stretch of
    rows whose steps (to the next row) pass within ``allowed`` of it, the nearest row."""
    for lo in range(start, len(rows), 4096):
        chunk = rows[lo:lo + 4097]
        if len(chunk) == 1:
            near = np.linalg.norm(chunk - point, axis=1)
        else:
            a, ab = chunk[:-1], np.diff(chunk, axis=0)
            t = np.clip(((point - a) * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-30),
                        0.0, 1.0)
            near = np.linalg.norm(a + t[:, None] * ab - point, axis=1)
        hits = np.flatnonzero(near <= allowed)
        if len(hits):
            first = int(hits[0])
            out = np.flatnonzero(near[first:] > allowed)
            last = first + (int(out[0]) if len(out) else len(near) - first)
            stretch = np.linalg.norm(chunk[first:last + 1] - point, axis=1)
            return lo + first + int(np.argmin(stretch))
    return None


@dataclass
class Agreement:
    """How a table follows rs274's motions: the worst distance (mm) of a row from the
    motions it runs between (a NURBS curve's: ``nurbs_mm``), how many motions and dwells."""

    worst_mm: float = 0.0
    nurbs_mm: float = 0.0
    motions: int = 0
    dwells: int = 0


def follow(rows: np.ndarray, motions: list[Motion], allowed: float,
           nurbs_allowed: float | None = None) -> Agreement:
    """Check that the rows (R, 3) reach each motion's end in order, the rows on the way
    within ``allowed`` of it and the motions either side (a corner is rounded inside the
    band; a NURBS curve: ``nurbs_allowed`` of the curve), and stand still through each
    dwell."""
    agreement = Agreement()
    index, previous = 0, rows[:1]
    for number, motion in enumerate(motions):
        if motion.name == "DWELL":
            still = np.all(rows[index:] == rows[index], axis=1)
            run = len(still) if still.all() else int(np.argmin(still))
            assert np.linalg.norm(rows[index] - motion.path[0]) <= allowed
            assert (run - 1) * PERIOD_S >= motion.seconds - 1e-9, (number, run)
            agreement.dwells += 1
            continue
        limit = nurbs_allowed if motion.name == "NURBS_FEED" and nurbs_allowed else allowed
        reached = _reach(rows, index, motion.path[-1], limit)
        assert reached is not None, (number, motion.name, motion.path[-1], rows[index])
        way = rows[index:reached + 1]
        after = [m.path for m in motions[number + 1:number + 2] if m.name != "DWELL"]
        near = _distance(way, np.vstack([previous, motion.path, *after]))
        assert near.max() <= limit, (number, motion.name, float(near.max()))
        if motion.name == "NURBS_FEED":
            agreement.nurbs_mm = max(agreement.nurbs_mm, float(near.max()))
        else:
            agreement.worst_mm = max(agreement.worst_mm, float(near.max()))
        agreement.motions += 1
        index, previous = reached, motion.path
    assert index >= len(rows) - 2 or np.all(rows[index:] == rows[-1])
    return agreement


def _sample_table(sample: Path) -> np.ndarray:
    """The rows (x, y, z) of the program's table: 10 um band, 1 ms, within the limits."""
    rows, _ = _table(sample.read_text(encoding="latin-1"), tolerance_mm=BAND_MM,
                     period_s=PERIOD_S, max_velocity_mm_s=_LIMITS[0],
                     max_accel_mm_s2=_LIMITS[1])
    xyz = rows[:, 1:4]
    limits = axis_limits(*_LIMITS, axes=3)
    assert limit_ratios(xyz, PERIOD_S, limits).within
    return xyz


@needs_rs274
@pytest.mark.parametrize("sample", ["drill_cycles.ngc", "ocode_parts.ngc"])
def test_a_table_follows_every_motion_rs274_makes(sample: str, tmp_path: Path) -> None:
    path = SAMPLES / sample
    nurbs = _nurbs(NURBS_POINTS, 3, 1001) if sample == "ocode_parts.ngc" else None
    motions = canon_motions(run_rs274(path, tmp_path / "home"), nurbs)
    rows = _sample_table(path)
    printed = math.sqrt(3) * 0.5e-4  # rs274 prints 4 decimals
    allowed = BAND_MM + printed + 1e-6
    # LinuxCNC's task makes arcs of a NURBS curve up to 4.3 um off it (rs274 prints none of
    # them: the rows are held to the curve, the arcs' distance from it allowed)
    agreement = follow(rows, motions, allowed, nurbs_allowed=allowed + NURBS_ARCS_MM)
    assert agreement.motions == sum(m.name != "DWELL" for m in motions)
    assert agreement.dwells == sum(m.name == "DWELL" for m in motions)
    print(f"{sample}: {agreement.motions} motions, {agreement.dwells} dwells, worst "
          f"{agreement.worst_mm * 1000:.2f} um, {agreement.nurbs_mm * 1000:.2f} um from the "
          "NURBS curve")


#: O-word flow rs274ngc runs (a sub that returns from inside an if, do-while, while with
#: continue and break, a dwell in a sub) around canned cycles in inches (pecks counted in
#: inches, G82's P kept from block to block, G91 repeats, G98 and G99).
INCH_FLOW = """(inch program: O-word flow and cycles in inches)
G20 G90 G17 G94
G0 Z0.5
o<peck> sub
  G98 G83 X#1 Y#2 Z-0.3 R0.1 Q0.08 F8
  G80
  o<peck> if [#1 GT 1.5]
    o<peck> return
  o<peck> endif
  G0 X[#1 + 0.1]
  G4 P0.05
o<peck> endsub
#<n> = 0
o10 do
  o<peck> call [#<n>] [0.5]
  #<n> = [#<n> + 1]
o10 while [#<n> LT 3]
#<k> = 0
o20 while [#<k> LT 4]
  #<k> = [#<k> + 1]
  #<n> = [#<n> - 1]
  o21 if [#<n> EQ 1]
    o20 continue
  o21 elseif [#<n> LT 0]
    o20 break
  o21 endif
  G99 G73 X[#<n> * 0.4] Y1.2 Z-0.2 R0.05 Q0.07 F10
  G82 X[#<n> * 0.4 + 0.2] Z-0.1 R0.05 P0.1
  X[#<n> * 0.4 + 0.3]
  G80
o20 endwhile
G0 Z0.5
G0 X0 Y0
G91 G99 G81 X0.3 Y0.1 Z-0.15 R-0.4 L3 F12
G90 G80
G0 Z0.5
G98 G89 X0.2 Y0.2 Z-0.1 R0.05 P0.2 F6
G80
M2
"""


@needs_rs274
def test_a_table_follows_o_word_flow_and_inch_cycles_as_rs274_runs_them(
        tmp_path: Path) -> None:
    program = tmp_path / "flow.ngc"
    program.write_text(INCH_FLOW)
    motions = canon_motions(run_rs274(program, tmp_path / "home"))
    agreement = follow(_sample_table(program), motions, BAND_MM + 0.5e-4 * 25.4 * 2 + 1e-6)
    assert agreement.motions == sum(m.name != "DWELL" for m in motions) > 90
    assert agreement.dwells == sum(m.name == "DWELL" for m in motions) == 7
    print(f"flow.ngc: {agreement.motions} motions, {agreement.dwells} dwells, worst "
          f"{agreement.worst_mm * 1000:.2f} um")
