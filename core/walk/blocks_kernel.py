"""The block planner's loop (:mod:`subtraj.core.walk.blocks`): plain Python that numba
compiles unchanged; it imports nothing of subtraj, so that the build compiles it from the
source tree (:mod:`subtraj.core.jit`)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["plan_blocks", "END_STEPS", "NO_RULE"]

#: Bisection steps that place a block's end inside the segment after its last vertex.
END_STEPS = 12
#: A ``least_cos`` at or below this is no junction rule at all.
NO_RULE = -2.0


def _vertex_direction(x: np.ndarray, k: int, out: np.ndarray, w: float) -> None:
    """Add ``w`` times the polyline's direction at vertex k (the unit chord of its two
    neighbours, or of its one segment at an end) to ``out``."""
    dim = x.shape[1]
    last = x.shape[0] - 1
    a = max(k - 1, 0)
    b = min(k + 1, last)
    norm = 0.0
    for d in range(dim):
        norm += (x[b, d] - x[a, d]) * (x[b, d] - x[a, d])
    norm = math.sqrt(norm)
    if norm > 0.0:
        for d in range(dim):
            out[d] += w * (x[b, d] - x[a, d]) / norm


def _direction(x: np.ndarray, k: int, f: float, out: np.ndarray) -> None:
    """The polyline's unit direction at position k + f (0 <= f < 1): at a vertex the chord of
    its two neighbours, between two vertices their directions interpolated."""
    for d in range(x.shape[1]):
        out[d] = 0.0
    _vertex_direction(x, k, out, 1.0 - f)
    if f > 0.0:
        _vertex_direction(x, k + 1, out, f)
    norm = 0.0
    for d in range(x.shape[1]):
        norm += out[d] * out[d]
    norm = math.sqrt(norm)
    for d in range(x.shape[1]):
        out[d] = out[d] / norm if norm > 0.0 else 0.0


def _least_cos(least_cos: np.ndarray, k: int, f: float) -> float:
    """The rule at position k + f: the stricter of its segment's two vertices."""
    if f > 0.0 and k + 1 < least_cos.shape[0]:
        return max(least_cos[k], least_cos[k + 1])
    return least_cos[k]


def _joins(x: np.ndarray, chord: np.ndarray, other: np.ndarray, least: float, k: int,
           f: float, tangent: np.ndarray) -> bool:
    """Whether the unit ``chord`` keeps to the junction rule ``least`` (a least cosine) at
    position k + f: within twice the half angle of the block before it, ``other``, or where
    there is none (zeros, or empty) within the half angle of the polyline's direction there
    (``tangent`` is scratch)."""
    if least <= NO_RULE:
        return True
    known = False
    for d in range(other.shape[0]):
        if other[d] != 0.0:
            known = True
    turn = 0.0
    if known:
        for d in range(chord.shape[0]):
            turn += chord[d] * other[d]
        return turn >= 2.0 * least * least - 1.0 if least > 0.0 else True
    _direction(x, k, f, tangent)
    for d in range(chord.shape[0]):
        turn += chord[d] * tangent[d]
    return turn >= least


def plan_blocks(x: np.ndarray, s: np.ndarray, v0: int, v1: int, delta: float,
                least_cos: np.ndarray, out_p: np.ndarray, out_seg: np.ndarray,
                out_arc: np.ndarray) -> int:
    """The block ends from vertex ``v0`` to vertex ``v1`` of the polyline ``x`` (P, D) with
    arc lengths ``s`` (P,): writes each end point, the segment it lies on and its arc length
    into ``out_p`` (M, D), ``out_seg``, ``out_arc`` (M >= v1 - v0 + 1; the first is vertex
    v0, the last vertex v1) and returns how many.  Every vertex strictly inside a block is
    within ``delta`` of its chord.  Plain Python that numba compiles unchanged.

    The junction rule (a planner whose speed at a join falls with the angle it turns):
    ``least_cos`` (P,) is, per vertex, the least cosine allowed between a block and the
    polyline's direction there (half the turn a join may make; NO_RULE: none).  A block's
    start turns from the block before by at most twice that half angle (the first block:
    leaves the polyline's direction by at most the half angle); its end leaves the
    polyline's direction by at most the half angle, so that the next block can always keep
    to the rule, and a neighbouring window's block, which keeps to it too, meets it within
    the whole angle.

    A block's end is a position u along the polyline (vertex floor(u), a fraction of the way
    to the next): doubling u from the start until a chord fails, bisection over whole
    vertices, then END_STEPS halvings into the segment after the last vertex that fits (or,
    if the junction rule refuses the next vertex, into the segment the block starts on)."""
    dim = x.shape[1]
    p = x[v0].copy()
    q = x[v0].copy()
    chord = np.zeros(dim)
    prev = np.zeros(dim)
    tangent = np.zeros(dim)
    j = v0  # p lies on the segment j -> j + 1, at position up
    up = float(v0)
    ruled = False
    for k in range(v0, v1 + 1):
        if least_cos[k] > NO_RULE:
            ruled = True
    for d in range(dim):
        out_p[0, d] = p[d]
    out_seg[0] = v0
    out_arc[0] = s[v0]
    n = 1
    while j < v1:
        lo = float(j + 1)  # fits: no vertex inside (with no junction rule)
        hi = float(v1 + 1)  # fails (none known yet)
        tested = not ruled  # whether lo is known to fit
        halvings = 0
        while True:
            if not tested:
                u = lo
            elif hi > v1:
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
            if fits and ruled and len2 > 0.0:
                length = math.sqrt(len2)
                for d in range(dim):
                    chord[d] = (q[d] - p[d]) / length
                fits = _joins(x, chord, prev, _least_cos(least_cos, j, up - j), j, up - j,
                              tangent)
                if fits:
                    fits = _joins(x, chord, tangent[:0], _least_cos(least_cos, k, f), k, f,
                                  tangent)
            if not tested:
                tested = True
                if not fits:  # the next vertex is too far: the end lies on segment j
                    hi = lo
                    lo = up
                    halvings = 0
                continue
            if fits:
                lo = u
            else:
                hi = u
        if lo <= up:  # nothing fits: the shortest block tried
            lo = hi
        k = int(lo)
        f = lo - k
        len2 = 0.0
        for d in range(dim):
            q[d] = x[k, d] + f * (x[k + 1, d] - x[k, d]) if f > 0.0 else x[k, d]
            e = q[d] - p[d]
            len2 += e * e
        length = math.sqrt(len2)
        for d in range(dim):
            if length > 0.0:
                prev[d] = (q[d] - p[d]) / length
            p[d] = q[d]
            out_p[n, d] = p[d]
        out_seg[n] = k
        out_arc[n] = s[k] + f * (s[k + 1] - s[k]) if f > 0.0 else s[k]
        n += 1
        j = k
        up = lo
    return n
