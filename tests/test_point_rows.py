"""Point-list rows read strictly (gcode/point_rows.py): every refusal names its line and
column, the fast path reads exactly what the checked reader reads, and an input's kind is
told by its content where its name does not tell it (stdin, no suffix, ``.txt``)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from subtraj.cli.inputs import kind_by_content, kind_by_name
from subtraj.core.errors import InputError
from subtraj.gcode import points
from subtraj.gcode.point_rows import cells, looks_like_gcode, looks_like_points, plain_value
from subtraj.gcode.points import read_point_run


def read(text: str) -> np.ndarray:
    run = read_point_run(text.splitlines(keepends=True), name="p.csv", closed=False)
    return np.asarray(run.points_mm[:, : run.dims])


def refused(text: str) -> tuple[int | None, int | None, str]:
    with pytest.raises(InputError) as err:
        read(text)
    assert err.value.file == "p.csv"
    return err.value.line, err.value.col, err.value.message


def test_cells_and_their_columns() -> None:
    assert cells("1, 2 ,3\n") == [("1", 1), ("2", 4), ("3", 7)]
    assert cells("1,,2") == [("1", 1), ("", 3), ("2", 4)]
    assert cells("1,2,") == [("1", 1), ("2", 3), ("", 5)]
    assert cells("  1\t 2  # a comment, with a comma") == [("1", 3), ("2", 6)]
    assert cells(" , ") == [("", 2), ("", 4)]
    assert cells("   \r\n") == [] and cells("# only a comment") == []
    assert cells("\t1\t 2 \t3\t") == [("1", 2), ("2", 5), ("3", 8)]  # a tab row
    assert cells("1\t\t2") == [("1", 1), ("", 3), ("2", 4)]  # a spreadsheet's empty cell
    assert cells("1 2\t3") == [("1 2", 1), ("3", 5)]


@pytest.mark.parametrize(("text", "line", "col", "message"), [
    ("0,0\n1,,2\n3,4\n", 2, 3, "an empty field (nothing between two separators)"),
    ("0,0\n1,2,\n3,4\n", 2, 5, "an empty field (nothing between two separators)"),
    ("0\t0\n1\t\t2\n3\t4\n", 2, 3, "an empty field (nothing between two separators)"),
    ("0,0\n,1\n3,4\n", 2, 1, "an empty field (nothing between two separators)"),
    ("x,y\n0,0,0\n", 2, 1, "row has 3 coordinates, the header (line 1) names 2"),
    ("# c\nx,y,z\n0,0\n", 3, 1, "row has 2 coordinates, the header (line 2) names 3"),
    ("0 0\n1 2 3\n", 2, 1, "row has 3 coordinates, earlier rows have 2"),
    ("y,x\n0,0\n", 1, 1, "the header names the columns y, x: a point list's columns are x, "
                         "y[, z], in this order"),
    ("x,z\n0,0\n", 1, 1, "the header names the columns x, z: a point list's columns are x, "
                         "y[, z], in this order"),
    ("0,0\n1_0,2\n", 2, 1, "'1_0' is not a plain decimal number (1.5, -2, 1e-3), as a point "
                           "list holds"),
    ("0,0\n1, 0x10\n", 2, 4, "'0x10' is not a number"),
    ("0,0\n1,inf\n", 2, 3, "'inf' is not a finite number"),
    ("0,0\n-nan 1\n", 2, 1, "'-nan' is not a finite number"),
    ("0,0\n1e999,1\n", 2, 1, "'1e999' is not a finite number"),
    ("0,0\n1 2,3\n", 2, 1, "'1 2' is not a number (a row with commas has one number between "
                           "two commas)"),
    ("G21\nG1 X1 Y2\n", 1, 1, "'G21' is not a number (if the input is a G-code program, give "
                              "--from gcode)"),
    ("(CamBam)\nG1 X1\n", 1, 1, "'(CamBam)' is not a number (if the input is a G-code "
                                "program, give --from gcode)"),
    ("0,0\n1,2\n3,٣\n", 3, 3, "'٣' is not a plain decimal number (1.5, -2, 1e-3), as a point "
                              "list holds"),
])
def test_a_bad_row_is_refused_where_it_is(text: str, line: int, col: int,
                                          message: str) -> None:
    assert refused(text) == (line, col, message)


def test_plain_decimals_in_every_form_are_read() -> None:
    text = "x_mm, y_mm\n1, -2\n+.5,5.\n1e-3,-2.5E+2\n0007,-0\n\n# end\n"
    assert read(text).tolist() == [[1.0, -2.0], [0.5, 5.0], [0.001, -250.0], [7.0, 0.0]]
    assert read("X(mm)\tY(mm)\tZ(mm)\n1\t2\t3\n4 \t5\t6\n").tolist() == [[1, 2, 3], [4, 5, 6]]


#: Tokens of every kind the two paths might read differently: plain decimals and the forms
#: that are not (Python's and numpy's own), blanks, separators.
TOKENS = st.sampled_from(["1", "-2.5", ".5", "5.", "+3", "1e3", "1E-2", "0", "1_0", "0x1", "1e",
                          "e5", "-", ".", "+-1", "1.2.3", "inf", "nan", "1e999", "", " ", "\t"])


@settings(max_examples=400, deadline=None)
@given(st.lists(st.lists(TOKENS, min_size=1, max_size=4), min_size=1, max_size=6),
       st.sampled_from([",", ", ", " ,", " ", "\t"]))
def test_the_fast_path_takes_only_what_the_checked_reader_reads_the_same(
        rows: list[list[str]], sep: str) -> None:
    """A block the fast path (numpy, at once) takes, the checked reader (cell by cell) reads
    to the same numbers; whatever else the fast path leaves to the checked reader."""
    body = [sep.join(row) + "\n" for row in rows]
    fast = points._parse_fast(body, 0)
    if fast is None:
        return
    values, offsets = points._parse_checked(body, 1, points._State(), "p.csv")
    assert values.tolist() == fast[0].tolist() and offsets.tolist() == fast[1].tolist()


def test_plain_value() -> None:
    assert [plain_value(c) for c in ("1.5", "-0", "1e3", "1_0", "inf", "1e999", "")] == [
        1.5, 0.0, 1000.0, None, None, None, None]


def test_an_input_by_its_content() -> None:
    cambam = "( CamBam 1.0 )\nG21 G90\nG0 X0 Y0\n"
    points = "x,y\n0,0\n1,1\n"
    assert looks_like_gcode(cambam) and looks_like_gcode("%\nG1 X1\n")
    assert looks_like_gcode("\n\nN10 G1 X1\n") and looks_like_gcode("X1.5 Y2")
    assert not looks_like_gcode(points) and not looks_like_gcode("1 2\n")
    assert looks_like_points(points) and looks_like_points("1,,2\n3,4\n")  # the reader says
    assert not looks_like_points(cambam)
    assert kind_by_name("part.txt", None) is None and kind_by_name("part.csv", None) == "points"
    assert kind_by_name("part.txt", "points") == "points"
    assert kind_by_content("part.txt", cambam) == "gcode"
    assert kind_by_content("part.txt", points) == "points"
    assert kind_by_content("part.txt", "0,,0\n1,1\n") == "points"  # refused as a point list
    assert kind_by_content("-", "G1 X1\n") == "gcode" and kind_by_content("-", "1 2\n") == "points"
