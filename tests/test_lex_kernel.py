"""The lexer's kernel and its tables: the plain-Python and the compiled kernel give the same
tables; numbers are bit for bit Python's ``float()``; line ends, flags and chunks."""

from __future__ import annotations

import decimal
import math
import struct
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from subtraj.core.errors import InputError
from subtraj.core.jit import compiled
from subtraj.gcode import lex_kernel as k
from subtraj.gcode.lexer import lex_buffer, tokenize

HERE = Path(__file__).resolve().parent
PROGRAMS = sorted(p for p in (HERE.parent / "samples").iterdir()
                  if p.suffix in (".nc", ".ngc", ".tap"))
PROGRAMS += sorted((HERE / "golden").glob("gcode-*/input.*"))
COMPILED = compiled(k.lex)
KERNELS = [k.lex] if COMPILED is None else [k.lex, COMPILED]
CASES = settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _tables(data: bytes, kernel: Any, lines: int = 64) -> list[tuple[Any, ...]]:
    """Every chunk's tables, values as bits (NaN compares equal)."""
    return [(chunk.first_line, chunk.lines.tobytes(), chunk.words.tobytes(),
             chunk.values.tobytes(), chunk.comments.tobytes())
            for chunk in lex_buffer(data, 1, kernel, lines)]


def _agree(data: bytes) -> None:
    if COMPILED is not None:
        assert _tables(data, COMPILED) == _tables(data, k.lex)


@pytest.mark.skipif(COMPILED is None, reason="numba is not installed")
@pytest.mark.parametrize("path", PROGRAMS, ids=lambda p: p.name)
def test_both_kernels_give_the_same_tables_on_the_samples(path: Path) -> None:
    _agree(path.read_bytes())


_letters = st.sampled_from("GXYZFIJKRSPMNTQLHDEABCUVWOgxyzfmnoe")
_numbers = st.one_of(
    st.integers(-9999, 99999).map(str),
    st.builds(lambda a, b: f"{a}.{b}", st.integers(-999, 999), st.integers(0, 99999)),
    st.sampled_from(["", "-", "+", ".", "1..2", "-.", "1.2.3", "9" * 30, "1" * 20 + ".5",
                     "-0", "1.05", " 1 . 5", "- 2"]),
)
_pieces = st.one_of(
    st.builds("".join, st.tuples(_letters, _numbers)),
    st.sampled_from(["", " ", "\t", "(c)", "(MSG, x)", "(a (b)", "(x", ";t", "*12", "/", "%",
                     "O1001", "#", "[", "@", "$", "\x00", "\r", "\x85", "\xe9", "(\xe9\xff)"]),
)


@pytest.mark.skipif(COMPILED is None, reason="numba is not installed")
@CASES
@given(st.lists(st.lists(_pieces, max_size=8).map("".join), min_size=1, max_size=20),
       st.sampled_from(["\n", "\r\n", "\r\r\n"]))
def test_both_kernels_give_the_same_tables_on_any_line(lines: list[str], end: str) -> None:
    _agree(end.join(lines).encode("latin-1"))


@st.composite
def decimal_strings(draw: st.DrawFn) -> str:
    """Decimal numbers as CAM writes them, near the kernel's exactness limits and halfway
    between neighbouring doubles."""
    sign = draw(st.sampled_from(["", "-", "+"]))
    kind = draw(st.integers(0, 3))
    if kind == 0:
        whole = draw(st.text(alphabet="0123456789", max_size=45))
        frac = draw(st.text(alphabet="0123456789", max_size=45))
    elif kind == 1:  # a double written out, maybe padded
        text = f"{draw(st.floats(0, 1e25)):.25f}".rstrip("0")
        whole, _, frac = text.partition(".")
        frac += "0" * draw(st.integers(0, 5))
    elif kind == 2:  # 15-19 digits, 2**53, 10**22
        mantissa = draw(st.one_of(st.integers(0, 2**64), st.integers(2**53 - 50, 2**53 + 50)))
        text = str(mantissa)
        shift = draw(st.integers(0, len(text) + 25))
        text = "0" * max(0, shift - len(text)) + text
        whole, frac = text[:len(text) - shift], text[len(text) - shift:]
    else:  # halfway between two doubles: exactly, or cut to 15-20 digits
        value = draw(st.floats(min_value=1e-30, max_value=1e30))
        upper = math.nextafter(value, math.inf)
        with decimal.localcontext() as context:
            context.prec = 2000
            middle = (decimal.Decimal(value) + decimal.Decimal(upper)) / 2
            if draw(st.booleans()):
                context.prec = draw(st.integers(15, 20))
                middle = +middle
        whole, _, frac = format(middle, "f").partition(".")
    return f"{sign}{whole or '0'}{'.' if frac else ''}{frac}"


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(decimal_strings(), min_size=1, max_size=20))
@example(["0.1", "9007199254740993", "123456789012345678", "0.30000000000000004",
          "179769313486231570" + "0" * 291, "1" + "0" * 309, "4.35", "0." + "0" * 330 + "5"])
def test_numbers_are_bit_identical_to_float(numbers: list[str]) -> None:
    data = "\n".join(f"X{number}" for number in numbers).encode()
    for kernel in KERNELS:
        chunk = next(lex_buffer(data, 1, kernel))
        for index, number in enumerate(numbers):
            error = chunk.error(index, "f.nc")
            if math.isinf(float(number)):
                assert error is not None and "out of range" in error.message
                continue
            assert error is None
            assert struct.pack("<d", chunk.values[index]) == struct.pack("<d", float(number))


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 2**53), st.integers(0, 22), st.sampled_from(["", "-"]))
def test_short_numbers_are_converted_by_the_kernel(mantissa: int, places: int,
                                                   sign: str) -> None:
    text = str(mantissa).rjust(places + 1, "0")
    number = f"{sign}{text[:len(text) - places]}.{text[len(text) - places:]}"
    for kernel in KERNELS:
        chunk = next(lex_buffer(f"X{number}".encode(), 1, kernel))
        assert chunk.words[0, k.W_FLAGS] == 0
        assert struct.pack("<d", chunk.values[0]) == struct.pack("<d", float(number))


@pytest.mark.parametrize("kernel", KERNELS)
def test_the_word_and_comment_tables(kernel: Any) -> None:
    data = b"G1 X1\n  n7 g 2 y-.5 (c) i 1\n"
    chunk = next(lex_buffer(data, 1, kernel))
    w = chunk.words
    assert w[:, k.W_LINE].tolist() == [0, 0, 1, 1, 1, 1]
    assert bytes(w[:, k.W_LETTER].astype(np.uint8)) == b"GXNGYI"
    assert w[:, k.W_COL].tolist() == [1, 4, 3, 6, 10, 19]
    assert [data[a:b] for a, b in w[:, [k.W_START, k.W_END]]] == [
        b"G1", b"X1", b"n7", b"g 2", b"y-.5", b"i 1"]
    assert chunk.values.tolist() == [1.0, 1.0, 7.0, 2.0, -0.5, 1.0]
    comment = chunk.comments[0]
    assert data[comment[k.C_START]:comment[k.C_END]] == b"c" and comment[k.C_LINE] == 1


@pytest.mark.parametrize("kernel", KERNELS)
def test_line_flags(kernel: Any) -> None:
    lines = ["/N12 G1 X5", "%", "O1001 (P)", "(MSG, hi \xe9)", "G1 X1.234567890123456789",
             "", "N5", "X1 X2"]
    chunk = next(lex_buffer("\n".join(lines).encode("latin-1"), 1, kernel))
    assert chunk.lines[:, k.L_FLAGS].tolist() == [
        k.LF_BLOCK_DELETE, k.LF_PERCENT | k.LF_EMPTY, k.LF_PROGRAM | k.LF_EMPTY,
        k.LF_ACTIVE | k.LF_EMPTY, k.LF_SLOW, k.LF_EMPTY, k.LF_EMPTY, 0]
    assert chunk.lines[2, k.L_PROGRAM] == 1001
    assert chunk.lines[7, k.L_ERROR] == k.ERR_REPEATED and chunk.lines[7, k.L_ERROR_COL] == 4


@pytest.mark.parametrize("kernel", KERNELS)
def test_line_ends_lf_crlf_and_cr_cr_lf(kernel: Any) -> None:
    data = b"G0 X1\nG0 X2\r\nG0 X3\r\r\nG0 X4\r\nG0 X5"
    chunk = next(lex_buffer(data, 1, kernel))
    assert chunk.texts() == ["G0 X1", "G0 X2", "G0 X3", "G0 X4", "G0 X5"]
    assert all(chunk.error(index, "f.nc") is None for index in range(5))
    inner = next(lex_buffer(b"G0 X1\rY2\n", 1, kernel))  # a CR inside a line is refused
    assert str(inner.error(0, "f.nc")) == "f.nc:1:6: control character 0x0d (binary data?)"


@pytest.mark.parametrize("kernel", KERNELS)
def test_chunks_grow_and_count_lines_on(kernel: Any) -> None:
    many = " ".join(["G1"] * 500) + " " + "".join(f"({i})" for i in range(300))
    data = "\n".join([many, "G1 X1", "", "G0 Y2", many]).encode()
    chunks = list(lex_buffer(data, 10, kernel, lines=2))
    assert [chunk.first_line for chunk in chunks] == [10, 12, 14]
    assert [len(chunk) for chunk in chunks] == [2, 2, 1]
    assert len(chunks[0].words) == 502 and len(chunks[0].comments) == 300
    assert chunks[1].block(1, "f.nc").words == {"Y": 2.0}


def test_an_overflowing_g_code_is_an_unknown_code() -> None:
    with pytest.raises(InputError, match="unknown G code") as error:
        tokenize("G" + "9" * 308)
    assert error.value.col == 1


def test_text_outside_latin1_is_refused_where_it_stands() -> None:
    with pytest.raises(InputError, match="'€' \\(0x20ac\\) outside a comment") as error:
        tokenize("G0 X1 €", name="u.nc", line=3)
    assert (error.value.line, error.value.col) == (3, 7)
    assert tokenize("G0 X1 (€ 5)").comments == ["€ 5"]
