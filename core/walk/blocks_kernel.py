"""The block planner's loop (:mod:`subtraj.core.walk.blocks`): plain Python that numba
compiles unchanged; it imports nothing of subtraj, so that the build compiles it from the
source tree (:mod:`subtraj.core.jit`)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["plan_blocks", "plan_parts", "end_segment", "END_STEPS", "NO_RULE"]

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


def _misses(x: np.ndarray, chord: np.ndarray, length: float, other: np.ndarray,
            other_length: float, least: float, k: int, f: float, noise: float,
            tangent: np.ndarray) -> float:
    """By how much (rad; <= 0: not at all) the unit ``chord`` (of a block ``length`` long)
    misses the junction rule ``least`` (a least cosine of the half turn) at position k + f:
    it may turn from the block before it, ``other`` (``other_length`` long), by twice the
    half angle, or where there is none (zeros, or empty) leave the polyline's direction
    there by the half angle; less, in both cases, the spread of the turn that rounding the
    block ends adds (``noise`` over the lengths: the planner's step times the quantization
    factor, see :mod:`subtraj.core.walk.junctions`).  ``tangent`` is scratch."""
    if least <= NO_RULE:
        return -1.0
    half = math.acos(min(max(least, -1.0), 1.0))
    known = False
    for d in range(other.shape[0]):
        if other[d] != 0.0:
            known = True
    dot = 0.0
    if known:
        for d in range(chord.shape[0]):
            dot += chord[d] * other[d]
        a, b = 1.0 / length, 1.0 / other_length
        margin = noise * math.sqrt((a * a + (a + b) * (a + b) + b * b) / 6.0)
        return math.acos(min(max(dot, -1.0), 1.0)) - (2.0 * half - margin)
    _direction(x, k, f, tangent)
    for d in range(chord.shape[0]):
        dot += chord[d] * tangent[d]
    return math.acos(min(max(dot, -1.0), 1.0)) - (half - 0.5 * noise / length)


def _chord_at(x: np.ndarray, p: np.ndarray, u: float, q: np.ndarray,
              chord: np.ndarray) -> float:
    """The point ``q`` at position u of the polyline, and the unit ``chord`` from ``p`` to it;
    returns the chord's length."""
    dim = x.shape[1]
    k = int(u)
    f = u - k
    len2 = 0.0
    for d in range(dim):
        q[d] = x[k, d] + f * (x[k + 1, d] - x[k, d]) if f > 0.0 else x[k, d]
        e = q[d] - p[d]
        len2 += e * e
    length = math.sqrt(len2)
    for d in range(dim):
        chord[d] = (q[d] - p[d]) / length if length > 0.0 else 0.0
    return length


def _within(x: np.ndarray, p: np.ndarray, j: int, u: float, delta: float,
            limit: np.ndarray, q: np.ndarray) -> bool:
    """Whether every vertex strictly between position up (on segment j) and u lies within
    ``delta`` of the chord from ``p`` to the point at u (written into ``q``), or, where
    ``limit`` (P,) is given (not empty), instead within the smallest of it over the vertices
    the chord spans."""
    dim = x.shape[1]
    k = int(u)
    f = u - k
    for d in range(dim):  # the point at u, as _chord_at places it
        q[d] = x[k, d] + f * (x[k + 1, d] - x[k, d]) if f > 0.0 else x[k, d]
    inside = k + 1 if f > 0.0 else k  # vertices j + 1 .. inside - 1 lie inside
    if limit.shape[0] > 0:
        delta = limit[j]
        for i in range(j + 1, min(k + 2, limit.shape[0])):
            delta = min(delta, limit[i])
    len2 = 0.0
    for d in range(dim):
        len2 += (q[d] - p[d]) * (q[d] - p[d])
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
            return False
    return True


def _farthest(x: np.ndarray, p: np.ndarray, j: int, v1: int, delta: float,
              limit: np.ndarray, q: np.ndarray) -> float:
    """The farthest position u (j < u <= v1) at which a block from ``p`` (on segment j) may
    end with every vertex inside within ``delta`` (or ``limit``, see :func:`_within`) of its
    chord: by doubling from the next vertex, bisection over whole vertices, then END_STEPS
    halvings into the segment after the last vertex that fits.  ``q`` is scratch."""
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
        if _within(x, p, j, u, delta, limit, q):
            lo = u
        else:
            hi = u
    return lo


def _ruled(x: np.ndarray, p: np.ndarray, j: int, up: float, lo: float,
           least_cos: np.ndarray, noise: float, prev: np.ndarray, prev_length: float,
           q: np.ndarray, chord: np.ndarray, tangent: np.ndarray) -> float:
    """Of the end ``lo`` (:func:`_farthest`) of a block from ``p`` (at position ``up`` on
    segment j) and the vertices before it, the farthest that keeps to the junction rule
    (``prev``: the block before, ``prev_length`` long, zeros for none; ``noise``: see
    :func:`_misses`), or, if none does, the one that misses it least.  ``q``, ``chord``,
    ``tangent`` are scratch."""
    best = lo
    worst = math.inf
    u = lo
    while u > up:
        length = _chord_at(x, p, u, q, chord)
        if length > 0.0:
            k = int(u)
            miss = _misses(x, chord, length, prev, prev_length,
                           _least_cos(least_cos, j, up - j), j, up - j, noise, tangent)
            miss = max(miss, _misses(x, chord, length, tangent[:0], length,
                                     _least_cos(least_cos, k, u - k), k, u - k, noise,
                                     tangent))
            if miss <= 0.0:
                return u
            if miss < worst:
                best, worst = u, miss
        u = float(int(u) if u > int(u) else int(u) - 1)  # the vertex before
    return best


def plan_blocks(x: np.ndarray, s: np.ndarray, v0: int, v1: int, delta: float,
                limit: np.ndarray, least_cos: np.ndarray, noise: float, out_p: np.ndarray,
                out_seg: np.ndarray, out_arc: np.ndarray) -> int:
    """The block ends from vertex ``v0`` to vertex ``v1`` of the polyline ``x`` (P, D) with
    arc lengths ``s`` (P,): writes each end point, the segment it lies on and its arc length
    into ``out_p`` (M, D), ``out_seg``, ``out_arc`` (the first is vertex v0, the last vertex
    v1) and returns how many, or -1 if M is too small (M = v1 - v0 + 2 is enough without the
    junction rule).  Every vertex strictly inside a block is within ``delta`` of its chord,
    or, where ``limit`` (P,) is not empty, within the smallest ``limit`` of the vertices the
    block spans.  Plain Python that numba compiles unchanged.

    The junction rule (a planner whose speed at a join falls with the angle it turns):
    ``least_cos`` (P,) is, per vertex, the least cosine allowed between a block and the
    polyline's direction there (half the turn a join may make; NO_RULE: none).  A block's
    start turns from the block before by at most twice that half angle (the first block:
    leaves the polyline's direction by at most the half angle); its end leaves the
    polyline's direction by at most the half angle, so that the next block can always keep
    to the rule, and a neighbouring window's block, which keeps to it too, meets it within
    the whole angle.  ``noise`` (mm): the spread the planner's rounding of the block ends
    adds to each turn, times a block's length (0: none; see :func:`_misses`).

    A block's end is a position u along the polyline (vertex floor(u), a fraction of the way
    to the next): doubling u from the start until a chord fails, bisection over whole
    vertices, then END_STEPS halvings into the segment after the last vertex that fits
    (:func:`_farthest`)."""
    dim = x.shape[1]
    p = x[v0].copy()
    q = x[v0].copy()
    chord = np.zeros(dim)
    prev = np.zeros(dim)
    prev_length = 0.0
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
        lo = _farthest(x, p, j, v1, delta, limit, q)
        if ruled:
            lo = _ruled(x, p, j, up, lo, least_cos, noise, prev, prev_length, q, chord,
                        tangent)
        if n >= out_p.shape[0]:
            return -1
        k = int(lo)
        f = lo - k
        length = _chord_at(x, p, lo, q, chord)
        if length > 0.0:
            prev_length = length
        for d in range(dim):
            if length > 0.0:
                prev[d] = chord[d]
            p[d] = q[d]
            out_p[n, d] = p[d]
        out_seg[n] = k
        out_arc[n] = s[k] + f * (s[k + 1] - s[k]) if f > 0.0 else s[k]
        n += 1
        j = k
        up = lo
    return n


def end_segment(points: np.ndarray, end: int, inner: int, least: float) -> bool:
    """Whether the programmed segment from ``points[end]`` (a run's end) to ``points[inner]``
    ((N, D) mm) is at least ``least`` mm long (:meth:`~subtraj.core.budget.Budget.end_block_mm`:
    then it is a block of its own)."""
    length = 0.0
    for d in range(points.shape[1]):
        u = points[inner, d] - points[end, d]
        length += u * u
    return math.sqrt(length) >= least


def plan_parts(x: np.ndarray, s: np.ndarray, v0: int, v1: int, cut0: int, cut1: int,
               delta: float, limit: np.ndarray, least_cos: np.ndarray, noise: float,
               out_p: np.ndarray, out_seg: np.ndarray, out_arc: np.ndarray,
               out_cut: np.ndarray) -> int:
    """:func:`plan_blocks` from vertex ``v0`` to ``v1`` with a block end on vertex ``cut0``
    and on ``cut1`` as well (v0 < cut0 < cut1 < v1; -1: none), each part planned on its own;
    ``out_cut`` (2,) gets the index of each cut's point in the output (-1: none).  Returns
    how many ends, or -1 if the output is too small."""
    cuts = np.empty(4, dtype=np.int64)
    count = 0
    cuts[count] = v0
    count += 1
    out_cut[0] = -1
    out_cut[1] = -1
    if cut0 > v0:
        cuts[count] = cut0
        count += 1
    if cut1 > cuts[count - 1] and cut1 < v1:
        cuts[count] = cut1
        count += 1
    cuts[count] = v1
    count += 1
    made = 0
    for part in range(count - 1):
        start = made - 1 if part > 0 else 0  # each part starts on the last one's end
        got = plan_blocks(x, s, cuts[part], cuts[part + 1], delta, limit, least_cos, noise,
                          out_p[start:], out_seg[start:], out_arc[start:])
        if got < 0:
            return -1
        made = start + got
        if part + 1 < count - 1:
            if cuts[part + 1] == cut0:
                out_cut[0] = made - 1
            else:
                out_cut[1] = made - 1
    return made
