"""Even out the spacing of a polyline's points before the spline is fitted.

The interpolating spline is uniform (one parameter step per point), so a segment much longer
than its neighbours makes it overshoot.  :func:`graded_points` inserts points along such
segments, without changing the polyline: piece lengths grow geometrically (factor
``growth``) away from each short neighbour and are even in the middle.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from subtraj.core.jit import compiled, use_compiled
from subtraj.core.prepare.spacing_kernel import breaks_along, graded_loop
from subtraj.core.toolpath import FloatArray, IntArray

__all__ = ["graded_points", "graded_breaks", "GROWTH"]

#: The ratio by which piece lengths grow away from a short neighbour (neighbouring pieces
#: differ by at most its square, where the growing pieces meet the even middle).
GROWTH = 1.5


def graded_breaks(length: float, left: float, right: float, growth: float = GROWTH) -> list[float]:
    """Interior break positions (0 < s < length, increasing) along one segment.

    left, right : lengths of the neighbouring pieces (``inf`` where there is none).  With
    no break needed (the segment is at most ``growth`` times its shorter neighbour) the list
    is empty.  Pieces grow by ``growth`` from either end (each next piece from the end whose
    piece is shorter) until what remains is at most ``growth`` times the next piece; the rest
    is cut evenly (:func:`~subtraj.core.prepare.spacing_kernel.breaks_along`).
    """
    count = breaks_along(length, left, right, growth, np.empty(0), 0, False)
    out = np.empty(count)
    breaks_along(length, left, right, growth, out, 0, True)
    return out.tolist()


def graded_points(
    points: FloatArray, lines: IntArray, growth: float = GROWTH
) -> tuple[FloatArray, IntArray, IntArray]:
    """points (N, D), lines (N,) -> the same polyline with points inserted where needed.

    Returns (points (M, D), lines (M,), index (N,) the new position of every old point).
    Inserted points take the source line of the segment's end point.  Compiled in one call
    where the kernels are at hand (:func:`graded_loop`, the same numbers).
    """
    same = np.arange(len(points), dtype=np.int64)
    if len(points) < 3:
        return points, lines, same
    kernel = compiled(graded_loop, check=False) if use_compiled(0) else None
    if kernel is not None:
        return _graded_compiled(kernel, points, lines, growth, same)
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


def _graded_compiled(kernel: Callable[..., int], points: FloatArray, lines: IntArray,
                     growth: float, same: IntArray) -> tuple[FloatArray, IntArray, IntArray]:
    pts = np.ascontiguousarray(points, dtype=np.float64)
    lns = np.ascontiguousarray(lines, dtype=np.int64)
    room = len(pts) + 64
    while True:
        out_points, out_lines = np.empty((room, pts.shape[1])), np.empty(room, dtype=np.int64)
        index = np.empty(len(pts), dtype=np.int64)
        size = kernel(pts, lns, float(growth), out_points, out_lines, index)
        if size >= 0:
            break
        room = -size
    if size == len(pts):  # nothing inserted: the input as it is
        return points, lines, same
    return out_points[:size], out_lines[:size], index
