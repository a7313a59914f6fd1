"""The NURBS baseline's curve: Piegl & Tiller's global interpolation (The NURBS Book, A9.1).

Cubic, chord-length parameters ``u_k`` (``u_0 = 0``, ``u_k - u_{k-1} = |Q_k - Q_{k-1}| / d``,
``u_n = 1``), clamped knots by averaging (``t_{j+3} = (u_j + u_{j+1} + u_{j+2}) / 3``,
j = 1 .. n - 3) and the control points that make ``C(u_k) = Q_k``.  The collocation system is
solved by scipy's ``make_interp_spline`` with those explicit knots (a banded solve; the same
control points as A9.1's dense one).  All weights are 1: an interpolating NURBS is a
non-rational B-spline.

Closed runs are interpolated as the closed point list *with its end point repeated*
(``Q_n = Q_0``), exactly as A9.1 does for any list: the curve closes on itself with C0 (not C2)
continuity at the start point.  Runs of 2 or 3 points, too few for cubic averaging, get the
natural cubic (second derivative 0 at both ends; a straight line for 2 points).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import BSpline, make_interp_spline

from subtraj.core.errors import GeometryError
from subtraj.core.geometry import drop_repeats
from subtraj.core.toolpath import FloatArray, IntArray

__all__ = ["NurbsCurve", "fit_nurbs", "chord_length_params", "averaged_knots", "DEGREE"]

DEGREE = 3

#: Gauss-Legendre nodes and weights on [0, 1] used for arc lengths.
_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(5)
_GAUSS_X = 0.5 * (_GAUSS_X + 1.0)
_GAUSS_W = 0.5 * _GAUSS_W


@dataclass(frozen=True)
class NurbsCurve:
    """A cubic clamped B-spline through a run's data points.

    knots : (n + 4,) float64 on [0, 1], clamped (four 0s, four 1s).
    control_mm : (n, D) float64 control points.  params : (Q,) float64 the parameter of each
    data point (``C(params[k]) = data[k]``).  kept : (K,) indices of the data points used.
    closed : the run is closed (then the last parameter is the first point again).
    """

    knots: FloatArray
    control_mm: FloatArray
    params: FloatArray
    kept: IntArray
    closed: bool

    @property
    def spline(self) -> BSpline:
        return BSpline(self.knots, self.control_mm, DEGREE, extrapolate=False)

    def evaluate(self, u: FloatArray, nu: int = 0) -> FloatArray:
        """C^(nu)(u) for (M,) parameters in [0, 1]: (M, D) float64."""
        u = np.clip(np.asarray(u, dtype=np.float64), 0.0, 1.0)
        return np.asarray(self.spline(u, nu=nu))

    def arc_between(self, u: FloatArray) -> FloatArray:
        """(M - 1,) arc lengths between successive parameters of increasing (M,) ``u``.

        Five-point Gauss–Legendre per interval (exact to rounding for intervals much
        shorter than a knot span, as the fixed-chord steps are).
        """
        u = np.asarray(u, dtype=np.float64)
        a, b = u[:-1], u[1:]
        nodes = a[:, None] + (b - a)[:, None] * _GAUSS_X[None, :]
        speed = np.linalg.norm(self.evaluate(nodes.ravel(), nu=1), axis=1).reshape(nodes.shape)
        return np.asarray((speed @ _GAUSS_W) * (b - a))

    def dense(self, per_span: int) -> FloatArray:
        """(S, D) points at ``per_span`` equal parameter steps in every knot span."""
        breaks = np.unique(self.knots)
        steps = np.linspace(0.0, 1.0, per_span + 1)[:-1]
        u = (breaks[:-1, None] + np.diff(breaks)[:, None] * steps[None, :]).ravel()
        return self.evaluate(np.concatenate([u, [1.0]]))


def chord_length_params(q: FloatArray) -> FloatArray:
    """(N,) chord-length parameters of (N, D) points, 0 to 1 (consecutive points distinct)."""
    step = np.linalg.norm(np.diff(q, axis=0), axis=1)
    u = np.concatenate([[0.0], np.cumsum(step)])
    u /= u[-1]
    u[-1] = 1.0
    return u


def averaged_knots(u: FloatArray, degree: int = DEGREE) -> FloatArray:
    """(N + degree + 1,) clamped knots by averaging (The NURBS Book, Eq. 9.8)."""
    n = len(u) - 1
    inner = [float(np.mean(u[j : j + degree])) for j in range(1, n - degree + 1)]
    return np.concatenate([np.zeros(degree + 1), inner, np.ones(degree + 1)])


def fit_nurbs(points_mm: FloatArray, closed: bool) -> NurbsCurve:
    """Global cubic interpolation of a run's (N, D) data points (A9.1, see the module)."""
    kept = drop_repeats(points_mm, closed)
    q = np.ascontiguousarray(points_mm[kept], dtype=np.float64)
    need = 3 if closed else 2
    if len(q) < need:
        kind = "closed" if closed else "open"
        raise GeometryError(f"an {kind} run needs at least {need} distinct points, got {len(q)}")
    if closed:
        q = np.vstack([q, q[:1]])
    u = chord_length_params(q)
    if len(q) > DEGREE:
        spline = make_interp_spline(u, q, k=DEGREE, t=averaged_knots(u))
    else:
        spline = make_interp_spline(u, q, k=DEGREE, bc_type="natural")
    knots = np.ascontiguousarray(spline.t, dtype=np.float64)
    ctrl = np.ascontiguousarray(spline.c, dtype=np.float64)
    for array in (knots, ctrl, u):
        array.setflags(write=False)
    return NurbsCurve(knots=knots, control_mm=ctrl, params=u, kept=kept, closed=closed)
