"""Curves: fit the interpolating spline through a run's points and subdivide it.

:func:`build_curve` is the checking factory every stage uses: it drops repeated points, then
fits and subdivides with the scheme asked for (the paper's uniform Catmull-Clark curve,
:mod:`.uniform`; chord-length knots, :mod:`.nonuniform`; per-interval levels,
:mod:`.adaptive`) to the level the rules of :mod:`.levels` choose.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from subtraj.core.curves.adaptive import build_adaptive_curve
from subtraj.core.curves.levels import MAX_VERTICES, LevelChoice, LevelRules
from subtraj.core.curves.nonuniform import build_nonuniform_curve
from subtraj.core.curves.polyline import SubdividedCurve
from subtraj.core.curves.uniform import build_uniform_curve
from subtraj.core.errors import GeometryError, UsageError
from subtraj.core.geometry import drop_repeats
from subtraj.core.job import CurveOptions
from subtraj.core.toolpath import FloatArray, IntArray

__all__ = ["build_curve", "SubdividedCurve", "LevelChoice", "LevelRules"]


#: How each scheme builds a curve: the paper's uniform curve, chord-length knots at one level,
#: chord-length knots refined interval by interval.
_BUILDERS: dict[str, Callable[[FloatArray, IntArray, bool, LevelRules], SubdividedCurve]] = {
    "uniform": build_uniform_curve,
    "nonuniform": build_nonuniform_curve,
    "adaptive": build_adaptive_curve,
}


def build_curve(
    points_mm: FloatArray,
    closed: bool,
    options: CurveOptions,
    *,
    min_chord_mm: float,
    tolerance_mm: float,
) -> SubdividedCurve:
    """Fit and subdivide a run.

    points_mm : (N, D) float64 data points.  options : the job's curve options (already
    checked by :func:`~subtraj.core.job.make_job`): the scheme, adaptive levels, a forced
    level, the paper's level rule.  min_chord_mm : the smallest chord the walk will take;
    tolerance_mm : bound on polyline-to-curve distance.  With the paper's rule every segment
    is also shorter than min_chord_mm (the exact walk does not need it: it intersects the
    chord's circle with a segment of any length).
    """
    if not (min_chord_mm > 0 and np.isfinite(min_chord_mm)):
        raise GeometryError(f"chord must be greater than zero, got {min_chord_mm}")
    if not tolerance_mm > 0:
        raise GeometryError(f"tolerance must be greater than zero, got {tolerance_mm}")
    kept = drop_repeats(points_mm, closed)
    q = np.ascontiguousarray(points_mm[kept])
    need = 3 if closed else 2
    if len(q) < need:
        kind = "closed" if closed else "open"
        raise GeometryError(f"an {kind} run needs at least {need} distinct points, got {len(q)}")
    level = options.level
    if level is not None:
        intervals = len(q) if closed else len(q) - 1
        need = intervals * 2**level + 1
        if need > MAX_VERTICES:
            most = int(np.floor(np.log2((MAX_VERTICES - 1) / intervals)))
            raise UsageError(
                f"--level {level} needs {need:,} polyline vertices for {len(q)} points, more "
                f"than the limit of {MAX_VERTICES:,}: choose --level {most} or less (or none)"
            )
    rules = LevelRules(min_chord_mm=min_chord_mm if options.paper_rule else float("inf"),
                       tolerance_mm=tolerance_mm, level=level)
    scheme: str = options.scheme
    if scheme == "nonuniform" and options.adaptive and level is None:
        scheme = "adaptive"
    return _BUILDERS[scheme](q, kept, closed, rules)
