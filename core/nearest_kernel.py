"""The compiled nearest-segment search of :func:`subtraj.core.geometry.nearest_on_polyline`:
plain Python that numba compiles unchanged; it imports nothing of subtraj, so that the build
compiles it from the source tree (:mod:`subtraj.core.jit`)."""

from __future__ import annotations

import numpy as np

__all__ = ["nearest_loop"]


def nearest_loop(points: np.ndarray, path: np.ndarray, hint: np.ndarray, window: int,
                 dist: np.ndarray, param: np.ndarray) -> None:
    """:func:`nearest_vectorised` point by point, into ``dist`` and ``param`` (K,): the same
    arithmetic in the same order (numba compiles it; see :mod:`subtraj.core.jit`)."""
    last = path.shape[0] - 2
    dims = points.shape[1]
    for k in range(points.shape[0]):
        best_d = np.inf
        best_param = 0.0
        for offset in range(-window, window + 1):
            seg = min(max(hint[k] + offset, 0), last)
            denom = 0.0
            along = 0.0
            for d in range(dims):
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
            for d in range(dims):
                ab = path[seg + 1, d] - path[seg, d]
                e = points[k, d] - (path[seg, d] + t * ab)
                if d == 0:
                    d2 = e * e
                else:
                    d2 += e * e
            here = np.sqrt(d2)
            if here < best_d:
                best_d = here
                best_param = seg + t
        dist[k] = best_d
        param[k] = best_param
