"""The G-code writer's tables of pieces, written in one compiled call.

:func:`write_piece_table` writes a :class:`~subtraj.core.batch.pieces.PieceTable` as
:class:`~subtraj.gcode.gcode_writer.GcodeWriter` writes it entry by entry (``verbatim``,
``run_start``, ``piece``, ``run_end``), with the same bytes and the same writer state after
(the F word and path mode in force, the program's path mode to restore, blocks written):
the texts (F words, path mode lines, verbatim lines) are made once per table, the lines by
:func:`~subtraj.gcode.table_kernel.write_table`.  A table whose numbers the kernel does not
write (coordinates beyond 10^15 output steps) is written entry by entry instead.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from subtraj.core.batch.pieces import PieceTable
from subtraj.core.jit import compiled
from subtraj.core.stream import Piece
from subtraj.core.toolpath import FloatArray, IntArray, Run, Verbatim
from subtraj.gcode.format_kernel import LIMIT
from subtraj.gcode.gcode_writer import END_BLEND_GAIN, blend_step, path_mode_text
from subtraj.gcode.profiles import check_line
from subtraj.gcode.table_kernel import (
    F_BEGINS,
    F_ENDS,
    F_INCREMENTAL,
    FLAGS,
    S_BLOCKS,
    S_FEED,
    S_MODE,
    S_RESTORE,
    STATE,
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


class _Texts:
    """The texts of one table, each once: the line end, G90 and G91 first."""

    def __init__(self, newline: str) -> None:
        self.texts = [newline, "G90", "G91"]
        self.index = {text: k for k, text in enumerate(self.texts)}

    def of(self, text: str | None) -> int:
        """The index of ``text`` (-1 for None)."""
        if text is None:
            return -1
        found = self.index.get(text)
        if found is None:
            found = self.index[text] = len(self.texts)
            self.texts.append(text)
        return found


def write_piece_table(writer: GcodeWriter, table: PieceTable) -> None:
    """Write ``table`` into ``writer`` (a converted program's: not standalone)."""
    assert not writer.standalone
    verbatims = list(table.verbatims)
    at = table.verbatim_at
    if not writer._header_done:  # a leading '%' goes before the header, as verbatim() puts it
        if verbatims and at[0] == 0:
            writer.verbatim(verbatims.pop(0))
            at = at[1:]
        writer._header()
    kernel = compiled(write_table, check=False)
    if kernel is None or not _in_range(table):
        _entry_by_entry(writer, table, verbatims, at)
        return
    texts = _Texts(writer.newline)
    runs = table.runs
    points, starts, owner, decimals, blend = _end_blocks(writer, table)
    scale = np.array([1.0 / run.unit_mm for run in runs])
    run_first = np.searchsorted(owner, np.arange(len(runs) + 1)).astype(np.int64)
    run_feed = np.full(len(runs), -1, dtype=np.int64)
    words: dict[tuple[float, float], int] = {}
    for r in np.flatnonzero(np.diff(run_first)).tolist():  # the runs with pieces here
        key = (float(table.feed_mm_min[r]), float(scale[r]))
        if key not in words:
            words[key] = texts.of(" F" + writer._feed_word(key[0] * key[1]))
        run_feed[r] = words[key]
    dims = table.points_mm.shape[1]
    axes = np.ones((len(runs), dims), dtype=np.uint8)
    flags = np.zeros((len(runs), FLAGS), dtype=np.int64)
    restore = np.empty(len(runs), dtype=np.int64)
    default = writer.writing.default_mode
    for r, run in enumerate(runs):
        for axis in run.skip_axes:
            axes[r, axis] = 0
        flags[r, F_INCREMENTAL] = run.incremental
        restore[r] = texts.of(run.path_mode or default)
    flags[:, F_BEGINS] = table.begins
    flags[:, F_ENDS] = table.ends
    mode = _modes(writer, table.runs, owner, blend, texts)
    verbatim_text, verbatim_moves = _verbatim_texts(writer, verbatims, texts)
    state = np.zeros(STATE, dtype=np.int64)
    state[S_MODE] = texts.of(writer._mode)
    state[S_FEED] = texts.of(None if writer._feed is None else " F" + writer._feed)
    state[S_RESTORE] = texts.of(writer._restore)
    encoded = [text.encode("latin-1") for text in texts.texts]
    blob = np.frombuffer(b"".join(encoded), dtype=np.uint8)
    ends = np.cumsum([len(text) for text in encoded]).astype(np.int64)
    longest = int(np.diff(starts).max()) if len(owner) else 0
    widest = int(np.diff(ends, prepend=0).max())
    room = max(BUFFER_BYTES, 2 * piece_bytes(longest, dims, int(decimals.max(initial=0)),
                                             widest), 8 * widest)
    out = np.empty(room, dtype=np.uint8)
    at = np.ascontiguousarray(at, dtype=np.int64)
    while True:
        size, status = kernel(points, starts, decimals, mode, _STEPS, run_first, scale, axes,
                              flags, run_feed, restore, at, verbatim_text, verbatim_moves, blob,
                              ends, state, out)
        writer.out.write(out[:size].tobytes().decode("latin-1"))
        if status == TABLE_DONE:
            break
        assert status == TABLE_FULL, "a number out of the kernel's range"
    writer.blocks += int(state[S_BLOCKS])
    last = texts.texts
    writer._mode = last[state[S_MODE]] if state[S_MODE] >= 0 else None
    writer._feed = last[state[S_FEED]][2:] if state[S_FEED] >= 0 else None
    writer._restore = last[state[S_RESTORE]] if state[S_RESTORE] >= 0 else None
    if len(owner):
        writer._at = points[-1] * (1.0 / runs[int(owner[-1])].unit_mm)


def _verbatim_texts(writer: GcodeWriter, verbatims: list[Verbatim], texts: _Texts
                    ) -> tuple[IntArray, np.ndarray]:
    """The verbatim blocks' lines as texts (V,) int64, each checked against the profile, and
    whether each moves the tool (V,) uint8."""
    profile, name, of = writer.profile, writer.name, texts.of
    verbatim_text = []
    for block in verbatims:
        text = block.text[:-1] if block.text.endswith("\r") else block.text
        check_line(profile, text, file=name, line=block.line, codes=block.codes)
        verbatim_text.append(of(text))
    moves = np.fromiter((block.moves for block in verbatims), dtype=np.uint8,
                        count=len(verbatims))
    return np.array(verbatim_text, dtype=np.int64), moves


def _in_range(table: PieceTable) -> bool:
    """Every number of ``table`` is one the kernel writes (with a margin)."""
    if not table.pieces:
        return True
    largest = float(np.abs(table.points_mm).max()) * max(1.0 / run.unit_mm for run in table.runs)
    return math.isfinite(largest) and largest * 10.0 ** int(table.decimals.max()) < 0.5 * LIMIT


def _end_blocks(writer: GcodeWriter, table: PieceTable
                ) -> tuple[FloatArray, IntArray, IntArray, IntArray, FloatArray]:
    """The table's pieces as the writer writes them: (points, starts, run, decimals, blend)
    with every piece whose end joins may be rounded by END_BLEND_GAIN more than its inner
    ones (and that has three blocks or more) as three pieces, its first block, its inner
    ones and its last, each with its own blend (:meth:`GcodeWriter.piece`)."""
    starts = table.starts
    points = np.ascontiguousarray(table.points_mm, dtype=np.float64)
    blend, ends = table.blend_mm, table.end_blend_mm
    counts = np.diff(starts)
    if not writer.writing.path_mode or not table.pieces:
        return points, starts, table.run, table.decimals, blend
    with np.errstate(invalid="ignore"):
        split = ((counts >= 4) & ~np.isnan(ends[:, 0]) & ~np.isnan(blend)
                 & (np.maximum(ends[:, 0], ends[:, 1]) >= END_BLEND_GAIN * blend))
    if not split.any():
        return points, starts, table.run, table.decimals, blend
    parts = np.where(split, 3, 1)
    piece = np.repeat(np.arange(table.pieces), parts)
    which = np.arange(len(piece)) - np.repeat(np.cumsum(parts) - parts, parts)  # 0, 1, 2
    whole = ~split[piece]
    lo = starts[piece] + np.where(whole | (which == 0), 0, np.where(which == 1, 1,
                                                                    counts[piece] - 2))
    hi = np.where(whole, starts[piece + 1], np.where(which == 0, lo + 2, np.where(
        which == 1, starts[piece + 1] - 1, starts[piece + 1])))
    sizes = hi - lo
    rows = np.arange(int(sizes.sum())) - np.repeat(np.cumsum(sizes) - sizes - lo, sizes)
    inner = blend[piece]
    first, last = ends[piece, 0], ends[piece, 1]
    new_blend = np.where(whole | (which == 1), inner,
                         np.where(which == 0, np.where(inner > first, inner, first),
                                  np.where(inner > last, inner, last)))
    new_starts = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
    return (points[rows], new_starts, table.run[piece].astype(np.int64),
            table.decimals[piece].astype(np.int64), new_blend)


def _modes(writer: GcodeWriter, runs: tuple[Run, ...], owner: IntArray, blend: FloatArray,
           texts: _Texts) -> np.ndarray:
    """Each piece's path mode line as a text (-1: none), its ``{band}`` rounded down as
    :func:`~subtraj.gcode.gcode_writer.path_mode_line` rounds it."""
    mode = np.full(len(owner), -1, dtype=np.int64)
    template = writer.writing.path_mode
    if template is None or not len(owner):
        return mode
    has = ~np.isnan(blend)
    unit = np.array([run.unit_mm for run in runs])[owner]
    for unit_mm in sorted(set(unit[has].tolist())):  # np.unique would import numpy.ma
        chosen = has & (unit == unit_mm)
        step = blend_step(unit_mm)
        value = np.maximum(np.floor(blend[chosen] / unit_mm / step * (1.0 + 1e-12)),
                           1.0) * step
        found, which = np.unique(value, return_inverse=True)
        text_of = np.array([texts.of(path_mode_text(template, band, unit_mm))
                            for band in found.tolist()], dtype=np.int64)
        mode[chosen] = text_of[which.ravel()]
    return mode


def _entry_by_entry(writer: GcodeWriter, table: PieceTable, verbatims: list[Verbatim],
                    at: np.ndarray) -> None:
    """``table`` through the writer's own calls (numbers the kernel does not write)."""
    v = 0
    for r, run in enumerate(table.runs):
        while v < len(verbatims) and at[v] <= r:
            writer.verbatim(verbatims[v])
            v += 1
        if table.begins[r]:
            writer.run_start(run)
        for i in np.flatnonzero(table.run == r).tolist():
            points = table.points_mm[table.starts[i] : table.starts[i + 1]]
            blend = float(table.blend_mm[i])
            first, last = table.end_blend_mm[i].tolist()
            writer.piece(Piece(points_mm=points,
                               feed_mm_min=np.full(len(points) - 1,
                                                   float(table.feed_mm_min[r])),
                               bound_mm=0.0, decimals=int(table.decimals[i]), run=run,
                               stream=None, blend_mm=None if math.isnan(blend) else blend,
                               end_blend_mm=None if math.isnan(first) else (first, last)))
        if table.ends[r]:
            writer.run_end(run)
    for block in verbatims[v:]:
        writer.verbatim(block)
