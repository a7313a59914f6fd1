"""What the G-code interpreter tells the rest of subtraj, one event per input line.

The interpreter (``subtraj.gcode.interpreter``) reads a program line by line and yields, for
every line, exactly one event: a :class:`Feed` for a line whose only effect is one feed move
(G1/G2/G3) that may be smoothed, or a :class:`Passthrough` for every other line (rapids, M/S/T
words, offsets, comments, blank lines, lines mixing motion with other words...), which is
written back unchanged.  Both carry the tool position after the line in program coordinates
(mm, absolute, in the current coordinate system), NaN for axes the interpreter cannot know
(after G28/G30, a coordinate-system change, ...).
"""

from __future__ import annotations

import struct
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

Vec3 = NDArray[np.float64]
Plane = Literal["G17", "G18", "G19"]
_PACK3 = struct.Struct("=3d").pack


def vec(x: float, y: float, z: float) -> Vec3:
    """A read-only (3,) float64 array: events share them (one move's end is the next's start),
    so nobody may change one in place.  (A view of immutable bytes: as fast as np.array.)"""
    return np.frombuffer(_PACK3(x, y, z), dtype=np.float64)


@dataclass(frozen=True)
class Modal:
    """The modal state that a run must share (a change of any of these ends a run).

    units : 'G20' (inch) or 'G21' (mm) — the program's own units, used when writing back.
    distance : 'G90' or 'G91'.  plane : arc plane.  feed_mm_min : modal F in mm/min (None
    before any F).  path_mode : the program's path control mode as a line ('G61', 'G61.1',
    'G64 P0.01'; None before the program sets one), restored after each run.  offset_mm :
    machine minus program coordinates (mm), where the interpreter knows the offsets (a fresh
    machine, :mod:`subtraj.gcode.fresh_machine`; else 0).  Other state (tool, spindle) is not
    here: lines that change it are passed through.
    """

    units: Literal["G20", "G21"] = "G21"
    distance: Literal["G90", "G91"] = "G90"
    arc_distance: Literal["G90.1", "G91.1"] = "G91.1"
    plane: Plane = "G17"
    feed_mm_min: float | None = None
    path_mode: str | None = None
    offset_mm: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Feed:
    """A line whose only effect is one feed move.

    line : 1-based input line; text : the original line (no line ending).
    kind : 'line' (G1) or 'arc' (G2/G3).  start_mm, end_mm : (3,) float64 program coords, mm.
    centre_mm : (3,) arc centre (its axis-normal coordinate equals start's), None for lines.
    clockwise : G2.  turns : P word (1 = ordinary arc).  modal : state in force for the move.
    modes : the plane, distance and units codes on the line ('G18', 'G91'), which the reader
    writes back on a line of their own when the move is smoothed.
    """

    line: int
    text: str
    kind: Literal["line", "arc"]
    start_mm: Vec3
    end_mm: Vec3
    modal: Modal
    centre_mm: Vec3 | None = None
    clockwise: bool = False
    turns: int = 1
    modes: tuple[str, ...] = ()

    @property
    def position_mm(self) -> Vec3:
        return self.end_mm


#: Why a feed move from a position the controller decides is left alone.
UNKNOWN_START = "the start is not known (program start, tool change, G28, G92, ...)"


@dataclass(frozen=True)
class Step:
    """One motion of a line that makes several, for an output that streams every motion: a
    canned cycle's rapids, feeds and dwells, the arcs LinuxCNC makes of a NURBS curve.

    kind : 'rapid', 'line', 'arc' or 'dwell'.  end_mm : (x, y, z) where it ends, program
    coordinates of the line's modal state, mm (a dwell's: where the tool stands).
    centre_mm, clockwise : an arc's, in the XY plane (the centre's z is the end's).
    dwell_s : a dwell's time (s).
    """

    kind: Literal["rapid", "line", "arc", "dwell"]
    end_mm: tuple[float, float, float]
    centre_mm: tuple[float, float, float] | None = None
    clockwise: bool = False
    dwell_s: float = 0.0


@dataclass(frozen=True)
class Passthrough:
    """A line passed through: written back exactly as it came (the reader makes it a
    :class:`~subtraj.core.toolpath.Verbatim` item, which ends a run).

    position_mm : (3,) tool position after the line (NaN where unknown).
    motion : the line moves the tool (rapid, or a feed move mixed with other words).
    codes : the line's G codes, then its M codes, as names ('G1', 'G59.1', 'M3'), for the
    profile check; None where the line was not read (after the program end).
    reason : why a feed move is left alone ('': not a feed move, or a rapid).
    motion_code : for a line that moves, the motion mode that moved it (tenths: 0 a rapid,
    10 G1, 20/30 an arc, others a cycle, a probe, G28...); arc : an arc's (centre (3,),
    clockwise, turns); via_mm : (3,) the point a G28/G30 passes.  dwell_s : a G4's dwell
    (s).  steps : the motions of a line that makes several, in order (a canned cycle; a
    NURBS curve at its G5.3; () for a G5.2 control point: the tool moves at G5.3); None
    where the line makes at most one (described by ``motion_code``).  why : what its motion
    is where such a stream cannot follow it (a probe, a tapping cycle; '' otherwise).  For
    an output that streams every motion (a servo table).
    acts : the line acts on the machine (False for an O-word line, a line that only assigns
    parameters, a line that does not run: a false branch, a sub where it is defined).
    again : a line of an O-word block run again from the kept lines (a loop's next turn, a
    sub's call), given only to an output that streams every motion: never written back.
    feed_only : the line sets the feed and does nothing else (an F word, perhaps an N word:
    no code, no other word, no comment).
    """

    line: int
    text: str
    position_mm: Vec3
    modal: Modal
    motion: bool = False
    codes: tuple[str, ...] | None = None
    reason: str = ""
    motion_code: int | None = None
    arc: tuple[Vec3, bool, int] | None = None
    dwell_s: float = 0.0
    via_mm: Vec3 | None = None
    steps: tuple[Step, ...] | None = None
    why: str = ""
    acts: bool = True
    again: bool = False
    feed_only: bool = False


@dataclass(frozen=True)
class FeedLines:
    """Consecutive plain ``G1`` lines (the batched interpreter), one array for all.

    Stands for exactly the :class:`Feed` events of lines ``first_line .. first_line + K - 1``
    (see :meth:`events`): line i goes from ``ends_mm[i - 1]`` (``start_mm`` for i = 0) to
    ``ends_mm[i]``, all in ``modal``, every start known.
    texts : (K,) the lines; start_mm : (3,); ends_mm : (K, 3) float64 read-only, mm.
    """

    first_line: int
    texts: tuple[str, ...]
    start_mm: Vec3
    ends_mm: NDArray[np.float64]
    modal: Modal

    def events(self) -> Iterator[Feed]:
        """The per-line events this batch stands for."""
        start = self.start_mm
        for index, text in enumerate(self.texts):
            end = self.ends_mm[index]
            yield Feed(self.first_line + index, text, "line", start, end, self.modal)
            start = end


Event = Feed | Passthrough
BatchedEvent = Feed | Passthrough | FeedLines
