"""What a conversion did, for a picture of the whole program: :class:`Trace`.

A :class:`Trace` is a pipeline sink (pass it a writer to tee) that keeps, in program order,
the programmed path of every run (arcs sampled within 1 um), the output of every run (the
pieces' points), and the moves written back verbatim between known positions (rapids and
feed moves left alone).  For an output that streams every motion in machine coordinates (a
servo table of a program: ``machine=True``) the programmed path is placed there too (each
run's offset added), and the verbatim moves are the rows streamed for them (a rapid's
straight line, an arc left alone, a G28's way through its point).  Long programs are thinned
as they come, so a trace holds at most about ``max_points`` points of each kind whatever the
program's size; the runs' ends and every verbatim move are kept.  :meth:`Trace.distances_mm`
gives each kept output point's distance to the programmed path (exact to the segment,
through a k-d tree).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from subtraj.core.pipeline import Passing, Sink
from subtraj.core.prepare.moves import polyline_of
from subtraj.core.stream import Piece
from subtraj.core.toolpath import FloatArray, Run, Verbatim

__all__ = ["Trace", "TRACE_POINTS", "ARC_DRAW_MM"]

#: The verbatim moves that are straight lines (their programmed path, in machine coordinates).
_STRAIGHT = frozenset({"rapid", "line"})
#: Points of each kind a trace keeps, about (a figure shows no more).
TRACE_POINTS = 400_000
#: Arcs of the programmed path are drawn as chords within this distance (mm).
ARC_DRAW_MM = 0.001


@dataclass
class _Thinned:
    """Polylines kept in order, every ``stride``-th point of each (its ends always), the
    stride doubling whenever more than ``most`` points are held."""

    most: int
    parts: list[FloatArray] = field(default_factory=list)
    stride: int = 1
    held: int = 0

    def add(self, points: FloatArray) -> None:
        kept = _every(points, self.stride)
        self.parts.append(kept)
        self.held += len(kept)
        while self.held > self.most:
            self.stride *= 2
            self.parts = [_every(part, 2) for part in self.parts]
            self.held = sum(len(part) for part in self.parts)


def _every(points: FloatArray, stride: int) -> FloatArray:
    """Every ``stride``-th row of ``points`` and its last one."""
    if stride == 1 or len(points) <= 2:
        return points
    index = np.arange(0, len(points), stride)
    if index[-1] != len(points) - 1:
        index = np.append(index, len(points) - 1)
    return points[index]


class Trace(Passing):
    """The whole program, programmed and converted (see the module docstring).

    After the conversion: ``programmed`` and ``output`` are lists of (K, 3) float64 mm
    polylines, one per run (thinned); ``verbatim_moves`` a list of (K, 3) polylines: from the
    position before each verbatim move to the one after it (K = 2), or with ``machine`` the
    rows of each (thinned); ``runs`` the runs seen.
    """

    def __init__(self, inner: Sink | None = None, *, max_points: int = TRACE_POINTS,
                 machine: bool = False) -> None:
        super().__init__(inner)
        self.machine = machine
        self._programmed = _Thinned(max_points)
        self._output = _Thinned(max_points)
        self._segments: list[FloatArray] = []  # verbatim moves between known positions
        self._moved = _Thinned(max_points)  # verbatim moves' rows (machine)
        self._straight = _Thinned(max_points)  # verbatim straight moves, programmed (machine)
        self.runs = 0
        self._at: FloatArray | None = None  # where the tool is, if known
        self._piece: list[FloatArray] = []
        self._in_run = False

    @property
    def programmed(self) -> list[FloatArray]:
        return self._programmed.parts

    @property
    def output(self) -> list[FloatArray]:
        return self._output.parts

    @property
    def verbatim_moves(self) -> list[FloatArray]:
        return self._moved.parts if self.machine else self._segments

    # ------------------------------------------------------------------ the sink
    def verbatim(self, block: Verbatim) -> None:
        position = block.position_mm
        if self.machine:  # its rows come as pieces; a straight move is programmed path too
            for move in block.path if block.path is not None else (block.move,):
                if move is not None and move.kind in _STRAIGHT:
                    ends = [move.start_mm, *([move.via_mm] if move.via_mm else []),
                            move.end_mm]
                    line = np.array(ends, dtype=np.float64)
                    if np.isfinite(line).all():
                        self._straight.add(line)
        elif position is not None and all(math.isfinite(v) for v in position):
            here = np.array(position, dtype=np.float64)
            if block.moves and self._at is not None and not np.array_equal(here, self._at):
                self._segments.append(np.vstack([self._at, here]))
            self._at = here
        elif block.moves:
            self._at = None
        super().verbatim(block)

    def run_start(self, run: Run) -> None:
        points, _, _, _ = polyline_of(run, ARC_DRAW_MM)
        points = np.ascontiguousarray(points[:, :3])
        if self.machine:
            points = points + np.asarray(run.offset_mm[: points.shape[1]])
        self._programmed.add(points)
        self._piece = []
        self._in_run = True
        super().run_start(run)

    def piece(self, piece: Piece) -> None:
        points = np.zeros((len(piece.points_mm), 3))
        points[:, : piece.points_mm.shape[1]] = piece.points_mm
        if self._in_run and not piece.verbatim:
            self._piece.append(points if not self._piece else points[1:])
        elif len(points) > 1 and np.ptp(points, axis=0).any():  # a verbatim move (not a dwell)
            self._moved.add(points)
        super().piece(piece)

    def run_end(self, run: Run) -> None:
        if self._piece:
            self._output.add(np.vstack(self._piece))
            self._at = self._piece[-1][-1].copy()
        self._piece = []
        self._in_run = False
        self.runs += 1
        super().run_end(run)

    # ---------------------------------------------------------------- the measure
    def distances_mm(self) -> list[FloatArray]:
        """For each run's kept output points, (K,) their distance (mm) to the programmed path
        of the whole program (the nearest segment of any run, exactly; in machine coordinates
        of the straight verbatim moves too, which a run's rows may round a corner onto)."""
        parts = [*self.programmed, *self._straight.parts]
        segments = [(part[:-1], part[1:]) for part in parts if len(part) > 1]
        if not segments:
            return [np.zeros(len(part)) for part in self.output]
        a = np.vstack([start for start, _ in segments])
        b = np.vstack([end for _, end in segments])
        return [_distance_to_segments(part, a, b) for part in self.output]


#: Long segments are found by pieces at most this long (mm); output points are measured this
#: many at a time.
_PIECE_MM = 1.0
_CHUNK_POINTS = 32_768


def _distance_to_segments(points: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """(K,) the distance of each of ``points`` (K, 3) to the nearest of the segments a[i] b[i]
    ((S, 3) each): a k-d tree over the segments' pieces finds every segment that can be the
    nearest, then the point-segment distance decides."""
    from scipy.spatial import cKDTree

    length = np.sqrt(((b - a) ** 2).sum(axis=1))
    pieces = np.maximum(1, np.ceil(length / _PIECE_MM)).astype(np.int64)
    owner = np.repeat(np.arange(len(a)), pieces)
    start = np.repeat(np.cumsum(pieces) - pieces, pieces)
    t = (np.arange(len(owner)) - start + 0.5) / pieces[owner]
    centres = a[owner] + t[:, None] * (b - a)[owner]
    reach = 0.5 * float((length / pieces).max())
    tree = cKDTree(centres)
    out = np.empty(len(points))
    for first in range(0, len(points), _CHUNK_POINTS):
        chunk = points[first: first + _CHUNK_POINTS]
        near, _ = tree.query(chunk)
        lists = tree.query_ball_point(chunk, near + reach)
        counts = np.fromiter((len(found) for found in lists), np.int64, len(lists))
        flat = np.fromiter((j for found in lists for j in found), np.int64, int(counts.sum()))
        which = np.repeat(np.arange(len(chunk)), counts)
        seg = owner[flat]
        ab = b[seg] - a[seg]
        denom = (ab * ab).sum(axis=1)
        along = np.clip(((chunk[which] - a[seg]) * ab).sum(axis=1)
                        / np.where(denom > 0.0, denom, 1.0), 0.0, 1.0)
        gap = chunk[which] - (a[seg] + along[:, None] * ab)
        best = np.full(len(chunk), np.inf)
        np.minimum.at(best, which, np.sqrt((gap * gap).sum(axis=1)))
        out[first: first + len(chunk)] = best
    return out
