"""The fixed-decimal row writer of :mod:`subtraj.gcode.formatting`: :func:`format_rows`,
plain Python over numpy arrays and bytes that numba compiles unchanged (built ahead of time
with the package, or at run time: :mod:`subtraj.core.jit`).  This module imports nothing
of subtraj, so that the build can compile it from the source tree."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["format_rows", "write_number", "powers", "ROUNDED", "FIXED", "PLAIN",
           "STATUS_DONE", "STATUS_FULL", "STATUS_RANGE", "LIMIT", "DIGITS"]

ROUNDED = 0  #: G1 blocks: np.round(v, d) + 0.0, then %.{d}f
FIXED = 1  #: numbers.fixed: %.{d}f of v, no '-' on a zero
PLAIN = 2  #: %.{d}f of v, '-' kept on -0.0 and on negatives that round to zero

STATUS_DONE = 0  #: every row asked for is written
STATUS_FULL = 1  #: the buffer is full: rows up to the returned row are written
STATUS_RANGE = 2  #: the returned row holds a value the kernel does not write (not written)

#: |v| * 10**d must stay below this (< 2**52: every integer up to it is an exact double).
LIMIT = 4.5e15
SPLIT = 134217729.0  # 2**27 + 1, Dekker's splitting constant for doubles
DIGITS = 16  # digits of an integer below LIMIT



def powers() -> tuple[np.ndarray, np.ndarray]:
    """(10.0**k for k = 0..22 (every one exact), 10**k for k = 0..16 as int64): the tables
    :func:`write_number` takes."""
    pow10 = np.empty(23)
    tens = np.empty(17, dtype=np.int64)
    p = 1.0
    for k in range(23):  # exact: every power up to 1e22 is a double
        pow10[k] = p
        if k < 17:
            tens[k] = 10**k
        p *= 10.0
    return pow10, tens


def write_number(out: Any, pos: int, v: float, d: int, mode: int, pow10: np.ndarray,
                 tens: np.ndarray) -> int:
    """``v`` with ``d`` digits after the point in ``mode`` (ROUNDED, FIXED or PLAIN) into
    ``out`` from byte ``pos``; returns the byte after it, or -1 (nothing written) where
    ``|v| * 10**d`` is not below LIMIT (inf and NaN included).  pow10, tens: :func:`powers`."""
    scale = float(pow10[d])
    x = v * scale
    if not abs(x) < LIMIT:
        return -1
    n = int(np.rint(x))  # ties to even, as np.round
    if mode != ROUNDED:
        half = x - n
        if half == 0.5 or half == -0.5:
            # x is at a half: the exact v * scale = x + y decides (Dekker)
            cv = SPLIT * v
            vh = cv - (cv - v)
            vl = v - vh
            cs = SPLIT * scale
            sh = cs - (cs - scale)
            sl = scale - sh
            y = ((vh * sh - x) + vh * sl + vl * sh) + vl * sl
            if half == 0.5 and y > 0.0:
                n += 1
            elif half == -0.5 and y < 0.0:
                n -= 1
    negative = n < 0
    if mode == PLAIN:
        negative = v < 0.0 or (v == 0.0 and math.copysign(1.0, v) < 0.0)
    if n < 0:
        n = -n
    if negative:
        out[pos] = 45
        pos += 1
    width = 1  # digits of n, at least d + 1, and the point
    while width < DIGITS and n >= tens[width]:
        width += 1
    if width < d + 1:
        width = d + 1
    if d > 0:
        width += 1
    k = pos + width - 1
    for _ in range(d):
        out[k] = 48 + n % 10
        n //= 10
        k -= 1
    if d > 0:
        out[k] = 46
        k -= 1
    while k >= pos:
        out[k] = 48 + n % 10
        n //= 10
        k -= 1
    return pos + width

def format_rows(
    values: np.ndarray,
    decimals: np.ndarray,
    modes: np.ndarray,
    text: Any,
    text_ends: np.ndarray,
    tails: Any,
    tail_ends: np.ndarray,
    tail_of_row: np.ndarray,
    out: Any,
    row0: int,
    row1: int,
) -> tuple[int, int, int]:
    """Write rows ``row0 .. row1 - 1`` of a number table into ``out`` from byte 0.

    values : (R, C) float64.  decimals, modes : (C,) int64 per column.
    text : (T,) uint8 (``bytes`` for plain Python): the labels back to back; text_ends :
        (C + 2,) int64, the ends of the prefix, of each column's label and of the row end.
    tails : (U,) uint8 (or ``bytes``): the tails back to back, tail t ending at
        ``tail_ends[t]`` ((N,) int64; tail 0 starts at 0); tail_of_row : (R,) int64, the tail
        of each row, -1 for none.
    out : (B,) uint8 buffer (``bytearray`` for plain Python).
    Returns (row, n_bytes, status): the first row not written, the bytes written (whole rows)
    and ``STATUS_DONE``, ``STATUS_FULL`` (flush and call again) or ``STATUS_RANGE`` (``row``
    holds a value the kernel does not write).
    """
    n_cells = len(decimals)
    capacity = len(out)
    pow10, tens = powers()
    longest = 0
    for t in range(len(tail_ends)):
        longest = max(longest, tail_ends[t] - (tail_ends[t - 1] if t > 0 else 0))
    bound = text_ends[n_cells + 1] + longest
    for c in range(n_cells):
        bound += 2 + max(DIGITS, decimals[c] + 1)
    pos = 0
    row = row0
    while row < row1:
        if pos + bound > capacity:
            return row, pos, STATUS_FULL
        start = pos
        for k in range(text_ends[0]):
            out[pos] = text[k]
            pos += 1
        for c in range(n_cells):
            for k in range(text_ends[c], text_ends[c + 1]):
                out[pos] = text[k]
                pos += 1
            pos = write_number(out, pos, float(values[row, c]), decimals[c], modes[c], pow10,
                               tens)
            if pos < 0:
                return row, start, STATUS_RANGE
        tail = tail_of_row[row]
        if tail >= 0:
            for k in range(tail_ends[tail - 1] if tail > 0 else 0, tail_ends[tail]):
                out[pos] = tails[k]
                pos += 1
        for k in range(text_ends[n_cells], text_ends[n_cells + 1]):
            out[pos] = text[k]
            pos += 1
        row += 1
    return row, pos, STATUS_DONE
