"""The interpreter's fast paths for the lines CAM programs are made of.

* :data:`FAST_MOVE` and :func:`fast_move`: one regex for ``[N..] [G1|G2|G3] [X..] [Y..] [Z..]
  [I.. J.. | R..] [F..]`` lines, which become events without the tokenizer;
* :class:`PlainChunk` and :func:`plain_lines`: runs of plain ``G1`` lines matched a chunk at
  a time and turned into one :class:`~subtraj.gcode.events.FeedLines` batch of arrays.

Both give exactly the events of the general path (the tests compare); anything they do not
want takes it.
"""

from __future__ import annotations

import dataclasses
import re
from typing import TYPE_CHECKING

import numpy as np

from subtraj.gcode.arc_centres import ArcProblem
from subtraj.gcode.events import Event, Feed, FeedLines, Modal, Vec3, Verbatim, vec
from subtraj.gcode.lexer import ACTIVE_COMMENTS

if TYPE_CHECKING:
    from subtraj.gcode.machine import Machine

__all__ = ["FAST_MOVE", "fast_move", "batchable", "plain_lines", "PlainChunk", "BATCH_LINES",
           "BATCH_PAUSE_CHUNKS"]

# The common CAM lines, read with one regex: [N..] [G1|G2|G3] [X..] [Y..] [Z..] [I.. J.. | R..]
# [F..] in that order, then at most one comment.  At most 20 digits a side, so no number can
# overflow.  Anything else, or anything this fast path does not want, takes the tokenizer.
_NUM = r"([-+]?(?:[0-9]{1,20}(?:\.[0-9]{0,20})?|\.[0-9]{1,20}))[ \t]*"


FAST_MOVE = re.compile(
    r"[ \t]*(?:[Nn][0-9]{1,9}[ \t]*)?(?:[Gg]0{0,3}([123])(?![0-9.])[ \t]*)?"
    rf"(?:[Xx]{_NUM})?(?:[Yy]{_NUM})?(?:[Zz]{_NUM})?"
    rf"(?:[Ii]{_NUM})?(?:[Jj]{_NUM})?(?:[Rr]{_NUM})?(?:[Ff]{_NUM})?"
    r"(?:\(([^()\x00-\x08\x0a-\x1f\x7f]*)\)[ \t]*)?(?:;([^\x00-\x08\x0a-\x1f\x7f]*))?"
)

# The batch path (``interpret(..., batches=True)``): consecutive lines that are nothing but
# [N..] [G1] [X..] [Y..] [Z..] [F..], matched a chunk at a time by one findall.  The numbers
# are _NUM's; possessive quantifiers (nothing after them could match what they gave back)
# make it about 1.5 times faster.
_PLAIN_NUM = r"([-+]?+(?:[0-9]{1,20}+(?:\.[0-9]{0,20}+)?+|\.[0-9]{1,20}+))[ \t]*+"

_PLAIN_G1 = re.compile(
    r"^[ \t]*+(?:[Nn][0-9]{1,9}+[ \t]*+)?+([Gg]0{0,3}+1(?![0-9.])[ \t]*+)?+"
    rf"(?:[Xx]{_PLAIN_NUM})?+(?:[Yy]{_PLAIN_NUM})?+(?:[Zz]{_PLAIN_NUM})?+(?:[Ff]{_PLAIN_NUM})?+$",
    re.MULTILINE,
)

#: Lines read at a time by the batch path.
BATCH_LINES = 1024

#: Fewer plain lines than this in a row take the line-by-line path (arrays do not pay).
BATCH_MIN_LINES = 8

#: After a chunk that was less than half batches, this many chunks go line by line (a program
#: whose F changes every few lines pays little for the batch path's look-ahead).
BATCH_PAUSE_CHUNKS = 7

# Feed objects on the fast path: a frozen dataclass's __init__ pays one object.__setattr__
# per field; filling __dict__ makes the same object at a third of the cost.  (Feed must
# therefore have no __post_init__: tests/test_interpreter.py checks that.)
_FEED_DEFAULTS = {
    field.name: field.default for field in dataclasses.fields(Feed)
    if field.default is not dataclasses.MISSING
}


def _line_feed(line: int, text: str, start: Vec3, end: Vec3, modal: Modal) -> Feed:
    """``Feed(line, text, 'line', start, end, modal)``, built fast (see _FEED_DEFAULTS)."""
    event = object.__new__(Feed)
    event.__dict__.update({**_FEED_DEFAULTS, "line": line, "text": text, "kind": "line",
                           "start_mm": start, "end_mm": end, "modal": modal})
    return event


def _arc_feed(line: int, text: str, start: Vec3, end: Vec3, modal: Modal, centre: Vec3,
              clockwise: bool) -> Feed:
    """``Feed(..., 'arc', ..., centre_mm=centre, clockwise=clockwise)``, built fast."""
    event = object.__new__(Feed)
    event.__dict__.update({**_FEED_DEFAULTS, "line": line, "text": text, "kind": "arc",
                           "start_mm": start, "end_mm": end, "modal": modal,
                           "centre_mm": centre, "clockwise": clockwise})
    return event


def _is_active(comment: str) -> bool:
    return comment.lstrip(" \t").upper().replace(" ", "").startswith(ACTIVE_COMMENTS)


def fast_move(
    machine: Machine, groups: tuple[str | None, ...], line: int, text: str
) -> Event | None:
    """A line matched by ``FAST_MOVE``: a G1, or a G17 G2/G3 with I/J or R, from a known
    start.  None: not for the fast path (the general path decides, and raises errors)."""
    g, x, y, z, i, j, r, feed, comment, tail = groups
    if (comment or tail) and _is_active(comment or tail or ""):
        return None
    motion = machine.motion if g is None else 10 * int(g)
    if x is None and y is None and z is None and (motion == 10 or i is None and j is None):
        return None  # blank and comment-only lines too
    machine.seen_text = True  # a '%' from now on closes the program, never opens it
    if motion == 10:
        if i is not None or j is not None or r is not None:
            return None
    elif motion == 20 or motion == 30:
        if (r is None) == (i is None and j is None) or machine.plane != "G17":
            return None
    else:
        return None
    scale = machine.scale
    if feed is not None and float(feed) * scale != machine.feed_mm_min:
        if feed[0] == "-":
            return None
        machine.feed_mm_min = float(feed) * scale
        machine._refresh_modal()
    if not machine.feed_mm_min:
        return None
    sx, sy, sz = machine.x, machine.y, machine.z
    if machine.distance == "G91":
        ex = sx if x is None else sx + float(x) * scale
        ey = sy if y is None else sy + float(y) * scale
        ez = sz if z is None else sz + float(z) * scale
    else:
        ex = sx if x is None else float(x) * scale
        ey = sy if y is None else float(y) * scale
        ez = sz if z is None else float(z) * scale
    known = sx - sx == 0.0 and sy - sy == 0.0 and sz - sz == 0.0  # start not NaN
    if motion == 10:
        start = machine._position if machine._position is not None else machine.position()
        machine.motion = 10
        machine.x, machine.y, machine.z = ex, ey, ez
        end = machine._position = vec(ex, ey, ez)
        # an unknown axis that the line does not name stays unknown and is not touched
        if known or ((x is None or sx == sx) and (y is None or sy == sy)
                     and (z is None or sz == sz)):
            return _line_feed(line, text, start, end, machine.modal)
        return Verbatim(line, text, end, machine.modal, True)
    if not known:
        return None
    try:
        if r is not None:
            cx, cy = machine.arc_r(sx, sy, ex, ey, float(r) * scale, motion == 20)
        else:
            cx, cy = machine.arc_ijk(sx, sy, ex, ey, float(i or 0.0) * scale,
                                   float(j or 0.0) * scale)
    except ArcProblem:
        return None
    start = machine._position if machine._position is not None else machine.position()
    centre = vec(cx, cy, sz)
    machine.motion = motion
    machine.x, machine.y, machine.z = ex, ey, ez
    end = machine._position = vec(ex, ey, ez)
    return _arc_feed(line, text, start, end, machine.modal, centre, motion == 20)


def batchable(machine: Machine) -> bool:
    """Plain G1 lines from here could be feed moves (see :meth:`plain_lines`)."""
    return (not machine.ended and machine.motion == 10 and machine.distance == "G90"
            and bool(machine.feed_mm_min))


def plain_lines(machine: Machine, chunk: PlainChunk, pos: int, number: int) -> FeedLines | None:
    """The plain G1 lines at chunk.lines[pos:] as one batch (None: the next line is not
    one).

    Exactly what :meth:`fast_move` does line by line (``batchable()`` must hold): absolute
    targets, F equal to the modal feed, unknown axes not named (they stay unknown).  A
    line that is not plain, names no axis, has another F or names an unknown axis ends the
    batch and takes the line-by-line path.  The work is vectorised over the rest of the
    chunk, then proportional to the batch."""
    scale, feed = machine.scale, machine.feed_mm_min
    # first the next few lines in plain Python: a short batch takes the line-by-line path
    few = pos + BATCH_MIN_LINES
    if few > len(chunk.lines):
        return None
    unknown = (machine.x != machine.x, machine.y != machine.y, machine.z != machine.z)
    for index in range(pos, few):
        x, y, z, f_text = chunk.xs[index], chunk.ys[index], chunk.zs[index], chunk.fs[index]
        if (not chunk.plain_list[index] or not (x or y or z)
                or (f_text and float(f_text) * scale != feed)
                or (unknown[0] and x) or (unknown[1] and y) or (unknown[2] and z)):
            return None
    f = chunk.feed[pos:]
    stop = ~chunk.plain[pos:] | ~chunk.named[pos:] | (~np.isnan(f) & (f * scale != feed))
    axes = ((machine.x, chunk.has_x), (machine.y, chunk.has_y), (machine.z, chunk.has_z))
    for now, named in axes:
        if now != now:  # unknown: a line naming it cannot be smoothed
            stop |= named[pos:]
    count = int(np.argmax(stop)) if stop.any() else len(stop)
    if count == 0:
        return None
    end = pos + count
    ends = np.empty((count, 3))
    ends[:, 0] = _column(chunk.xs[pos:end], machine.x, scale)
    ends[:, 1] = _column(chunk.ys[pos:end], machine.y, scale)
    ends[:, 2] = _column(chunk.zs[pos:end], machine.z, scale)
    ends.setflags(write=False)
    start = machine.position()
    machine.seen_text = True
    machine._set(*ends[-1].tolist())
    return FeedLines(number, tuple(chunk.lines[pos:end]), start, ends, machine.modal)


class PlainChunk:
    """Which lines of a chunk are plain G1 lines, and their words, found once per chunk.

    lines : the K lines; plain, has_x/y/z : (K,) bool; xs, ys, zs : (K,) number strings
    ('' = not named, or not a plain line); feed : (K,) F in program units (NaN = none)."""

    def __init__(self, lines: list[str]) -> None:
        self.lines = lines
        count = len(lines)
        joined = "\n".join(lines)
        found: list[tuple[str, ...]] = _PLAIN_G1.findall(joined)
        if len(found) == count and joined.count("\n") == count - 1:
            self.plain = np.ones(count, dtype=bool)
        else:  # some line is not plain: match them one by one
            match = _PLAIN_G1.fullmatch
            empty = ("",) * 5
            hits = [None if "\n" in text else match(text) for text in lines]
            self.plain = np.array([hit is not None for hit in hits], dtype=bool)
            found = [empty if hit is None else tuple(g or "" for g in hit.groups())
                     for hit in hits]
        columns: list[tuple[str, ...]] = list(zip(*found, strict=True)) if found else [()] * 5
        self.xs, self.ys, self.zs, fs = columns[1], columns[2], columns[3], columns[4]
        self.has_x, self.has_y, self.has_z = (
            np.ones(count, dtype=bool) if "" not in column
            else np.array([bool(text) for text in column], dtype=bool)
            for column in (self.xs, self.ys, self.zs)
        )
        self.named = self.has_x | self.has_y | self.has_z
        self.feed = (np.full(count, np.nan) if not any(fs)
                     else np.array([text or "nan" for text in fs], dtype=np.float64))
        self.fs = fs
        self.plain_list: list[bool] = self.plain.tolist()


def _column(values: tuple[str, ...], start_mm: float, scale: float) -> np.ndarray:
    """(K,) mm of number strings in program units; '' keeps the previous value (``start_mm``
    before the first), as a line that does not name the axis does."""
    if "" not in values:
        return np.array(values, dtype=np.float64) * scale
    if not any(values):
        return np.full(len(values), start_mm)
    given = [index for index, text in enumerate(values) if text]
    where = np.zeros(len(values), dtype=np.int64)
    where[given] = np.arange(1, len(given) + 1)
    named = np.array([values[i] for i in given], dtype=np.float64) * scale
    return np.concatenate([[start_mm], named])[np.maximum.accumulate(where)]
