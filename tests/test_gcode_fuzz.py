"""Fuzzing the tokenizer and interpreter: whatever the input, only SubtrajError escapes, and
every event stream keeps one event per line with the line's own text."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from subtraj.core.errors import SubtrajError
from subtraj.gcode.events import Feed
from subtraj.gcode.interpreter import interpret
from subtraj.gcode.lexer import tokenize

FUZZ = settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _consume(lines: list[str]) -> None:
    try:
        events = list(interpret(lines, name="fuzz.nc"))
    except SubtrajError as error:
        assert error.file == "fuzz.nc" and error.line is not None
        assert 1 <= error.line <= len(lines)
        return
    assert [event.line for event in events] == list(range(1, len(lines) + 1))
    for event, line in zip(events, lines, strict=True):
        assert event.text == line.rstrip("\r\n")
        assert event.position_mm.shape == (3,)
        if isinstance(event, Feed):  # an unknown axis stays unknown: the move leaves it alone
            unknown = np.isnan(event.start_mm)
            assert (np.isnan(event.end_mm) == unknown).all() and not unknown.all()
            assert event.modal.feed_mm_min is not None and event.modal.feed_mm_min > 0


@FUZZ
@given(st.text(alphabet=st.characters(max_codepoint=255), max_size=80))
def test_any_latin1_line_tokenizes_or_raises_our_error(text: str) -> None:
    try:
        tokenize(text, name="fuzz.nc", line=1)
    except SubtrajError as error:
        assert error.line == 1 and error.col is not None and 1 <= error.col <= len(text) + 1


@FUZZ
@given(st.binary(max_size=400))
def test_binary_garbage_raises_only_our_error(data: bytes) -> None:
    _consume(data.decode("latin-1").split("\n"))


_real = st.one_of(
    st.integers(-2000, 2000).map(str),
    st.floats(-500, 500, allow_nan=False).map(lambda v: f"{v:.4f}"),
    st.sampled_from([".5", "-.25", "1.", "+3", "0", "-0", "1e3", "1..2", "-", "", "9" * 40]),
)
_word = st.one_of(
    st.builds(lambda c: f"G{c}", st.sampled_from(
        ["0", "1", "01", "2", "3", "4", "17", "18", "19", "20", "21", "28", "40", "41", "43",
         "49", "53", "54", "55", "59.1", "61", "64", "80", "81", "83", "90", "91", "90.1",
         "91.1", "92", "92.1", "93", "94", "98", "99", "5", "38.2", "7", "12"])),
    st.builds(lambda c: f"M{c}", st.sampled_from(
        ["0", "2", "3", "5", "6", "8", "9", "30", "61", "62", "70", "100"])),
    st.builds(lambda letter, value: f"{letter}{value}", st.sampled_from("XYZIJKRFPQLSTHDA"),
              _real),
    st.sampled_from(["(comment)", "(MSG, hi)", "; tail", "(open", "#1", "[1]", "O10", "@1",
                     "*5", "/", "%", "N10", "\t", "(Ø°)"]),
)
_line = st.lists(_word, max_size=6).map(" ".join)


@FUZZ
@given(st.lists(_line, min_size=1, max_size=25))
def test_plausible_gcode_raises_only_our_error(lines: list[str]) -> None:
    _consume(["G21 G90 G0 X0 Y0 Z0", "G1 F500", *lines])


_move = st.tuples(
    st.sampled_from(["G1", "", "G2", "G3", "G0", "G91 G1", "G90 G1"]),
    st.floats(-50, 50, allow_nan=False), st.floats(-50, 50, allow_nan=False),
    st.floats(-10, 10, allow_nan=False),
    st.sampled_from(["", " R5", " R-5", " I1 J1", " I-2 J0.5"]),
)


@FUZZ
@given(st.lists(_move, min_size=1, max_size=30))
def test_random_moves_stay_consistent(moves: list[tuple[str, float, float, float, str]]) -> None:
    lines = ["G21 G90 G0 X0 Y0 Z0", "G1 F300"]
    for code, x, y, z, centre in moves:
        arc = centre if code[-2:] in ("G2", "G3") else ""
        lines.append(f"{code} X{x:.3f} Y{y:.3f} Z{z:.3f}{arc}")
    try:
        events = list(interpret(lines, name="moves.nc"))
    except SubtrajError:
        return  # an arc the radius check refuses, an R arc too small for its chord
    for event in events:
        assert np.isfinite(event.position_mm).all()
        if isinstance(event, Feed) and event.kind == "arc":
            assert event.centre_mm is not None
            r1 = math.dist(event.centre_mm[:2], event.start_mm[:2])
            r2 = math.dist(event.centre_mm[:2], event.end_mm[:2])
            assert abs(r1 - r2) <= max(0.0283, 0.001 * max(r1, r2)) + 1e-9
