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

A planner that slows down at its joins by the angle they turn (Grbl's junction deviation)
also gets a junction rule (:func:`subtraj.core.walk.junctions.junction_rule`): shorter blocks
where the curve is tight, so that no join turns more than the speed there allows.
"""

from __future__ import annotations

import math

import numpy as np

from subtraj.core.curves.polyline import SubdividedCurve
from subtraj.core.toolpath import FloatArray, IntArray
from subtraj.core.walk.blocks_kernel import END_STEPS, NO_RULE, plan_blocks, plan_parts
from subtraj.core.walk.jit import compiled, use_compiled

__all__ = ["plan", "plan_cut", "plan_blocks", "END_STEPS", "NO_RULE"]


def plan(curve: SubdividedCurve, v0: int, v1: int, delta_mm: float, *,
         least_cos: FloatArray | None = None, noise_mm: float = 0.0,
         limit_mm: FloatArray | None = None) -> tuple[FloatArray, IntArray, FloatArray]:
    """The block ends of ``curve`` from vertex ``v0`` to ``v1``: (B, D) points on its
    polyline (vertex v0 first, vertex v1 last), the segment each lies on and its arc length;
    every vertex in between within ``delta_mm`` of its block's chord.

    least_cos : (P,) the junction rule per vertex, noise_mm the turn the planner's rounding
    adds times a block's length (see :func:`plan_blocks`; None: no rule).  limit_mm : (P,)
    the distance per vertex instead of ``delta_mm`` (None: ``delta_mm`` everywhere)."""
    if not (delta_mm > 0.0 and math.isfinite(delta_mm)):
        raise ValueError(f"the block tolerance must be greater than zero, got {delta_mm}")
    x, s = curve.vertices_mm, curve.arc_mm
    rule = np.full(len(x), NO_RULE) if least_cos is None else np.ascontiguousarray(
        least_cos, dtype=np.float64)
    kernel = plan_blocks
    if use_compiled(v1 - v0):
        kernel = compiled(plan_blocks) or plan_blocks
    limit = np.zeros(0) if limit_mm is None else np.ascontiguousarray(limit_mm, dtype=np.float64)
    size = v1 - v0 + 2
    while True:  # blocks shorter than a segment (the junction rule) may need more room
        out_p = np.empty((size, x.shape[1]))
        out_seg = np.empty(size, dtype=np.int64)
        out_arc = np.empty(size)
        count = kernel(x, s, v0, v1, delta_mm, limit, rule, noise_mm, out_p, out_seg, out_arc)
        if count >= 0:
            return out_p[:count], out_seg[:count], out_arc[:count]
        size *= 2


def plan_cut(curve: SubdividedCurve, v0: int, v1: int, delta_mm: float, cut0: int, cut1: int
             ) -> tuple[FloatArray, IntArray, FloatArray, IntArray]:
    """:func:`plan` (no junction rule) with a block end on vertex ``cut0`` and on ``cut1``
    too (-1: none; :func:`~subtraj.core.walk.blocks_kernel.plan_parts`): the blocks, and
    (2,) where each cut is among them (-1: none)."""
    if not (delta_mm > 0.0 and math.isfinite(delta_mm)):
        raise ValueError(f"the block tolerance must be greater than zero, got {delta_mm}")
    x, s = curve.vertices_mm, curve.arc_mm
    rule = np.full(len(x), NO_RULE)
    kernel = plan_parts
    if use_compiled(v1 - v0):
        kernel = compiled(plan_parts) or plan_parts
    size = v1 - v0 + 4
    cut = np.empty(2, dtype=np.int64)
    while True:
        out_p = np.empty((size, x.shape[1]))
        out_seg = np.empty(size, dtype=np.int64)
        out_arc = np.empty(size)
        count = kernel(x, s, v0, v1, cut0, cut1, delta_mm, np.zeros(0), rule, 0.0, out_p,
                       out_seg, out_arc, cut)
        if count >= 0:
            return out_p[:count], out_seg[:count], out_arc[:count], cut
        size *= 2
