"""Curvature of a walked polyline, and the largest value of a profile within an arc window.

The curvature at vertex i is that of the circle through vertices i-1, i, i+1
(``kappa = 2 |a x b| / (|a| |b| |a + b|)``).  On a dense polyline whose vertices lie on the
curve (limit points) this is the curve's curvature to second order in the spacing, and it is
local (three vertices), so it follows the curvature where it changes fast.  It needs only the
vertices, so it works for any polyline (uniform, non-uniform or adaptive subdivision).
"""

from __future__ import annotations

import numpy as np

from subtraj.core.toolpath import FloatArray, IntArray

__all__ = ["vertex_curvature", "orientation", "window_max"]


def _core(vertices_mm: FloatArray, closed: bool) -> FloatArray:
    """The distinct vertices: a closed polyline's repeated last vertex is dropped."""
    x = np.asarray(vertices_mm, dtype=np.float64)
    if closed and len(x) > 1 and np.array_equal(x[0], x[-1]):
        x = x[:-1]
    return x


def vertex_curvature(vertices_mm: FloatArray, closed: bool, *, signed: bool = False) -> FloatArray:
    """Curvature (1/mm) at each vertex of a polyline; (P, D) -> (P,) float64.

    signed (2-D only): positive where the path turns left (centre of curvature on the left of
    the direction of travel).  Open ends copy their neighbour's value; a closed polyline that
    repeats its first vertex at the end gets the same value at both.
    """
    x = _core(vertices_mm, closed)
    count, dim = x.shape
    if count < 3:
        return np.zeros(len(vertices_mm))
    if closed:
        prev, nxt = np.roll(x, 1, axis=0), np.roll(x, -1, axis=0)
    else:
        prev, nxt = x[:-2], x[2:]
        x = x[1:-1]
    a = x - prev
    b = nxt - x
    if dim == 2:
        cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
        if not signed:
            cross = np.abs(cross)
    else:
        if signed:
            raise ValueError("signed curvature needs a 2-D polyline")
        cross = np.linalg.norm(np.cross(a, b), axis=1)
    denom = (
        np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1) * np.linalg.norm(a + b, axis=1)
    )
    kappa = np.divide(2.0 * cross, denom, out=np.zeros_like(cross), where=denom > 0.0)
    if closed:
        return np.concatenate([kappa, kappa[:1]]) if len(vertices_mm) > count else kappa
    return np.concatenate([kappa[:1], kappa, kappa[-1:]])


def orientation(vertices_mm: FloatArray) -> float:
    """+1 for a counter-clockwise closed 2-D polygon (interior on the left), -1 clockwise."""
    x = np.asarray(vertices_mm, dtype=np.float64)
    area2 = float(np.sum(x[:-1, 0] * x[1:, 1] - x[1:, 0] * x[:-1, 1]))
    area2 += float(x[-1, 0] * x[0, 1] - x[0, 0] * x[-1, 1])
    return 1.0 if area2 >= 0.0 else -1.0


def window_max(
    values: FloatArray,
    arc_mm: FloatArray,
    half_width_mm: FloatArray,
    closed: bool,
    *,
    after_mm: FloatArray | None = None,
) -> FloatArray:
    """For each vertex v, the largest ``values`` over the vertices from ``half_width_mm[v]``
    before it to ``after_mm[v]`` (default: ``half_width_mm[v]``) after it by arc length
    (closed: across the seam).  (P,) arrays in, (P,) out.

    A range-maximum query answered with two overlapping power-of-two blocks; the blocks are
    built level by level, so memory stays O(P).
    """
    vals = np.asarray(values, dtype=np.float64)
    arc = np.asarray(arc_mm, dtype=np.float64)
    half = np.broadcast_to(np.asarray(half_width_mm, dtype=np.float64), vals.shape)
    ahead = half if after_mm is None else np.broadcast_to(
        np.asarray(after_mm, dtype=np.float64), vals.shape)
    count = len(vals)
    if count == 0:
        return vals.copy()
    query_arc = arc
    if closed and count > 1:
        total = float(arc[-1])
        # three laps of the distinct vertices (the last repeats the first)
        core_v, core_a = vals[:-1], arc[:-1]
        vals = np.concatenate([core_v, core_v, core_v, vals[-1:]])
        arc = np.concatenate([core_a - total, core_a, core_a + total, arc[-1:] + total])
        half = np.minimum(half, total)
        ahead = np.minimum(ahead, total)
    lo: IntArray = np.searchsorted(arc, query_arc - half, side="left").astype(np.int64)
    hi: IntArray = np.searchsorted(arc, query_arc + ahead, side="right").astype(np.int64) - 1
    lo = np.clip(lo, 0, len(vals) - 1)
    hi = np.clip(hi, lo, len(vals) - 1)
    length = hi - lo + 1
    level = np.floor(np.log2(length)).astype(np.int64)
    out = np.empty(count)
    table = vals.copy()
    top = int(level.max())
    for k in range(top + 1):
        if k > 0:
            span = 1 << (k - 1)
            table = np.maximum(table[:-span], table[span:])
        pick = np.flatnonzero(level == k)
        if len(pick):
            width = 1 << k
            out[pick] = np.maximum(table[lo[pick]], table[hi[pick] - width + 1])
    return out
