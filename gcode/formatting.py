"""Fixed-decimal text of number tables: the writers' G1 blocks and CSV rows, never ``%g``.

A :class:`Layout` says what a row is: a prefix, one label and number per column, an optional
tail (an F word, chosen per row) and the row end.  Each column's numbers are written with a
fixed count of decimals in one of three modes:

``ROUNDED`` (G1 blocks) — ``'%.{d}f' % (np.round(v, d) + 0.0)``: ``np.round`` computes
    ``rint(v * 10.0**d) / 10.0**d``; the kernel writes the integer ``n = rint(v * 10.0**d)``
    (the same product, ties to even) with the point put in.  That is the same text while
    ``|n| < 2**52``: r = fl(n / 10**d) is within half an ulp of n / 10**d, less than half a
    unit of the last digit, so ``%.{d}f`` of r is n / 10**d again.  ``+ 0.0``: no ``-0``.
``FIXED`` (:func:`~subtraj.gcode.numbers.fixed`, CSV coordinates) — ``'%.{d}f' % v`` (v's
    exact binary value rounded, ties to even), no ``-`` on a zero.  ``rint(fl(v * 10**d))``
    is wrong where the product's rounding lands on a half (``0.615 * 100`` is 61.5 though
    ``'%.2f' % 0.615`` is ``0.61``), so there the kernel takes the product's exact error
    (Dekker's two-product) into account: exact for ``|v * 10**d| < 2**52``.
``PLAIN`` (CSV time and feed) — ``'%.{d}f' % v``, the sign of a negative zero kept.

:func:`format_rows` is the kernel: plain Python that numba compiles unchanged, writing bytes
into a buffer with integer arithmetic.  :func:`format_table` runs it compiled for big outputs
(the one rule, :func:`subtraj.core.jit.use_compiled`, a row a step); small outputs are
written by Python's own ``%`` over the same layout, which the kernel reproduces byte for byte
(the kernel as plain Python takes 13 us a three-axis G1 row, ``%`` 0.7 us).  Rows the kernel
refuses (``|v| * 10**d >= 4.5e15``, inf, NaN) are written by ``%`` too.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from subtraj.core.jit import compiled, use_compiled
from subtraj.gcode.format_kernel import (
    DIGITS,
    FIXED,
    LIMIT,
    PLAIN,
    ROUNDED,
    STATUS_DONE,
    STATUS_FULL,
    STATUS_RANGE,
    format_rows,
)

__all__ = ["Layout", "format_table", "format_rows", "warm_up", "ROUNDED", "FIXED", "PLAIN",
           "STATUS_DONE", "STATUS_FULL", "STATUS_RANGE", "LIMIT"]

_BUFFER_BYTES = 1 << 20
_PERCENT_ROWS = 4096  # rows per % operation


@dataclass(frozen=True)
class Layout:
    """What one row is: ``prefix``, then per column ``labels[c]`` and its number (``modes[c]``
    with ``decimals[c]`` digits after the point, 0..22), then the row's tail, then ``end``."""

    prefix: str
    labels: tuple[str, ...]
    decimals: tuple[int, ...]
    modes: tuple[int, ...]
    end: str


def format_table(values: np.ndarray, layout: Layout, tails: Sequence[str] = (),
                 tail_of_row: np.ndarray | None = None) -> str:
    """The rows of ``values`` ((R, C) float64, one column per label) as ``layout`` says.

    tails : texts a row may end with (before ``layout.end``; ASCII); tail_of_row : (R,)
    int64 index into ``tails`` per row, -1 (or None for all rows): no tail."""
    rows = len(values)
    tail_index = (np.full(rows, -1, dtype=np.int64) if tail_of_row is None
                  else np.ascontiguousarray(tail_of_row, dtype=np.int64))
    kernel = compiled(format_rows, check=False) if use_compiled(rows) else None
    if kernel is None or rows == 0:
        return _percent(values, layout, tails, tail_index)
    decimals, modes, text, text_ends, cell_bytes = _layout_arrays(layout)
    tail_text, tail_ends, tail_bytes = _tail_arrays(tuple(tails))
    args = (np.ascontiguousarray(values, dtype=np.float64), decimals, modes, text, text_ends,
            tail_text, tail_ends, tail_index)
    row_bytes = cell_bytes + tail_bytes
    out = np.empty(min(_BUFFER_BYTES, rows * row_bytes) + row_bytes, dtype=np.uint8)
    parts = []
    row = 0
    while row < rows:
        row, size, status = kernel(*args, out, row, rows)
        parts.append(out[:size].tobytes().decode("ascii"))
        if status == STATUS_RANGE:
            parts.append(_percent(values[row : row + 1], layout, tails, tail_index[row:]))
            row += 1
    return "".join(parts)


@lru_cache(maxsize=64)
def _layout_arrays(layout: Layout) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:
    """The kernel's view of a layout (read-only arrays: decimals, modes, the text and where its
    parts end) and the most bytes a row's cells and texts take.  Made once per layout: a
    conversion writes thousands of small pieces in a handful of layouts."""
    text = "".join([layout.prefix, *layout.labels, layout.end]).encode("ascii")
    parts = (layout.prefix, *layout.labels, layout.end)
    arrays = (np.array(layout.decimals, dtype=np.int64), np.array(layout.modes, dtype=np.int64),
              np.frombuffer(text, dtype=np.uint8),
              np.cumsum([len(part) for part in parts]).astype(np.int64))
    for array in arrays:
        array.setflags(write=False)
    row_bytes = len(text) + sum(2 + max(DIGITS, places + 1) for places in layout.decimals)
    return (*arrays, row_bytes)


@lru_cache(maxsize=64)
def _tail_arrays(tails: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray, int]:
    """The tails' text, where each ends (read-only) and the longest's length."""
    text = np.frombuffer("".join(tails).encode("ascii"), dtype=np.uint8)
    ends = np.cumsum([len(tail) for tail in tails], dtype=np.int64)
    ends.setflags(write=False)
    return text, ends, max((len(tail) for tail in tails), default=0)


def _percent(values: np.ndarray, layout: Layout, tails: Sequence[str],
             tail_of_row: np.ndarray) -> str:
    """:func:`format_table` by Python's ``%`` (what the kernel reproduces)."""
    columns = []
    for c, (places, mode) in enumerate(zip(layout.decimals, layout.modes, strict=True)):
        column = values[:, c]
        if mode == ROUNDED:
            column = np.round(column, places) + 0.0
        elif mode == FIXED:
            column = _no_negative_zero(column, places)
        columns.append(column)
    row = layout.prefix + "".join(f"{label}%.{places}f" for label, places
                                  in zip(layout.labels, layout.decimals, strict=True))
    if len(tails) and (tail_of_row >= 0).any():  # one more cell per row: its tail, or ''
        row += "%s"
        columns.append(np.array(["", *tails], dtype=object)[tail_of_row + 1])
    row += layout.end
    parts = []
    for lo in range(0, len(values), _PERCENT_ROWS):
        table = np.empty((min(_PERCENT_ROWS, len(values) - lo), len(columns)),
                         dtype=object if len(columns) > len(layout.labels) else np.float64)
        for c, column in enumerate(columns):
            table[:, c] = column[lo : lo + len(table)]
        parts.append((row * len(table)) % tuple(table.ravel().tolist()))
    return "".join(parts)


def _no_negative_zero(column: np.ndarray, places: int) -> np.ndarray:
    """``column`` with +0.0 where ``%.{places}f`` would write ``-0.00..``."""
    small = (np.signbit(column)) & (np.abs(column) < 10.0 ** -places)
    if not small.any():
        return column
    column = column.copy()
    for index in np.flatnonzero(small).tolist():
        if not f"{column[index]:.{places}f}".strip("-0."):
            column[index] = 0.0
    return column


def warm_up() -> None:
    """Load the compiled formatter's machine code (:func:`subtraj.core.jit.preload`)."""
    fast = compiled(format_rows)
    if fast is not None:
        text = np.frombuffer(b"G1 X\n", dtype=np.uint8)
        fast(np.zeros((1, 1)), np.array([4]), np.array([ROUNDED]), text,
             np.array([2, 4, 5]), np.frombuffer(b" F1", dtype=np.uint8), np.array([3]),
             np.array([0]), np.empty(128, dtype=np.uint8), 0, 1)
