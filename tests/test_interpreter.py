"""The modal interpreter: exact positions and arc centres, event kinds, refusals with line and
column, and agreement with LinuxCNC's own interpreter (``rs274``) where it is installed."""

from __future__ import annotations

import dataclasses
import io
import itertools
import math
import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from subtraj.core.errors import InputError
from subtraj.gcode.events import Event, Feed, Modal, Passthrough
from subtraj.gcode.interpreter import interpret, interpret_batched
from subtraj.gcode.scan import LineRules, scan_gcode

INCH = 25.4


def run(text: str) -> list[Feed | Passthrough]:
    return list(interpret(text.strip("\n").splitlines(), name="t.ngc"))


def pos(event: Feed | Passthrough) -> list[float]:
    return [round(float(v), 9) for v in event.position_mm]


def test_one_event_per_line_verbatim_text() -> None:
    text = "%\n(header)\n\nG21 G90\nG0 X0 Y0 Z0\nG1 X1 F100\nM30\n%\n"
    events = run(text)
    assert [e.line for e in events] == list(range(1, 9))
    assert [e.text for e in events] == text.strip("\n").splitlines()
    assert [type(e).__name__[0] for e in events] == list("PPPPPFPP")


def test_position_unknown_until_programmed() -> None:
    events = run("G21 G90\nG0 X1\nG0 Y2 Z3\nG1 X4 F100")
    assert np.isnan(events[0].position_mm).all()
    assert pos(events[1])[0] == 1.0 and np.isnan(events[1].position_mm[1:]).all()
    assert pos(events[2]) == [1.0, 2.0, 3.0]
    assert isinstance(events[3], Feed) and pos(events[3]) == [4.0, 2.0, 3.0]


def test_feed_move_from_unknown_start_is_verbatim_motion() -> None:
    events = run("G1 X1 Y2 F100\nG1 X2\nG1 Z-1\nG1 X3\nG91 G1 X1\nG0 Z5\nG1 Z1\nG28\nG90\nG1 X1")
    assert isinstance(events[0], Passthrough) and events[0].motion
    assert pos(events[0])[:2] == [1.0, 2.0] and math.isnan(events[0].position_mm[2])
    # Z unknown but not named: a feed move that leaves Z unknown (and untouched)
    assert isinstance(events[1], Feed) and np.isnan(events[1].start_mm[2])
    assert np.isnan(events[1].end_mm[2]) and pos(events[1])[:2] == [2.0, 2.0]
    assert isinstance(events[2], Passthrough) and pos(events[2]) == [2, 2, -1]  # names unknown Z
    assert isinstance(events[3], Feed)
    assert isinstance(events[6], Feed)  # incremental, Z known again after G0 Z5
    assert isinstance(events[9], Passthrough)  # after G28 X and Y are unknown: it names X


def test_modal_motion_feed_and_incremental_moves() -> None:
    events = run("G0 X0 Y0 Z0\nG1 X1 F200\nY1\nG91 X1 Y-0.5\nX0.25\nG90 X0")
    assert [pos(e) for e in events[1:]] == [
        [1, 0, 0], [1, 1, 0], [2, 0.5, 0], [2.25, 0.5, 0], [0, 0.5, 0]]
    assert all(e.modal.feed_mm_min == 200 for e in events[1:])
    assert events[4].modal.distance == "G91" and isinstance(events[4], Feed)
    assert isinstance(events[3], Feed) and events[3].modes == ("G91",)  # G91 on the line
    assert isinstance(events[2], Feed) and np.array_equal(events[2].start_mm, [1, 0, 0])


def test_inch_program_positions_in_mm_units_kept() -> None:
    events = run("G20 G90\nG0 X0 Y0 Z0\nG1 X1 Y.5 F10\nG91 X-.25\nG21 G90 G1 X1")
    assert pos(events[2]) == [INCH, 0.5 * INCH, 0]
    assert events[2].modal == Modal(units="G20", feed_mm_min=10 * INCH)
    assert pos(events[3]) == pytest.approx([0.75 * INCH, 0.5 * INCH, 0])
    assert pos(events[4]) == pytest.approx([1.0, 0.5 * INCH, 0])
    assert events[4].modal.units == "G21" and events[4].modal.feed_mm_min == 10 * INCH


def test_arcs_ijk_r_both_signs_full_circle_helix_turns() -> None:
    events = run(
        "G0 X0 Y0 Z0\nG1 X1 F100\n"
        "G2 X2 Y1 R1\n"          # 90 deg cw, centre (2, 0)
        "G3 X0 Y1 R-1.2\n"       # > 180 deg ccw
        "G2 X0 Y1 I1 J0\n"       # full circle around (1, 1)
        "G3 X0 Y1 Z-2 I1 J0 P3\n"  # helix, three turns
        "Y3 X-2 R2\n"            # modal G3 continued, R only
    )
    arc1, arc2, full, helix, modal = events[2:]
    assert all(isinstance(e, Feed) and e.kind == "arc" for e in events[2:])
    assert arc1.clockwise and pos(arc1) == [2, 1, 0]
    assert arc1.centre_mm is not None and list(arc1.centre_mm) == pytest.approx([2, 0, 0])
    assert not arc2.clockwise and arc2.centre_mm is not None
    # R < 0: centre on the far side, arc longer than a half circle
    assert list(arc2.centre_mm) == pytest.approx([1, 1 + math.sqrt(1.44 - 1), 0])
    assert np.array_equal(full.start_mm, full.end_mm) and full.turns == 1
    assert full.centre_mm is not None and list(full.centre_mm) == [1, 1, 0]
    assert helix.turns == 3 and pos(helix) == [0, 1, -2]
    assert helix.centre_mm is not None and helix.centre_mm[2] == 0  # start's Z
    assert not modal.clockwise and pos(modal) == [-2, 3, -2]
    assert modal.centre_mm is not None and list(modal.centre_mm) == pytest.approx([-2, 1, -2])


def test_arc_planes_absolute_ijk_and_inch() -> None:
    events = run(
        "G20 G0 X0 Y0 Z0\nG1 F5\n"
        "G18\nG2 X1 Z1 I0 K1\n"        # XZ plane: centre (0, _, 1)
        "G19\nG3 Y1 Z2 J0 K1\n"
        "G17 G90.1\nG2 X3 Y1 I2 J1\n"  # absolute centre
    )
    xz, yz, xy = events[3], events[5], events[7]
    assert xz.modal.plane == "G18" and xz.centre_mm is not None
    assert list(xz.centre_mm) == pytest.approx([0, 0, INCH])
    assert yz.centre_mm is not None and list(yz.centre_mm) == pytest.approx([INCH, 0, 2 * INCH])
    assert xy.modal.arc_distance == "G90.1" and xy.centre_mm is not None
    assert list(xy.centre_mm) == pytest.approx([2 * INCH, INCH, 2 * INCH])
    assert isinstance(events[6], Passthrough) and not events[6].motion
    events = run("G0 X1 Y1 Z0\nG1 F5\nG90.1\nG2 X3 Y1 I2 J1")
    assert events[3].modal.arc_distance == "G90.1"
    assert list(events[3].centre_mm) == [2, 1, 0]


def test_radius_check_matches_linuxcnc_tolerances() -> None:
    # mm: spiral tolerance 0.028 mm absolute, 0.1 % relative: 0.02 mm off passes, 0.03 fails
    run("G0 X0 Y0 Z0\nG1 F10\nG2 X10.02 Y0 I5 J0")
    with pytest.raises(InputError, match="Radius to end of arc differs") as err:
        run("G0 X0 Y0 Z0\nG1 F10\nG2 X10.03 Y0 I5 J0")
    assert (err.value.line, err.value.col) == (3, 1)
    assert ("start=(X0.0000,Y0.0000) center=(X5.0000,Y0.0000) end=(X10.0300,Y0.0000) "
            "r1=5.0000 r2=5.0300 abs_err=0.03 rel_err=0.5964%") in str(err.value)
    # a big arc: 0.04 mm off on r = 50 mm is under 0.1 %: passes; 0.06 mm is over
    run("G0 X0 Y0 Z0\nG1 F10\nG2 X100.04 Y0 I50 J0")
    with pytest.raises(InputError, match="rel_err"):
        run("G0 X0 Y0 Z0\nG1 F10\nG2 X100.06 Y0 I50 J0")
    # inch programs have an inch tolerance (0.0028 in), messages in inches
    run("G20 G0 X0 Y0 Z0\nG1 F10\nG2 X10.002 Y0 I5 J0")
    with pytest.raises(InputError, match=r"end=\(X10.0100,Y0.0000\)"):
        run("G20 G0 X0 Y0 Z0\nG1 F10\nG2 X10.01 Y0 I5 J0")
    with pytest.raises(InputError, match="Zero-radius arc"):
        run("G0 X0 Y0 Z0\nG1 F10\nG2 X1 Y1 I0.001 J0")
    with pytest.raises(InputError, match="too small to reach end point") as err:
        run("G0 X0 Y0 Z0\nG1 F10\nG2 X2 R0.9")
    assert err.value.col == 7  # the R word
    with pytest.raises(InputError, match="same as end point"):
        run("G0 X0 Y0 Z0\nG1 F10\nG2 X0 R1")


def test_g92_g28_g53_offsets_and_tool_changes() -> None:
    events = run(
        "G0 X5 Y5 Z5\nG92 X0 Y0\nG28 Z1\nG0 Z2\nG53 G0 X0\nG0 X1 Y1\nG54\nG0 X1 Y1 Z1\n"
        "G43 H1 Z10\nT2 M6\nG0 X0 Y0 Z0\nG92.1\nG0 X0 Y0 Z0\nG28\nG0 X1 Y2 Z3\nG49\n"
        "G0 Z3\nG43.1 Z0.5\n")
    assert pos(events[1]) == [0, 0, 5]
    assert pos(events[2])[:2] == [0, 0] and math.isnan(events[2].position_mm[2])
    assert events[2].motion
    assert pos(events[3]) == [0, 0, 2]
    assert math.isnan(events[4].position_mm[0]) and pos(events[4])[1:] == [0, 2]
    assert np.isnan(events[6].position_mm).all()
    assert pos(events[8]) == [1, 1, 10]  # G43: the tool length (Z) offset is unknown
    assert np.isnan(events[9].position_mm).all()
    assert np.isnan(events[11].position_mm).all()
    assert np.isnan(events[13].position_mm).all()
    assert pos(events[15])[:2] == [1, 2] and math.isnan(events[15].position_mm[2])
    assert pos(events[17])[:2] == [1, 2] and math.isnan(events[17].position_mm[2])


def test_canned_cycles_end_at_the_retract_level() -> None:
    events = run(
        "G0 X0 Y0 Z10\nG98 G81 X1 Y2 Z-3 R2 F100\nX5\nG99 G82 X6 Y7 Z-1 R1 P0.5\nG80\n"
        "G0 Z10\nG91 G98 G83 X1 Y2 Z-3 R-2 Q1 L3\nG90 G80\nG0 Z1\nG98 G81 X0 Y0 Z-1 R2\n")
    assert pos(events[1]) == [1, 2, 10]
    assert pos(events[2]) == [5, 2, 10]  # sticky R and Z
    assert pos(events[3]) == [6, 7, 1]
    assert all(isinstance(e, Passthrough) and e.motion for e in events[1:4])
    assert pos(events[6]) == [9, 13, 10]  # incremental, three repeats
    assert pos(events[9]) == [0, 0, 2]  # old Z below R: retract to R
    # G91 cycles measure R from the initial level, latched by the first cycle block
    events = run("G0 X0 Y0 Z0\nG91 G98 G81 X1 Y0 Z-0.1 R1 F10\nX1\nG83 X1 Z-0.1 R1 Q0.1\n"
                 "G90 G0 Z-1\nG98 G81 X0 Y0 Z-2 R-1.5\n")
    assert [pos(e) for e in events[1:4]] == [[1, 0, 1], [2, 0, 1], [3, 0, 1]]
    assert pos(events[5]) == [0, 0, -1]  # after G0 the level is latched again
    # no G98/G99 in the program: the controller's retract mode decides, Z is unknown
    events = run("G0 X0 Y0 Z10\nG81 X1 Y2 Z-3 R2 F100")
    assert pos(events[1])[:2] == [1, 2] and math.isnan(events[1].position_mm[2])


def test_mixed_lines_are_verbatim_motion_and_feed_lines_are_feed() -> None:
    events = run(
        "G0 X0 Y0 Z0\nG1 X1 F100\nG1 X2 M8\nG4 P1 X3\nG1 X4 S2000\nG1 G17 X5\n"
        "N10 G1 X6 (plain comment)\nG1 X7 (MSG, hi)\nG1 X8 A10\nG1 F50\nG1 X9 F60\n")
    kinds = [(type(e).__name__, getattr(e, "motion", None)) for e in events[1:]]
    assert kinds == [("Feed", None), ("Passthrough", True), ("Passthrough", True),
                     ("Passthrough", True), ("Feed", None), ("Feed", None),
                     ("Passthrough", True), ("Passthrough", True), ("Passthrough", False),
                     ("Feed", None)]
    assert pos(events[-1]) == [9, 0, 0] and events[-1].modal.feed_mm_min == 60
    assert events[-2].modal.feed_mm_min == 50


def test_feed_word_uses_the_units_before_the_lines_g20() -> None:
    events = run("G0 X0 Y0 Z0\nG20 F10\nG1 X1")  # rs274ngc: F (step 3) before G20 (step 12)
    assert events[2].modal.feed_mm_min == 10.0 and events[2].modal.units == "G20"


def test_program_end_and_tape_markers() -> None:
    events = run("G0 X1\nM30\nG0 X99 this is not G-code\n")
    assert pos(events[2])[0] == 1 and not events[2].motion
    events = run("%\nG0 X1\n%\nnot G-code either")
    assert len(events) == 4
    lines = ["", "  ", "%", "G1 X1 F10", "%", "not G-code either"]  # blanks before the '%'
    assert len(list(interpret(lines, name="t.ngc"))) == 6
    for program in ("G0 X1\n%", "G1 X1 F100\n%"):
        with pytest.raises(InputError, match="did not open with one") as err:
            run(program)
        assert (err.value.line, err.value.col) == (2, 1)
    with pytest.raises(InputError, match="control character"):
        run("M2\n\x00\x01binary")


def test_block_delete_lines() -> None:
    events = run("G0 X0 Y0 Z0\nG1 F10\n/G1 X5\nG1 Y1\n")
    assert math.isnan(events[2].position_mm[0]) and pos(events[2])[1:] == [0, 0]
    assert isinstance(events[2], Passthrough) and events[2].motion
    assert isinstance(events[3], Feed)  # X unknown but not named: it stays untouched
    assert np.isnan(events[3].start_mm[0]) and pos(events[3])[1:] == [1, 0]
    with pytest.raises(InputError, match="motion mode is unknown") as err:
        run("G0 X0 Y0 Z0\nG1 F10\n/G0 X3\nY2\n")
    assert (err.value.line, err.value.col) == (4, 1)
    with pytest.raises(InputError, match="block-delete") as err:
        run("G0 X0\n/G91 X1")
    assert (err.value.line, err.value.col) == (2, 2)


def test_utf8_comment_on_a_feed_line() -> None:
    text = "G1 X2 (Ø6 – finish)".encode().decode("latin-1")
    events = run(f"G0 X0 Y0 Z0\nG1 X1 F100\n{text}")
    assert isinstance(events[2], Feed) and events[2].text == text


def test_crlf_and_streaming() -> None:
    events = list(interpret(["G0 X0 Y0 Z0\r\n", "G1 X1 F100\r\n"], name="w.nc"))
    assert events[1].text == "G1 X1 F100" and isinstance(events[1], Feed)

    def endless():
        yield "G0 X0 Y0 Z0\n"
        yield "G1 F100\n"
        for index in itertools.count():
            yield f"G1 X{index % 7}.5 Y1\n"

    first = list(itertools.islice(interpret(endless(), name="pipe"), 1000))
    assert len(first) == 1000 and isinstance(first[-1], Feed)


def test_fast_path_events_equal_general_path_events() -> None:
    lines = ["G0 X0 Y0 Z0", "G1 X1.5 Y-2 F300", "X2 Y3 Z-.5", "G01 X1 F250", "Y7"]
    fast = list(interpret_batched(lines, name="a"))  # the fast paths (too few for a batch)
    general = list(interpret([f"{line} ()" for line in lines], name="a"))  # the general path
    for one, two in zip(fast, general, strict=True):
        assert type(one) is type(two)
        for field in dataclasses.fields(one):
            a, b = getattr(one, field.name), getattr(two, field.name)
            if field.name == "text":
                assert b == a + " ()"
            elif isinstance(a, np.ndarray):
                assert np.array_equal(a, b, equal_nan=True) and not a.flags.writeable
            else:
                assert a == b, field.name


REFUSED = [
    ("G0 X0 Y0 Z0\nG1 X1", 2, 1, "zero feed rate"),
    ("G1 F100\nG1 F0", 2, 1, "zero feed rate"),
    ("G0 X0\nG93 G1 X1 F1", 2, 1, "G93 inverse-time"),
    ("G0 X0\nG94 G41 D1 X1", 2, 5, "cutter radius compensation"),
    ("G42.1 D2", 1, 1, "cutter radius compensation"),
    ("G5 X1 I1 J1 P1 Q1", 1, 1, "G5 cubic splines"),
    ("G1 F1\nG5.2 X1 P1 L3", 2, 1, "both X and Y coordinates"),
    ("G1 F1\nG0 X0 Y0\nG2 X1 Y1 F10", 3, 1, "R, I, J, K words all missing"),
    ("G1 F1\nG2", 2, 1, "R, I, J, K words all missing"),
    ("G0 X0 Y0\nG2 X1 R1 I1 F1", 2, 7, "mixed radius and IJK"),
    ("G0 X0 Y0\nG2 X1 K1 F1", 2, 7, "K word given for arc in XY plane"),
    ("G0 X0 Y0\nG18 G2 X1 J1 F1", 2, 11, "J word given for arc in XZ plane"),
    ("G0 X0 Y0\nG3 X0 Y0 I1 P0 F1", 2, 13, "P value should be 1 or greater"),
    ("G0 X0 Y0\nG3 X0 Y0 I1 P1.5 F1", 2, 13, "not an integer"),
    ("G33 X1 K1", 1, 1, "G33"),
    ("G76 P1 Z-1", 1, 1, "G76"),
    ("G95 G1 X1 F1", 1, 1, "G95"),
    ("G7", 1, 1, "diameter"),
    ("G17.1", 1, 1, "UVW"),
    ("G12.3", 1, 1, "unknown G code"),
    ("M123", 1, 1, "unknown M code"),
    ("M72", 1, 1, "M72"),
    ("M98 P100", 1, 1, "subprogram"),
    ("G0 G1 X1 F1", 1, 4, "same modal group"),
    ("M3 M4", 1, 4, "same modal group"),
    ("X1", 1, 1, "no motion mode is active"),
    ("G0 X0\nG80 X2", 2, 1, "with G80"),
    ("G0 X1 R1", 1, 7, "R word with no"),
    ("G0 X1 I1", 1, 7, "I word with no"),
    ("G0 X1 P1", 1, 7, "P word with no"),
    ("G0 X1 Q1", 1, 7, "Q word with no"),
    ("G0 X1 L1", 1, 7, "L word with no"),
    ("G0 X1 H1", 1, 7, "H word with no"),
    ("G0 X1 D1", 1, 7, "D word with no"),
    ("G0 X1e5", 1, 6, "E word with no"),
    ("G4", 1, 1, "dwell time"),
    ("G92", 1, 1, "all axes missing with G92"),
    ("G91 G53 G0 X1", 1, 5, "incremental"),
    ("G53 G2 X1 I1 F1", 1, 1, "G53 needs G0 or G1"),
    ("G28 G1 X1 F1", 1, 5, "both use axis values"),
    ("G0 Z10\nG81 X1 Y2 Z-3 F100", 2, 1, "R clearance plane unspecified"),
    ("G0 Z10\nG83 X1 Y2 Z-3 R1 F100", 2, 1, "Q word missing"),
    ("G84 X1 Y1 Z-1 R1 F10", 1, 1, "spindle not turning"),
    ("G10 L3 P1", 1, 1, "G10 needs L1"),
    ("M61", 1, 1, "M61 needs a Q word"),
    ("T1.5", 1, 1, "integer"),
    ("G43 H1.5", 1, 5, "integer"),
    ("S-1", 1, 1, "negative spindle speed"),
    ("G1 X1 F-100", 1, 7, "negative feed rate"),
    ("G0 Z5\nG81 X1 Y1 Z-1 R1 L2.5 F10", 2, 18, "integer"),
    ("G0 Z5\nG81 X1 Y1 Z-1 R1 L0 F10", 2, 18, "zero repeats"),
    ("G0 Z5\nG81 X1 Y1 Z-1 R1 L-1 F10", 2, 18, "negative repeat count"),
    ("G0 Z5\nG81 X1 Y1 Z2 R1 F10", 2, 1, "R less than Z"),
]


@pytest.mark.parametrize(("text", "line", "col", "fragment"), REFUSED)
def test_refused_constructs_name_line_and_column(text: str, line: int, col: int,
                                                 fragment: str) -> None:
    with pytest.raises(InputError) as err:
        run(text)
    assert (err.value.file, err.value.line, err.value.col) == ("t.ngc", line, col)
    assert fragment in err.value.message


# ------------------------------------------------------------------ rs274 (LinuxCNC)
RS274 = shutil.which("rs274")
needs_rs274 = pytest.mark.skipif(
    RS274 is None, reason="rs274 (LinuxCNC's standalone interpreter, Debian linuxcnc-uspace) "
                          "is not installed: the LinuxCNC agreement tests do not run")
_CALL = re.compile(r"^\s*\d+\s+N(\d+)\s+(STRAIGHT_FEED|STRAIGHT_TRAVERSE|ARC_FEED)\((.*)\)")
_PLANE = re.compile(r"SELECT_PLANE\(CANON_PLANE_(\w+)\)")
_ORDER = {"XY": (0, 1, 2), "XZ": (2, 0, 1), "YZ": (1, 2, 0)}


def rs274(tmp_path: Path, lines: list[str]) -> tuple[dict[int, tuple], str | None]:
    """rs274's last move per input line (program units) and its error message, if any
    (``"LINE: message"`` when rs274 names the line)."""
    numbered = [f"N{index} {line}" if line.strip() else line
                for index, line in enumerate(lines, start=1)]
    path = tmp_path / "p.ngc"
    path.write_text("\n".join(numbered) + "\n", encoding="latin-1")
    home = tmp_path / "home"  # rs274 keeps its tool table in $HOME/.tool.mmap: one per call
    home.mkdir(exist_ok=True)
    done = subprocess.run([str(RS274), "-g", str(path)], capture_output=True, text=True,
                          stdin=subprocess.DEVNULL, timeout=60, encoding="latin-1",
                          env={**os.environ, "HOME": str(home)})
    moves: dict[int, tuple] = {}
    plane = "XY"
    error = None
    report = [row.strip() for row in done.stderr.splitlines()
              if row.strip() and row.strip() != "executing"]
    if report:
        where = re.match(r"N(\d+)\b", report[1]) if len(report) > 1 else None
        error = f"{where.group(1)}: {report[0]}" if where else report[0]
    for row in done.stdout.splitlines():
        found = _PLANE.search(row)
        if found:
            plane = found.group(1)
        call = _CALL.match(row)
        if call:
            args = [float(a) for a in re.split(r"[,\s]+", call.group(3)) if a]
            end = [0.0, 0.0, 0.0]
            if call.group(2) == "ARC_FEED":
                first, second, normal = _ORDER[plane]
                end[first], end[second], end[normal] = args[0], args[1], args[5]
                centre = {first: args[2], second: args[3]}
                moves[int(call.group(1))] = (tuple(end), centre, int(args[4]))
            else:
                moves[int(call.group(1))] = (tuple(args[:3]), None, None)
    return moves, error


ACCEPTED = [
    "G1 F100 X1\nG2 X2 Y1 R1\nG3 X0 Y1 R-1.2\nG91 G2 X1 Y1 I1 J0\nG90 G20 G1 X1 Y0 Z0\n"
    "G18 G2 X2 Z1 I0.5 K0.5\nG19 G3 Y1 Z1 J0.5 K0\nG17 G90.1 G2 X2 Y1 I1.5 J0.5 P2\n"
    "G91.1 G3 X2 Y1 Z-1 I0.1 J0.1\nG21 G91 G1 X1 Y1\nX1 Z1\nG90 G0 X1\nG2 X2 I0.5 J0 F5\n"
    "G2 X2.5 Y26.9 R0.5\nG2 X3 Y26.4 R-0.5 P3 Z3\nG1 X0.1 Y0.2 F1",
    "G1 F300\nG2 X10.02 Y0 I5 J0\nG3 X0 Y0 R5.01\nG2 X0 Y0 I2 J2 P2 Z-1\nY0 X4 I2 J0\n"
    "G0 X0 Y0\nG53 X1\nG0 X0\nG2 X100.04 Y0 I50 J0",
    "G20 G1 F10\nG2 X10.002 Y0 I5 J0\nG0 X 1 . 5 Y - 2\ng0x1y2\nG1 X1 F1 ; hi (x\n"
    "G1 X1 F1 (a)(b) Y2\nG0 X1 (MSG,hello)\nM0 M3\nG64 P0.01 Q0.01\nG61.1\nM19 R90 Q1 P0\n"
    "G4 P1.5 F1\nM61 Q1.5\nG1 X2\nO1001 (PART)\nG1 X3",
    "G0 Z10\nG98 G81 X1 Y2 Z-3 R2 F100\nX5\nG99 G82 X6 Y7 Z-1 R1 P0.5\nG80\nG0 Z10\n"
    "G91 G98 G83 X1 Y2 Z-3 R-2 Q1 L3\nG90 G80\nG0 Z1\nG98 G81 X0 Y0 Z-1 R2\nG80\n"
    "G1 F10\nG4 P1 X3\nG1 X2 Y3 M3 S100\nG28 X1\n",
]


def assert_agrees(event: Event, move: tuple, tol: float) -> None:
    """Our event ends where rs274's move of that line ends (program units), arcs alike."""
    scale = INCH if event.modal.units == "G20" else 1.0
    end, centre, turns = move
    assert list(event.position_mm / scale) == pytest.approx(end, abs=tol), event.text
    if isinstance(event, Feed) and event.kind == "arc":
        assert event.centre_mm is not None
        for axis, value in centre.items():
            assert event.centre_mm[axis] / scale == pytest.approx(value, abs=tol)
        assert turns == (-1 if event.clockwise else 1) * event.turns


@needs_rs274
@pytest.mark.parametrize("program", ACCEPTED)
def test_positions_and_arc_centres_agree_with_rs274(tmp_path: Path, program: str) -> None:
    lines = ["G0 X0 Y0 Z0", *program.strip("\n").splitlines(), "M2"]
    moves, error = rs274(tmp_path, lines)
    assert error is None, error
    events = list(interpret(lines, name="p.ngc"))
    compared = 0
    for event in events:
        if event.line not in moves or np.isnan(event.position_mm).any():
            continue
        assert_agrees(event, moves[event.line], 1e-4)
        compared += 1
    assert compared >= 5


REJECTED_BY_LINUXCNC = [
    "G1 X1", "G0 X1..2", "G0 X-", "G0 X", "G0 X1 (abc", "G0 X1 (a (b) c)", "G1 F1\nG2 X1",
    "G1 F1\nG2 X1 Y1 I0 J0", "G1 F1\nG3 X2 Y3 I0 J1", "G1 F1\nG2 X2 R0.4", "G1 F1\nG2 X0 R1",
    "G1.5", "M123", "G0 X1 X2", "G0 G1 X1 F1", "M3 M4", "G80\nX1", "G0 X1 R1", "G0 X1 I1",
    "G0 X1 P1", "G0 X1 Q1", "G0 X1 L1", "G0 X1 H1", "G0 X1 D1", "G0 X1e5", "G4", "G92",
    "G91 G53 G0 X1", "G1 F1\nG2 X1 Y1 I1 K1", "G18 G1 F1\nG2 X1 Z1 I1 J1", "G0 X1 / G0 X2",
    "G0 X1\n%", "G1 F1\nG3 X0 Y0 I1 J0 P0", "G1 F1\nG3 X0 Y0 I1 J0 P1.5",
    "G0 Z10\nG81 X1 Y2 Z-3 F100", "G0 Z10\nG83 X1 Y2 Z-3 R1 F100", "G84 X1 Y1 Z-1 R1 F10",
    "G0 X1 T1 T2", "M7 M8", "G0 X1 *12", "G1 X1 F0", "G0 X\xb0", "G28 G1 X1 F1", "G0 X1 E1",
    "G33 X1 K1", "G76 P1 Z-1 I1 J1 K1", "G10 L2", "M61", "G1 F10\nG2 X10.03 Y0 I5 J0",
    "G20 G1 F10\nG2 X10.01 Y0 I5 J0", "G1 F10\nG2 X100.06 Y0 I50 J0", "G53 G2 X1 I1 F1",
    "G1 F1\nG2", "G80\nG53 X1",
    "G1 F1\nG2 X0 Y0 I0.0001 J0", "G1 F100\nG1 F0", "T1.5", "G43 H1.5", "S-1", "O1001 G0 X1",
    "G0 Z5\nG81 X1 Y1 Z-1 R1 L2.5 F10", "G0 Z5\nG81 X1 Y1 Z-1 R1 L0 F10",
    "G0 Z5\nG81 X1 Y1 Z-1 R1 L-1 F10", "G0 Z5\nG81 X1 Y1 Z2 R1 F10",
]


@needs_rs274
@pytest.mark.parametrize("program", REJECTED_BY_LINUXCNC)
def test_programs_linuxcnc_rejects_are_rejected(tmp_path: Path, program: str) -> None:
    lines = ["G0 X0 Y0 Z0", *program.split("\n"), "M2"]
    _, error = rs274(tmp_path, lines)
    assert error is not None, "rs274 accepted it: the list is wrong"
    with pytest.raises(InputError) as err:
        list(interpret(lines, name="p.ngc"))
    where = re.match(r"(\d+): ", error)
    assert where is not None, f"rs274 did not name the line: {error}"
    assert err.value.line == int(where.group(1)), (error, str(err.value))
    # the conversion's scan (the linuxcnc profile's dialect) refuses it on the same line
    numbered = [f"N{index} {line}" if line.strip() else line
                for index, line in enumerate(lines, start=1)]
    scan = scan_gcode(io.BytesIO("\n".join(numbered).encode("latin-1")), name="p.ngc",
                      rules=LineRules(max_line=252, checksums=False), keep=lambda item: None)
    assert scan.first is not None and scan.first.line == int(where.group(1)), (error, scan)


_PLANE_WORDS = {"G17": ("X", "Y", "I", "J"), "G18": ("Z", "X", "K", "I"),
                "G19": ("Y", "Z", "J", "K")}


@st.composite
def _programs(draw: st.DrawFn) -> list[str]:
    """Random valid programs: G0/G1, IJK and R arcs (incremental, so always on the circle),
    unit, distance and plane changes, modal continuation."""
    lines = ["G0 X0 Y0 Z0", "G1 F100"]
    for _ in range(draw(st.integers(3, 25))):
        kind = draw(st.sampled_from(["line", "line", "rapid", "arc", "arc", "rarc", "mode",
                                     "badarc", "cycle"]))
        value = st.floats(-2, 2, allow_nan=False).map(lambda v: round(v, 3))
        if kind == "cycle":  # Z below R both in G90 and G91 (Z relative to R there)
            retract = draw(st.sampled_from(["G98", "G99"]))
            code = draw(st.sampled_from(["G81", "G82 P0.1", "G83 Q0.3", "G73 Q0.2", "G85"]))
            repeat = draw(st.sampled_from(["", " L2", " L3"]))
            lines.append(f"G17 {retract} {code} X{draw(value)} Y{draw(value)} "
                         f"Z{-abs(draw(value)) - 0.1:.3f} R{abs(draw(value)):.3f}{repeat}")
            if draw(st.booleans()):
                lines.append(f"X{draw(value)}")  # the cycle again, sticky R and Z
            lines.append("G80")
        elif kind == "mode":
            lines.append(draw(st.sampled_from(["G20", "G21", "G90", "G91", "G17", "G18",
                                               "G19", "G17 G91"])))
        elif kind in ("line", "rapid"):
            code = "G1" if kind == "line" else "G0"
            words = " ".join(f"{axis}{draw(value)}" for axis in "XYZ" if draw(st.booleans()))
            lines.append(f"{code} {words or 'X0'}")
        else:
            plane = draw(st.sampled_from(["G17", "G18", "G19"]))
            a, b, oa, ob = _PLANE_WORDS[plane]
            normal = next(axis for axis in "XYZ" if axis not in (a, b))
            i, j = draw(value), draw(value)
            if math.hypot(i, j) < 0.05:
                i = 0.5
            turn = draw(st.floats(0.2, 6.0)) * (1 if draw(st.booleans()) else -1)
            cw = turn < 0
            code = "G2" if cw else "G3"
            ea, eb = -i, -j  # start relative to the centre, rotated by `turn`
            ra = ea * math.cos(turn) - eb * math.sin(turn)
            rb = ea * math.sin(turn) + eb * math.cos(turn)
            da, db = round(i + ra, 4), round(j + rb, 4)
            if kind == "badarc":  # near LinuxCNC's radius tolerance: accepted or refused alike
                da = round(da + draw(st.floats(-0.04, 0.04)), 4)
                kind = "arc"
            helix = f" {normal}{draw(value)}" if draw(st.booleans()) else ""
            if kind == "arc":
                lines.append(f"{plane} G91 {code} {a}{da} {b}{db}{helix} {oa}{i} {ob}{j}")
            else:
                chord = math.hypot(da, db)
                if chord < 0.05:
                    continue
                radius = round(max(math.hypot(i, j), chord / 2 + 0.001), 4)
                sign = "-" if draw(st.booleans()) else ""
                lines.append(f"{plane} G91 {code} {a}{da} {b}{db}{helix} R{sign}{radius}")
            if draw(st.booleans()):  # modal continuation: same arc again, no G word
                lines.append(lines[-1].split(f"{code} ", 1)[1])
    return [*lines, "M2"]


@needs_rs274
@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(_programs())
def test_random_programs_agree_with_rs274(tmp_path: Path, lines: list[str]) -> None:
    moves, error = rs274(tmp_path, lines)
    ours: list[Feed | Passthrough] | None
    try:
        ours = list(interpret(lines, name="r.ngc"))
    except InputError as refusal:
        assert error is not None, (str(refusal), lines)
        assert error.startswith(f"{refusal.line}: "), (error, str(refusal))
        return
    assert error is None, (error, lines)
    for event in ours:
        if event.line not in moves:
            continue
        assert_agrees(event, moves[event.line], 2e-4)


def test_events_have_no_post_init_for_the_fast_factory_to_skip() -> None:
    from subtraj.gcode.events import Feed, Passthrough

    assert not hasattr(Feed, "__post_init__") and not hasattr(Passthrough, "__post_init__")


def test_a_maker_makes_what_the_dataclass_makes() -> None:
    from subtraj.core.toolpath import Maker, Move, Verbatim

    move = Maker(Move)(kind="line", start_mm=(0.0, 1.0, 2.0), end_mm=(1.0, 1.0, 2.0),
                       feed_mm_min=600.0)
    assert move == Move("line", (0.0, 1.0, 2.0), (1.0, 1.0, 2.0), feed_mm_min=600.0)
    made = Maker(Verbatim)(text="G0 X1", line=3, moves=True, move=move)
    assert made == Verbatim("G0 X1", 3, True, move=move) and made.reason == ""
    assert hash(made) == hash(Verbatim("G0 X1", 3, True, move=move))
    with pytest.raises(dataclasses.FrozenInstanceError):
        made.line = 4  # type: ignore[misc]

    @dataclasses.dataclass(frozen=True)
    class Checked:
        value: int

        def __post_init__(self) -> None:
            assert self.value > 0

    with pytest.raises(AssertionError, match="__post_init__"):
        Maker(Checked)


def test_a_dialect_extended_with_a_code_dispatches_it_to_its_handler() -> None:
    """A dialect owns its code tables and handler registry: a code added to an extended one
    runs the Machine method it names, and the plain dialect still refuses it."""
    from subtraj.core.errors import InputError
    from subtraj.gcode.dialect import RS274NGC
    from subtraj.gcode.lexer import tokenize
    from subtraj.gcode.machine import Machine

    class Stopping(Machine):
        """A machine whose G5.1 (a quadratic spline here) leaves the position unknown."""

        def cmd_G5_1(self, block: object, code: int) -> None:
            self._set(float("nan"), float("nan"), float("nan"))

    dialect = RS274NGC.extended("splines", g_groups={51: 0}, nonmodal={51: "cmd_G5_1"})
    assert 51 not in dialect.refused_g and 51 in RS274NGC.refused_g
    machine = Stopping("p.ngc", dialect)
    machine.step(tokenize("G21 G90 G0 X1 Y2 Z3", name="p.ngc", line=1))
    event = machine.step(tokenize("G5.1", name="p.ngc", line=2))
    assert np.isnan(event.position_mm).all()
    with pytest.raises(InputError, match="G5.1 quadratic splines are not supported"):
        Machine("p.ngc").step(tokenize("G5.1", name="p.ngc", line=1))
