"""Curves: fit the interpolating spline through a run's points and subdivide it.

:func:`build_curve` is the checking factory every stage uses: it drops repeated points, then
fits and subdivides with the scheme asked for (the paper's uniform Catmull-Clark curve,
:mod:`.uniform`; chord-length knots, :mod:`.nonuniform`; per-interval levels,
:mod:`.adaptive`) to the level the rules of :mod:`.levels` choose.
"""

from __future__ import annotations

import numpy as np

from subtraj.core.curves.adaptive import build_adaptive_curve
from subtraj.core.curves.levels import MAX_VERTICES, LevelChoice
from subtraj.core.curves.nonuniform import build_nonuniform_curve
from subtraj.core.curves.polyline import SubdividedCurve
from subtraj.core.curves.uniform import build_uniform_curve
from subtraj.core.errors import GeometryError, UsageError
from subtraj.core.geometry import drop_repeats
from subtraj.core.toolpath import FloatArray

__all__ = ["build_curve", "SubdividedCurve", "LevelChoice"]


def build_curve(
    points_mm: FloatArray,
    closed: bool,
    *,
    min_chord_mm: float,
    tolerance_mm: float,
    scheme: str = "nonuniform",
    adaptive: bool = False,
    level: int | None = None,
    paper_rule: bool = True,
) -> SubdividedCurve:
    """Fit and subdivide a run.

    points_mm : (N, D) float64 data points.  min_chord_mm : the smallest chord the walk will
    take; tolerance_mm : bound on polyline-to-curve distance.  scheme : 'nonuniform'
    (chord-length knots) or 'uniform' (the paper's curve); adaptive : per-interval levels
    (non-uniform); level : force one level instead of choosing.  paper_rule : also make every
    segment shorter than min_chord_mm (the paper's rule; the exact walk does not need it: it
    intersects the chord's circle with a segment of any length).
    """
    if not (min_chord_mm > 0 and np.isfinite(min_chord_mm)):
        raise GeometryError(f"chord must be greater than zero, got {min_chord_mm}")
    if not paper_rule:
        min_chord_mm = float("inf")  # every segment is shorter than that
    if not tolerance_mm > 0:
        raise GeometryError(f"tolerance must be greater than zero, got {tolerance_mm}")
    if scheme not in ("nonuniform", "uniform"):
        raise UsageError(f"the scheme must be 'nonuniform' or 'uniform', got {scheme!r}")
    if adaptive and scheme == "uniform":
        raise UsageError("adaptive levels need the non-uniform scheme (--scheme nonuniform)")
    kept = drop_repeats(points_mm, closed)
    q = np.ascontiguousarray(points_mm[kept])
    need = 3 if closed else 2
    if len(q) < need:
        kind = "closed" if closed else "open"
        raise GeometryError(f"an {kind} run needs at least {need} distinct points, got {len(q)}")
    if level is not None:
        intervals = len(q) if closed else len(q) - 1
        need = intervals * 2**level + 1
        if need > MAX_VERTICES:
            most = int(np.floor(np.log2((MAX_VERTICES - 1) / intervals)))
            raise UsageError(
                f"--level {level} needs {need:,} polyline vertices for {len(q)} points, more "
                f"than the limit of {MAX_VERTICES:,}: choose --level {most} or less (or none)"
            )
    if scheme == "uniform":
        return build_uniform_curve(q, kept, closed, min_chord_mm=min_chord_mm,
                                   tolerance_mm=tolerance_mm, level=level)
    if adaptive and level is None:
        return build_adaptive_curve(q, kept, closed, min_chord_mm=min_chord_mm,
                                    tolerance_mm=tolerance_mm)
    return build_nonuniform_curve(q, kept, closed, min_chord_mm=min_chord_mm,
                                  tolerance_mm=tolerance_mm, level=level)
