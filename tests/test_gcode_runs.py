"""From interpreter events to windows: the reader's runs (modal changes, verbatim lines,
unknown positions) and the prepare stage (corners, arcs, spacing, windows of long runs)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from subtraj.core.errors import InputError
from subtraj.core.job import make_job
from subtraj.core.prepare import Preparer, Window
from subtraj.core.prepare import windows as windows_module
from subtraj.core.prepare.corners import corner_mask
from subtraj.core.toolpath import Verbatim as Block
from subtraj.gcode import reader
from subtraj.gcode.events import BatchedEvent, Feed, Modal, Passthrough
from subtraj.gcode.interpreter import interpret

from curves import PieceCollector

MM = Modal(feed_mm_min=600.0)


def prepared(events: list[BatchedEvent], **job: object) -> list[Window | Block]:
    """The reader's items for ``events``, through the prepare stage."""
    preparer = Preparer(make_job("gcode", **job))  # type: ignore[arg-type]
    return [w for w in preparer.windows(reader.runs_of(events, name="t.ngc"))
            if isinstance(w, Window | Block)]


def items(text: str, **job: object) -> list[Window | Block]:
    lines = text.strip("\n").splitlines()
    return prepared(list(interpret(lines, name="t.ngc")), tolerance_mm=0.008, **job)


def runs(result: list) -> list[Window]:
    return [r for r in result if isinstance(r, Window)]


def feed(line: int, a: tuple, b: tuple, modal: Modal = MM) -> Feed:
    return Feed(line=line, text=f"G1 X{b[0]}", kind="line", start_mm=np.array(a, float),
                end_mm=np.array(b, float), modal=modal)


def test_hand_made_events_corner_is_pinned() -> None:
    events = [
        Passthrough(line=1, text="G0 X0 Y0 Z0", position_mm=np.zeros(3), modal=MM, motion=True),
        feed(2, (0, 0, 0), (10, 0, 0)),
        feed(3, (10, 0, 0), (10, 10, 0)),
    ]
    out = prepared(events)
    assert isinstance(out[0], Block) and out[0].text == "G0 X0 Y0 Z0"
    a, b = out[1], out[2]
    assert isinstance(a, Window) and isinstance(b, Window)
    assert np.array_equal(a.points_mm[-1], [10, 0, 0])
    assert np.array_equal(b.points_mm[0], [10, 0, 0])
    assert a.lines.tolist() == [2, 2] and b.lines.tolist() == [2, 3]


def test_corner_angle_decides() -> None:
    program = "G21 G90\nG0 X0 Y0 Z0\nG1 X10 F600\nG1 X20 Y5\nG1 X30 Y5\n"
    # the joins turn by 26.6 degrees each
    assert len(runs(items(program))) == 1
    assert len(runs(items(program, corner_angle_deg=20.0))) == 3
    assert len(runs(items(program, corner_angle_deg=180.0))) == 1


def test_smooth_polyline_is_one_run() -> None:
    lines = ["G21 G90", "G0 X10 Y0 Z0", "G1 F1000"]
    for k in range(1, 361):
        a = math.radians(k)
        lines.append(f"X{10 * math.cos(a):.4f} Y{10 * math.sin(a):.4f}")
    result = runs(items("\n".join(lines)))
    assert len(result) == 1
    assert len(result[0].points_mm) == 361
    assert result[0].reference_error_mm == 0.0


@pytest.mark.parametrize(
    "between",
    ["M8", "F700", "G91 G1 X0 Y0\nG90", "G18", "(comment)", "G4 P1", "G0 X20"],
    ids=["m-code", "feed", "distance", "plane", "comment", "dwell", "rapid"],
)
def test_runs_break_at_non_motion_and_modal_changes(between: str) -> None:
    program = f"G21 G90 G17\nG0 X0 Y0 Z0\nG1 X10 Y1 F600\nX20 Y2\n{between}\nG1 X30 Y3\nX40 Y4\n"
    result = items(program)
    assert len(runs(result)) == 2
    verbatim = [r.text for r in result if isinstance(r, Block)]
    for text in between.splitlines():
        if not text.startswith(("F", "G91 G1")):
            assert text in verbatim


def test_arcs_are_sampled_within_their_error() -> None:
    result = runs(items("G21 G90\nG0 X10 Y0 Z0\nG3 X-10 Y0 I-10 J0 F600\n"))
    (arc,) = result
    pts = arc.points_mm
    assert 0 < arc.reference_error_mm <= 0.001  # 1/8 of the tolerance
    assert np.allclose(np.hypot(pts[:, 0], pts[:, 1]), 10.0, atol=1e-12)
    assert np.array_equal(pts[-1], [-10, 0, 0])
    assert (pts[:, 1] >= -1e-12).all()  # counter-clockwise over the top


def test_helical_full_circle() -> None:
    (arc,) = runs(items("G21 G90\nG0 X5 Y0 Z0\nG2 X5 Y0 Z-1 I-5 J0 F600\n"))
    pts = arc.points_mm
    assert np.allclose(np.hypot(pts[:, 0], pts[:, 1]), 5.0)
    assert np.all(np.diff(pts[:, 2]) < 0)
    assert np.array_equal(pts[-1], [5, 0, -1])


def test_long_segment_gets_points() -> None:
    program = "G21 G90\nG0 X0 Y0 Z0\nG1 X0.1 Y0.01 F600\nX0.2 Y0.03\nX20 Y0.5\nX20.1 Y0.52\n"
    (run,) = runs(items(program))
    assert len(run.points_mm) > 5
    assert run.lines.tolist().count(5) > 1


def test_unknown_position_passes_the_move_through() -> None:
    # at program start the position is unknown: the first feed cannot be smoothed
    result = items("G21 G90\nG1 X10 F600\nG1 Y5 Z0\nG1 X20\n")
    kinds = [type(r).__name__ for r in result]
    assert kinds == ["Verbatim", "Verbatim", "Verbatim", "Window"]


def test_feed_without_f_is_an_error() -> None:
    events = [feed(7, (0, 0, 0), (1, 0, 0), Modal(feed_mm_min=None))]
    with pytest.raises(InputError, match="no feed rate") as err:
        list(reader.runs_of(events, name="p.nc"))
    assert str(err.value).startswith("p.nc:7:1:")


def test_corner_mask_ignores_points_inside_arcs() -> None:
    pts = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    assert corner_mask(pts, np.array([0, 1, 1, 0]), 30.0).tolist() == [1, 2]
    assert corner_mask(pts, np.array([0, 0, 1, 0]), 30.0).tolist() == [2]


def test_long_chains_come_in_parts_and_are_fitted_in_windows(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from subtraj.core.pipeline import convert

    monkeypatch.setattr(reader, "PART_MOVES", 700)
    monkeypatch.setattr(windows_module, "WINDOW_POINTS", 300)
    lines = ["G21 G90", "G0 X0 Y0 Z0", "G1 F3000"]
    for k in range(1, 2001):
        t = k * 0.05
        lines.append(f"X{t:.4f} Y{math.sin(t):.4f}")
    lines.append("G1 X100.05 Y0")  # a corner at the end
    parts = [i for i in reader.runs_of(interpret(lines, name="t.ngc"))
             if not isinstance(i, Block)]
    assert len(parts) == 3 and [p.continues for p in parts] == [True, True, False]
    result = runs(items("\n".join(lines)))
    assert len(result) >= 6
    assert [w.starts_run for w in result].count(True) == 1
    owned = [ln for w in result for ln in w.lines[w.own[0] : w.own[1] + 1]]
    assert sorted(set(owned)) == list(range(4, 2005))  # every move, once or at joints
    sink = PieceCollector()
    convert(reader.runs_of(interpret(lines, name="t.ngc")), make_job("gcode", tolerance_mm=0.002),
            sink)
    pieces = sink.pieces
    for left, right in zip(pieces[:-1], pieces[1:], strict=True):
        assert np.array_equal(left.points_mm[-1], right.points_mm[0])
    assert np.allclose(pieces[0].points_mm[0], [0, 0, 0])
    assert np.allclose(pieces[-1].points_mm[-1], [100.05, 0, 0])
    assert sink.runs == 1


@settings(max_examples=30, deadline=None)
@given(
    st.lists(st.tuples(st.floats(-170, 170), st.floats(0.01, 5.0)), min_size=1, max_size=40),
    st.floats(5.0, 120.0),
)
def test_runs_cover_every_move_and_pin_every_corner(
    turns: list[tuple[float, float]], corner: float
) -> None:
    heading, position = 0.0, np.zeros(3)
    events, ends = [], [position]
    for line, (turn, length) in enumerate(turns, start=1):
        heading += math.radians(turn)
        end = np.round(position + length * np.array([math.cos(heading), math.sin(heading), 0]), 6)
        if np.array_equal(end, position):
            continue
        events.append(feed(line, tuple(position), tuple(end)))
        position = end
        ends.append(end)
    result = runs(prepared(events, corner_angle_deg=corner))
    # consecutive windows join exactly, and together they pass through every programmed point
    for a, b in zip(result[:-1], result[1:], strict=True):
        assert np.array_equal(a.points_mm[a.own[1]], b.points_mm[b.own[0]])
    pts = np.vstack([r.points_mm for r in result]) if result else np.zeros((0, 3))
    for end in ends[1:] if result else []:
        assert (np.abs(pts - end).max(axis=1) == 0).any()
    # a join turning more than the corner angle ends a window there
    boundaries = {tuple(r.points_mm[r.own[1]]) for r in result}
    for i in range(1, len(ends) - 1):
        d0, d1 = ends[i] - ends[i - 1], ends[i + 1] - ends[i]
        cos = d0 @ d1 / (np.linalg.norm(d0) * np.linalg.norm(d1))
        if cos < math.cos(math.radians(corner)) - 1e-9:
            assert tuple(ends[i]) in boundaries


@pytest.mark.parametrize(("line", "only"), [
    ("F300", True), ("N20 F300", True), ("f 300.0", True), ("#1=250\nF#1", True),
    ("F300 (slower)", False), ("F300 S100", False), ("G1 F300", False), ("F300 M8", False),
    ("S100", False), ("(F300)", False),
])
def test_a_line_that_only_sets_the_feed_is_told_apart(line: str, only: bool) -> None:
    """The reader marks a block that does nothing but set the feed (a stream of every
    motion goes on through it moving); a comment, another word or a code makes it a block
    like any other."""
    text = f"G21 G90\nG1 X1 F100\n{line}\nG1 X2\nM2\n"
    blocks = [item for item in items(text) if isinstance(item, Block)
              and item.line == 2 + line.count("\n") + 1]
    assert len(blocks) == 1
    assert blocks[0].feed_only is only
