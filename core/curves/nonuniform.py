"""Non-uniform subdivision: the chord-length fit and midpoint knot insertion.

The interpolating cubic B-spline through the data points at their chord-length parameters
(:func:`fit`, not-a-knot ends for open runs, periodic for closed ones) is subdivided by
inserting a knot at the midpoint of every knot interval at every level (the curve case of
Sederberg et al.'s non-uniform recursive subdivision surfaces).  Knot insertion does not change
the curve; each new control point is a fixed local combination of at most three old ones,
computed from the knot intervals only (:mod:`subtraj.core.curves.spline` holds the spline
itself, its blossoms and bounds).
"""

from __future__ import annotations

import numpy as np

from subtraj.core.curves.banded_solve import solve_banded
from subtraj.core.curves.fit_kernel import FIT_SINGULAR, FIT_WIDE, fit_open
from subtraj.core.curves.levels import (
    LevelChoice,
    LevelRules,
    predicted_level,
    refine_to_level,
    size_cap,
)
from subtraj.core.curves.polyline import SubdividedCurve
from subtraj.core.curves.spline import (
    DEGREE,
    Centres,
    NonUniformSpline,
    apply_rows,
    breakpoints,
    interval_bounds,
    limit_points,
    limit_rows,
    parameters,
    spline_rows,
)
from subtraj.core.errors import GeometryError
from subtraj.core.jit import compiled, use_compiled
from subtraj.core.toolpath import FloatArray, IntArray

__all__ = ["fit", "refine", "refined_knots", "refinement_rows", "build_nonuniform_curve"]


def refined_knots(spline: NonUniformSpline, mask: np.ndarray | None) -> FloatArray:
    """The knots after inserting the midpoint of every (masked) breakpoint interval."""
    u = breakpoints(spline)
    mids = 0.5 * (u[:-1] + u[1:])
    chosen = np.ones(len(mids), dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
    if len(chosen) != len(mids):
        raise ValueError(f"mask has {len(chosen)} entries for {len(mids)} intervals")
    merged = np.empty(len(u) + int(chosen.sum()))
    slots = np.arange(len(u)) + np.concatenate([[0], np.cumsum(chosen)])
    merged[slots] = u
    merged[slots[:-1][chosen] + 1] = mids[chosen]
    if spline.closed:
        return merged
    return np.concatenate([np.repeat(merged[0], DEGREE), merged, np.repeat(merged[-1], DEGREE)])


def refinement_rows(
    spline: NonUniformSpline, mask: np.ndarray | None
) -> tuple[FloatArray, IntArray, FloatArray]:
    """(new knots, cols, weights): the Oslo rows of one (masked) midpoint refinement, each
    new control point a blossom of the old spline (see :func:`spline.blossom_rows`)."""
    new = refined_knots(spline, mask)
    if spline.closed:
        m_new = len(new) - 1
        period = new[-1] - new[0]
        r = np.arange(m_new)
        before = np.where(r > 0, new[np.maximum(r - 1, 0)], new[m_new - 1] - period)
        args = np.column_stack([before, new[r], new[r + 1]])
    else:
        m_new = len(new) - DEGREE - 1
        r = np.arange(m_new)
        args = np.column_stack([new[r + 1], new[r + 2], new[r + 3]])
    cols, weights = spline_rows(spline, args)
    return new, cols, weights


def _refine_all(spline: NonUniformSpline) -> NonUniformSpline:
    """Midpoints in every interval, by the closed-form rules (slicing, no gathers)."""
    cen = Centres(spline)
    c = spline.control_mm
    new_knots = refined_knots(spline, None)
    if spline.closed:
        m, dim = c.shape
        out = np.empty((2 * m, dim))
        out[0::2] = cen.vertex(slice(None))
        out[1::2] = cen.edge(slice(None))
        return NonUniformSpline(knots=new_knots, control_mm=out, closed=True)
    n_int = len(c) - 3
    out = np.empty((2 * n_int + 3, c.shape[1]))
    out[0], out[-1] = c[0], c[-1]
    out[1] = 0.5 * (c[0] + c[1])
    out[-2] = 0.5 * (c[-2] + c[-1])
    out[2 : 2 * n_int + 1 : 2] = cen.edge(slice(0, n_int))
    out[3 : 2 * n_int : 2] = cen.vertex(slice(1, n_int))
    return NonUniformSpline(knots=new_knots, control_mm=out, closed=False)


def refine(spline: NonUniformSpline, mask: np.ndarray | None = None) -> NonUniformSpline:
    """One level: a knot at the midpoint of every breakpoint interval (or the masked ones).

    mask : (B - 1,) bool over the breakpoint intervals, None = all (uniform level).
    The curve is unchanged; closed m -> 2m control points, open m = N + 3 -> 2N + 3.
    Without a mask the closed-form midpoint rules are used, else the general Oslo rows.
    """
    if mask is None:
        return _refine_all(spline)
    new, cols, weights = refinement_rows(spline, mask)
    control = apply_rows(cols, weights, spline.control_mm)
    return NonUniformSpline(knots=new, control_mm=control, closed=spline.closed)


def fit(points_mm: FloatArray, closed: bool, alpha: float = 1.0) -> NonUniformSpline:
    """The interpolating cubic spline through the points at their chord-length parameters.

    points_mm : (N, D) float64, no two consecutive equal.  alpha : 1 chord length,
    0.5 centripetal.  Closed: periodic, N >= 3.  Open: clamped, not-a-knot ends (N >= 4;
    N = 3 a parabola, N = 2 the segment).  Banded solve; the curve passes through every
    point at a breakpoint (data point i is breakpoint i).  An open fit is compiled in one call
    where the kernels are at hand (:func:`fit_open`, the same numbers).
    """
    q = np.asarray(points_mm, dtype=np.float64)
    n = len(q)
    u = parameters(q, closed, alpha)
    if closed:
        if n < 3:
            raise GeometryError(f"a closed run needs at least 3 distinct points, got {n}")
        zero = NonUniformSpline(knots=u, control_mm=np.zeros((n, 1)), closed=True)
        cols, weights = limit_rows(zero)
        rows = np.repeat(np.arange(n), DEGREE + 1)
        control = _solve(rows, cols.ravel(), weights.ravel(), n, q)
        return NonUniformSpline(knots=u, control_mm=control.reshape(n, -1), closed=True)
    if n < 2:
        raise GeometryError(f"a run needs at least 2 distinct points, got {n}")
    t = np.concatenate([np.repeat(u[0], DEGREE), u, np.repeat(u[-1], DEGREE)])
    m = n + 2
    kernel = compiled(fit_open, check=False) if use_compiled(0) else None
    if kernel is not None:
        control = np.empty((m, q.shape[1]))
        status = kernel(u, np.ascontiguousarray(q), control)
        if status == FIT_SINGULAR:
            raise np.linalg.LinAlgError("singular banded matrix")
        if status != FIT_WIDE:
            return NonUniformSpline(knots=t, control_mm=control, closed=False)
    zero = NonUniformSpline(knots=t, control_mm=np.zeros((m, 1)), closed=False)
    cols, weights = limit_rows(zero)  # (n, 4): row i interpolates data point i
    if n == 2:  # straight: C'' = 0 at both ends
        extra = [_derivative_row(t, 2, 2), _derivative_row(t, 2, 3)]
    elif n == 3:  # parabola: third derivative zero on both pieces
        extra = [_derivative_row(t, 3, 3), _derivative_row(t, 3, 4)]
    else:  # not-a-knot at u_1 and u_{n-2}
        extra = [_derivative_row(t, 3, 4, 3), _derivative_row(t, 3, m - 1, m - 2)]
    # equation order: data 0, extra 0, data 1 .. n-2, extra 1, data n-1
    place = np.concatenate([[0], np.arange(2, n), [m - 1]])
    rows = np.concatenate([np.repeat(place, DEGREE + 1), np.full(len(extra[0][0]), 1),
                           np.full(len(extra[1][0]), m - 2)])
    all_cols = np.concatenate([cols.ravel(), extra[0][0], extra[1][0]])
    values = np.concatenate([weights.ravel(), extra[0][1], extra[1][1]])
    rhs = np.zeros((m, q.shape[1]))
    rhs[place] = q
    control = _solve(rows, all_cols, values, m, rhs).reshape(m, -1)
    control[0], control[-1] = q[0], q[-1]  # the clamped ends are the end points exactly
    return NonUniformSpline(knots=t, control_mm=control, closed=False)


def _derivative_row(
    t: FloatArray, order: int, j: int, minus: int | None = None
) -> tuple[IntArray, FloatArray]:
    """Row j of the ``order``-th derivative coefficient map of the spline on knots ``t`` (row
    j holds the coefficient of basis j of degree 3 - order), less row ``minus`` if given, as
    (columns, values)."""

    known: dict[tuple[int, int], dict[int, float]] = {}  # each (r, k) once: a row is reused

    def row(r: int, k: int) -> dict[int, float]:
        if r == 0:
            return {k: 1.0}
        if k < r:
            return {}
        if (r, k) not in known:
            denom = float(t[k + DEGREE + 1 - r]) - float(t[k])
            scale = (DEGREE + 1 - r) / denom if denom > 0 else 0.0
            here, before = row(r - 1, k), row(r - 1, k - 1)
            known[r, k] = {c: scale * (here.get(c, 0.0) - before.get(c, 0.0))
                           for c in {*here, *before}}
        return known[r, k]

    out = row(order, j)
    if minus is not None:
        other = row(order, minus)
        out = {c: out.get(c, 0.0) - other.get(c, 0.0) for c in {*out, *other}}
    cols = np.array(sorted(out), dtype=np.int64)
    return cols, np.array([out[c] for c in cols.tolist()], dtype=np.float64)


def _solve(
    rows: IntArray, cols: IntArray, values: FloatArray, m: int, rhs: FloatArray
) -> FloatArray:
    """Solve the (m, m) system given by its entries (duplicates add up) for rhs (m, D).

    Banded (:func:`subtraj.core.curves.banded_solve.solve_banded`, partial pivoting) on the
    entries near the diagonal; the few wrap-around entries of a closed spline by the Woodbury
    identity."""
    offset = cols - rows
    near = np.abs(offset) <= 2 * DEGREE
    lower = int(max(0, -offset[near].min()))
    upper = int(max(0, offset[near].max()))
    # entry (r, c) summed in input order, as np.add.at would (bincount is the fast form)
    flat = (upper - offset[near]) * m + cols[near]
    summed = np.bincount(flat, weights=values[near], minlength=(lower + upper + 1) * m)
    band = np.asarray(summed, dtype=np.float64).reshape(lower + upper + 1, m)
    far = ~near & (values != 0.0)
    if not far.any():
        return solve_banded(lower, upper, band, rhs)
    # A = B + U V^T: U = e_row, V^T = value * e_col^T for every wrap-around entry
    far_rows, far_cols, far_values = rows[far], cols[far], values[far]
    u = np.zeros((m, len(far_rows)))
    u[far_rows, np.arange(len(far_rows))] = 1.0
    solved = solve_banded(lower, upper, band, np.hstack([rhs, u]))
    y, w = solved[:, : rhs.shape[1]], solved[:, rhs.shape[1] :]
    vt_y = far_values[:, None] * y[far_cols]
    vt_w = far_values[:, None] * w[far_cols]
    correction = np.linalg.solve(np.eye(len(far_rows)) + vt_w, vt_y)
    return np.asarray(y - w @ correction)


def build_nonuniform_curve(q: FloatArray, kept: IntArray, closed: bool,
                           rules: LevelRules) -> SubdividedCurve:
    """Fit (chord-length knots) and subdivide a run to one level for all intervals.

    q : (N, D) distinct consecutive data points, kept : their indices in the run.  The level
    is the smallest meeting both the paper's rule (every segment shorter than the smallest
    chord) and the tolerance rule (:func:`~subtraj.core.curves.spline.interval_bounds` within
    the tolerance), or the forced one.  ``choice.bound_mm`` is the exact bound at the level
    used.
    """
    spline = fit(q, closed)
    intervals = len(breakpoints(spline)) - 1
    tol_level = predicted_level(float(interval_bounds(spline).max()), rules.tolerance_mm)
    refined = refine_to_level(
        spline, limit_points, refine, closed,
        min_chord_mm=rules.min_chord_mm, tolerance_level=tol_level, level=rules.level,
        cap=size_cap(intervals),
    )
    choice = LevelChoice(
        level=refined.level,
        paper_level=refined.paper_level,
        tolerance_level=tol_level,
        bound_mm=float(interval_bounds(refined.state).max()),
        max_segment_mm=refined.longest_mm,
        scheme="nonuniform",
        capped=refined.capped,
    )
    return SubdividedCurve(
        vertices_mm=refined.vertices_mm,
        arc_mm=refined.arc_mm,
        control_mm=refined.state.control_mm,
        data_index=np.arange(len(q), dtype=np.int64) * (2**refined.level),
        kept=kept,
        closed=closed,
        choice=choice,
    )
