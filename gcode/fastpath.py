"""The interpreter's fast paths for the lines CAM programs are made of, read from the lexer's
tables without building a :class:`~subtraj.gcode.lexer.Block`.

* :class:`MoveTable`: per chunk, vectorised, which lines are nothing but ``[N] [G1|G2|G3]
  [X] [Y] [Z] [I] [J] [R] [F] [S] [A] [B] [C] [U] [V] [W]`` and comments, and their numbers;
* :func:`fast_move`: one such line, a G1 or a G17 G2/G3 from a known start, as its event,
  or a G0, a G1 with S (laser rasters write one on every move) or a G1 that moves an axis
  beyond X Y Z as the verbatim move it is;
* :func:`plain_lines`: consecutive plain ``G1`` lines as one
  :class:`~subtraj.gcode.events.FeedLines` batch of arrays (A B C U V W words that leave
  their axis where it is included).

Both give exactly the events of the general path (the tests compare); a line they do not
want takes it (:meth:`~subtraj.gcode.machine.Machine.step`).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from subtraj.core.toolpath import Maker
from subtraj.gcode import lex_kernel as k
from subtraj.gcode.arc_centres import ArcProblem
from subtraj.gcode.events import (
    UNKNOWN_START,
    Event,
    Feed,
    FeedLines,
    Passthrough,
    vec,
)
from subtraj.gcode.extra_axes import EXTRA_AXES
from subtraj.gcode.lexer import Chunk

if TYPE_CHECKING:
    from subtraj.gcode.machine import Machine

__all__ = ["MoveTable", "fast_move", "batchable", "plain_lines", "BATCH_LINES",
           "BATCH_MIN_LINES"]

#: Lines lexed at a time by :func:`~subtraj.gcode.interpreter.interpret_batched` (text lines).
BATCH_LINES = 1024

#: Fewer plain lines than this in a row take the line-by-line path (arrays do not pay).
BATCH_MIN_LINES = 8

# The columns of MoveTable.cells, and the letter of each: X Y Z I J R F, the G code, S, then
# the axes beyond X Y Z.
_LETTERS = "XYZIJRFGS" + EXTRA_AXES
_G = 7
_S = 8
_EXTRA = 9
# letter code -> its column; N is skipped (-2); any other letter: not a fast line (-1)
_COLUMN = np.full(128, -1, dtype=np.int64)
_COLUMN[[ord(letter) for letter in _LETTERS]] = np.arange(len(_LETTERS))
_COLUMN[ord("N")] = -2
# lines with these flags (or an error, or a slow number) take the general path
_GENERAL = k.LF_ACTIVE | k.LF_BLOCK_DELETE | k.LF_PERCENT | k.LF_PROGRAM | k.LF_SLOW
# left_alone's reasons for a feed line with S, and for one that moves an axis beyond X Y Z
_WITH_S = "other words on the line (S)"
_EXTRA_MOVED = "it moves an axis beyond X Y Z (A B C U V W)"

# the events of the fast path, made without their dataclass __init__ (see Maker; Feed and
# Passthrough therefore have no __post_init__: tests/test_interpreter.py checks that)
_feed = Maker(Feed)
_passthrough = Maker(Passthrough)


class MoveTable:
    """The fast paths' view of a chunk's lines, made once per chunk.

    fast : (L,) bool, lines of nothing but N, one G0/G1/G2/G3, X Y Z I J R F S A B C U V W
    (each once) and comments (none active), without an error; cells : (L, 15) float64, their
    X Y Z I J R F (program units), G code in tenths, S and A B C U V W, NaN where not given;
    extra : (L,) bool, the lines with A B C U V W words.
    plain : fast, no G but G1, no I J R S.  For the batches: ``run_end[i]``, the first line
    from i that is not plain (L if none); ``feed_lines``, the plain lines with F (``feeds``:
    each line's F, NaN where none);
    ``extra_lines``, the plain lines with A B C U V W.
    """

    def __init__(self, chunk: Chunk) -> None:
        count = len(chunk)
        lines, words = chunk.lines, chunk.words
        owner = words[:, k.W_LINE]
        column = _COLUMN[words[:, k.W_LETTER]]
        cells = np.full((count, len(_LETTERS)), np.nan)
        named = column >= 0
        cells[owner[named], column[named]] = chunk.values[named]
        is_g = column == _G
        cells[owner[is_g], _G] = np.rint(chunk.values[is_g] * 10)
        motion = cells[:, _G]
        has = ~np.isnan(cells)
        fast = ((lines[:, k.L_ERROR] == 0) & (lines[:, k.L_FLAGS] & _GENERAL == 0)
                & (np.bincount(owner[column == -1], minlength=count) == 0)  # other letters
                & (np.bincount(owner[is_g], minlength=count) <= 1)
                & (np.isnan(motion) | (motion == 0) | (motion == 10) | (motion == 20)
                   | (motion == 30))
                & has[:, :5].any(axis=1))  # no X Y Z I J: not a move fast_move takes
        self.cells = cells
        self.fast = fast.tolist()
        self.has_x, self.has_y, self.has_z = has[:, 0], has[:, 1], has[:, 2]
        plain = (fast & (np.isnan(motion) | (motion == 10)) & ~has[:, 3:6].any(axis=1)
                 & ~has[:, _S])
        extra = has[:, _EXTRA:].any(axis=1)
        self.extra = extra.tolist()
        self.plain = plain.tolist()
        stops = np.where(plain, count, np.arange(count))
        self.run_end = np.minimum.accumulate(stops[::-1])[::-1]
        self.feed_lines = np.flatnonzero(has[:, 6] & plain)
        self.feeds = cells[:, 6].tolist()
        self.extra_lines = np.flatnonzero(extra & plain)

    def first_named(self, named: np.ndarray, start: int, stop: int) -> int:
        """The first line in start..stop - 1 that names an axis (``named``: has_x ...),
        else ``stop``."""
        hits = np.flatnonzero(named[start:stop])
        return start + int(hits[0]) if len(hits) else stop


def fast_move(machine: Machine, row: list[float], line: int, text: str,
              extra: bool = False) -> Event | None:
    """A ``fast`` line of a :class:`MoveTable` (``row``: its cells; ``extra``: it has A B C
    U V W words): a G0 or G1, or a G17 G2/G3 with I/J or R (without A B C U V W), from a
    known start.  None: not for the fast path (the general path decides, and raises
    errors)."""
    x, y, z, i, j, r, feed, g, speed = row[:_EXTRA]
    motion = machine.motion if g != g else int(g)
    if x != x and y != y and z != z and (motion == 10 or i != i and j != j):
        return None  # blank and comment-only lines too
    if speed == speed and (motion not in (0, 10) or math.copysign(1.0, speed) < 0):
        return None  # an arc with S, a negative S: the general path
    if motion == 0 or motion == 10:
        if i == i or j == j or r == r:
            return None
    elif motion == 20 or motion == 30:
        if (r != r) == (i != i and j != j) or machine.plane != "G17" or extra:
            return None
    else:
        return None
    scale = machine.scale
    if feed == feed and feed * scale != machine.feed_mm_min:
        if math.copysign(1.0, feed) < 0:
            return None
        machine.set_feed(feed * scale)
    if not machine.feed_mm_min and motion != 0:
        return None
    sx, sy, sz = machine.x, machine.y, machine.z
    if machine.distance == "G91":
        ex = sx if x != x else sx + x * scale
        ey = sy if y != y else sy + y * scale
        ez = sz if z != z else sz + z * scale
    else:
        ex = sx if x != x else x * scale
        ey = sy if y != y else y * scale
        ez = sz if z != z else z * scale
    known = sx - sx == 0.0 and sy - sy == 0.0 and sz - sz == 0.0  # start not NaN
    moved = extra and machine.extra.move(
        {letter: value for letter, value in zip(EXTRA_AXES, row[_EXTRA:], strict=True)
         if value == value}, incremental=machine.distance == "G91", scale=scale)
    if motion == 0:  # a rapid, written back as it is
        end = machine.arrive(0, ex, ey, ez)
        return _passthrough(line=line, text=text, position_mm=end, modal=machine.modal,
                            motion=True, codes=("G0",) if g == g else (), motion_code=0)
    if motion == 10:
        start = machine.position()
        end = machine.arrive(10, ex, ey, ez)
        if moved or speed == speed:  # moves A B C U V W, or sets the spindle speed: left
            return _passthrough(line=line, text=text, position_mm=end, modal=machine.modal,
                                motion=True, codes=("G1",) if g == g else (),  # as it is
                                reason=_EXTRA_MOVED if moved else _WITH_S, motion_code=10)
        # an unknown axis that the line does not name stays unknown and is not touched
        if known or ((x != x or sx == sx) and (y != y or sy == sy) and (z != z or sz == sz)):
            return _feed(line=line, text=text, kind="line", start_mm=start, end_mm=end,
                         modal=machine.modal)
        codes = ("G1",) if g == g else ()
        return Passthrough(line, text, end, machine.modal, True, codes=codes,
                           reason=UNKNOWN_START, motion_code=10)
    if not known:
        return None
    try:
        if r == r:
            cx, cy = machine.arc_r(sx, sy, ex, ey, r * scale, motion == 20)
        else:
            cx, cy = machine.arc_ijk(sx, sy, ex, ey, (i if i == i else 0.0) * scale,
                                     (j if j == j else 0.0) * scale)
    except ArcProblem:
        return None
    start = machine.position()
    end = machine.arrive(motion, ex, ey, ez)
    return _feed(line=line, text=text, kind="arc", start_mm=start, end_mm=end,
                 modal=machine.modal, centre_mm=vec(cx, cy, sz), clockwise=motion == 20)


def batchable(machine: Machine) -> bool:
    """Plain G1 lines from here could be feed moves (see :func:`plain_lines`)."""
    return (not machine.ended and machine.motion == 10 and machine.distance == "G90"
            and bool(machine.feed_mm_min))


def plain_lines(machine: Machine, table: MoveTable, texts: list[str], pos: int,
                number: int) -> FeedLines | None:
    """The plain G1 lines from ``pos`` as one batch (None: fewer than BATCH_MIN_LINES).

    Exactly what :func:`fast_move` does line by line (``batchable()`` must hold): absolute
    targets, F equal to the modal feed, unknown axes not named (they stay unknown).  A line
    that is not plain, has another F, names an unknown axis or moves an axis beyond X Y Z
    ends the batch.  The work is proportional to the batch."""
    scale, feed = machine.scale, machine.feed_mm_min
    end = int(table.run_end[pos])
    if end - pos < BATCH_MIN_LINES:
        return None
    feeds = table.feeds
    for line in range(pos, pos + BATCH_MIN_LINES):  # (a quick look: feeds that change often)
        given = feeds[line]
        if given == given and given * scale != feed:
            return None
    for now, named in ((machine.x, table.has_x), (machine.y, table.has_y),
                       (machine.z, table.has_z)):
        if now != now:  # unknown: a line naming it cannot be smoothed
            end = table.first_named(named, pos, end)
    with_f = table.feed_lines[np.searchsorted(table.feed_lines, pos):
                              np.searchsorted(table.feed_lines, end)]
    if len(with_f):
        other = table.cells[with_f, 6] * scale != feed
        if other.any():
            end = int(with_f[np.argmax(other)])
    if len(table.extra_lines):
        end = _extra_end(machine, table, pos, end, scale)
    count = end - pos
    if count < BATCH_MIN_LINES:
        return None
    ends = np.empty((count, 3))
    for axis, now in enumerate((machine.x, machine.y, machine.z)):
        ends[:, axis] = _column(table.cells[pos:end, axis], now, scale)
    ends.setflags(write=False)
    start = machine.position()
    machine.arrive(10, *ends[-1].tolist())
    return FeedLines(number, tuple(texts[pos:end]), start, ends, machine.modal)


def _extra_end(machine: Machine, table: MoveTable, pos: int, end: int, scale: float) -> int:
    """The first line in pos..end - 1 whose A B C U V W words move an axis or name one not
    known (``end`` if none): the batch ends there.  A word that does not move its axis
    leaves it as it is (absolute distance, G90).  Looked for in spans that double, so the
    work is proportional to the batch."""
    now = np.array([machine.extra.values[letter] for letter in EXTRA_AXES])
    unit = np.array([1.0 if letter in "ABC" else scale for letter in EXTRA_AXES])
    lines = table.extra_lines
    lo = int(np.searchsorted(lines, pos))
    span = 2 * BATCH_MIN_LINES
    while lo < len(lines) and lines[lo] < end:
        reach = min(end, int(lines[lo]) + span)
        hi = int(np.searchsorted(lines, reach))
        words = table.cells[lines[lo:hi], _EXTRA:]
        moves = (~np.isnan(words) & ~(words * unit == now)).any(axis=1)
        if moves.any():
            return int(lines[lo + int(np.argmax(moves))])
        lo, span = hi, 2 * span
    return end


def _column(values: np.ndarray, start_mm: float, scale: float) -> np.ndarray:
    """(K,) mm of (K,) values in program units; NaN (not named) keeps the previous value
    (``start_mm`` before the first), as a line that does not name the axis does."""
    given = ~np.isnan(values)
    if given.all():
        return values * scale
    where = np.where(given, np.arange(1, len(values) + 1), 0)
    return np.concatenate([[start_mm], values * scale])[np.maximum.accumulate(where)]
