"""The rs274ngc language (parameters, expressions, O-word control flow, polar words, G5.2):
its values, the events it gives, what is written back verbatim and why, its errors at their
line and column, the line store and the bound on endless loops.  LinuxCNC's own interpreter
is compared in tests/test_language_rs274.py."""

from __future__ import annotations

import dataclasses
import io
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from subtraj.core.errors import InputError, SubtrajError
from subtraj.core.toolpath import Run, Verbatim
from subtraj.gcode.events import UNKNOWN_START, Event, Feed, FeedLines
from subtraj.gcode.events import Passthrough as VerbatimEvent
from subtraj.gcode.interpreter import interpret, interpret_batched
from subtraj.gcode.language import stage, store
from subtraj.gcode.language.reader import LineCache
from subtraj.gcode.reader import read_gcode
from subtraj.gcode.scan import scan_gcode

ROOT = Path(__file__).resolve().parent.parent


def run(text: str) -> list[Event]:
    return list(interpret(text.strip("\n").splitlines(), name="t.ngc"))


def x_of(text: str) -> float:
    """The X the last line of ``text`` moves to."""
    return float(run(text)[-1].position_mm[0])


def value(expression: str, before: str = "") -> float:
    """The value of ``expression`` (as LinuxCNC would compute it)."""
    return x_of(f"{before}\nG0 X{expression}")


def refusal(text: str) -> InputError:
    with pytest.raises(InputError) as caught:
        run(text)
    return caught.value


def items(text: str) -> list[object]:
    return list(read_gcode(io.BytesIO(text.encode("latin-1")), name="t.ngc"))


# ------------------------------------------------------------------ expressions
@pytest.mark.parametrize(("expression", "expected"), [
    ("[2.0 / 3 * 1.5 - 5.5 / 11.0]", 0.5),  # LinuxCNC's manual
    ("[1 + 2 * 3 ** 2 - 4 / 2]", 17.0),
    ("[2 ** 3 ** 2]", 64.0),  # left to right
    ("[5 - 3 - 1]", 1.0),
    ("[1 + 2 EQ 3]", 1.0),
    ("[1 LT 2 AND 3 GT 4]", 0.0),
    ("[0 OR 2]", 1.0),
    ("[1 XOR 1]", 0.0),
    ("[3 NE 3.00005]", 0.0),  # within 0.0001: equal
    ("[3 EQ 3.0002]", 0.0),
    ("[2 GE 2]", 1.0),
    ("[2 LE 1]", 0.0),
    ("[-7 MOD 3]", 2.0),  # never negative
    ("[7 MOD -3]", 1.0),
    ("[-7 MOD -3]", 2.0),
    ("[1 + [2 * [3 - 1]]]", 5.0),
    ("-[2]", -2.0),
    ("--1", 1.0),
    ("-+1", -1.0),
    ("[ABS[-2.5]]", 2.5),
    ("[FIX[-2.5]]", -3.0),
    ("[FUP[-2.5]]", -2.0),
    ("[ROUND[2.5]]", 3.0),
    ("[ROUND[-2.5]]", -3.0),
    ("[ROUND[2.4999]]", 2.0),
    ("[ASIN[1]]", 90.0),
    ("[ACOS[0]]", 90.0),
    ("[ATAN[1]/[-1]]", 135.0),
    ("[ATAN[-1]/[-1]]", -135.0),
    ("[SQRT[2] * SQRT[2]]", 2.0),
    ("[LN[EXP[2]]]", 2.0),
    ("SIN[30]", 0.5),
    ("[COS[60]]", 0.5),
    ("[TAN[45]]", 1.0),
    ("[ 1 . 5 + 1 ]", 2.5),  # blanks anywhere
])
def test_expressions_operators_functions_and_precedence(expression: str,
                                                        expected: float) -> None:
    assert value(expression) == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize(("line", "col", "fragment"), [
    ("G0 X[1/0]", 7, "divide by zero"),
    ("#1 = SQRT[-1]", 6, "negative argument to sqrt"),
    ("#1 = ACOS[2]", 6, "acos out of range"),
    ("#1 = LN[0]", 6, "negative argument to ln"),
    ("#1 = [-2 ** 0.5]", 10, "non integer power"),
    ("#1 = [1 MOD 0]", 6, "not a number"),
    ("#1 = [1 + 2", 12, "unclosed expression"),
    ("#1 = [1 & 2]", 9, "unknown operation '&'"),
    ("#1 = [1 AMD 2]", 9, "unknown operation name starting with A"),
    ("#1 = [1 FOO 2]", 9, "unknown operation 'F'"),
    ("#1 = [BAR[2]]", 7, "unknown word where unary operation could be"),
    ("#1 = SIN 30", 10, "left bracket missing"),
    ("#1 = ATAN[1]", 13, "slash missing"),
    ("#1 = 1..2", 6, "bad number format"),
    ("#1 = ", 6, "no characters found"),
    ("#6000 = 1", 1, "parameter number out of range"),
    ("#0 = 1", 1, "parameter number out of range"),
    ("#1.5 = 1", 1, "non integer value"),
    ("#5420 = 1", 1, "#5420 is read-only"),
    ("#1 2", 5, "equal sign missing"),  # '#12', blanks out
    ("G0 X#<nope>", 5, "#<nope> not defined"),
    ("#<_x> = 1", 1, "read-only parameter #<_x>"),
    ("G0 X1 X#1", 7, "more than one X word"),
    ("G0 X1 $1", 7, "bad character '$'"),
    ("#<a = 1", 2, "named parameter not terminated"),
    ("#1=[1] (unclosed", 8, "unclosed comment"),
    ("G0 X[#1] (a (b) c)", 13, "nested comment"),
    ("G[1.25] X1", 1, "G code out of range"),
    ("M[200]", 1, "M code greater than 199"),
    ("M[1.5]", 1, "non integer value for integer"),
    ("G0 X1 F#5061", 7, "F word is a value only the machine knows"),
    ("N G0 X[1]", 1, "bad format unsigned integer"),
])
def test_errors_name_line_column_and_linuxcnc_s_reason(line: str, col: int,
                                                       fragment: str) -> None:
    error = refusal(f"G21 G90\n{line}\nM2")
    assert (error.file, error.line, error.col) == ("t.ngc", 2, col), str(error)
    assert fragment in error.message


def test_the_first_error_on_a_line_is_the_first_one_read() -> None:
    error = refusal("G0 X[1/0] Y[2 +")
    assert (error.col, error.message) == (7, "attempt to divide by zero")
    error = refusal("G0 X[1 + 2")  # the syntax error comes first here
    assert "unclosed expression" in error.message


# ------------------------------------------------------------------ parameters
def test_numbered_named_global_and_indirect_parameters() -> None:
    assert value("#1", "#1 = 0.1") == pytest.approx(0.1)
    assert value("#<xscale>", "#<xscale> = 1.5") == 1.5
    assert value("#<myname>", "#< My Name > = 4") == 4.0  # blanks out, lower case
    assert value("#<_global>", "#<_Global> = 7") == 7.0
    assert value("##2", "#2 = 7\n#7 = 3") == 3.0
    assert value("#[#2 - 4]", "#2 = 7\n#3 = 9") == 9.0
    assert value("#[#1 + 100]", "#1 = 7\n#[#1 + 100] = 5") == 5.0  # a computed target
    assert value("#107", "#107 = 0") == 0.0
    assert value("#4000") == 0.0  # never set: 0
    assert value("#<a>", "#<a> = [#<a> + 1]") == 1.0  # made (0) as its setting is read


def test_settings_take_effect_after_the_line_is_read_in_order() -> None:
    events = run("#3 = 15\n#3 = 6 G0 X#3\nG0 Y#3\n#4 = 1 #4 = 2\nG0 Z#4")
    assert events[1].position_mm[0] == 15.0  # the old value: reads come first
    assert events[2].position_mm[1] == 6.0
    assert events[4].position_mm[2] == 2.0  # the last setting wins
    assert value("#2", "#1 = 5\n#1 = 10 #2 = #1") == 5.0  # set in parallel


def test_subroutine_parameters_and_named_locals_are_local() -> None:
    program = """
#1 = 5
#<a> = 1
#<_g> = 1
o100 sub
  #1 = 9
  #<a> = 2
  #<_g> = [#<_g> + #2]
  G0 X#1 Y#2 Z#3
o100 endsub
o100 call [3] [4]
G0 X#1 Y#<a> Z#<_g>
"""
    events = run(program)
    assert list(events[-1].position_mm) == [5.0, 1.0, 5.0]
    assert "not defined" in refusal("#<a> = 1\no1 sub\nG0 X#<a>\no1 endsub\no1 call").message


def test_position_and_mode_parameters_read_the_interpreter() -> None:
    events = run("G21 G90 G17\nG0 X1 Y2 Z3\nG1 F120 X[#5420 + 1] Y[#<_y> * 2] Z#5422\n"
                 "G20 G0 X[#<_x> * 25.4]\n"
                 "G0 Y[#<_metric> + 2 * #<_imperial> + 10 * #<_absolute>] Z#<_plane>\n"
                 "G91 G1 X#<_incremental>\nG90\nG0 X#<_feed>\nG0 X#<_line>\nG0 X#<_motion_mode>")
    assert list(events[2].position_mm) == [2.0, 4.0, 3.0]
    # read before the line's G20 runs: #<_x> is 2 (mm), X2*25.4 in inches
    assert events[3].position_mm[0] == pytest.approx(2.0 * 25.4 * 25.4)
    assert list(events[4].position_mm[1:] / 25.4) == pytest.approx([12.0, 170.0])
    assert events[5].position_mm[0] == events[4].position_mm[0]  # read before its G91
    assert events[7].position_mm[0] / 25.4 == pytest.approx(120 / 25.4)  # F, units of now
    assert events[8].position_mm[0] / 25.4 == 9.0
    assert events[9].position_mm[0] / 25.4 == 0.0  # G0: motion mode 0
    assert value("#<_task>") == 1.0  # a converted program runs on the machine, not a preview
    assert value("[EXISTS[#<_vmajor>] + 1]") == 2.0


def test_values_only_the_machine_knows_make_axes_unknown_not_a_refusal() -> None:
    program = ("G21 G90\nG0 X0 Y0 Z5\nG38.2 Z-10 F50\n#500 = #5063\nG0 Z[#500 + 2]\n"
               "G1 X10 F100\nG1 X20 Y0 Z[#500]\nG0 Z5\nG1 X30 F100\nG1 X#<_hal[x.pos]>\n"
               "G0 X0\nG1 X10 Y10")
    events = run(program)
    assert isinstance(events[4], VerbatimEvent) and events[4].reason == ""  # a rapid
    assert np.isnan(events[4].position_mm[2])
    assert isinstance(events[5], VerbatimEvent)  # Z unknown: the move is LinuxCNC's
    assert events[6].reason == stage.MACHINE_VALUE
    assert isinstance(events[8], Feed)  # the G0 Z5 fixed it
    assert events[9].reason == stage.MACHINE_VALUE and np.isnan(events[9].position_mm[0])
    assert isinstance(events[11], Feed)


def test_an_if_on_a_probe_result_runs_neither_branch_and_forgets_what_they_change() -> None:
    program = ("G21 G90\nG0 X0 Y0 Z5\nG1 F100\n#31 = 1\nG38.3 Z-10\n"
               "o1 if [#5070 EQ 0]\n  (MSG, the probe did not trip)\n  G0 Z20\n  #31 = 2\n"
               "  M2\no1 else\n  #<_depth> = #5063\no1 endif\n"
               "G0 Z5\nG1 X1\nG0 X0 Y0\nG1 X1\nG0 Y#31 Z#<_depth>")
    events = run(program)
    assert all(isinstance(e, VerbatimEvent) for e in events[5:13])
    assert events[14].reason == UNKNOWN_START  # X and Y unknown after the block
    assert isinstance(events[16], Feed)  # the G0 X0 Y0 fixed them
    assert np.isnan(events[17].position_mm[1:]).all()  # #31, #<_depth>: unknown now
    for text, line, fragment in [
        ("G38.3 Z-10 F1\no1 if [#5070]\nG20\no1 endif", 3, "G20"),
        ("G38.3 Z-10 F1\no1 if [#5070]\nF50\no1 endif", 3, "a feed"),
        ("o2 sub\no2 endsub\nG38.3 Z-10 F1\no1 if [#5070]\no2 call\no1 endif", 5, "call"),
        ("G38.3 Z-10 F1\no1 if [#5070]\n#[#1+2] = 1\no1 endif", 3, "number is computed"),
        ("G38.3 Z-10 F1\no1 while [#5070]\no1 endwhile", 2, "which way the program goes"),
        ("G38.3 Z-10 F1\no1 repeat [#5070]\no1 endrepeat", 2, "repeat count"),
    ]:
        error = refusal(text)
        assert error.line == line and fragment in error.message, (text, str(error))


# ------------------------------------------------------------------ control flow
def test_loops_subs_and_conditions_leave_the_position_linuxcnc_leaves() -> None:
    program = """
G21 G90 G17
G0 X0 Y0 Z0
G1 F100
#1 = 0
o101 while [#1 LT 10]
  G1 X[#1 / 10] Y#1
  #1 = [#1 + 1]
o101 endwhile
G1 X#1
o102 repeat [3]
  G91 G1 X1
  G90
o102 endrepeat
G1 Y[#5420]
#2 = 0
o103 do
  #2 = [#2 + 1]
  o104 if [#2 EQ 2]
    o103 continue
  o104 elseif [#2 GT 4]
    o103 break
  o104 else
    G1 Z#2
  o104 endif
o103 while [#2 LT 10]
G1 X[#5422 * 100]
o<pocket> sub
  o110 if [#1 GT 0]
    G1 X#1
    o<pocket> call [#1 - 1]
  o110 endif
  o<pocket> return [#1 * 2]
o<pocket> endsub
o<pocket> call [3]
G1 Y#<_value> Z#<_value_returned>
"""
    feeds = [event for event in run(program) if isinstance(event, Feed)]
    # the manual's do loop: skipping to its end after the continue (#2 = 2), LinuxCNC acts
    # on the 'o103 break' it passes (the same label) and leaves the loop there
    assert [list(feed.position_mm) for feed in feeds] == [
        [10.0, 9.0, 0.0], [13.0, 13.0, 0.0], [100.0, 13.0, 1.0], [1.0, 6.0, 1.0]]
    assert list(feeds[0].start_mm) == [0.9, 9.0, 0.0]  # after the last G1 of the loop


def test_block_lines_are_verbatim_run_as_often_as_linuxcnc_runs_them() -> None:
    events = run("G0 X0 Y0 Z0\nG1 F100\n#1 = 0\no1 while [#1 LT 3]\nG1 X[#1 + 1]\n"
                 "#1 = [#1 + 1]\no1 endwhile\nG1 Y1\no2 sub\nG1 Z#1\no2 endsub\nG1 Y2\n"
                 "o2 call [5]\nG1 X0 Y0")
    kinds = [(type(e).__name__, e.reason if isinstance(e, VerbatimEvent) else "")
             for e in events]
    assert kinds[3:8] == [("Passthrough", ""), ("Passthrough", stage.IN_BLOCK), ("Passthrough", ""),
                          ("Passthrough", ""), ("Feed", "")]
    assert all(events[i].motion for i in (3, 4, 5, 6))  # a block may move the tool
    assert kinds[8:13] == [("Passthrough", ""), ("Passthrough", stage.IN_BLOCK),
                           ("Passthrough", ""), ("Feed", ""), ("Passthrough", "")]
    assert list(events[7].start_mm) == [3.0, 0.0, 0.0]
    assert events[9].position_mm[2] == 0.0  # a definition does not run
    assert list(events[13].start_mm) == [3.0, 2.0, 5.0]  # the call did


def test_a_move_with_parameters_outside_blocks_is_smoothed_and_assignments_stay() -> None:
    program = ("G21 G90\n#1 = 0.1\n#2 = -1.5\n#<xscale> = 2.0\nG0 X0 Y0 Z5\nG1 Z#2 F300\n"
               "G1 X[10 * #<xscale>] Y#1\nG1 X[20 * #<xscale>] Y[#1 * 2]\n#1 = 1 G1 X50\nM2")
    out = items(program)
    texts = [item.text for item in out if isinstance(item, Verbatim)]
    assert texts == ["G21 G90", "#1 = 0.1", "#2 = -1.5", "#<xscale> = 2.0", "G0 X0 Y0 Z5",
                     "#1 = 1 G1 X50", "M2"]
    run_ = next(item for item in out if isinstance(item, Run))
    assert run_.points_mm.tolist() == [[0, 0, 5], [0, 0, -1.5], [20, 0.1, -1.5],
                                       [40, 0.2, -1.5]]
    assert next(item for item in out if isinstance(item, Verbatim)
                and item.text.startswith("#1 = 1")).reason == stage.ASSIGNS


def test_labels_are_checked_as_linuxcnc_checks_them() -> None:
    cases = [
        ("o1 endif", 1, "undefined O-word label"),
        ("o1 endsub", 1, "not in a subroutine definition"),
        ("o1 if [1]\no1 endif\no1 if [1]\no1 endif", 3, "duplicate O-word label"),
        ("o1 sub\no2 sub", 2, "nested subroutine definition"),
        ("#1=0\no1 while #1 LT 2", 2, "left bracket missing after 'while'"),
        ("o1 if [1] G0 X1\no1 endif", 1, "unexpected character after O-word"),
        ("o1 foo", 1, "unknown control command"),
        ("o1 repeat [2]\no1 continue\no1 endrepeat", 2, "no matching while/do label"),
        ("o1 while [0]\no1 endrepeat", 2, "no matching repeat label"),
        ("o9 call\nG0 X1\nM2", 3, "the file ends while seeking sub o9"),
        ("o9 call\nG0 X1\no9 sub\no9 endsub\nM2", 3, "called in line 1, before it is defined"),
        ("o1 sub\nG0 X1\no1 call\no1 endsub\no1 call", 3, "too many subroutine levels"),
        ("o1 if [0]\nG0 X1", 1, "o1 is not closed"),
        ("o100 sub\nG0 X1", 1, "the definition of sub o100 has no endsub"),
        ("/o1 if [1]\no1 endif", 1, "'/' block-delete line"),
        ("o[#5061] if [1]", 1, "label only the machine knows"),
    ]
    for text, line, fragment in cases:
        error = refusal(text)
        assert error.line == line and fragment in error.message, (text, str(error))


def test_labels_are_local_to_their_sub_and_skipped_lines_are_not_read() -> None:
    program = ("o1 sub\no10 if [#1 GT 0]\nG0 X#1\no10 endif\no1 endsub\n"
               "o10 if [1]\nG0 Y1\no10 endif\no1 call [2]\n"
               "o20 if [0]\nG0 X1 X2 (not read: no error)\nG12.3\n#31 = [1/0]\n"
               "o20 endif\nG0 Z1")
    events = run(program)
    assert list(events[-1].position_mm) == [2.0, 1.0, 1.0]


def test_an_endless_loop_is_stopped_with_a_message(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(stage, "MAX_REPEATED_LINES", 5000)
    error = refusal("G0 X0\no1 while [1]\nG0 X1\no1 endwhile\nM2")
    assert "more than 5,000 lines run again" in error.message
    assert "endless loop" in error.message and error.line in (2, 3, 4)
    run("G0 X0\n#1=0\no1 while [#1 LT 1000]\n#1=[#1+1]\no1 endwhile\nM2")  # 4000: fine


@pytest.mark.parametrize("window", [24, 64, 1 << 18])
def test_loops_read_the_line_store_through_any_window(window: int,
                                                      monkeypatch: pytest.MonkeyPatch
                                                      ) -> None:
    monkeypatch.setattr(store, "WINDOW_BYTES", window)
    monkeypatch.setattr(store, "MEMORY_BYTES", 100)  # to a file at once
    program = ("G0 X0 Y0 Z0\n#1 = 0\no1 sub\n  G0 Z[#1 + #2]\n  (a comment line)\no1 endsub\n"
               "o2 while [#1 LT 4]\n  o1 call [#1] [0.5]\n  #1 = [#1 + 1]\n"
               "  o3 repeat [2]\n    G91 G0 X1\n    G90\n  o3 endrepeat\no2 endwhile\n"
               "G0 Y#5420 Z#5422")
    assert list(run(program)[-1].position_mm) == [8.0, 8.0, 3.5]


@pytest.mark.parametrize("window", [16, 1 << 18])
def test_subs_kept_apart_are_numbered_and_run_right(window: int,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(store, "WINDOW_BYTES", window)
    program = ("G0 X0 Y0 Z0\no1 sub\nG0 X#1\no1 endsub\nG0 Y1\nG0 Y2\no2 sub\n"
               "G0 Z#1\nG0 Z[#1 / 0]\no2 endsub\no1 call [3]\no1 call [5]\no2 call [4]")
    error = refusal(program)
    assert (error.line, error.message) == (9, "attempt to divide by zero")  # its own line
    events = run(program.replace("G0 Z[#1 / 0]\n", "") + "\nG0 X#5420")
    assert list(events[-1].position_mm) == [5.0, 2.0, 4.0]


def test_a_jump_back_past_lines_not_kept_is_refused() -> None:
    """A stray endwhile sends LinuxCNC back to its loop, which then runs on into lines that
    were not kept (LinuxCNC loops for ever there): refused."""
    program = ("#1=0\no1 while [#1 LT 2]\n#1=[#1+1]\no1 endwhile\nG0 X1\no2 repeat [1]\n"
               "G0 Y1\no2 endrepeat\no1 endwhile\nM2")
    error = refusal(program)
    assert error.line == 9 and "did not keep" in error.message


# ------------------------------------------------------------------ polar, NURBS, modes
def test_polar_words_absolute_incremental_and_bolt_circles() -> None:
    events = run("G21 G90 G17\nG0 X0 Y0 Z0\nG1 F100 @5 ^90\nG1 ^0\nG1 @2\nG91 G1 ^90\n"
                 "G91 G1 @1\nG90 G0 X10 Y0 Z5\nG91 G98 G81 ^60 Z-3 R-2 L6\nG90 G80")
    positions = [list(np.round(e.position_mm, 9)) for e in events[2:7]]
    assert positions == [[0, 5, 0], [5, 0, 0], [2, 0, 0], [0, 2, 0], [0, 3, 0]]
    assert list(np.round(events[8].position_mm, 9)) == [10, 0, 5]  # six holes round
    for text, fragment in [("G0 X0 Y0\nG1 @1 F1", "if at the origin"),
                           ("G0 X1 Y0\nG1 X1 @1 F1", "both polar coordinate and X word"),
                           ("G0 X1 Y0\nG18\nG1 @1 F1", "except in G17 plane"),
                           ("G0 X0 Y0\nG91 G1 ^10 F1", "indeterminate when at the origin"),
                           ("G0 X1 Y0\nG92 @1", "only be used for motion")]:
        assert fragment in refusal(text).message, text


def test_nurbs_blocks_end_at_their_last_control_point() -> None:
    events = run("G21 G90\nG0 X0 Y0 Z1\nG1 F100\nG5.2 X0 Y1 P1 L3\nX2 Y2 P1\nX3 Y0 P2\n"
                 "G5.3\nG91 G1 X1\nG5.2 X1 Y1 P1\nX1 Y0 P1\nG5.3\nG90 G1 X0")
    assert list(events[6].position_mm) == [3.0, 0.0, 1.0]
    assert events[6].reason.startswith("a NURBS block")
    assert [e.reason for e in events[3:6]] == ["", "", ""]  # the points: not moves yet
    assert list(events[7].start_mm) == [3.0, 0.0, 1.0] and isinstance(events[7], Feed)
    assert list(events[11].start_mm) == [5.0, 0.0, 1.0]  # G91 points: from the start
    for text, fragment in [("G1 F1\nG5.3", "without G5.2 first"),
                           ("G1 F1\nG5.2 X1 Y1 P1 L4\nX2 Y2 P1\nG5.3", "equal to the order"),
                           ("G1 F1\nG5.2 X1 Y1 P1\nX2 Y2", "positive weight P"),
                           ("G5.2 X1 Y1", "0 feedrate")]:
        assert fragment in refusal(text).message, text


def test_plane_units_and_distance_words_on_a_move_line_do_not_keep_it_verbatim() -> None:
    program = ("G21 G90 G17\nG0 X0 Y0 Z0\nG1 X1 F100\nG17 G2 X2 Y1 I0 J1\nG17 G1 X3\n"
               "G91 G1 X1\nG90 G18 G2 X5 Z1 I0.5 K0.5\nG17 G20 G1 X1\nM2")
    events = run(program)
    assert all(isinstance(e, Feed) for e in events[2:8])
    assert [e.modes for e in events[3:8]] == [("G17",), ("G17",), ("G91",),
                                               ("G90", "G18"), ("G17", "G20")]
    texts = [item.text for item in items(program) if isinstance(item, Verbatim)]
    # before the run a move starts (they may set its state), after the run the others
    assert texts == ["G21 G90 G17", "G0 X0 Y0 Z0", "G17", "G17", "G91", "G90 G18",
                     "G17 G20", "M2"]
    assert "other G codes" in run("G0 X0 Y0 Z0\nG1 X1 F100\nG54 G1 X2")[-1].reason


# ------------------------------------------------------------------ the paths agree
LANGUAGE_PROGRAMS = [
    "G21 G90\nG0 X0 Y0 Z0\n#1=0\nG1 F100\n" + "G1 X1\n" * 20
    + "o1 while [#1 LT 5]\n" + "G1 X[#1] Y[#1 * 2]\n" * 12 + "#1=[#1+1]\no1 endwhile\n"
    + "G1 X2 Y2\n" * 20 + "G1 X[#1] Y#1\n" + "G1 X3\n" * 12 + "M2",
    "G21\nG0 X0 Y0 Z0\nG1 F100\no1 sub\nG1 X#1 Y#2\no1 endsub\n"
    + "".join(f"o1 call [{i}] [{i % 3}]\nG1 X{i + 0.5} Y0\nG17 G2 X{i + 1.5} Y0 I0.5 J0\n"
              for i in range(30)) + "M2",
]


@pytest.mark.parametrize("program", LANGUAGE_PROGRAMS, ids=["loop", "calls"])
def test_fast_paths_give_the_general_path_s_events(program: str) -> None:
    lines = program.splitlines()
    expected = list(interpret(lines, name="b.ngc"))
    got: list[Event] = []
    for event in interpret_batched(lines, name="b.ngc"):
        got.extend(event.events() if isinstance(event, FeedLines) else [event])
    assert len(got) == len(expected)
    for one, two in zip(got, expected, strict=True):
        assert type(one) is type(two)
        for field in dataclasses.fields(one):
            a, b = getattr(one, field.name), getattr(two, field.name)
            if isinstance(a, np.ndarray):
                assert np.array_equal(a, b, equal_nan=True), field.name
            else:
                assert a == b, field.name


def test_the_scan_counts_refused_lines_and_goes_on() -> None:
    program = "G0 X0\n#1=[1/0]\nG0 X#<none>\no1 while [1]\nG0 X1\no1 endwhile\nG0 Y1\nM2"
    found = scan_gcode(io.BytesIO(program.encode()), name="s.ngc", keep=lambda item: None)
    assert found.first is not None and found.first.line == 2
    assert found.refused is not None and [e.line for e in found.refused][:2] == [2, 3]


def test_compiled_lines_are_cached_by_text_and_their_errors_name_the_line() -> None:
    cache = LineCache()
    first = cache.compile("G0 X[#1 + 1]", name="a.ngc", line=3)
    assert cache.compile("G0 X[#1 + 1]", name="b.ngc", line=9) is first
    assert LineCache().compile("G0 X[#1 + 1]", name="a.ngc", line=3) is not first
    program = "o1 repeat [2]\n#1 = [#1 + 1]\no2 if [#1 GT 1]\nG0 X[1/[#1 - 2]]\n" \
              "o2 endif\no1 endrepeat"
    error = refusal(program)
    assert (error.line, error.col) == (4, 7) and "divide by zero" in error.message


# ------------------------------------------------------------------ memory
@pytest.mark.slow
def test_a_big_sub_runs_in_flat_memory(tmp_path: Path) -> None:
    """A sub of 300,000 lines (12 MB), called twice, under a 300 MiB address-space limit:
    its lines are kept in the line store (a temporary file), not in memory."""
    program = tmp_path / "big.ngc"
    with program.open("w") as out:
        out.write("G21 G90\nG0 X0 Y0 Z0\no1 sub\n")
        for index in range(300_000):
            out.write(f"G0 X{index % 97} (a comment to make the line long)\n")
        out.write("o1 endsub\no1 call\no1 call\nG0 Y#5420\nM2\n")
    code = ("import io, resource, sys\n"
            "resource.setrlimit(resource.RLIMIT_AS, (300 << 20, 300 << 20))\n"
            "from subtraj.gcode.reader import read_gcode\n"
            "last = None\n"
            "for item in read_gcode(open(sys.argv[1], 'rb'), name='big.ngc'):\n"
            "    last = item\n"
            "print(last.line)\n")
    done = subprocess.run([sys.executable, "-c", code, str(program)], capture_output=True,
                          timeout=600, env=dict(os.environ, SUBTRAJ_JIT="0",
                                                OPENBLAS_NUM_THREADS="1"))
    assert done.returncode == 0, done.stderr.decode()[-2000:]
    assert done.stdout.decode().strip() == "300008"


def test_no_module_state_survives_between_programs() -> None:
    """Two programs in one process: the second does not see the first's parameters or
    labels (each run has its own stage)."""
    run("#1 = 5\n#<a> = 1\no1 sub\no1 endsub")
    assert value("#1") == 0.0
    assert "not defined" in refusal("G0 X#<a>").message
    run("o1 sub\no1 endsub")  # the label again: no 'redefining'
    with pytest.raises(SubtrajError, match="seeking sub o1"):
        run("o1 call")
