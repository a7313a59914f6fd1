"""A run's moves as one polyline: arcs sampled inside their share of the band.

Straight moves are their end points; an arc becomes points whose polyline stays within
``arc_error_mm`` of it (:func:`~subtraj.core.prepare.arcs.sample_arc`).  Every vertex says
whether it joins two moves (a corner may only be there, never inside a sampled arc).
"""

from __future__ import annotations

import numpy as np

from subtraj.core.errors import GeometryError
from subtraj.core.prepare.arcs import ArcMove, sample_arc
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
    parts_p: list[FloatArray] = []
    parts_l: list[IntArray] = []
    parts_j: list[IntArray] = []
    error = 0.0
    done = 0  # points[: done + 1] are in the parts
    parts_p.append(points[:1])
    parts_l.append(lines[:1])
    parts_j.append(joins[:1])
    for move in np.flatnonzero(arcs.direction).tolist():
        parts_p.append(points[done + 1 : move + 1])  # the straight moves before the arc
        parts_l.append(lines[done + 1 : move + 1])
        parts_j.append(joins[done + 1 : move + 1])
        try:
            sampled, err = sample_arc(
                ArcMove(points[move], points[move + 1], arcs.centre_mm[move], arcs.plane,
                        bool(arcs.direction[move] < 0), int(arcs.turns[move])),
                max_error_mm=arc_error_mm,
            )
        except GeometryError as exc:
            raise exc.located(line=int(lines[move + 1]), col=1) from None
        error = max(error, err)
        inner = np.zeros(len(sampled), dtype=np.int64)
        inner[-1] = joins[move + 1]
        parts_p.append(sampled)
        parts_l.append(np.full(len(sampled), lines[move + 1], dtype=np.int64))
        parts_j.append(inner)
        done = move + 1
    parts_p.append(points[done + 1 :])
    parts_l.append(lines[done + 1 :])
    parts_j.append(joins[done + 1 :])
    return np.vstack(parts_p), np.concatenate(parts_l), np.concatenate(parts_j), error
