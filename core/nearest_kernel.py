"""The band proof's point-to-segment kernels: the nearest-segment search of
:func:`subtraj.core.geometry.nearest_on_polyline` and the chord check of
:func:`subtraj.core.certify.check._chord_deviation`.  Plain Python that numba compiles
unchanged, the numpy forms' arithmetic in its order (the same numbers); it imports nothing of
subtraj, so that the build compiles it from the source tree (:mod:`subtraj.core.jit`)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["nearest_loop", "chord_deviation_loop", "segment_foot"]


def segment_foot(points: np.ndarray, k: int, path: np.ndarray, seg: int) -> tuple[float, float]:
    """(distance, t): from point ``points[k]`` to the segment ``path[seg] .. path[seg + 1]``
    and the clamped parameter of its foot there (0 for a segment of zero length), with
    :func:`~subtraj.core.geometry.point_segment_distance`'s arithmetic in its order."""
    denom = 0.0
    along = 0.0
    for d in range(points.shape[1]):
        ab = path[seg + 1, d] - path[seg, d]
        if d == 0:
            denom = ab * ab
            along = (points[k, d] - path[seg, d]) * ab
        else:
            denom += ab * ab
            along += (points[k, d] - path[seg, d]) * ab
    t = 0.0
    if denom > 0.0:
        t = min(max(along / denom, 0.0), 1.0)
    d2 = 0.0
    for d in range(points.shape[1]):
        ab = path[seg + 1, d] - path[seg, d]
        e = points[k, d] - (path[seg, d] + t * ab)
        if d == 0:
            d2 = e * e
        else:
            d2 += e * e
    return math.sqrt(d2), t


def nearest_loop(points: np.ndarray, path: np.ndarray, hint: np.ndarray, window: int,
                 dist: np.ndarray, param: np.ndarray) -> None:
    """:func:`nearest_vectorised` point by point, into ``dist`` and ``param`` (K,): the same
    arithmetic in the same order (numba compiles it; see :mod:`subtraj.core.jit`)."""
    last = path.shape[0] - 2
    for k in range(points.shape[0]):
        best_d = np.inf
        best_param = 0.0
        for offset in range(-window, window + 1):
            seg = min(max(hint[k] + offset, 0), last)
            here, t = segment_foot(points, k, path, seg)
            if here < best_d:
                best_d = here
                best_param = seg + t
        dist[k] = best_d
        param[k] = best_param


def chord_deviation_loop(vertices: np.ndarray, points: np.ndarray, segment: np.ndarray,
                         backtrack: float, out: np.ndarray) -> None:
    """Into ``out`` (K - 1,): for each step of ``points`` (K, D), the largest distance from its
    chord of the polyline ``vertices`` (P, D) that lie inside it (``segment`` (K,): the
    polyline segment each point is on, so step s passes vertices segment[s] + 1 ..
    segment[s + 1]); inf where those vertices project onto the chord out of order (back by
    more than ``backtrack``)."""
    for s in range(points.shape[0] - 1):
        worst = 0.0
        before = 0.0
        first = True
        back = False
        for v in range(segment[s] + 1, segment[s + 1] + 1):
            dist, t = segment_foot(vertices, v, points, s)
            if dist > worst or dist != dist:
                worst = dist
            here = float(s) + t
            if not first and here - before < -backtrack:
                back = True  # the Fréchet argument fails here
            before = here
            first = False
        out[s] = np.inf if back else worst
