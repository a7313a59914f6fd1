"""Real-client test: the servo table of a whole program against the program as LinuxCNC's
interpreter, ``rs274``, reads it.

Every G-code sample a table takes (samples/*.nc, *.ngc, *.tap, with samples/tools.tbl) and
the programs of ``table_programs`` (a 720-segment circle, a square, small pads, a long smooth
contour, and one with G54/G55, G92, a G43 tool length, dwells, spindle and coolant lines,
arcs and a G28) are converted with ``subtraj convert PROG --to csv --tolerance 0.01mm
--max-velocity 100mm/s --max-accel 1000mm/s^2``, and rs274 reads each program (O-word
subroutines and loops, canned cycles, a NURBS curve included).  A sample a table refuses
(:data:`REFUSED`) is skipped with its message, and checked once a table takes it.  rs274
prints no point of a NURBS curve (G5.2): the rows of its line, and of the move after it
(which starts where the curve ends), are not measured from the path.

**rs274's coordinates.** STRAIGHT_TRAVERSE, STRAIGHT_FEED and ARC_FEED are printed in
PROGRAM coordinates (the program's units), before every offset; the offsets are calls of
their own (SET_G5X_OFFSET, SET_G92_OFFSET, USE_TOOL_LENGTH_OFFSET, in the program's units at
the call), and LinuxCNC's canon (``emccanon.cc``) commands the machine at ``program + G92 +
G5X + tool length`` (with an XY rotation, which no program here sets, rotated after the G92
offset).  ``rs274_client.machine_path`` builds the programmed path in machine coordinates
so, from machine 0, 0, 0.  rs274 (without an INI, and every version before LinuxCNC's fix of
its issue #1279) reads a tool table's lengths as inches: it is given the lengths / 25.4, so
that it applies the millimetres a metric machine (and the table) applies.

**Lines.** rs274 prints the N word of the line each call comes from: it reads the program
with every line numbered ``N<line>`` (the calls are checked to be the same as without).

What is asserted, for every program:

* the limits, from the written rows: every row within 100 mm/s and 1000 mm/s^2 per axis,
  from rest before the first row to rest after the last; the table starts at machine 0, 0,
  0 and ends where the program does;
* the path: every row within the band (10 um, plus the written rounding and rs274's
  4-decimal print) of the programmed path (feeds, rapids, arcs as arcs: chords within
  0.01 um), and every point of the path within the band of the rows (the chords between
  them; ``table_check.deviations`` finds the farthest to within 1 um);
* the feeds: no row on a feed move is faster than its line's programmed feed (plus what
  rounding adds to a step; a line that also moves at rapids, a canned cycle, is left out);
* the events: the lines of rs274's event calls (spindle, coolant, tool change, dwell,
  program stop and end, the program's comments and messages; a comment on a line that moves
  does nothing, and is no event) are events of the table, in rs274's order and between the
  same motions (the last line that moved before each is the same); the machine is at rest on
  each (but a comment's, which LinuxCNC does not stop for); a dwell holds its row for its
  time (a canned cycle's, on a line that moves, is rows of that line at rest for its
  time); no line that only moves (every rs274 call of it a motion) is an event.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import pytest
import rs274_client
import table_check
from click.testing import CliRunner
from table_programs import GENERATED

from subtraj.cli.main import cli
from subtraj.core.motion import axis_limits, limit_ratios

import hal_client

pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(rs274_client.unavailable() is not None,
                                 reason=str(rs274_client.unavailable()))]

ROOT = Path(__file__).resolve().parent.parent
SAMPLES = ROOT / "samples"
PERIOD = 1e-3
VELOCITY = 100.0
ACCEL = 1000.0
BAND = 0.01
OPTIONS = ["--to", "csv", "--tolerance", f"{BAND}mm", "--max-velocity", f"{VELOCITY:g}mm/s",
           "--max-accel", f"{ACCEL:g}mm/s^2"]
#: Samples a table refuses: name -> (what its message says, why); skipped while it does,
#: checked as soon as it does not.  (None now: O-word blocks and canned cycles are taken.)
REFUSED: dict[str, tuple[str, str]] = {}
SAMPLE_NAMES = sorted(p.name for p in SAMPLES.iterdir()
                      if p.suffix.lower() in (".nc", ".ngc", ".tap"))


@dataclass
class Case:
    """A program, its table and what rs274 made of it."""

    program: Path
    text: str
    table: table_check.Table
    path: rs274_client.MachinePath


def convert(program: Path, out: Path, tool_table: Path | None) -> table_check.Table:
    extra = ["--tool-table", str(tool_table)] if tool_table is not None else []
    result = CliRunner().invoke(cli, ["convert", str(program), "-o", str(out), *OPTIONS,
                                      *extra])
    if program.name in REFUSED and result.exit_code != 0:
        message, why = REFUSED[program.name]
        assert message in result.output, result.output
        pytest.skip(f"a table refuses {program.name} ({why}): {message}")
    assert result.exit_code == 0, f"{result.output}\n{result.exception!r}"
    return table_check.read_table(out.read_text(encoding="latin-1"))


def prepare(name: str, work: Path) -> Case:
    """Convert ``name`` (a sample or a generated program) and read it with rs274."""
    if name in GENERATED:
        made = GENERATED[name]()
        program = work / f"{name}.ngc"
        program.write_text(made.text)
        ours = theirs = None
        if made.tool_lengths_mm:
            ours, theirs = work / "tools.tbl", work / "rs274-tools.tbl"
            ours.write_text("".join(f"T{t} P{t} Z{z:+.4f}\n"
                                    for t, z in sorted(made.tool_lengths_mm.items())))
            theirs.write_text(rs274_client.inch_tool_table(made.tool_lengths_mm))
    else:
        program = SAMPLES / name
        ours = theirs = rs274_client.TOOLS  # every length 0: the same in inches
    text = program.read_text(encoding="latin-1")
    table = convert(program, work / "table.csv", ours)
    numbered = work / f"numbered{program.suffix}"
    numbered.write_text(rs274_client.numbered(text), encoding="latin-1")
    home = work / "home"
    plain = rs274_client.calls(rs274_client.run(program, home, theirs or rs274_client.TOOLS))
    output = rs274_client.run(numbered, home, theirs or rs274_client.TOOLS)
    path = rs274_client.machine_path(output)
    # numbering the lines changed nothing rs274 does
    assert [(c.name, c.args) for c in path.calls] == [(c.name, c.args) for c in plain]
    return Case(program, text, table, path)


CASES = [*SAMPLE_NAMES, *GENERATED]


@pytest.mark.parametrize("name", CASES)
def test_table_agrees_with_rs274(name: str, tmp_path: Path) -> None:
    case = prepare(name, tmp_path)
    check_limits(case)
    check_path(case)
    check_feeds(case)
    check_events(case)


def check_limits(case: Case) -> None:
    """The limits, as the consumer counts them from the written rows, from rest to rest; from
    where rs274 starts to where it ends."""
    table, path = case.table, case.path
    rows = table.rows_mm
    assert table.period_s == pytest.approx(PERIOD)
    assert np.allclose(table.t_s, np.arange(len(rows)) * PERIOD)
    ratios = limit_ratios(rows, PERIOD, axis_limits(VELOCITY, ACCEL, axes=3))
    assert ratios.within, (ratios.velocity, ratios.accel)
    assert ratios.accel.max() > 0.9  # and it uses what it may
    assert np.abs(rows[0]).max() <= table.rounding_mm
    end = [m for m in path.motions if len(m.points_mm)][-1].points_mm[-1]
    assert np.abs(rows[-1] - end).max() <= table.rounding_mm + path.printed_mm()


def check_path(case: Case) -> None:
    """Within the band of the programmed path, both ways."""
    table, path = case.table, case.path
    allowed = BAND + table.rounding_mm + path.printed_mm()
    a, b = path.segments()
    # the rows of a NURBS curve, and of the move after it, are on a path rs274 does not print
    known = path.on_known_path(table.lines)
    to_path, row_at, to_rows, path_at = table_check.deviations(table.rows_mm, a, b, known)
    assert to_path <= allowed, f"a row {to_path * 1e3:.2f} um from the path at {row_at}"
    assert to_rows <= allowed, f"the path {to_rows * 1e3:.2f} um from the rows at {path_at}"


def check_feeds(case: Case) -> None:
    """No row on a feed move is faster than its line's feed (rounding adds up to two
    roundings to a step)."""
    table = case.table
    feeds: dict[int, float] = {}
    rapid_lines = {m.line for m in case.path.motions if m.kind == "rapid"}
    for motion in case.path.motions:
        # a line that moves at feeds and rapids (a canned cycle) is not told apart by row
        if motion.kind != "rapid" and motion.line is not None and \
                motion.line not in rapid_lines:
            feeds[motion.line] = max(feeds.get(motion.line, 0.0), motion.feed_mm_min)
    speed = table.steps_mm() / PERIOD
    row_feed = np.array([feeds.get(int(line), math.inf) for line in table.lines[1:]])
    slack = 2.0 * table.rounding_mm / PERIOD
    too_fast = np.flatnonzero(speed > row_feed / 60.0 * (1 + 1e-9) + slack)
    assert not len(too_fast), (f"row {too_fast[0] + 1} (line {table.lines[too_fast[0] + 1]}) "
                               f"at {speed[too_fast[0]] * 60:.3f} mm/min, its line's feed "
                               f"{row_feed[too_fast[0]]:.3f}")


def check_events(case: Case) -> None:
    table, path = case.table, case.path
    placed = table_check.event_lines(table, case.text)
    row_of: dict[int, int] = {}
    for row, line, _ in placed:
        row_of.setdefault(line, row)
    theirs = rs274_client.events(path)
    missing = sorted({c.line for c in theirs if c.line not in row_of})
    assert not missing, f"rs274's events on lines {missing} are not events of the table"
    # between the same motions: the last line that moved before each event
    steps = np.abs(np.diff(table.rows_mm, axis=0)).max(axis=1) > table_check.MOVE_EPS_MM
    moved_rows = np.flatnonzero(steps) + 1  # rows reached by a step that moved
    last_moved = None
    before_rs274: dict[int, int | None] = {}
    motions = iter(path.motions)  # one for each motion call, in order
    events = {id(call) for call in theirs}
    for call in path.calls:
        if call.name in rs274_client.MOTIONS:
            if next(motions).moves:
                last_moved = call.line
        elif id(call) in events and call.line is not None:
            before_rs274.setdefault(call.line, last_moved)
    for line, expected in before_rs274.items():
        row = row_of[line]
        earlier = moved_rows[moved_rows <= row]
        ours = int(table.lines[earlier[-1]]) if len(earlier) else None
        assert ours == expected, (f"line {line}'s event (row {row}) comes after line {ours}'s "
                                  f"motion, rs274's after line {expected}'s")
    # at rest where LinuxCNC waits for the motion to end
    still = math.sqrt(3.0) * ACCEL * PERIOD**2 + 2.0 * table.rounding_mm
    steps_mm = np.concatenate([[0.0], table.steps_mm(), [0.0]])  # rest before and after
    for call in theirs:
        if call.name in ("COMMENT",):
            continue
        row = row_of[call.line]  # type: ignore[index]
        assert steps_mm[row] <= still and steps_mm[row + 1] <= still, (
            f"line {call.line} ({call.name}): the machine moves at row {row}")
        if call.name == "DWELL":
            held = np.flatnonzero(np.abs(table.rows_mm[row:] - table.rows_mm[row]).max(axis=1)
                                  > 0.0)
            periods = (held[0] if len(held) else len(table.rows_mm) - row) - 1
            assert periods >= math.ceil(call.numbers()[0] / PERIOD - 1e-9), (
                f"line {call.line}: DWELL({call.args}) holds {periods} periods")
    # a canned cycle's dwells: rows of its line at rest, each for its time
    for line, dwells in rs274_client.cycle_dwells(path).items():
        rows = table.rows_mm[table.lines == line]
        still_runs = _rest_runs(rows)
        for seconds in dwells:
            need = math.ceil(seconds / PERIOD - 1e-9)
            long_enough = [k for k, periods in enumerate(still_runs) if periods >= need]
            assert long_enough, f"line {line}: a {seconds} s dwell is not held ({still_runs})"
            still_runs.pop(long_enough[0])
    # a line that only moves is no event
    stray = sorted(set(row_of) & rs274_client.only_moving_lines(path))
    assert not stray, f"lines {stray} move and do nothing else, but are events of the table"


def _rest_runs(rows_mm: np.ndarray) -> list[int]:
    """The periods of each run of equal rows (rest) in ``rows_mm``, in order."""
    if len(rows_mm) < 2:
        return []
    same = np.concatenate([[False], np.abs(np.diff(rows_mm, axis=0)).max(axis=1) == 0.0, [False]])
    edges = np.flatnonzero(np.diff(same.astype(np.int8)))
    return [int(stop - start) for start, stop in zip(edges[::2], edges[1::2], strict=True)]


def test_rest_runs() -> None:
    rows = np.array([[0.0, 0, 0], [0, 0, 0], [0, 0, 0], [1, 0, 0], [1, 0, 0], [2, 0, 0]])
    assert _rest_runs(rows) == [2, 1]
    assert _rest_runs(rows[3:]) == [1]
    assert _rest_runs(rows[:1]) == []


def test_the_checks_can_fail(tmp_path: Path) -> None:
    """Each check fails on a table made wrong: moved by 20 um, too fast for a line's feed,
    an event dropped, a dwell cut short, an event where the machine moves."""
    case = prepare("features", tmp_path)
    table = case.table
    moved = replace(table, rows_mm=table.rows_mm + np.array([0.02, 0.0, 0.0]))
    with pytest.raises(AssertionError, match="from the path"):
        check_path(replace(case, table=moved))
    lines = table.lines.copy()
    lines[1:][table.steps_mm() > 0.01] = 11  # faster than 600 mm/min, on the F300 plunge
    with pytest.raises(AssertionError, match="its line's feed"):
        check_feeds(replace(case, table=replace(table, lines=lines)))
    dropped = [(row, text) for row, text in table.events if "M9" not in text]
    with pytest.raises(AssertionError, match="are not events of the table"):
        check_events(replace(case, table=replace(table, events=dropped)))
    dwell = next(row for row, text in table.events if text == "G4 P0.25")
    short = table.rows_mm.copy()
    short[dwell + 100] += np.array([0.0, 0.0, 1e-4])
    with pytest.raises(AssertionError, match="holds 99 periods"):
        check_events(replace(case, table=replace(table, rows_mm=short)))
    early = [(row - 50 if "M9" in text else row, text) for row, text in table.events]
    with pytest.raises(AssertionError, match="the machine moves at row"):
        check_events(replace(case, table=replace(table, events=early)))


@pytest.mark.skipif(hal_client.unavailable() is not None,
                    reason=str(hal_client.unavailable()))
def test_a_program_table_passes_limit3(tmp_path: Path) -> None:
    """The features program's table (offsets, dwells, arcs, a G28) through LinuxCNC's
    ``limit3``: no row is moved."""
    case = prepare("features", tmp_path)
    try:
        playback = hal_client.play(case.table.rows_mm, period_s=PERIOD,
                                   max_velocity_mm_s=VELOCITY, max_accel_mm_s2=ACCEL)
    except hal_client.HalUnavailable as why:
        pytest.skip(str(why))
    assert playback.complete
    assert np.abs(playback.commanded - case.table.rows_mm).max() < 1e-6
    assert playback.moved_mm <= 1e-4
