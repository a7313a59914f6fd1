"""Point-list reader: one point a row, ``x y [z]`` in mm, streamed in bounded parts.

Cells are separated by commas, or by tabs and spaces; ``#`` starts a comment; the first
non-comment row may be a header (``x,y[,z]``).  Rows are read strictly
(:mod:`subtraj.gcode.point_rows`: no empty field, plain decimal numbers only, every row as wide
as the header and the first row).  Every error names the file, line and column.

The rows are read :data:`PART_ROWS` lines at a time and each block is parsed at once (numpy;
a block with anything unusual in it goes through the checked reader, which names the cell).
A list that fits in one block is one whole :class:`~subtraj.core.toolpath.Run`; a longer one
is given out in parts (``Run.continues``, each part starting on the last point of the one
before), so memory stays flat however long the list is.  Whether a long list is a ring (its
last point is its first) is known only at its end: the reader looks at the input's end first
(the ``ending`` callback: a file's last bytes), and a ring's first part carries the ring's
last points as context before its first point, its last part the ring's first points after
it (``Run.context``), so that the seam is as smooth as the rest of the curve.
"""

from __future__ import annotations

import io
import itertools
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass

import numpy as np

from subtraj.core.errors import InputError
from subtraj.core.prepare import OVERLAP_POINTS
from subtraj.core.toolpath import FloatArray, IntArray, Run, frozen
from subtraj.gcode.point_rows import (
    block_delimiter,
    header_width,
    looks_like_gcode,
    looks_like_points,
    number,
    plain_block,
    plain_value,
)
from subtraj.gcode.point_rows import cells as row_cells

__all__ = ["read_points", "read_point_run", "looks_like_points", "looks_like_gcode", "Ending",
           "POINT_SUFFIXES", "SNIFFED_SUFFIXES", "PART_ROWS", "RING_ROWS"]

POINT_SUFFIXES = (".csv", ".txt", ".xy", ".xyz")
#: Point-list suffixes that G-code programs have too (CAM systems save as .txt): the content
#: decides (:func:`looks_like_gcode`).
SNIFFED_SUFFIXES = (".txt",)
#: Lines read and parsed at a time (a long list's parts hold about this many points).
PART_ROWS = 65536
#: Rows of a ring's end and of its start carried across the seam as context (the windows
#: fit :data:`~subtraj.core.prepare.OVERLAP_POINTS` of them; the rest covers repeated rows).
RING_ROWS = 2 * OVERLAP_POINTS
#: Bytes of the input's end read first to find a ring's last rows (more if too few rows).
ENDING_BYTES = 1 << 16
#: The most bytes of the end read ahead (an end that is mostly comments: the list is then
#: read whole, in memory).
MAX_ENDING_BYTES = 1 << 24
#: The input's end: ``ending(size)`` gives the complete lines among its last ``size`` bytes
#: (a line cut by the start of those bytes left out) and whether they are the whole input;
#: None when the end cannot be read ahead.
Ending = Callable[[int], tuple[list[str], bool] | None]


@dataclass(frozen=True)
class _Block:
    """Points parsed from one block of lines: points (K, 3) float64 mm (z = 0 for 2-D
    lists), lines (K,) int64 their input lines (K >= 1), dims : 2 or 3, the rows' width."""

    points: FloatArray
    lines: IntArray
    dims: int


def read_points(
    lines: Iterable[str],
    *,
    name: str = "<stdin>",
    closed: bool | None = None,
    ending: Ending | None = None,
    part_rows: int = PART_ROWS,
) -> Iterator[Run]:
    """The runs of a point list: one run, whole or (longer than ``part_rows`` lines) in parts.

    lines : the input's lines (line endings kept or not), read once, ``part_rows`` at a time.
    closed : None: closed when the last point equals the first.  ending : the input's end,
    for a long list that may be closed (default: from ``lines`` if it is a sequence; without
    one, a long list that may be closed is read whole, in memory).  Raises InputError with
    file:line:col for a bad cell, a row of the wrong width, or fewer than two distinct points
    (as the rows are reached: parts before a bad row may have been given out).
    """
    if ending is None and isinstance(lines, Sequence):
        ending = _sequence_ending(lines)
    blocks = _blocks(lines, name, max(1, part_rows))
    first = next(blocks, None)
    if first is None:
        raise InputError("no points: the file is empty or holds only comments", file=name)
    second = next(blocks, None)
    if second is None:
        yield _whole(first, name, closed)
        return
    dims = first.dims
    ring_end: FloatArray | None = None
    if closed is not False:
        found = _ring_end(ending, first.points[0], dims) if ending is not None else None
        if found is None:  # the end cannot be read ahead: the whole list, in memory
            yield _whole(_joined([first, second, *blocks]), name, closed)
            return
        is_ring, rows = found
        if closed or is_ring:
            ring_end = rows
    read = [first, second]  # given back to the parts, and let go of as they are used
    del first, second
    yield from _parts(_pushed_back(read, blocks), dims, ring_end, name)


def read_point_run(lines: Iterable[str], *, name: str = "<stdin>",
                   closed: bool | None = None) -> Run:
    """A point list as one whole run, however long (memory grows with it: for short lists,
    the bench's curves and tests)."""
    return next(read_points(lines, name=name, closed=closed, part_rows=1 << 62))


def _whole(block: _Block, name: str, closed: bool | None) -> Run:
    """A list read whole as one run (closed when its last point is its first, unless told)."""
    points, numbers = block.points, block.lines
    if not (points != points[0]).any():
        raise InputError(
            "need at least two distinct points, got 1", file=name, line=int(numbers[-1])
        )
    is_closed = bool(np.array_equal(points[0], points[-1])) if closed is None else closed
    run = Run.from_points(points[:, : block.dims], closed=is_closed, lines=numbers, label=name)
    if is_closed and len(run) < 3:
        raise InputError("a closed contour needs at least 3 distinct points", file=name)
    return run


def _joined(blocks: list[_Block]) -> _Block:
    return _Block(np.vstack([b.points for b in blocks]),
                  np.concatenate([b.lines for b in blocks]), blocks[0].dims)


def _parts(blocks: Iterator[_Block], dims: int, ring_end: FloatArray | None,
           name: str) -> Iterator[Run]:
    """A long list's parts, each starting on the last point of the one before; a ring's
    (``ring_end``: its last rows, not the closing one) with its ends as context."""
    ring = ring_end is not None
    pending = next(blocks)
    start = pending.points[0].copy()
    head_p = pending.points[: RING_ROWS + 1].copy()  # copies: the block may go
    head_l = pending.lines[: RING_ROWS + 1].copy()
    distinct = bool((pending.points != start).any())
    before: tuple[FloatArray, IntArray] | None = None  # the last point given out
    for block in blocks:
        if len(head_p) <= RING_ROWS:  # a ring's start, whatever the rows per block
            more = RING_ROWS + 1 - len(head_p)
            head_p = np.vstack([head_p, block.points[:more]])
            head_l = np.concatenate([head_l, block.lines[:more]])
        distinct = distinct or bool((block.points != start).any())
        points, lines = _continued(pending, before)
        context = 0
        if before is None and ring_end is not None:  # the ring's end comes before its start
            points = np.vstack([ring_end, points])
            lines = np.concatenate([np.zeros(len(ring_end), dtype=np.int64), lines])
            context = len(ring_end)
        yield _part(points, lines, dims, name, closed=ring, continues=True,
                    context=(context, 0))
        before = (points[-1].copy(), lines[-1:].copy())
        pending = block
    if not distinct:
        raise InputError("need at least two distinct points, got 1", file=name,
                         line=int(pending.lines[-1]))
    points, lines = _continued(pending, before)
    trail = 0
    if ring:  # back to the first point, then the ring's start as context
        if not np.array_equal(points[-1], start):
            points = np.vstack([points, start[None, :]])
            lines = np.concatenate([lines, head_l[:1]])
        points = np.vstack([points, head_p[1:]])
        lines = np.concatenate([lines, head_l[1:]])
        trail = len(head_p) - 1
    yield _part(points, lines, dims, name, closed=ring, continues=False, context=(0, trail))


def _pushed_back(read: list[_Block], rest: Iterator[_Block]) -> Iterator[_Block]:
    """The blocks already read (emptying ``read``: none stays referenced here), then the
    rest."""
    while read:
        yield read.pop(0)
    yield from rest


def _continued(block: _Block,
               before: tuple[FloatArray, IntArray] | None) -> tuple[FloatArray, IntArray]:
    """A block's points and lines, after the last point given out (None: the first part)."""
    if before is None:
        return block.points, block.lines
    return (np.vstack([before[0][None, :], block.points]),
            np.concatenate([before[1], block.lines]))


def _part(points: FloatArray, lines: IntArray, dims: int, name: str, *, closed: bool,
          continues: bool, context: tuple[int, int]) -> Run:
    return Run(points_mm=frozen(np.ascontiguousarray(points)),
               lines=frozen(np.ascontiguousarray(lines, dtype=np.int64)), closed=closed,
               dims=dims, continues=continues, context=context, label=name)


# -- parsing, a block at a time ----------------------------------------------------------------


@dataclass
class _State:
    """What the blocks read so far decided: the rows' width (0: no row yet), whether the
    header's place (the first row that is not blank or a comment) has passed, and the line of
    the header that set the width (0: none, the first row did)."""

    width: int = 0
    started: bool = False
    header_line: int = 0


def _blocks(lines: Iterable[str], name: str, part_rows: int) -> Iterator[_Block]:
    """The points of ``lines``, ``part_rows`` lines at a time (blocks without a point are
    skipped); raises InputError for a bad row when its block is read."""
    source = iter(lines)
    state = _State()
    first_line = 1
    while True:
        chunk = list(itertools.islice(source, part_rows))
        if not chunk:
            return
        values, offsets = _parse(chunk, first_line, state, name)
        block = _Block(_xyz(values), first_line + offsets, state.width) if len(values) else None
        first_line += len(chunk)
        del chunk, values, offsets  # nothing but the block is kept while it is used
        if block is not None:
            yield block


def _xyz(values: FloatArray) -> FloatArray:
    """(K, 3) points from (K, 2) or (K, 3) rows."""
    if values.shape[1] == 3:
        return np.ascontiguousarray(values)
    out = np.zeros((len(values), 3))
    out[:, :2] = values
    return out


def _parse(chunk: list[str], first_line: int, state: _State,
           name: str) -> tuple[FloatArray, IntArray]:
    """(rows (K, width), offsets (K,) of their lines in ``chunk``) of one block of lines
    whose first is line ``first_line``: at once where the block is plain, else checked."""
    start = 0
    if not state.started:  # the first row that is not blank or a comment may be a header
        while start < len(chunk) and not row_cells(chunk[start]):
            start += 1
        if start < len(chunk):
            state.started = True
            width = header_width(row_cells(chunk[start]), name=name, line=first_line + start)
            if width is not None:
                state.width, state.header_line = width, first_line + start
                start += 1
    body = chunk[start:]
    fast = _parse_fast(body, state.width)
    if fast is None:
        values, offsets = _parse_checked(body, first_line + start, state, name)
    else:
        values, offsets = fast
    if len(values) and not state.width:
        state.width = values.shape[1]
    return values, offsets + start


def _parse_fast(body: list[str], width: int) -> tuple[FloatArray, IntArray] | None:
    """Unchecked fast path for the common block: plain numbers only (:func:`plain_block`), no
    comments, one width (``width`` if the header or the rows before gave one), all numbers
    finite.  None whenever anything is unusual: the checked reader then finds and names it."""
    text = "".join(body)
    if not plain_block(text):
        return None
    if not text.strip(" \t\r\n"):
        return np.zeros((0, width or 2)), np.zeros(0, dtype=np.int64)
    try:  # numpy's delimited mode refuses an empty field and two cells in one
        values = np.loadtxt(io.StringIO(text.replace("\r", "\n")), dtype=np.float64,
                            delimiter=block_delimiter(text), comments=None, ndmin=2)
    except ValueError:
        return None
    if values.shape[1] not in (2, 3) or (width and values.shape[1] != width):
        return None
    if not np.isfinite(values).all():
        return None
    if len(values) == len(body):
        return values, np.arange(len(body), dtype=np.int64)
    offsets = [i for i, line in enumerate(body) if line.strip(" \t\r\n")]  # blank lines
    if len(offsets) != len(values):
        return None
    return values, np.asarray(offsets, dtype=np.int64)


def _parse_checked(body: list[str], first_line: int, state: _State,
                   name: str) -> tuple[FloatArray, IntArray]:
    """The checked reader: every bad cell is an InputError with its line and column."""
    rows: list[list[float]] = []
    offsets: list[int] = []
    width = state.width
    for offset, line in enumerate(body):
        row = row_cells(line)
        if not row:
            continue
        lineno = first_line + offset
        values = [number(cell, name=name, line=lineno, col=col) for cell, col in row]
        if width == 0:
            if len(values) not in (2, 3):
                raise InputError(
                    f"a point has 2 or 3 coordinates (x y [z]), this row has {len(values)}",
                    file=name, line=lineno, col=1,
                )
            width = len(values)
        elif len(values) != width:
            what = (f"the header (line {state.header_line}) names {width}" if state.header_line
                    else f"earlier rows have {width}")
            raise InputError(f"row has {len(values)} coordinates, {what}", file=name,
                             line=lineno, col=row[0][1])
        rows.append(values)
        offsets.append(offset)
    values_array = np.asarray(rows, dtype=np.float64).reshape(len(rows), width or 2)
    return values_array, np.asarray(offsets, dtype=np.int64)


# -- a ring's end, read ahead ----------------------------------------------------------------


def _ring_end(ending: Ending, start: FloatArray, dims: int) -> tuple[bool, FloatArray] | None:
    """(whether the last row is ``start``, the last up to :data:`RING_ROWS` rows before the
    rows that repeat ``start`` at the end (R, 3)) from the input's end; None when it cannot
    tell (no end to read, or a row there that the reader will refuse when it gets there)."""
    size = ENDING_BYTES
    while True:
        got = ending(size)
        if got is None:
            return None
        lines, whole = got
        rows = _last_rows(lines, whole, dims, start)
        if rows is None:
            return None
        points, closing = rows
        if len(points) >= RING_ROWS or whole:
            return closing > 0, points
        if size >= MAX_ENDING_BYTES:
            return None
        size *= 16


def _last_rows(lines: list[str], whole: bool, dims: int,
               start: FloatArray) -> tuple[FloatArray, int] | None:
    """(the last up to RING_ROWS rows before the closing ones (R, 3), how many rows at the end
    repeat ``start``) of ``lines``, read from the end; None for a row the reader refuses."""
    found: list[list[float]] = []
    closing = 0
    first_row = next((i for i, line in enumerate(lines) if row_cells(line)), len(lines))
    for index in range(len(lines) - 1, -1, -1):
        cells = row_cells(lines[index])
        if not cells:
            continue
        if whole and index == first_row and _header(cells):
            break
        parsed = [plain_value(cell) for cell, _ in cells]
        values = [value for value in parsed if value is not None]
        if len(values) != dims or len(parsed) != dims:
            return None
        row = values + [0.0] * (3 - dims)
        if not found and row == start.tolist():
            closing += 1
            continue
        found.append(row)
        if len(found) >= RING_ROWS:
            break
    points = np.asarray(found[::-1], dtype=np.float64).reshape(len(found), 3)
    return points, closing


def _sequence_ending(lines: Sequence[str]) -> Ending:
    """The end of lines held in memory, as :data:`Ending` gives it."""

    def ending(size: int) -> tuple[list[str], bool]:
        total, index = 0, len(lines)
        while index > 0 and total + len(lines[index - 1]) <= size:
            index -= 1
            total += len(lines[index])
        return list(lines[index:]), index == 0

    return ending


def _header(row: list[tuple[str, int]]) -> bool:
    """Whether ``row`` (at a list's first row) is a header; a header the reader refuses is
    no row of points either."""
    try:
        return header_width(row, name="", line=0) is not None
    except InputError:
        return True
