"""The block planner's loop (:mod:`subtraj.core.walk.blocks`): plain Python that numba
compiles unchanged; it imports nothing of subtraj, so that the build compiles it from the
source tree (:mod:`subtraj.core.jit`)."""

from __future__ import annotations

import numpy as np

__all__ = ["plan_blocks", "END_STEPS"]

#: Bisection steps that place a block's end inside the segment after its last vertex.
END_STEPS = 12


def plan_blocks(x: np.ndarray, s: np.ndarray, v0: int, v1: int, delta: float,
                out_p: np.ndarray, out_seg: np.ndarray, out_arc: np.ndarray) -> int:
    """The block ends from vertex ``v0`` to vertex ``v1`` of the polyline ``x`` (P, D) with
    arc lengths ``s`` (P,): writes each end point, the segment it lies on and its arc length
    into ``out_p`` (M, D), ``out_seg``, ``out_arc`` (M >= v1 - v0 + 1; the first is vertex
    v0, the last vertex v1) and returns how many.  Every vertex strictly inside a block is
    within ``delta`` of its chord.  Plain Python that numba compiles unchanged.

    A block's end is a position u along the polyline (vertex floor(u), a fraction of the way
    to the next): doubling u from the start until a chord fails, bisection over whole
    vertices, then END_STEPS halvings into the segment after the last vertex that fits."""
    dim = x.shape[1]
    p = x[v0].copy()
    q = x[v0].copy()
    j = v0  # p lies on the segment j -> j + 1
    for d in range(dim):
        out_p[0, d] = p[d]
    out_seg[0] = v0
    out_arc[0] = s[v0]
    n = 1
    while j < v1:
        lo = float(j + 1)  # fits: no vertex inside
        hi = float(v1 + 1)  # fails (none known yet)
        halvings = 0
        while True:
            if hi > v1:
                if lo >= v1:
                    break
                u = float(min(j + 2 * (int(lo) - j), v1))
            elif hi - lo > 1.0:
                u = float((int(lo) + int(hi)) // 2)
            elif halvings < END_STEPS and lo < v1:
                u = 0.5 * (lo + hi)
                halvings += 1
            else:
                break
            k = int(u)
            f = u - k
            inside = k + 1 if f > 0.0 else k  # vertices j + 1 .. inside - 1 lie inside
            len2 = 0.0
            for d in range(dim):
                q[d] = x[k, d] + f * (x[k + 1, d] - x[k, d]) if f > 0.0 else x[k, d]
                e = q[d] - p[d]
                len2 += e * e
            fits = True
            for i in range(j + 1, inside):  # the distance of vertex i from the chord p -> q
                dot = 0.0
                for d in range(dim):
                    dot += (x[i, d] - p[d]) * (q[d] - p[d])
                t = dot / len2 if len2 > 0.0 else 0.0
                t = min(max(t, 0.0), 1.0)
                dist2 = 0.0
                for d in range(dim):
                    e = p[d] + t * (q[d] - p[d]) - x[i, d]
                    dist2 += e * e
                if dist2 > delta * delta:
                    fits = False
                    break
            if fits:
                lo = u
            else:
                hi = u
        k = int(lo)
        f = lo - k
        for d in range(dim):
            p[d] = x[k, d] + f * (x[k + 1, d] - x[k, d]) if f > 0.0 else x[k, d]
            out_p[n, d] = p[d]
        out_seg[n] = k
        out_arc[n] = s[k] + f * (s[k + 1] - s[k]) if f > 0.0 else s[k]
        n += 1
        j = k
    return n
