"""Reading G-code from bytes (``read_gcode``): the same items as the line-by-line path, buffer
by buffer and with either lexer kernel; line ends; the codes verbatim items carry."""

from __future__ import annotations

import io
from pathlib import Path

import pytest

from subtraj.core.errors import InputError
from subtraj.core.toolpath import Run, Verbatim
from subtraj.gcode import source
from subtraj.gcode.interpreter import interpret
from subtraj.gcode.profiles import Profile, Writing, check_line
from subtraj.gcode.reader import read_gcode, runs_of

SAMPLES = Path(__file__).resolve().parent.parent / "samples"
PROGRAMS = sorted(p for p in SAMPLES.iterdir() if p.suffix in (".nc", ".ngc", ".tap"))


def _items(items: object) -> list[tuple[object, ...]]:
    out: list[tuple[object, ...]] = []
    for item in items:  # type: ignore[attr-defined]
        if isinstance(item, Run):
            out.append((item.points_mm.tobytes(), item.lines.tobytes(), item.continues,
                        item.feed_mm_min, item.skip_axes,
                        None if item.arcs is None else item.arcs.centre_mm.tobytes()))
        else:
            out.append((item.text, item.line))
    return out


def _from_bytes(data: bytes) -> list[tuple[object, ...]]:
    return _items(read_gcode(io.BytesIO(data), name="s.nc"))


def _line_by_line(data: bytes) -> list[tuple[object, ...]]:
    lines = data.decode("latin-1").split("\n")
    if lines[-1] == "":
        lines.pop()
    return _items(runs_of(interpret(lines, name="s.nc"), name="s.nc"))


@pytest.mark.parametrize("jit", ["0", "1"])
@pytest.mark.parametrize("path", PROGRAMS, ids=lambda p: p.name)
def test_bytes_give_the_items_of_the_line_by_line_path(
    path: Path, jit: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("SUBTRAJ_JIT", jit)  # the plain-Python and the compiled lexer
    data = path.read_bytes()
    expected = _line_by_line(data)
    assert _from_bytes(data) == expected
    monkeypatch.setattr(source, "BUFFER_BYTES", 333)  # lines cut by buffer ends
    assert _from_bytes(data) == expected


PROGRAM = b"G21 G90\nG0 X0 Y0 Z0\nM3 S1000 (spindle)\nG1 X1 F600\nX2 Y1\nX3\n\nM5\nM2"


@pytest.mark.parametrize("end", [b"\r\n", b"\r\r\n", b"\r"])
def test_crlf_cr_cr_lf_and_cr_only_files_read_as_lf(end: bytes) -> None:
    assert _from_bytes(PROGRAM.replace(b"\n", end)) == _from_bytes(PROGRAM)
    assert _from_bytes(PROGRAM + b"\n") == _from_bytes(PROGRAM)  # the last LF is optional
    assert _from_bytes(PROGRAM)[-1] == ("M2", 9)


def test_errors_name_the_line_in_a_later_buffer(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(source, "BUFFER_BYTES", 16)
    data = b"G21 G90\n" + b"G0 X1\n" * 50 + b"G0 X1 X#1\n"
    with pytest.raises(InputError) as error:
        _from_bytes(data)
    assert (error.value.line, error.value.col) == (52, 7)


def test_verbatim_items_carry_their_codes() -> None:
    items = list(read_gcode(io.BytesIO(b"G21 G90 G17\nG0 X0 Y0\nM3 S1000\n(c)\nG59.1\nM2\nX1\n"),
                            name="c.nc"))
    codes = [item.codes for item in items if isinstance(item, Verbatim)]
    assert codes == [("G21", "G90", "G17"), ("G0",), ("M3",), (), ("G59.1",), ("M2",), None]


def test_the_profile_check_reads_the_codes_given() -> None:
    profile = Profile(name="no-m3", writing=Writing(refuse=frozenset({"M3"})))
    check_line(profile, "M3 S1000", file="p.nc", line=4, codes=("M5",))  # trusts the codes
    with pytest.raises(InputError, match="does not accept M3") as error:
        check_line(profile, "S1000 M3", file="p.nc", line=4, codes=("M3",))
    assert (error.value.line, error.value.col) == (4, 7)
    with pytest.raises(InputError, match="does not accept M3"):
        check_line(profile, "S1000 M3", file="p.nc", line=4)  # no codes: the text is read
