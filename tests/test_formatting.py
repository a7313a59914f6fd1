"""The formatting kernel against Python's formatting, byte for byte: ``np.round`` then
``%.{d}f`` (G1 blocks), ``numbers.fixed`` (no ``-0``) and plain ``%.{d}f`` (CSV time and
feed); compiled, as plain Python, and by ``%`` (small outputs)."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from subtraj.core.jit import compiled
from subtraj.core.units import plain
from subtraj.gcode import formatting
from subtraj.gcode.formatting import FIXED, PLAIN, ROUNDED, Layout, format_table
from subtraj.gcode.numbers import fixed

pytestmark = pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")
COMPILED = compiled(formatting.format_rows)
FORMS = ["percent", "python-kernel"] + ([] if COMPILED is None else ["compiled"])
CASES = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _cell(value: float, decimals: int, mode: int) -> str:
    """One number as subtraj wrote it before the kernel: the reference."""
    if mode == ROUNDED:
        return f"{float(np.round(np.array([value]), decimals)[0] + 0.0):.{decimals}f}"
    return fixed(value, decimals) if mode == FIXED else f"{value:.{decimals}f}"


def _reference(values: np.ndarray, layout: Layout, tails: list[str],
               tail_of_row: np.ndarray) -> str:
    rows = []
    for r, row in enumerate(values.tolist()):
        cells = [f"{label}{_cell(v, d, m)}" for label, v, d, m
                 in zip(layout.labels, row, layout.decimals, layout.modes, strict=True)]
        tail = tails[tail_of_row[r]] if tail_of_row[r] >= 0 else ""
        rows.append(layout.prefix + "".join(cells) + tail + layout.end)
    return "".join(rows)


def _formatted(form: str, monkeypatch: pytest.MonkeyPatch) -> Callable[..., str]:
    """format_table as ``form``: by ``%``, the plain-Python kernel, the compiled kernel."""
    monkeypatch.setenv("SUBTRAJ_JIT", "0" if form == "percent" else "1")
    if form == "python-kernel":
        monkeypatch.setattr(formatting, "compiled", lambda function, check=True: function)
    return format_table


def _near_halves(decimals: int) -> st.SearchStrategy[float]:
    """Values at or next to k.5 units of the last digit, where rounding decides."""
    scale = 10.0 ** decimals

    def build(k: int, step: int) -> float:
        value = (k + 0.5) / scale
        for _ in range(abs(step)):
            value = math.nextafter(value, math.copysign(math.inf, step))
        return value

    return st.builds(build, st.integers(-10**12, 10**12), st.integers(-2, 2))


@st.composite
def tables(draw: st.DrawFn) -> tuple[np.ndarray, Layout, list[str], np.ndarray]:
    decimals = draw(st.integers(0, 9))
    columns = draw(st.integers(1, 4))
    value = st.one_of(
        st.floats(allow_nan=True, allow_infinity=True), st.floats(-1e4, 1e4),
        st.floats(-1e-3, 1e-3), _near_halves(decimals),
        st.sampled_from([0.0, -0.0, 1e15, -1e15, 4.4e15, 2.0**52, 0.615, 1.005, 2.675,
                         -1e-300, 0.5, 2.5, -2.5, 4.5e15 / 10.0**decimals]))
    rows = draw(st.integers(0, 12))
    values = np.array(draw(st.lists(st.lists(value, min_size=columns, max_size=columns),
                                    min_size=rows, max_size=rows)), dtype=np.float64)
    values = values.reshape(rows, columns)
    modes = tuple(draw(st.lists(st.sampled_from([ROUNDED, FIXED, PLAIN]), min_size=columns,
                                max_size=columns)))
    layout = Layout(draw(st.sampled_from(["", "G1"])),
                    tuple(draw(st.sampled_from([" X", ",", ""])) for _ in range(columns)),
                    (decimals,) * columns, modes, draw(st.sampled_from(["\n", "\r\n"])))
    tails = draw(st.sampled_from([[], [" F600.0"], [" F1.5", " F250.3423"]]))
    tail_of_row = np.array([draw(st.integers(-1, len(tails) - 1)) for _ in range(rows)],
                           dtype=np.int64)
    return values, layout, tails, tail_of_row


@pytest.mark.parametrize("form", FORMS)
@CASES
@given(tables())
def test_every_form_writes_what_python_wrote(
    form: str, table: tuple[np.ndarray, Layout, list[str], np.ndarray]
) -> None:
    values, layout, tails, tail_of_row = table
    with pytest.MonkeyPatch.context() as patch:
        got = _formatted(form, patch)(values, layout, tails, tail_of_row)
    assert got == _reference(values, layout, tails, tail_of_row)


@pytest.mark.parametrize("form", FORMS)
def test_long_tables_cross_buffer_ends(form: str, monkeypatch: pytest.MonkeyPatch) -> None:
    rng = np.random.default_rng(5)
    values = np.cumsum(rng.normal(0.0, 0.05, size=(5000, 3)), axis=0)
    values[::97, 1] = np.nan  # refused by the kernel: written by % in their place
    layout = Layout("G1", (" X", " Y", " Z"), (4, 4, 4), (ROUNDED,) * 3, "\n")
    tails = [" F100.0", " F2000.0"]
    tail_of_row = np.where(np.arange(5000) % 13 == 0, np.arange(5000) % 2, -1)
    monkeypatch.setattr(formatting, "_BUFFER_BYTES", 700)
    got = _formatted(form, monkeypatch)(values, layout, tails, tail_of_row)
    assert got == _reference(values, layout, tails, tail_of_row)


def test_the_kernel_reports_a_full_buffer_and_refused_rows() -> None:
    args: list[Any] = [np.array([[1.0], [1e20], [2.0]]), np.array([2]), np.array([FIXED]),
                       b"X\n", np.array([0, 1, 2]), b"", np.zeros(0, dtype=np.int64),
                       np.full(3, -1)]
    out = bytearray(64)
    assert formatting.format_rows(*args, out, 0, 3) == (1, 6, formatting.STATUS_RANGE)
    assert out[:6] == b"X1.00\n"
    assert formatting.format_rows(*args, out, 2, 3) == (3, 6, formatting.STATUS_DONE)
    assert formatting.format_rows(*args, bytearray(8), 2, 3) == (2, 0, formatting.STATUS_FULL)


def test_f_words_stand_where_the_written_feed_changes() -> None:
    """GcodeWriter.piece: F on a block where the feed as written differs from the one in
    force (two feeds that write the same word are one), carried from piece to piece."""
    import io

    from subtraj.core.stream import Piece
    from subtraj.core.toolpath import Run
    from subtraj.gcode.gcode_writer import GcodeWriter
    from subtraj.gcode.numbers import feed_text
    from subtraj.gcode.settings import make_settings

    rng = np.random.default_rng(2)
    run = Run.from_points(np.zeros((2, 3)))
    pieces = []
    for size in (40, 25, 1):
        points = np.cumsum(rng.normal(0.0, 0.1, size=(size + 1, 3)), axis=0)
        feeds = rng.choice([600.0, 600.0000001, 450.5, 333.33, 1200.0], size=size)
        pieces.append(Piece(points, feeds, 0.0, 4, run, None))  # type: ignore[arg-type]
    out = io.StringIO()
    writer = GcodeWriter(out, make_settings("gcode"), source_name="f.nc")
    expected, now = [], None
    for piece in pieces:
        writer.piece(piece)
        for point, feed in zip(piece.points_mm[1:].tolist(), piece.feed_mm_min.tolist(),
                               strict=True):
            row = "G1" + "".join(f" {axis}{_cell(v, 4, ROUNDED)}"
                                 for axis, v in zip("XYZ", point, strict=True))
            word = feed_text(feed)
            expected.append(row if word == now else f"{row} F{word}")
            now = word
    body = [line for line in out.getvalue().splitlines() if not line.startswith("(")]
    assert body == expected


@settings(max_examples=200, deadline=None)
@given(st.integers(min_value=0, max_value=2**32 - 1), st.integers(min_value=0, max_value=6),
       st.sampled_from([1.0, 25.4]), st.sampled_from([(), (2,)]))
def test_a_one_block_piece_is_written_as_the_arrays_write_it(seed: int, decimals: int,
                                                             unit_mm: float,
                                                             skip: tuple[int, ...]) -> None:
    """GcodeWriter writes a piece of one block in Python floats: the bytes of the array path,
    for steps shorter than the resolution, ties at the last digit, negative zeros, inches and
    an axis left out."""
    import dataclasses
    import io

    from subtraj.core.stream import Piece
    from subtraj.core.toolpath import Run
    from subtraj.gcode.gcode_writer import GcodeWriter
    from subtraj.gcode.settings import make_settings

    rng = np.random.default_rng(seed)
    run = dataclasses.replace(Run.from_points(np.zeros((2, 3))), unit_mm=unit_mm,
                              skip_axes=skip)
    pieces = []
    at = rng.normal(0.0, 50.0, size=3)
    for _ in range(30):
        kind = rng.integers(0, 4)
        move = rng.normal(0.0, [10.0, 1e-3, 10.0 ** -decimals, 0.0][kind], size=3)
        end = at + move
        if kind == 3:  # the double nearest a tie of the last digit written
            end[0] = (int(rng.integers(-2000, 2000)) + 0.5) / 10.0**decimals * unit_mm
        if rng.random() < 0.2:
            end[1] = -0.0
        feed = float(rng.choice([600.0, 600.0000001, 333.33, 1200.0]))
        pieces.append(Piece(np.array([at, end]), np.array([feed]), 0.0, decimals, run, None))
        at = end
    written = []
    for one_block in (True, False):
        out = io.StringIO()
        writer = GcodeWriter(out, make_settings("gcode"), source_name="f.nc")
        for piece in pieces:
            if one_block:
                writer.piece(piece)
            else:
                writer._blocks(piece, 1.0 / unit_mm)
        written.append((out.getvalue(), writer.blocks, writer._feed))
    assert written[0] == written[1]
    assert written[0][1] == len(pieces)


@pytest.mark.parametrize(("value", "digits", "text"), [
    (3490.2, 3, "3490"), (0.000123456, 3, "0.000123"), (2.5, 3, "2.5"), (1.0, 6, "1"),
    (1234567.0, 3, "1234567"), (9.9996, 3, "10"), (-4e-05, 3, "-0.00004"), (0.0, 3, "0"),
    (-1e-20, 3, "-0.00000000000000000001"),
])
def test_plain_numbers_never_have_an_exponent(value: float, digits: int, text: str) -> None:
    assert plain(value, digits) == text
