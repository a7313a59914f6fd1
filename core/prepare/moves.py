"""A run's moves as one polyline: arcs sampled inside their share of the band.

Straight moves are their end points; an arc becomes points whose polyline stays within
``arc_error_mm`` of it (:func:`~subtraj.core.prepare.arcs.sample_arcs`).  Every vertex says
whether it joins two moves (a corner may only be there, never inside a sampled arc).
"""

from __future__ import annotations

import numpy as np

from subtraj.core.prepare.arcs import sample_arcs
from subtraj.core.toolpath import FloatArray, IntArray, Run

__all__ = ["polyline_of"]


def polyline_of(run: Run, arc_error_mm: float) -> tuple[FloatArray, IntArray, IntArray, float]:
    """(points (M, 3), lines (M,), joins (M,) int64, error_mm) of a run's moves.

    joins[i] is 1 where vertex i is the end of one move and the start of the next; the first
    and last vertex are 0.  error_mm : how far the polyline may be from the programmed moves
    (the largest arc sampling error; 0 for straight moves).
    """
    points, lines = run.points_mm, run.lines
    count = len(points)
    joins = np.ones(count, dtype=np.int64)
    joins[0] = joins[-1] = 0
    arcs = run.arcs
    if arcs is None or not arcs.direction.any():
        return points, lines, joins, 0.0
    moves = np.flatnonzero(arcs.direction)
    sampled, counts, error = sample_arcs(points, arcs, moves, lines, max_error_mm=arc_error_mm)
    # point 0, then each move's: a line its end, an arc its samples (the last its end)
    sizes = np.ones(count - 1, dtype=np.int64)
    sizes[moves] = counts
    at = np.cumsum(sizes) - sizes + 1  # where each move's points start
    total = int(sizes.sum()) + 1
    out_points = np.empty((total, points.shape[1]))
    out_lines = np.empty(total, dtype=np.int64)
    out_joins = np.zeros(total, dtype=np.int64)
    out_points[0], out_lines[0], out_joins[0] = points[0], lines[0], joins[0]
    straight = np.flatnonzero(arcs.direction == 0)
    out_points[at[straight]] = points[straight + 1]
    out_lines[at[straight]] = lines[straight + 1]
    out_joins[at[straight]] = joins[straight + 1]
    inner = np.repeat(at[moves], counts) + (np.arange(len(sampled)) - np.repeat(
        np.cumsum(counts) - counts, counts))
    out_points[inner] = sampled
    out_lines[inner] = np.repeat(lines[moves + 1], counts)
    ends = at[moves] + counts - 1
    out_joins[ends] = joins[moves + 1]
    return out_points, out_lines, out_joins, error
