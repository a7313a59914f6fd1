"""Adaptive subdivision levels: each span is refined only as far as it needs.

Start from the chord-length spline of :mod:`subtraj.core.curves.nonuniform` and insert the midpoint
knot only in the intervals that still break a rule:

* the tolerance rule: the interval's chord-to-curve bound ``h^2 / 8 * max |C''|``
  (:func:`~subtraj.core.curves.spline.interval_bounds`, rigorous on each cubic piece) exceeds
  ``tolerance_mm``;
* the paper's rule: the interval's polyline segment is not shorter than the smallest chord
  (so that each step passes at least one vertex).

Knot insertion leaves the curve unchanged, so the mixed-level polyline joins points of one
and the same spline: neighbouring spans at different levels share their end vertex and the
sampler walks it seamlessly, like any polyline with arc lengths.  Flat spans stay coarse, but
never coarser than the chord allows: where the chord is short (low feed, short period), the
paper's rule decides the level everywhere and adaptivity saves nothing.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from subtraj.core.curves.adaptive_kernel import adaptive_loop, capacity
from subtraj.core.curves.levels import MAX_VERTICES, LevelChoice, LevelRules
from subtraj.core.curves.nonuniform import fit, refine
from subtraj.core.curves.polyline import SubdividedCurve, polyline_from_vertices
from subtraj.core.curves.spline import NonUniformSpline, breakpoints, interval_bounds, limit_points
from subtraj.core.jit import compiled, use_compiled
from subtraj.core.job import MAX_LEVEL
from subtraj.core.toolpath import FloatArray, IntArray

__all__ = ["AdaptiveRefinement", "refine_adaptive", "build_adaptive_curve"]


@dataclass(frozen=True)
class AdaptiveRefinement:
    """The locally refined spline and, per breakpoint interval (I,), its level.

    spline : the refined spline (the same curve as the fit).  level : (I,) int64 halvings of
    the data interval each lies in; paper_need / tolerance_need : (I,) the deepest level each
    rule asked for there.  is_data : (I + 1,) bool, breakpoints that are data points.
    segment_mm / bound_mm : (I,) polyline segment lengths and chord-to-curve bounds.
    walked_mm / arc_mm : (I + 1, D) / (I + 1,) the polyline of the refined spline's limit
    points (closed: vertex 0 repeated at the end) and its cumulative length.
    """

    spline: NonUniformSpline
    level: IntArray
    paper_need: IntArray
    tolerance_need: IntArray
    is_data: np.ndarray
    segment_mm: FloatArray
    bound_mm: FloatArray
    walked_mm: FloatArray
    arc_mm: FloatArray
    capped: bool = False


def refine_adaptive(
    spline: NonUniformSpline, *, min_chord_mm: float, tolerance_mm: float
) -> AdaptiveRefinement:
    """Insert midpoint knots only where an interval breaks the tolerance or the paper's rule.

    Compiled in one call where the kernels are at hand (:func:`adaptive_loop`, the same
    numbers), level by level in numpy otherwise.
    """
    loop = compiled(adaptive_loop, check=False) if use_compiled(0) else None
    if loop is not None:
        return _refine_compiled(loop, spline, min_chord_mm=min_chord_mm,
                                tolerance_mm=tolerance_mm)
    closed = spline.closed
    count = len(breakpoints(spline)) - 1
    level = np.zeros(count, dtype=np.int64)
    paper_need = np.zeros(count, dtype=np.int64)
    tol_need = np.zeros(count, dtype=np.int64)
    is_data = np.ones(count + 1, dtype=bool)
    capped = False
    while True:
        walked, arc = polyline_from_vertices(limit_points(spline), closed)
        segment = np.diff(arc)
        bounds = interval_bounds(spline)
        long_ = segment >= min_chord_mm
        loose = bounds > tolerance_mm
        need = (long_ | loose) & (level < MAX_LEVEL)
        if not need.any():
            capped = bool((loose & (level >= MAX_LEVEL)).any())
            break
        if len(walked) + int(need.sum()) > MAX_VERTICES:
            capped = True
            break
        paper_need = np.where(long_, level + 1, paper_need)
        tol_need = np.where(loose, level + 1, tol_need)
        spline = refine(spline, need)
        repeats = np.where(need, 2, 1)
        level = np.repeat(level + need, repeats)
        paper_need = np.repeat(paper_need, repeats)
        tol_need = np.repeat(tol_need, repeats)
        is_data = np.insert(is_data, np.flatnonzero(need) + 1, False)
    return AdaptiveRefinement(
        spline=spline, level=level, paper_need=paper_need, tolerance_need=tol_need,
        is_data=is_data, segment_mm=segment, bound_mm=bounds, walked_mm=walked, arc_mm=arc,
        capped=capped,
    )


def _refine_compiled(
    loop: Callable[..., tuple[int, int]], spline: NonUniformSpline, *, min_chord_mm: float,
    tolerance_mm: float
) -> AdaptiveRefinement:
    knots = np.ascontiguousarray(spline.knots, dtype=np.float64)
    control = np.ascontiguousarray(spline.control_mm, dtype=np.float64)
    room = capacity(len(breakpoints(spline)) - 1)
    dim = control.shape[1]
    while True:
        outputs = (np.empty(room + 7), np.empty((room + 3, dim)),
                   np.empty(room, dtype=np.int64), np.empty(room, dtype=np.int64),
                   np.empty(room, dtype=np.int64), np.empty(room + 1, dtype=np.uint8),
                   np.empty(room), np.empty(room), np.empty((room + 1, dim)),
                   np.empty(room + 1))
        count, capped = loop(knots, control, bool(spline.closed), float(min_chord_mm),
                             float(tolerance_mm), MAX_LEVEL, MAX_VERTICES, *outputs)
        if count >= 0:
            break
        room = -count
    new_knots, new_control, level, paper, tol, data, segment, bound, walked, arc = outputs
    size = count + 1 if spline.closed else count + 7
    controls = count if spline.closed else count + 3
    return AdaptiveRefinement(
        spline=NonUniformSpline(knots=new_knots[:size], control_mm=new_control[:controls],
                                closed=spline.closed),
        level=level[:count], paper_need=paper[:count], tolerance_need=tol[:count],
        is_data=data[: count + 1].astype(bool), segment_mm=segment[:count],
        bound_mm=bound[:count], walked_mm=walked[: count + 1], arc_mm=arc[: count + 1],
        capped=bool(capped),
    )


def build_adaptive_curve(q: FloatArray, kept: IntArray, closed: bool,
                         rules: LevelRules) -> SubdividedCurve:
    """Fit and refine a run interval by interval until every interval meets both rules (a
    forced level is not for this scheme).

    q : (N, D) distinct consecutive data points, kept : their indices in the run.
    ``choice.min_level / max_level`` give the range of levels over the intervals (level =
    number of halvings of the data interval it lies in); ``choice.bound_mm`` the largest
    interval bound (within the tolerance unless the size cap was hit); paper_level /
    tolerance_level the deepest level each rule asked for.
    """
    result = refine_adaptive(
        fit(q, closed), min_chord_mm=rules.min_chord_mm, tolerance_mm=rules.tolerance_mm
    )
    walked, arc = result.walked_mm, result.arc_mm
    level = result.level
    choice = LevelChoice(
        level=int(level.max()),
        paper_level=int(result.paper_need.max()),
        tolerance_level=int(result.tolerance_need.max()),
        bound_mm=float(result.bound_mm.max()),
        max_segment_mm=float(result.segment_mm.max()),
        scheme="nonuniform",
        min_level=int(level.min()),
        max_level=int(level.max()),
        capped=result.capped,
    )
    return SubdividedCurve(
        vertices_mm=walked,
        arc_mm=arc,
        control_mm=result.spline.control_mm,
        data_index=np.flatnonzero(result.is_data)[: len(q)].astype(np.int64),
        kept=kept,
        closed=closed,
        choice=choice,
    )
