"""Polyline primitives shared by every stage: one implementation each.

Points are (N, D) float64 arrays (D = 2 or 3), lengths mm.
"""

from __future__ import annotations

import numpy as np

from subtraj.core.jit import compiled, use_compiled
from subtraj.core.nearest_kernel import nearest_loop
from subtraj.core.toolpath import FloatArray, IntArray

__all__ = [
    "drop_repeats",
    "cumulative_length",
    "point_segment_distance",
    "nearest_on_polyline",
    "nearest_loop",
    "nearest_vectorised",
    "unit_ball",
    "REPEAT_MM",
]

#: Consecutive points closer than this are one point.
REPEAT_MM = 1e-9
#: Rows per chunk of the vectorised nearest-segment search (bounds the temporary arrays).
_CHUNK = 32768


def drop_repeats(points: FloatArray, closed: bool, eps_mm: float = REPEAT_MM) -> IntArray:
    """Indices of the points to keep so that no two consecutive ones coincide.

    points : (N, D).  Returns (K,) int64 increasing indices.  For a closed run a last point
    equal to the first is dropped as well.
    """
    if len(points) == 0:
        return np.zeros(0, dtype=np.int64)
    step = np.sqrt((np.diff(points, axis=0) ** 2).sum(axis=1))
    keep = np.concatenate([[True], step > eps_mm])
    index = np.flatnonzero(keep)
    if closed and len(index) > 1 and np.linalg.norm(points[index[-1]] - points[0]) <= eps_mm:
        index = index[:-1]
    return index


def cumulative_length(points: FloatArray) -> FloatArray:
    """(K, D) polyline -> (K,) arc length at each vertex, starting at 0."""
    step = np.sqrt((np.diff(points, axis=0) ** 2).sum(axis=1))
    return np.concatenate([[0.0], np.cumsum(step)])


def point_segment_distance(
    p: FloatArray, a: FloatArray, b: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Distance from points p to segments ab and the clamped parameter of the foot.

    p, a, b : (..., D).  Returns (dist (...,), t (...,)) with t in [0, 1] (0 for a segment of
    zero length).
    """
    ab = b - a
    denom = (ab * ab).sum(axis=-1)
    positive = denom > 0.0
    t = np.minimum(np.maximum(((p - a) * ab).sum(axis=-1) / np.where(positive, denom, 1.0), 0.0),
                   1.0)
    t = np.where(positive, t, 0.0)
    diff = p - (a + t[..., None] * ab)
    return np.sqrt((diff * diff).sum(axis=-1)), t


def nearest_on_polyline(
    points: FloatArray, path: FloatArray, hint: IntArray, window: int
) -> tuple[FloatArray, FloatArray]:
    """For each point, the nearest point on segments ``hint - window .. hint + window`` of
    ``path``: compiled (:func:`nearest_loop`) for a big job or once the kernels are loaded,
    else vectorised (:func:`nearest_vectorised`); both give the same numbers."""
    count = len(points)
    if use_compiled(count):
        loop = compiled(nearest_loop, check=False)
        if loop is not None:
            dist, param = np.empty(count), np.empty(count)
            loop(np.ascontiguousarray(points, dtype=np.float64),
                 np.ascontiguousarray(path, dtype=np.float64),
                 np.ascontiguousarray(hint, dtype=np.int64), int(window), dist, param)
            return dist, param
    return nearest_vectorised(points, path, hint, window)


def warm_up() -> None:
    """Load the compiled :func:`nearest_loop` (2-D and 3-D points)."""
    loop = compiled(nearest_loop)
    if loop is None:  # pragma: no cover - without numba
        return
    for dim in (2, 3):
        path = np.zeros((2, dim))
        path[1, 0] = 1.0
        loop(np.zeros((1, dim)), path, np.zeros(1, dtype=np.int64), 1, np.empty(1), np.empty(1))


def nearest_vectorised(
    points: FloatArray, path: FloatArray, hint: IntArray, window: int
) -> tuple[FloatArray, FloatArray]:
    """For each point, the nearest point on segments ``hint - window .. hint + window`` of
    ``path``.

    points : (K, D); path : (S, D), S >= 2; hint : (K,) a segment index near each point.
    Returns (distance (K,), parameter (K,) = segment + t along ``path``).  The arithmetic is
    :func:`point_segment_distance`'s, one coordinate column at a time (contiguous 1-D arrays,
    a few times faster); ties go to the first candidate.  A poor hint only gives a larger
    distance, never a smaller one.
    """
    count = len(points)
    dist = np.empty(count)
    param = np.empty(count)
    last = len(path) - 2
    dims = points.shape[1]
    columns = [np.ascontiguousarray(path[:, d]) for d in range(dims)]
    hint = np.asarray(hint, dtype=np.int64)
    for lo in range(0, count, _CHUNK):
        hi = min(count, lo + _CHUNK)
        p = [np.ascontiguousarray(points[lo:hi, d]) for d in range(dims)]
        best_d = np.full(hi - lo, np.inf)
        best_param = np.zeros(hi - lo)
        for offset in range(-window, window + 1):
            seg = np.minimum(np.maximum(hint[lo:hi] + offset, 0), last)
            a = [column[seg] for column in columns]
            ab = [column[seg + 1] - start for column, start in zip(columns, a, strict=True)]
            denom = ab[0] * ab[0]
            along = (p[0] - a[0]) * ab[0]
            for d in range(1, dims):
                denom += ab[d] * ab[d]
                along += (p[d] - a[d]) * ab[d]
            positive = denom > 0.0
            t = np.minimum(np.maximum(along / np.where(positive, denom, 1.0), 0.0), 1.0)
            t = np.where(positive, t, 0.0)
            e = p[0] - (a[0] + t * ab[0])
            d2 = e * e
            for d in range(1, dims):
                e = p[d] - (a[d] + t * ab[d])
                d2 += e * e
            here = np.sqrt(d2)
            better = here < best_d
            best_d = np.where(better, here, best_d)
            best_param = np.where(better, seg + t, best_param)
        dist[lo:hi] = best_d
        param[lo:hi] = best_param
    return dist, param


def unit_ball(rng: np.random.Generator, count: int, dim: int) -> FloatArray:
    """(count, dim) points uniform in the unit ball of R^dim (a disc for dim = 2)."""
    direction = rng.standard_normal((count, dim))
    norm = np.linalg.norm(direction, axis=1)
    norm[norm == 0.0] = 1.0
    radius = rng.random(count) ** (1.0 / dim)
    return np.asarray(direction / norm[:, None] * radius[:, None])
