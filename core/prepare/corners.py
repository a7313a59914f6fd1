"""Sharp corners: where a path turns by more than a threshold, a smooth run must end.

A corner is pinned: the run before it ends exactly on it and the next begins there, so no
spline ever rounds off a corner that the input asks for.

For a planner that slows down at its joins (Grbl), a join where a long straight segment
meets much shorter ones nearly straight on (a pad's circle and the trace that leaves it
tangentially) is pinned too: one spline over both must swing across the straight to come
out of the curve, and the blocks, kept within what the band leaves, turn sharply there;
pinned, the straight segment is its own block and the curve ends where the program's does.
"""

from __future__ import annotations

import math

import numpy as np

from subtraj.core.toolpath import FloatArray, IntArray

__all__ = ["corner_mask"]


#: With ``straights``, a join where one segment is at least this many times longer than the
#: other, and that turns by less than STRAIGHT_TURN_DEG (a tangent exit), is pinned too.
STRAIGHT_RATIO = 8.0
STRAIGHT_TURN_DEG = 10.0


def corner_mask(points: FloatArray, joins: IntArray, corner_angle_deg: float, *,
                straights: bool = False) -> IntArray:
    """Indices of the interior vertices of ``points`` (N, D) that are corners.

    joins : (N,) non-zero where a corner may be (a join between two moves; not inside a
    sampled arc).  A vertex is a corner when the direction turns there by more than the angle
    (180: never), or, with ``straights``, when one of its segments is STRAIGHT_RATIO times
    longer than the other and it turns by less than STRAIGHT_TURN_DEG.  Consecutive points
    must differ.
    """
    if len(points) < 3 or (corner_angle_deg >= 180.0 and not straights):
        return np.zeros(0, dtype=np.int64)
    d = np.diff(points, axis=0)
    length = np.sqrt((d * d).sum(axis=1))
    d = d / length[:, None]
    cos = (d[:-1] * d[1:]).sum(axis=1)
    sharp = cos < math.cos(math.radians(corner_angle_deg)) if corner_angle_deg < 180.0 else \
        np.zeros(len(cos), dtype=bool)
    if straights:
        longer = np.maximum(length[:-1], length[1:])
        sharp |= ((longer >= STRAIGHT_RATIO * np.minimum(length[:-1], length[1:]))
                  & (cos > math.cos(math.radians(STRAIGHT_TURN_DEG))))
    return np.flatnonzero(sharp & (np.asarray(joins)[1:-1] != 0)) + 1
