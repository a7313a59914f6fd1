"""Even out the spacing of a polyline's points before the spline is fitted.

The interpolating spline is uniform (one parameter step per point), so a segment much longer
than its neighbours makes it overshoot.  :func:`graded_points` inserts points along such
segments, without changing the polyline: piece lengths grow geometrically (factor
``growth``) away from each short neighbour and are even in the middle.
"""

from __future__ import annotations

import math

import numpy as np

from subtraj.core.toolpath import FloatArray, IntArray

__all__ = ["graded_points", "graded_breaks", "GROWTH"]

#: Largest ratio between the lengths of neighbouring pieces after grading.
GROWTH = 1.5


def graded_breaks(length: float, left: float, right: float, growth: float = GROWTH) -> list[float]:
    """Interior break positions (0 < s < length, increasing) along one segment.

    left, right : lengths of the neighbouring pieces (``inf`` where there is none).  With
    no break needed (the segment is at most ``growth`` times its shorter neighbour) the list
    is empty.
    """
    if not length > growth * min(left, right):
        return []
    head: list[float] = []  # pieces from the left end
    tail: list[float] = []  # pieces from the right end
    next_left, next_right = left * growth, right * growth
    remaining = length
    while True:
        step = min(next_left, next_right)
        if remaining <= growth * step:
            break
        if next_left <= next_right:
            head.append(next_left)
            next_left *= growth
        else:
            tail.append(next_right)
            next_right *= growth
        remaining -= step
    count = max(1, math.ceil(remaining / min(next_left, next_right) - 1e-9))
    middle = [remaining / count] * count
    pieces = head + middle + tail[::-1]
    return list(np.cumsum(pieces)[:-1])


def graded_points(
    points: FloatArray, lines: IntArray, growth: float = GROWTH
) -> tuple[FloatArray, IntArray, IntArray]:
    """points (N, D), lines (N,) -> the same polyline with points inserted where needed.

    Returns (points (M, D), lines (M,), index (N,) the new position of every old point).
    Inserted points take the source line of the segment's end point.
    """
    same = np.arange(len(points), dtype=np.int64)
    if len(points) < 3:
        return points, lines, same
    seg = np.sqrt((np.diff(points, axis=0) ** 2).sum(axis=1))
    left = np.concatenate([[np.inf], seg[:-1]])
    right = np.concatenate([seg[1:], [np.inf]])
    long = np.flatnonzero(seg > growth * np.minimum(left, right))
    if len(long) == 0:
        return points, lines, same
    inserted = np.zeros(len(points), dtype=np.int64)
    parts_p: list[FloatArray] = []
    parts_l: list[IntArray] = []
    done = 0
    for i in long.tolist():
        breaks = graded_breaks(float(seg[i]), float(left[i]), float(right[i]), growth)
        if not breaks:
            continue
        parts_p.append(points[done : i + 1])
        parts_l.append(lines[done : i + 1])
        frac = np.asarray(breaks) / seg[i]
        parts_p.append(points[i] + frac[:, None] * (points[i + 1] - points[i]))
        parts_l.append(np.full(len(frac), lines[i + 1], dtype=np.int64))
        inserted[i + 1] = len(frac)
        done = i + 1
    parts_p.append(points[done:])
    parts_l.append(lines[done:])
    return np.vstack(parts_p), np.concatenate(parts_l), same + np.cumsum(inserted)
