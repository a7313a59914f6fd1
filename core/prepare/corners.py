"""Sharp corners: where a path turns by more than a threshold, a smooth run must end.

A corner is pinned: the run before it ends exactly on it and the next begins there, so no
spline ever rounds off a corner that the input asks for.
"""

from __future__ import annotations

import math

import numpy as np

from subtraj.core.toolpath import FloatArray, IntArray

__all__ = ["corner_mask"]


def corner_mask(points: FloatArray, joins: IntArray, corner_angle_deg: float) -> IntArray:
    """Indices of the interior vertices of ``points`` (N, D) that are corners.

    joins : (N,) non-zero where a corner may be (a join between two moves; not inside a
    sampled arc).  A vertex is a corner when the direction turns there by more than the angle
    (180: never).  Consecutive points must differ.
    """
    if len(points) < 3 or corner_angle_deg >= 180.0:
        return np.zeros(0, dtype=np.int64)
    d = np.diff(points, axis=0)
    d = d / np.sqrt((d * d).sum(axis=1))[:, None]
    cos = (d[:-1] * d[1:]).sum(axis=1)
    limit = math.cos(math.radians(corner_angle_deg))
    return np.flatnonzero((cos < limit) & (np.asarray(joins)[1:-1] != 0)) + 1
