"""The G-code tokenizer: words, columns, comments, markers, and every refusal with its column."""

from __future__ import annotations

import pytest

from subtraj.core.errors import InputError
from subtraj.gcode.lexer import tokenize


def test_words_without_spaces_keep_their_columns() -> None:
    block = tokenize("N210G1X.796Y.6845", name="f.nc", line=3)
    assert block.number == 210
    assert block.g == [10]
    assert block.words == {"X": 0.796, "Y": 0.6845}
    assert block.where("X") == (7, "X.796")
    assert block.where("Y") == (12, "Y.6845")
    assert block.where("G10") == (5, "G1")


def test_lower_case_signs_dots_tabs() -> None:
    block = tokenize("g01\tx-1.\ty+.5 z-.25 f1200.")
    assert block.g == [10]
    assert block.words == {"X": -1.0, "Y": 0.5, "Z": -0.25, "F": 1200.0}


def test_decimal_g_and_m_codes_are_tenths() -> None:
    block = tokenize("G90.1 G59.3 G0 M3 M30")
    assert block.g == [901, 593, 0]
    assert block.m == [30, 300]


def test_spaces_inside_words_as_linuxcnc_reads_them() -> None:
    block = tokenize("G0 X 1 . 5 Y - 2")
    assert block.words == {"X": 1.5, "Y": -2.0}
    assert block.where("X")[0] == 4


def test_comments_do_not_hide_words_after_them() -> None:
    block = tokenize("G1 X1 (cut here) Y2 F300 ; the end (not a comment start")
    assert block.words == {"X": 1.0, "Y": 2.0, "F": 300.0}
    assert block.comments == ["cut here", " the end (not a comment start"]
    assert not block.active


@pytest.mark.parametrize("text", ["(MSG, tool change)", "G0 X1 (debug,x=1)", "( PRINT, hi)",
                                  "(LOGOPEN,log.txt)", "(PROBEOPEN probe.txt)"])
def test_active_comments_are_flagged(text: str) -> None:
    assert tokenize(text).active


def test_markers_block_delete_and_line_number() -> None:
    assert tokenize("%").percent
    assert tokenize("  % (start)").percent
    block = tokenize("/N20 G0 X1")
    assert block.block_delete and block.number == 20 and block.g == [0]
    assert tokenize("").empty and tokenize("   \t").empty and tokenize("(only)").empty
    assert tokenize("N10").empty  # a line number alone does nothing
    program = tokenize("O1001 (BRACKET)")  # a Fanuc-style program number, as LinuxCNC allows
    assert program.program == 1001 and program.empty and program.comments == ["BRACKET"]


def test_latin1_in_comments_and_crlf() -> None:
    block = tokenize("G0 X1 (Ø 6 mm, 90° tip)\r")
    assert block.text == "G0 X1 (Ø 6 mm, 90° tip)"
    assert block.comments == ["Ø 6 mm, 90° tip"]
    assert block.words == {"X": 1.0}


def test_utf8_comments_read_as_latin1_pass_through() -> None:
    text = "G0 X1 (Ø 6 mm – 90°) ; ü".encode().decode("latin-1")  # bytes 0x80-0x9f inside
    block = tokenize(text)
    assert block.words == {"X": 1.0}
    assert block.comments[0].encode("latin-1").decode() == "Ø 6 mm – 90°"
    assert tokenize("(\x98 only)").empty


def test_checksum_is_checked() -> None:
    body = "N12 G1 X5"
    checksum = 0
    for char in body:
        checksum ^= ord(char)
    assert tokenize(f"{body}*{checksum}").words == {"X": 5.0}
    with pytest.raises(InputError, match="checksum") as err:
        tokenize(f"{body}*{(checksum + 1) % 256}", name="p.gcode", line=4)
    assert (err.value.line, err.value.col) == (4, len(body) + 1)


@pytest.mark.parametrize(
    ("text", "col", "fragment"),
    [
        ("G1 X1..2 Y3", 4, "'X1..2'"),
        ("G1 X Y3", 4, "bad number in 'X'"),
        ("G1 X- Y3", 4, "'X-'"),
        ("G1 X1.2.3", 4, "'X1.2.3'"),
        ("G0 X" + "9" * 400, 4, "out of range"),
        ("G0 X1 (open", 7, "unclosed comment"),
        ("G0 (a (b) c)", 7, "nested comment"),
        ("G0 X1 \x00", 7, "control character 0x00"),
        ("G0 X1\x1bY2", 6, "control character 0x1b"),
        ("G0 X1 (ab\x07c)", 10, "control character 0x07"),
        ("G0 X1\rY2", 6, "control character 0x0d"),
        ("G0 X°", 4, "bad number"),
        ("G0 X1 Ø", 7, "outside a comment"),
        ("G0 X#1", 5, "'#' parameter: a line of the language"),
        ("#1=2", 1, "'#' parameter"),
        ("G0 X[1+2]", 5, "expression"),
        ("O100 sub", 1, "O-word"),
        ("o100 if [#1 gt 2]", 1, "O-word"),
        ("O1001 G0 X1", 1, "O-word"),
        ("O1001 (part) G0 X1", 1, "holds nothing else"),
        ("G0 @1 ^2", 4, "polar"),
        ("G0 X1 / Y2", 7, "first character"),
        ("N10 /G0 X7", 5, "first character"),
        ("G0 X1 %", 7, "alone"),
        ("% G0", 3, "after the '%'"),
        ("G0 X1 X2", 7, "more than one X word"),
        ("G0 X1 N2", 7, "must come first"),
        ("G1.55 X1", 1, "unknown G code"),
        ("G0 X1 *", 7, "bad checksum"),
        ("G0 X1 $", 7, "bad character '$'"),
    ],
)
def test_refusals_name_line_and_column(text: str, col: int, fragment: str) -> None:
    with pytest.raises(InputError) as err:
        tokenize(text, name="bad.nc", line=7)
    assert (err.value.file, err.value.line, err.value.col) == ("bad.nc", 7, col)
    assert fragment in err.value.message
    assert str(err.value).startswith(f"bad.nc:7:{col}: ")
