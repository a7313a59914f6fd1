"""The items that flow from the readers through the pipeline to the writers.

A reader yields, in program order, :class:`Run` items (feed moves that may be joined into one
smooth curve) and :class:`Verbatim` items (blocks written back exactly as they came).  The
pipeline (:mod:`subtraj.core.pipeline`) turns every run into certified :class:`Piece` objects
for the writer.  Arrays are float64 (int64 for line numbers) and read-only once built.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import MISSING, dataclass, field, fields
from typing import Any, Generic, TypeVar

import numpy as np
from numpy.typing import NDArray

from subtraj.core.errors import GeometryError

__all__ = ["FloatArray", "IntArray", "Move", "Verbatim", "Arcs", "Run", "Item", "frozen",
           "Maker"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
_T = TypeVar("_T", bound=np.generic)
_C = TypeVar("_C")


def frozen(array: NDArray[_T]) -> NDArray[_T]:
    """``array``, made read-only (returned for chaining)."""
    array.setflags(write=False)
    return array


class Maker(Generic[_C]):
    """Instances of the frozen dataclass ``cls`` made without its ``__init__`` (which pays one
    ``object.__setattr__`` per field): ``maker(**fields)``, the fields not given at their
    defaults; the same object, at a third of the cost, for readers that make one per input
    line.  ``cls`` may have no ``__post_init__`` and no ``default_factory`` field."""

    def __init__(self, cls: type[_C]) -> None:
        assert not hasattr(cls, "__post_init__"), f"{cls.__name__} has a __post_init__"
        self.cls = cls
        self.defaults: dict[str, Any] = {}
        for item in fields(cls):  # type: ignore[arg-type]
            assert item.default_factory is MISSING, f"{item.name} has a default factory"
            if item.default is not MISSING:
                self.defaults[item.name] = item.default

    def __call__(self, **values: Any) -> _C:
        made = object.__new__(self.cls)
        state = made.__dict__
        state.update(self.defaults)
        state.update(values)
        return made


@dataclass(frozen=True)
class Move:
    """The motion of a block written back verbatim, for an output that streams every motion
    (a servo table).

    kind : 'rapid', 'line', 'arc', 'dwell' (the tool stands ``dwell_s`` at ``end_mm``);
    'other' a move the stream cannot follow (a probe, a tapping cycle: ``why`` says what it
    is and why).  start_mm, end_mm : (x, y, z) machine coordinates, mm (program coordinates
    plus the offsets where the reader knows them, else the program's; NaN where unknown).
    via_mm : the point a rapid passes on its way (G28, G30).  feed_mm_min : the feed in force
    (None for a rapid or where none is).  centre_mm, clockwise, turns, plane : an arc's (see
    :class:`Arcs`; the centre in the same coordinates).
    """

    kind: str
    start_mm: tuple[float, float, float]
    end_mm: tuple[float, float, float]
    feed_mm_min: float | None = None
    centre_mm: tuple[float, float, float] | None = None
    clockwise: bool = False
    turns: int = 1
    plane: tuple[int, int, int] = (0, 1, 2)
    via_mm: tuple[float, float, float] | None = None
    dwell_s: float = 0.0
    why: str = ""


@dataclass(frozen=True)
class Verbatim:
    """A block written back verbatim: its original text (no line ending), its input line, and
    whether it moves the tool (a rapid, a move the pipeline leaves alone).

    codes : its G codes, then its M codes, as names ('G0', 'G59.1', 'M3'), for the profile
    check; None where the reader did not read them (the check then reads the text).
    reason : why a feed move was left alone (a rotary axis moves, M codes on the line, ...);
    '' for every other block (rapids included).  position_mm : where the tool is after the
    block (program coordinates, mm; NaN for an axis the reader does not know; None where
    it did not read the block).  move : its motion, where it moves (:class:`Move`).
    dwell_s : the time it dwells (G4).  path : where the block makes several motions, all
    of them in order (a canned cycle's rapids, feeds and dwells, the arcs of a NURBS curve;
    () for a block whose motion another block makes); None: ``move`` is its motion.
    acts : the block acts on the machine (False: an O-word line, a line that only assigns
    parameters, a line that does not run), so a table gives it no event.  again : a line of
    an O-word block run again (a loop's next turn, a sub's call), for an output that streams
    every motion (its motion and its event); never written back.  feed_only : the block
    does nothing but set the feed (an F word, perhaps an N word: no code, no other word, no
    comment), so a stream of every motion goes on through it moving.
    """

    text: str
    line: int = 0
    moves: bool = False
    codes: tuple[str, ...] | None = None
    reason: str = ""
    position_mm: tuple[float, float, float] | None = None
    move: Move | None = None
    dwell_s: float = 0.0
    path: tuple[Move, ...] | None = None
    acts: bool = True
    again: bool = False
    feed_only: bool = False


@dataclass(frozen=True)
class Arcs:
    """The circular and helical moves of a run, one entry per move.

    Move i goes from ``points_mm[i]`` to ``points_mm[i + 1]`` of its run.
    direction : (N - 1,) int8, 0 a straight move, +1 counter-clockwise (G3), -1 clockwise (G2).
    centre_mm : (N - 1, 3) float64 arc centres (any value for straight moves); the coordinate
        along the plane's normal is the start's.
    turns : (N - 1,) int64 full turns (the P word; 1 = an ordinary arc).
    plane : (u, v, normal) axis indices of the arc plane (G17 (0, 1, 2), G18 (2, 0, 1),
        G19 (1, 2, 0)).
    """

    direction: NDArray[np.int8]
    centre_mm: FloatArray
    turns: IntArray
    plane: tuple[int, int, int] = (0, 1, 2)


@dataclass(frozen=True)
class Run:
    """One run of feed moves that may be joined into one smooth curve.

    points_mm : (N, 3) float64: where the run starts, then the end of every move (program
        coordinates, mm; z = 0 for 2-D data).  Point lists: the points in order.
    lines : (N,) int64 input line of each point (0 where unknown).
    arcs : the arc moves, or None when every move is straight.
    closed : the last point joins the first (it is not repeated in ``points_mm``; a closed
        run that arrives in parts says so on every part, and its last part ends on the
        first point again, see ``context``).
    feed_mm_min : programmed feed, or None (point lists have none).
    dims : 2 or 3, how many axes the input gave (a point list's width; 3 for G-code).
    skip_axes : axes (0 X, 1 Y, 2 Z) whose position is unknown all along the run (a 2-D
        program that never programs Z): they are 0 here and never written.
    unit_mm : mm per unit of the program the run came from (25.4 after G20): output units.
    incremental : the program is in G91 (the writer wraps the run's absolute blocks).
    path_mode : the program's path control mode in force ('G64 P0.01'; None: never set),
        which the writer restores after the run.
    continues : the run goes on in the next item (a long run arrives in bounded parts; the
        next part starts where this one ends).
    context : (before, after) points at the start and at the end of ``points_mm`` that are
        context only: fitted so that the curve runs on smoothly there, never walked.  A
        closed run in parts carries its last points before its first part's first point and
        its first points after its last part's last point (the first point again): the seam
        is then as smooth as any other place of the ring.  (0, 0) for every other run.
    label : where the run comes from (``FILE:LINE``), for messages.
    offset_mm : machine minus program coordinates (mm) along the run, where the reader knows
    the offsets (a fresh machine: an output in machine coordinates adds it); else 0.
    """

    points_mm: FloatArray
    lines: IntArray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    arcs: Arcs | None = None
    closed: bool = False
    feed_mm_min: float | None = None
    dims: int = 3
    skip_axes: tuple[int, ...] = ()
    unit_mm: float = 1.0
    incremental: bool = False
    path_mode: str | None = None
    continues: bool = False
    context: tuple[int, int] = (0, 0)
    label: str = ""
    offset_mm: tuple[float, float, float] = (0.0, 0.0, 0.0)

    @staticmethod
    def from_points(
        points: NDArray[np.floating] | Sequence[Sequence[float]],
        *,
        closed: bool = False,
        feed_mm_min: float | None = None,
        lines: NDArray[np.integer] | Sequence[int] | None = None,
        label: str = "",
    ) -> Run:
        """Checked factory: (N, 2) or (N, 3) finite points; a repeated closing point is dropped."""
        xyz = np.asarray(points, dtype=np.float64)
        if xyz.ndim != 2 or xyz.shape[1] not in (2, 3):
            raise GeometryError(f"points must be (N, 2) or (N, 3), got shape {xyz.shape}")
        if not np.isfinite(xyz).all():
            raise GeometryError("points must be finite")
        dims = xyz.shape[1]
        if dims == 2:
            xyz = np.column_stack([xyz, np.zeros(len(xyz))])
        rows = np.zeros(len(xyz), dtype=np.int64) if lines is None else np.asarray(
            lines, dtype=np.int64)
        if rows.shape != (len(xyz),):
            raise GeometryError("lines must have one entry per point")
        if closed and len(xyz) > 1 and np.array_equal(xyz[0], xyz[-1]):
            xyz, rows = xyz[:-1], rows[:-1]
        return Run(
            points_mm=frozen(np.ascontiguousarray(xyz)),
            lines=frozen(np.ascontiguousarray(rows)),
            closed=closed,
            feed_mm_min=feed_mm_min,
            dims=dims,
            label=label,
        )

    def __len__(self) -> int:
        return len(self.points_mm)


Item = Run | Verbatim
