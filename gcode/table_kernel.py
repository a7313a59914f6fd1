"""The lines of a table of pieces in one call: :func:`write_table`.

What :class:`~subtraj.gcode.gcode_writer.GcodeWriter` writes for a
:class:`~subtraj.core.batch.pieces.PieceTable` (its runs' ``run_start``, ``piece`` and
``run_end``, and the verbatim blocks between them), in the same bytes: the path mode line
where a piece's differs from the one in force, one ``G1`` block per point after the first
with the axes that move within the piece (all the run's axes, and the last point alone,
where none does), its numbers rounded as ``np.round`` does
(:func:`~subtraj.gcode.format_kernel.write_number`), the F word on the first block that
changes it, ``G90`` / ``G91`` around an incremental program's runs, and before a verbatim
block that moves the tool, the program's own path mode where a run changed it.  The texts
(line end, ``G90``, ``G91``, path mode lines, F words, verbatim lines) come made, as bytes.

Plain Python that numba compiles unchanged; it imports nothing of subtraj but other kernels,
so that the build compiles it from the source tree (:mod:`subtraj.core.jit`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .format_kernel import DIGITS, ROUNDED, powers, write_number

__all__ = ["write_table", "piece_bytes", "T_NEWLINE", "T_G90", "T_G91", "F_BEGINS", "F_ENDS",
           "F_INCREMENTAL", "FLAGS", "S_RUN", "S_PIECE", "S_PHASE", "S_MODE", "S_FEED",
           "S_RESTORE", "S_VERBATIM", "S_BLOCKS", "STATE", "TABLE_DONE", "TABLE_FULL",
           "TABLE_RANGE"]

# the fixed texts: the line end, then G90 and G91
T_NEWLINE, T_G90, T_G91 = range(3)
# the columns of ``run_flags``: the table holds the run's start, its end; the run is in G91
F_BEGINS, F_ENDS, F_INCREMENTAL = range(3)
FLAGS = 3
# the entries of ``state``: the next run, its next piece, whether its start is written; the
# path mode line in force, the F word in force, the path mode to restore before the next
# verbatim block that moves (each a text; -1: none); the next verbatim block; blocks written
S_RUN, S_PIECE, S_PHASE, S_MODE, S_FEED, S_RESTORE, S_VERBATIM, S_BLOCKS = range(8)
STATE = 8
#: write_table's results: all written; the buffer is full (write it out, call again); a
#: number the kernel does not write (nothing of that piece is written).
TABLE_DONE, TABLE_FULL, TABLE_RANGE = range(3)

_AXIS = (88, 89, 90)  # X Y Z


def _text(out: Any, pos: int, texts: Any, ends: np.ndarray, t: int) -> int:
    """Text ``t`` into ``out`` from ``pos``; returns the byte after it."""
    for k in range(ends[t - 1] if t > 0 else 0, ends[t]):
        out[pos] = texts[k]
        pos += 1
    return pos


def piece_bytes(rows: int, dims: int, decimals: int, longest_text: int) -> int:
    """The most bytes a piece of ``rows`` blocks of ``dims`` axes takes (with its path mode
    line and its F word, each at most ``longest_text`` bytes, and the line ends)."""
    row = 2 + dims * (3 + max(DIGITS, decimals + 1)) + 2 * longest_text
    return rows * row + 2 * longest_text


def _verbatims(until: int, verbatim_at: np.ndarray, verbatim_text: np.ndarray,
               verbatim_moves: np.ndarray, texts: Any, ends: np.ndarray, longest: int,
               state: np.ndarray, out: Any, pos: int) -> tuple[int, bool]:
    """The verbatim blocks placed before run ``until`` (all that are left: ``until`` past the
    last run) from ``state[S_VERBATIM]`` on; (the byte after them, whether all went)."""
    capacity = len(out)
    while state[S_VERBATIM] < verbatim_at.shape[0] and verbatim_at[state[S_VERBATIM]] <= until:
        if pos + 4 * longest > capacity:
            return pos, False
        v = state[S_VERBATIM]
        if state[S_RESTORE] >= 0 and verbatim_moves[v]:
            pos = _text(out, pos, texts, ends, state[S_RESTORE])
            pos = _text(out, pos, texts, ends, T_NEWLINE)
            state[S_RESTORE] = -1
            state[S_MODE] = -1
        pos = _text(out, pos, texts, ends, verbatim_text[v])
        pos = _text(out, pos, texts, ends, T_NEWLINE)
        state[S_VERBATIM] = v + 1
    return pos, True


def write_table(points: np.ndarray, starts: np.ndarray, decimals: np.ndarray,
                mode: np.ndarray, steps: np.ndarray, run_first: np.ndarray,
                run_scale: np.ndarray, run_axes: np.ndarray, run_flags: np.ndarray,
                run_feed: np.ndarray, run_restore: np.ndarray, verbatim_at: np.ndarray,
                verbatim_text: np.ndarray, verbatim_moves: np.ndarray, texts: Any,
                text_ends: np.ndarray, state: np.ndarray, out: Any) -> tuple[int, int]:
    """Write the table from ``state`` on into ``out`` from byte 0; returns (bytes written,
    TABLE_DONE / TABLE_FULL / TABLE_RANGE); ``state`` (STATE,) int64 is read and advanced
    (the ``S_*`` entries), so a call after TABLE_FULL goes on where this one stopped.

    points : (Q, D) float64 mm, piece i's at ``starts[i] .. starts[i + 1] - 1`` (starts
    (N + 1,)); decimals (N,) its digits; mode (N,) its path mode line (a text; -1: none);
    steps : (23,) ``10.0 ** -d`` for each d.  run_first (R + 1,) each run's first piece;
    run_scale (R,) output units per mm; run_axes (R, D) uint8, 1 where the run may write
    the axis; run_flags (R, FLAGS) int64; run_feed (R,) its F word (a text, ``" F600.0"``;
    -1 for a run without pieces here); run_restore (R,) the path mode to restore after it
    (a text; -1: none).  verbatim_at (V,) the run each verbatim block comes before (R: after
    the last), non-decreasing; verbatim_text (V,) its line (a text); verbatim_moves (V,)
    uint8, 1 where it moves the tool.  texts : (T,) uint8 (``bytes`` for plain Python),
    text t ending at ``text_ends[t]``.  out : (B,) uint8 buffer (``bytearray`` for plain
    Python) with room for the largest piece (:func:`piece_bytes`) and four of the longest
    text."""
    pow10, tens = powers()
    dims = points.shape[1]
    capacity = len(out)
    longest = 0
    for t in range(text_ends.shape[0]):
        longest = max(longest, text_ends[t] - (text_ends[t - 1] if t > 0 else 0))
    runs = run_first.shape[0] - 1
    moved = np.zeros(dims, dtype=np.uint8)
    pos = 0
    while state[S_RUN] < runs:
        r = state[S_RUN]
        flags = run_flags[r]
        if state[S_PHASE] == 0:
            pos, done = _verbatims(r, verbatim_at, verbatim_text, verbatim_moves, texts,
                                   text_ends, longest, state, out, pos)
            if not done or pos + 2 * longest > capacity:
                return pos, TABLE_FULL
            if flags[F_BEGINS]:
                state[S_FEED] = -1
                state[S_RESTORE] = -1
                if flags[F_INCREMENTAL]:
                    pos = _text(out, pos, texts, text_ends, T_G90)
                    pos = _text(out, pos, texts, text_ends, T_NEWLINE)
            state[S_PHASE] = 1
            state[S_PIECE] = run_first[r]
        scale = run_scale[r]
        while state[S_PIECE] < run_first[r + 1]:
            i = state[S_PIECE]
            lo = starts[i]
            hi = starts[i + 1]
            d = decimals[i]
            if pos + piece_bytes(hi - lo - 1, dims, d, longest) > capacity:
                return pos, TABLE_FULL
            begin = pos
            m = mode[i]
            if m >= 0 and m != state[S_MODE]:
                pos = _text(out, pos, texts, text_ends, m)
                pos = _text(out, pos, texts, text_ends, T_NEWLINE)
            step = steps[d]
            any_axis = False
            for a in range(dims):
                moved[a] = 0
                if not run_axes[r, a]:
                    continue
                start = points[lo, a] * scale
                for k in range(lo + 1, hi):
                    if np.rint((points[k, a] * scale - start) / step) != 0.0:
                        moved[a] = 1
                        any_axis = True
                        break
            first_row = lo + 1
            if not any_axis:  # shorter than the output's resolution: the last point alone
                for a in range(dims):
                    moved[a] = run_axes[r, a]
                first_row = hi - 1
            feed = run_feed[r]
            for k in range(first_row, hi):
                out[pos] = 71  # G1
                out[pos + 1] = 49
                pos += 2
                for a in range(dims):
                    if not moved[a]:
                        continue
                    out[pos] = 32
                    out[pos + 1] = _AXIS[a]
                    pos = write_number(out, pos + 2, points[k, a] * scale, d, ROUNDED, pow10,
                                       tens)
                    if pos < 0:
                        return begin, TABLE_RANGE
                if k == first_row and feed != state[S_FEED]:
                    pos = _text(out, pos, texts, text_ends, feed)
                pos = _text(out, pos, texts, text_ends, T_NEWLINE)
            state[S_FEED] = feed
            if m >= 0:
                state[S_MODE] = m
            state[S_BLOCKS] += hi - first_row
            state[S_PIECE] = i + 1
        if flags[F_ENDS]:
            if flags[F_INCREMENTAL]:
                if pos + 2 * longest > capacity:
                    return pos, TABLE_FULL
                pos = _text(out, pos, texts, text_ends, T_G91)
                pos = _text(out, pos, texts, text_ends, T_NEWLINE)
            if state[S_MODE] != -1:
                state[S_RESTORE] = run_restore[r]
        state[S_RUN] = r + 1
        state[S_PHASE] = 0
    pos, done = _verbatims(runs, verbatim_at, verbatim_text, verbatim_moves, texts,
                           text_ends, longest, state, out, pos)
    return pos, TABLE_DONE if done else TABLE_FULL
