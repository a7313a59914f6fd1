"""G-code blocks for a trajectory planner: the longest chords of the curve's polyline that stay
within a distance of it.

A planner joins blocks itself: it blends each join within its path tolerance (LinuxCNC's
``G64 P``), runs every block at the feed, and looks ahead a fixed number of blocks.  So a
program runs fastest as few, long blocks, and the servo-period stream of the walk is for a
controller that takes positions directly.  :func:`plan_blocks` picks the blocks greedily: from
each block's start vertex, the farthest vertex such that every vertex in between lies within
``delta_mm`` of the chord (found by doubling, then bisection).  The chords end on the curve's
vertices, which lie on the spline, so the output is a subset of the polyline the band proof
measures.
"""

from __future__ import annotations

import math

import numpy as np

from subtraj.core.curves.polyline import SubdividedCurve
from subtraj.core.toolpath import IntArray
from subtraj.core.walk.jit import compiled, use_compiled

__all__ = ["block_vertices", "plan_blocks"]


def plan_blocks(x: np.ndarray, v0: int, v1: int, delta: float, out: np.ndarray) -> int:
    """The block ends from vertex ``v0`` to vertex ``v1`` of the polyline ``x`` (P, D): writes
    the vertex indices (v0 first, v1 last) into ``out`` (at least v1 - v0 + 1 long) and
    returns how many.  Every vertex strictly inside a block is within ``delta`` of its chord.
    Plain Python that numba compiles unchanged."""
    dim = x.shape[1]
    out[0] = v0
    n = 1
    i = v0
    while i < v1:
        good = i + 1  # the farthest end known to fit (a single segment always does)
        bad = v1 + 1  # the nearest end known not to (none yet)
        while bad - good > 1 and good < v1:
            # double the span until one fails, then bisect
            k = min(i + 2 * (good - i), v1) if bad > v1 else (good + bad) // 2
            len2 = 0.0
            for d in range(dim):
                e = x[k, d] - x[i, d]
                len2 += e * e
            fits = True
            for j in range(i + 1, k):  # the distance of vertex j from the chord i -> k
                dot = 0.0
                for d in range(dim):
                    dot += (x[j, d] - x[i, d]) * (x[k, d] - x[i, d])
                t = dot / len2 if len2 > 0.0 else 0.0
                t = min(max(t, 0.0), 1.0)
                dist2 = 0.0
                for d in range(dim):
                    e = x[i, d] + t * (x[k, d] - x[i, d]) - x[j, d]
                    dist2 += e * e
                if dist2 > delta * delta:
                    fits = False
                    break
            if fits:
                good = k
            else:
                bad = k
        out[n] = good
        n += 1
        i = good
    return n


def block_vertices(curve: SubdividedCurve, v0: int, v1: int, delta_mm: float) -> IntArray:
    """(B,) int64 the vertices of ``curve`` that end its blocks from vertex ``v0`` to ``v1``
    (both included): every vertex in between within ``delta_mm`` of its block's chord."""
    if not (delta_mm > 0.0 and math.isfinite(delta_mm)):
        raise ValueError(f"the block tolerance must be greater than zero, got {delta_mm}")
    x = curve.vertices_mm
    out = np.empty(v1 - v0 + 1, dtype=np.int64)
    kernel = plan_blocks
    if use_compiled(v1 - v0):
        kernel = compiled(plan_blocks) or plan_blocks
    count = kernel(x, v0, v1, delta_mm, out)
    return out[:count]
