"""The paper's curve: a uniform cubic B-spline and its Catmull-Clark curve subdivision.

Interpolation.  The limit position of control point i is ``(c[i-1] + 4 c[i] + c[i+1]) / 6``;
asking it to be data point ``q[i]`` for every i is a tridiagonal system (cyclic for closed
runs, solved by Sherman-Morrison on a banded solve).  Open runs pin their end points with the
subdivision boundary rule (the end vertex never moves).

Subdivision.  One level maps m control points to 2m (closed) or 2m - 1 (open): vertex point
``(c[i-1] + 6 c[i] + c[i+1]) / 8``, edge point ``(c[i] + c[i+1]) / 2``; the limit stencil
``(x[i-1] + 4 x[i] + x[i+1]) / 6`` puts every vertex exactly on the limit curve.

Level bound.  On span i the second derivative is linear between the second differences
``d_i = c[i-1] - 2 c[i] + c[i+1]`` at its ends and the walked polyline joins the limit points,
so it lies within ``max_i |d_i| / 8`` of the curve (the linear-interpolation remainder; Lutterkort
& Peters 1998 prove bounds of this form).  Second differences shrink 4x per level.
"""

from __future__ import annotations

import numpy as np

from subtraj.core.curves.banded_solve import solve_banded
from subtraj.core.curves.levels import (
    LevelChoice,
    LevelRules,
    predicted_level,
    refine_to_level,
    size_cap,
)
from subtraj.core.curves.polyline import SubdividedCurve
from subtraj.core.errors import GeometryError
from subtraj.core.toolpath import FloatArray, IntArray

__all__ = [
    "control_points",
    "subdivide_once",
    "subdivide",
    "limit_points",
    "refined_count",
    "second_difference_max",
    "polyline_bound",
    "build_uniform_curve",
]


def control_points(points: FloatArray, closed: bool) -> FloatArray:
    """Control points whose uniform cubic B-spline limit curve passes through ``points``.

    points : (N, D) float64, no two consecutive points equal.  Returns (N, D) float64.
    Open: ``c[0] = q[0]``, ``c[-1] = q[-1]``.  Closed: cyclic.
    """
    q = np.asarray(points, dtype=np.float64)
    n = len(q)
    if closed:
        if n < 3:
            raise GeometryError(f"a closed run needs at least 3 distinct points, got {n}")
        return _solve_cyclic(q)
    if n < 2:
        raise GeometryError(f"a run needs at least 2 distinct points, got {n}")
    if n == 2:
        return q.copy()
    # Rows: c0 = q0; (c[i-1] + 4c[i] + c[i+1]) / 6 = q[i]; c[n-1] = q[n-1].  Scaled by 6.
    ab = np.zeros((3, n))
    ab[0, 2:] = 1.0  # super-diagonal (row i has c[i+1])
    ab[1, :] = 4.0
    ab[1, 0] = ab[1, -1] = 6.0
    ab[2, :-2] = 1.0  # sub-diagonal (row i has c[i-1])
    c = solve_banded(1, 1, ab, 6.0 * q)
    c[0], c[-1] = q[0], q[-1]  # pinned exactly, not to the solver's rounding
    return c


def _solve_cyclic(q: FloatArray) -> FloatArray:
    """Cyclic tridiagonal (1, 4, 1) c = 6 q by Sherman-Morrison on a banded solve."""
    n = len(q)
    # A = T + u v^T with T tridiagonal: corners A[0, n-1] = A[n-1, 0] = 1.
    gamma = -4.0
    ab = np.zeros((3, n))
    ab[0, 1:] = 1.0
    ab[1, :] = 4.0
    ab[2, :-1] = 1.0
    ab[1, 0] = 4.0 - gamma
    ab[1, -1] = 4.0 - 1.0 / gamma
    u = np.zeros(n)
    u[0], u[-1] = gamma, 1.0
    rhs = np.column_stack([6.0 * q, u])
    sol = solve_banded(1, 1, ab, rhs)
    y, z = sol[:, :-1], sol[:, -1]
    v_y = y[0] + y[-1] / gamma
    v_z = z[0] + z[-1] / gamma
    return np.asarray(y - np.outer(z, v_y / (1.0 + v_z)))


def refined_count(n: int, closed: bool, level: int) -> int:
    """Number of control points after ``level`` subdivisions of ``n``."""
    return n * 2**level if closed else (n - 1) * 2**level + 1


def subdivide_once(c: FloatArray, closed: bool) -> FloatArray:
    """One level of subdivision.  c : (m, D) -> (2m, D) closed, (2m - 1, D) open."""
    m, dim = c.shape
    if closed:
        prev, nxt = np.roll(c, 1, axis=0), np.roll(c, -1, axis=0)
        out = np.empty((2 * m, dim))
        out[0::2] = (prev + 6.0 * c + nxt) * 0.125
        out[1::2] = (c + nxt) * 0.5
        return out
    out = np.empty((2 * m - 1, dim))
    out[0], out[-1] = c[0], c[-1]
    out[2:-1:2] = (c[:-2] + 6.0 * c[1:-1] + c[2:]) * 0.125
    out[1::2] = (c[:-1] + c[1:]) * 0.5
    return out


def subdivide(c: FloatArray, closed: bool, level: int) -> FloatArray:
    """``level`` applications of :func:`subdivide_once` (the direct per-level kernel)."""
    x = np.asarray(c, dtype=np.float64)
    for _ in range(level):
        x = subdivide_once(x, closed)
    return x


def limit_points(x: FloatArray, closed: bool) -> FloatArray:
    """Project control points onto the limit curve: (1, 4, 1) / 6; open ends stay."""
    if closed:
        return (np.roll(x, 1, axis=0) + 4.0 * x + np.roll(x, -1, axis=0)) / 6.0
    out = x.copy()
    out[1:-1] = (x[:-2] + 4.0 * x[1:-1] + x[2:]) / 6.0
    return out


def second_difference_max(c: FloatArray, closed: bool) -> float:
    """max_i |c[i-1] - 2 c[i] + c[i+1]|; c : (m, D).  Open ends have none (phantom rule)."""
    if len(c) < 3:
        return 0.0
    if closed:
        d = np.roll(c, 1, axis=0) - 2.0 * c + np.roll(c, -1, axis=0)
    else:
        d = c[:-2] - 2.0 * c[1:-1] + c[2:]
    return float(np.sqrt((d * d).sum(axis=1)).max())


def polyline_bound(c: FloatArray, closed: bool) -> float:
    """Guaranteed distance (mm) between the level's limit polyline and the limit curve."""
    return second_difference_max(c, closed) / 8.0


def build_uniform_curve(q: FloatArray, kept: IntArray, closed: bool,
                        rules: LevelRules) -> SubdividedCurve:
    """Fit and subdivide a run on the paper's uniform curve.

    q : (N, D) distinct consecutive data points, kept : their indices in the run.  The level
    meets both level rules (see :mod:`~subtraj.core.curves.levels`) or is the forced one.
    """
    c = control_points(q, closed)
    tol_level = predicted_level(polyline_bound(c, closed), rules.tolerance_mm)
    refined = refine_to_level(
        c,
        lambda ck: limit_points(ck, closed),
        lambda ck: subdivide_once(ck, closed),
        closed,
        min_chord_mm=rules.min_chord_mm,
        tolerance_level=tol_level,
        level=rules.level,
        cap=size_cap(len(c) if closed else len(c) - 1),
    )
    choice = LevelChoice(
        level=refined.level,
        paper_level=refined.paper_level,
        tolerance_level=tol_level,
        bound_mm=polyline_bound(refined.state, closed),
        max_segment_mm=refined.longest_mm,
        capped=refined.capped,
    )
    return SubdividedCurve(
        vertices_mm=refined.vertices_mm,
        arc_mm=refined.arc_mm,
        control_mm=refined.state,
        data_index=np.arange(len(q), dtype=np.int64) * (2**refined.level),
        kept=kept,
        closed=closed,
        choice=choice,
    )
