"""A table of pieces written by the G-code writer in one compiled call.

:func:`write_piece_table` writes a :class:`~subtraj.core.batch.pieces.PieceTable` as
:class:`~subtraj.gcode.gcode_writer.GcodeWriter` writes its runs piece by piece
(``run_start``, ``piece``, ``run_end``), with the same bytes and the same writer state
after (F word and path mode in force, the program's path mode to restore, blocks written):
the texts (F words, path mode lines) are made once per table, the blocks by
:func:`~subtraj.gcode.table_kernel.write_table`.  A table whose numbers the kernel does not
write (coordinates beyond 10^15 output steps) is written piece by piece instead.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from subtraj.core.batch.pieces import PieceTable
from subtraj.core.jit import compiled
from subtraj.core.stream import Piece
from subtraj.gcode.format_kernel import LIMIT
from subtraj.gcode.gcode_writer import blend_step, path_mode_text
from subtraj.gcode.table_kernel import (
    F_BEGINS,
    F_ENDS,
    F_INCREMENTAL,
    FLAGS,
    S_BLOCKS,
    S_FEED,
    S_MODE,
    STATE,
    T_G90,
    T_G91,
    T_NEWLINE,
    TABLE_DONE,
    TABLE_FULL,
    piece_bytes,
    write_table,
)

if TYPE_CHECKING:
    from subtraj.gcode.gcode_writer import GcodeWriter

__all__ = ["write_piece_table", "BUFFER_BYTES"]

#: The output buffer's size (at least; a longer piece gets room of its own).
BUFFER_BYTES = 1 << 20
#: 10.0 ** -d for every d the formatter writes.
_STEPS = np.array([10.0 ** (-d) for d in range(23)])
_STEPS.setflags(write=False)


def write_piece_table(writer: GcodeWriter, table: PieceTable) -> None:
    """Write ``table`` into ``writer`` (a converted program's: not standalone)."""
    assert not writer.standalone
    writer._header()
    kernel = compiled(write_table, check=False)
    if kernel is None or not _in_range(table):
        _piece_by_piece(writer, table)
        return
    texts = [writer.newline, "G90", "G91"]
    runs = table.runs
    scale = np.array([1.0 / run.unit_mm for run in runs])
    run_first = np.searchsorted(table.run, np.arange(len(runs) + 1)).astype(np.int64)
    feed_text: dict[tuple[float, float], int] = {}
    words: dict[str, int] = {}
    run_feed = np.full(len(runs), -1, dtype=np.int64)
    for r in np.flatnonzero(np.diff(run_first)).tolist():  # the runs with pieces here
        key = (float(table.feed_mm_min[r]), float(scale[r]))
        if key not in feed_text:
            word = writer._feed_word(key[0] * key[1])
            if word not in words:
                words[word] = len(texts)
                texts.append(" F" + word)
            feed_text[key] = words[word]
        run_feed[r] = feed_text[key]
    mode, mode_texts = _modes(writer, table, texts)
    dims = table.points_mm.shape[1]
    axes = np.ones((len(runs), dims), dtype=np.uint8)
    flags = np.zeros((len(runs), FLAGS), dtype=np.int64)
    for r, run in enumerate(runs):
        for axis in run.skip_axes:
            axes[r, axis] = 0
        flags[r, F_INCREMENTAL] = run.incremental
    flags[:, F_BEGINS] = table.begins
    flags[:, F_ENDS] = table.ends
    encoded = [text.encode("ascii") for text in texts]
    blob = np.frombuffer(b"".join(encoded), dtype=np.uint8)
    ends = np.cumsum([len(text) for text in encoded]).astype(np.int64)
    state = np.zeros(STATE, dtype=np.int64)
    state[S_MODE] = _mode_index(writer._mode, mode_texts)
    state[S_FEED] = _mode_index(writer._feed, words)
    longest = int(np.diff(table.starts).max()) if table.pieces else 0
    room = max(BUFFER_BYTES, 2 * piece_bytes(longest, dims, int(table.decimals.max(initial=0)),
                                             int(np.diff(ends, prepend=0).max())))
    out = np.empty(room, dtype=np.uint8)
    run_mode = np.empty(len(runs), dtype=np.int64)
    points = np.ascontiguousarray(table.points_mm, dtype=np.float64)
    while True:
        size, status = kernel(points, table.starts, table.run, table.decimals, mode, _STEPS,
                              run_first, scale, axes, flags, run_feed, blob, ends, state,
                              run_mode, out)
        writer.out.write(out[:size].tobytes().decode("ascii"))
        if status == TABLE_DONE:
            break
        assert status == TABLE_FULL, "a number out of the kernel's range"
    writer.blocks += int(state[S_BLOCKS])
    _after(writer, table, texts, run_mode, state)


def _in_range(table: PieceTable) -> bool:
    """Every number of ``table`` is one the kernel writes (with a margin)."""
    if not table.pieces:
        return True
    largest = float(np.abs(table.points_mm).max()) * max(1.0 / run.unit_mm for run in table.runs)
    return math.isfinite(largest) and largest * 10.0 ** int(table.decimals.max()) < 0.5 * LIMIT


def _modes(writer: GcodeWriter, table: PieceTable,
           texts: list[str]) -> tuple[np.ndarray, dict[str, int]]:
    """Each piece's path mode line as a text index (-1: none), its texts appended to
    ``texts``; and the texts by line.  The ``{band}`` is rounded down as
    :func:`~subtraj.gcode.gcode_writer.path_mode_line` rounds it."""
    mode = np.full(table.pieces, -1, dtype=np.int64)
    template = writer.writing.path_mode
    index: dict[str, int] = {}
    if template is None:
        return mode, index
    has = ~np.isnan(table.blend_mm)
    if not has.any():
        return mode, index
    unit = np.array([run.unit_mm for run in table.runs])[table.run]
    step = np.where(unit == 1.0, blend_step(1.0), blend_step(25.4))
    value = np.maximum(np.floor(table.blend_mm / unit / step * (1.0 + 1e-12)), 1.0) * step
    pairs, which = np.unique(np.column_stack([value[has], unit[has]]), axis=0,
                             return_inverse=True)
    text_of = np.empty(len(pairs), dtype=np.int64)
    for k, (band, unit_mm) in enumerate(pairs.tolist()):
        line = path_mode_text(template, band, unit_mm)
        if line not in index:
            index[line] = len(texts)
            texts.append(line)
        text_of[k] = index[line]
    mode[has] = text_of[which.ravel()]
    return mode, index


def _mode_index(text: str | None, texts: dict[str, int]) -> int:
    """The path mode (or F word) in force as the kernel sees it: a text, -1 (none) or -2
    (one that is none of the table's)."""
    if text is None:
        return -1
    return texts.get(text, -2)


def _after(writer: GcodeWriter, table: PieceTable, texts: list[str], run_mode: np.ndarray,
           state: np.ndarray) -> None:
    """The writer's state after the table, as its runs one by one would leave it."""
    final = int(state[S_MODE])
    if final >= 0:
        writer._mode = texts[final]
    feed = int(state[S_FEED])
    if feed >= 0:
        writer._feed = texts[feed][2:]
    elif feed == -1:
        writer._feed = None
    for r, run in enumerate(table.runs):
        if table.begins[r]:
            writer._restore = None
        if table.ends[r] and int(run_mode[r]) != -1:
            writer._restore = run.path_mode or writer.writing.default_mode
    if table.pieces:
        last = table.points_mm[-1] * (1.0 / table.runs[int(table.run[-1])].unit_mm)
        writer._at = last


def _piece_by_piece(writer: GcodeWriter, table: PieceTable) -> None:
    """``table`` through the writer's own calls (numbers the kernel does not write)."""
    for r, run in enumerate(table.runs):
        if table.begins[r]:
            writer.run_start(run)
        for i in np.flatnonzero(table.run == r).tolist():
            points = table.points_mm[table.starts[i] : table.starts[i + 1]]
            blend = float(table.blend_mm[i])
            writer.piece(Piece(points_mm=points,
                               feed_mm_min=np.full(len(points) - 1,
                                                   float(table.feed_mm_min[r])),
                               bound_mm=0.0, decimals=int(table.decimals[i]), run=run,
                               stream=None, blend_mm=None if math.isnan(blend) else blend))
        if table.ends[r]:
            writer.run_end(run)
