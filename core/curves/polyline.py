"""The subdivided curve that the walk follows: a polyline of points on the curve.

Every scheme (uniform, non-uniform, adaptive) ends in a :class:`SubdividedCurve`: its vertices
lie on the run's spline (limit points), its arc lengths are the polyline's, and its
:class:`~subtraj.core.curves.levels.LevelChoice` says which level was used and what bound the
polyline keeps from the curve.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from subtraj.core.curves.levels import LevelChoice
from subtraj.core.geometry import cumulative_length
from subtraj.core.toolpath import FloatArray, IntArray

__all__ = ["SubdividedCurve", "polyline_from_vertices", "polyline_curve", "with_ramp_vertices",
           "RAMP_CHORDS"]


@dataclass(frozen=True)
class SubdividedCurve:
    """A run's curve, discretised.

    vertices_mm : (P, D) float64 polyline walked by the sampler (closed runs repeat vertex 0
        at the end, so the walk ends where it began).
    arc_mm : (P,) float64 cumulative polyline length, arc_mm[0] = 0.
    control_mm : (m, D) float64 control points of the level reached (closed: not repeated).
    data_index : (Q,) int64 polyline vertex of each kept data point; kept : (Q,) the indices
        of the data points that were kept (consecutive repeats removed).
    closed, choice : the run's topology and the level chosen.
    """

    vertices_mm: FloatArray
    arc_mm: FloatArray
    control_mm: FloatArray
    data_index: IntArray
    kept: IntArray
    closed: bool
    choice: LevelChoice

    @property
    def level(self) -> int:
        return self.choice.level

    @property
    def length_mm(self) -> float:
        return float(self.arc_mm[-1])


def polyline_from_vertices(vertices: FloatArray, closed: bool) -> tuple[FloatArray, FloatArray]:
    """(P, D) vertices -> (walked vertices, cumulative arc length); closed repeats vertex 0."""
    walked = np.vstack([vertices, vertices[:1]]) if closed else vertices
    walked = np.ascontiguousarray(walked, dtype=np.float64)
    return walked, cumulative_length(walked)


def polyline_curve(points_mm: FloatArray) -> SubdividedCurve:
    """An open polyline (M, D) as its own curve: level 0, every point a vertex, exact (bound
    0).  For a straight stretch, which the output follows segment by segment anyway."""
    vertices, arc = polyline_from_vertices(points_mm, False)
    index = np.arange(len(vertices), dtype=np.int64)
    index.setflags(write=False)
    longest = float(np.diff(arc).max()) if len(arc) > 1 else 0.0
    choice = LevelChoice(level=0, paper_level=0, tolerance_level=0, bound_mm=0.0,
                         max_segment_mm=longest, scheme="polyline")
    return SubdividedCurve(vertices_mm=vertices, arc_mm=arc, control_mm=vertices,
                           data_index=index, kept=index, closed=False, choice=choice)


#: Segments longer than this many chords get ramp vertices (:func:`with_ramp_vertices`).
RAMP_CHORDS = 4.0


def with_ramp_vertices(curve: SubdividedCurve, chord_mm: float) -> SubdividedCurve:
    """``curve`` with collinear vertices on every segment longer than RAMP_CHORDS chords, at
    ``d * 2**k`` (k = 0, 1, ...) from both of its ends up to its middle, where ``d`` is the
    chord or the neighbouring segment if that is shorter (a finer feature next to it).

    The polyline is the same; only the walk's chord, which is given per vertex and
    interpolated between vertices, can now change along a long segment: it is short near a
    bend at either end and full in between (a long line among short moves is otherwise
    walked with the chord of its ends).  Adds about 2 log2(length / d) vertices per long
    segment.
    """
    x, s = curve.vertices_mm, curve.arc_mm
    seg = np.diff(s)
    long = np.flatnonzero(seg > RAMP_CHORDS * chord_mm)
    if len(long) == 0 or not chord_mm > 0.0:
        return curve
    length = seg[long]
    count = len(seg)
    prev, succ = seg[(long - 1) % count], seg[(long + 1) % count]
    if not curve.closed:  # the ends of an open polyline have no neighbour
        prev = np.where(long > 0, prev, 0.0)
        succ = np.where(long < count - 1, succ, 0.0)
    floor = 1e-3 * chord_mm
    start = np.clip(np.where(prev > 0.0, prev, chord_mm), floor, chord_mm)  # (S,)
    end = np.clip(np.where(succ > 0.0, succ, chord_mm), floor, chord_mm)
    steps = int(np.ceil(np.log2(float(length.max()) / floor)))
    powers = 2.0 ** np.arange(steps)  # (K,)
    from_start = start[:, None] * powers[None, :]  # (S, K)
    from_end = end[:, None] * powers[None, :]
    half = 0.5 * length[:, None]
    t = np.concatenate([from_start / length[:, None], 1.0 - (from_end / length[:, None])[:, ::-1]],
                       axis=1)
    keep = np.concatenate([from_start < half, (from_end < half)[:, ::-1]], axis=1)
    count = keep.sum(axis=1)
    owner = np.repeat(long, count)  # the segment of each new vertex, in order
    frac = t[keep]
    new_x = x[owner] + frac[:, None] * (x[owner + 1] - x[owner])
    new_s = s[owner] + frac * seg[owner]
    # vertex i of the old polyline moves down by the new vertices before it
    added = np.zeros(len(s), dtype=np.int64)
    np.add.at(added, owner + 1, 1)
    position = np.arange(len(s)) + np.cumsum(added)
    total = len(s) + len(frac)
    vertices = np.empty((total, x.shape[1]))
    arc = np.empty(total)
    old = np.zeros(total, dtype=bool)
    old[position] = True
    vertices[old], arc[old] = x, s
    vertices[~old], arc[~old] = new_x, new_s
    data_index = np.ascontiguousarray(position[curve.data_index], dtype=np.int64)
    for array in (vertices, arc, data_index):
        array.setflags(write=False)
    return SubdividedCurve(vertices_mm=vertices, arc_mm=arc, control_mm=curve.control_mm,
                           data_index=data_index, kept=curve.kept, closed=curve.closed,
                           choice=curve.choice)
