"""Non-uniform cubic B-splines: the representation, blossoms, evaluation and bounds.

The curve of the non-uniform scheme is a cubic B-spline whose knots are the data points'
chord-length (``alpha = 1``) or centripetal (``alpha = 0.5``) parameters
(:mod:`subtraj.core.curves.nonuniform` fits and refines it).

Representations (``knots`` of :class:`NonUniformSpline`):

* open: the clamped knot vector ``(m + 4,)`` of scipy's convention (end knots four-fold), so
  the curve starts and ends exactly on the end points.
* closed: the breakpoints ``u_0 < ... < u_m`` (``(m + 1,)``, ``u_m = u_0 + period``), and
  control point i is the blossom ``b(u_{i-1}, u_i, u_{i+1})`` (indices periodic).

Limit points: the curve at a breakpoint is ``b(u, u, u)``, three control points (the
non-uniform limit stencil), so the walked vertices lie exactly on the spline.

Polyline bound: on a knot interval of parameter length h the spline is one cubic, its second
derivative is linear there, and the chord between the two limit points misses it by at most
``h^2 / 8 * max(|C''(left)|, |C''(right)|)`` (the linear-interpolation remainder, valid for
vector-valued curves since the Green's function of ``e'' = C''`` is non-negative).  Halving the
interval at least quarters the bound, so it falls as ``4^-k`` with the level.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from subtraj.core.curves.blossom_kernel import blossom_loop
from subtraj.core.errors import GeometryError
from subtraj.core.jit import compiled, use_compiled
from subtraj.core.toolpath import FloatArray, IntArray

__all__ = [
    "DEGREE",
    "NonUniformSpline",
    "breakpoints",
    "parameters",
    "blossom_rows",
    "spline_rows",
    "apply_rows",
    "limit_rows",
    "limit_points",
    "evaluate",
    "scipy_form",
    "second_derivative_at_breakpoints",
    "interval_bounds",
    "Centres",
]

DEGREE = 3


@dataclass(frozen=True)
class NonUniformSpline:
    """A cubic B-spline with arbitrary knots.

    knots : open (m + 4,) clamped knot vector; closed (m + 1,) breakpoints with the period.
    control_mm : (m, D) float64 control points.  closed : periodic or open.
    """

    knots: FloatArray
    control_mm: FloatArray
    closed: bool

    @property
    def breakpoints(self) -> FloatArray:
        """The distinct knots that bound the polynomial pieces, (B,) increasing."""
        return breakpoints(self)


def breakpoints(spline: NonUniformSpline) -> FloatArray:
    """Closed: (m + 1,) u_0..u_m; open: (N + 1,) the distinct knots of the clamped vector."""
    if spline.closed:
        return spline.knots
    return spline.knots[DEGREE:-DEGREE]


def parameters(points_mm: FloatArray, closed: bool, alpha: float = 1.0) -> FloatArray:
    """Knot parameters: cumulative ``|q[i+1] - q[i]| ** alpha``; closed adds the closing chord.

    points_mm : (N, D), no two consecutive equal.  Returns (N,) open, (N + 1,) closed (the last
    entry is the period), starting at 0.
    """
    q = np.asarray(points_mm, dtype=np.float64)
    ring = np.vstack([q, q[:1]]) if closed else q
    step = np.linalg.norm(np.diff(ring, axis=0), axis=1) ** alpha
    if (step <= 0).any():
        raise GeometryError("two consecutive points coincide; remove repeats before fitting")
    return np.concatenate([[0.0], np.cumsum(step)])


def _extended_knots(spline: NonUniformSpline) -> tuple[FloatArray, int]:
    """A scipy-convention knot vector for the spline and the control-index shift.

    Closed: (m + 7,) knots ``t_j = u_{j-3}`` (periodic extension), control ``j`` of that
    vector is ``control_mm[(j - 1) % m]``.  Open: the knots as they are, shift 0.
    """
    if not spline.closed:
        return spline.knots, 0
    u = spline.knots
    m = len(u) - 1
    period = u[-1] - u[0]
    idx = np.arange(-3, m + 4)
    ext = u[idx % m] + period * np.floor_divide(idx, m)
    return ext, -1


def blossom_rows(
    knots: FloatArray, args: FloatArray, pieces: tuple[int, int]
) -> tuple[IntArray, FloatArray]:
    """Blossom weights: ``b(x1, x2, x3) = sum_r w[:, r] * P[cols[:, r]]``.

    knots : scipy-convention knot vector of a cubic spline; args : (J, 3) non-decreasing
    arguments, each row consecutive knots of a refinement (or one value three times, a point
    on the curve).  The polynomial piece used is the one containing ``x2`` (clipped to the
    ``pieces`` range of valid, non-empty intervals).  Returns cols (J, 4) int64 (control
    indices mu - 3 .. mu) and weights (J, 4) float64 (the Oslo algorithm, product of the
    de Boor matrices R_1(x1) R_2(x2) R_3(x3)); exact zeros where an argument equals a knot.
    Compiled row by row where the kernels are at hand (:func:`blossom_loop`, the same
    numbers), vectorised otherwise.
    """
    t = knots
    x = np.asarray(args, dtype=np.float64)
    if use_compiled(len(x)):
        loop = compiled(blossom_loop, check=False)
        if loop is not None:
            cols = np.empty((len(x), DEGREE + 1), dtype=np.int64)
            out = np.empty((len(x), DEGREE + 1))
            loop(np.ascontiguousarray(t, dtype=np.float64), np.ascontiguousarray(x),
                 int(pieces[0]), int(pieces[1]), cols, out)
            return cols, out
    mu = np.searchsorted(t, x[:, 1], side="right") - 1
    mu = np.minimum(np.maximum(mu, pieces[0]), pieces[1])
    weights = np.ones((len(x), 1))
    for r in range(1, DEGREE + 1):
        xr = x[:, r - 1]
        new = np.zeros((len(x), r + 1))
        for i in range(1, r + 1):
            right = t[mu + i]
            left = t[mu + i - r]
            denom = right - left
            new[:, i - 1] += weights[:, i - 1] * (right - xr) / denom
            new[:, i] += weights[:, i - 1] * (xr - left) / denom
        weights = new
    cols = mu[:, None] + np.arange(-DEGREE, 1)[None, :]
    return cols.astype(np.int64), weights


def _pieces(knots: FloatArray, closed: bool) -> tuple[int, int]:
    """First and last index mu of a non-empty interval [t_mu, t_mu+1) in the knot vector."""
    del closed  # the same for the clamped (m + 4,) and the extended closed (m + 7,) vectors
    return DEGREE, len(knots) - DEGREE - 2


def spline_rows(spline: NonUniformSpline, args: FloatArray) -> tuple[IntArray, FloatArray]:
    """Blossom rows in the spline's own control indices (closed: wrapped)."""
    ext, shift = _extended_knots(spline)
    cols, weights = blossom_rows(ext, args, _pieces(ext, spline.closed))
    if spline.closed:
        cols = (cols + shift) % len(spline.control_mm)
    return cols, weights


def apply_rows(
    cols: IntArray, weights: FloatArray, control: FloatArray
) -> FloatArray:
    out = weights[:, 0, None] * control[cols[:, 0]]
    for r in range(1, DEGREE + 1):
        out += weights[:, r, None] * control[cols[:, r]]
    return out


class Centres:
    """The three-point neighbourhoods of the controls that sit at a breakpoint.

    Control i with centre knot u_i (closed: every control; open: controls 1..N+1 of the
    clamped vector, at breakpoints v_0..v_N, the zero-length end intervals included) has
    neighbours prev / nxt and the knot intervals a2, a (left of u_i) and b, b2 (right).
    Closed-form blossoms of these give the midpoint refinement, the limit stencil and C''
    with slicing only; they equal the general Oslo rows (the tests compare them).
    """

    def __init__(self, spline: NonUniformSpline) -> None:
        c = spline.control_mm
        if spline.closed:
            d = np.diff(spline.knots)
            self.prev, self.cur, self.nxt = np.roll(c, 1, axis=0), c, np.roll(c, -1, axis=0)
            self.a2, self.a = np.roll(d, 2), np.roll(d, 1)
            self.b, self.b2 = d, np.roll(d, -1)
            return
        d = np.diff(breakpoints(spline))
        pad = np.concatenate([[0.0, 0.0], d, [0.0, 0.0]])
        k = len(d) + 1
        self.prev, self.cur, self.nxt = c[0:k], c[1 : k + 1], c[2 : k + 2]
        self.a2, self.a, self.b, self.b2 = pad[0:k], pad[1 : k + 1], pad[2 : k + 2], pad[3 : k + 3]

    def limit(self) -> FloatArray:
        """C(u_i) = b(u_i, u_i, u_i), (K, D)."""
        a2, a, b, b2 = self.a2, self.a, self.b, self.b2
        left, right, ab = a2 + a + b, a + b + b2, a + b
        wp = b * b / (left * ab)
        wn = a * a / (right * ab)
        wc = (b * (a2 + a) / left + a * (b + b2) / right) / ab
        return np.asarray(wp[:, None] * self.prev + wc[:, None] * self.cur + wn[:, None] * self.nxt)

    def second_derivative(self) -> FloatArray:
        """C''(u_i), (K, D)."""
        a2, a, b, b2 = self.a2, self.a, self.b, self.b2
        ahead = (self.nxt - self.cur) / (a + b + b2)[:, None]
        behind = (self.cur - self.prev) / (a2 + a + b)[:, None]
        return np.asarray((6.0 / (a + b))[:, None] * (ahead - behind))

    def vertex(self, sl: slice) -> FloatArray:
        """b(m_left, u_i, m_right) for the centres in ``sl`` (both intervals non-empty)."""
        a2, a, b, b2 = self.a2[sl], self.a[sl], self.b[sl], self.b2[sl]
        left, right = a2 + a + b, a + b + b2
        wl = 0.5 * b / (a + b)
        wr = 1.0 - wl
        alpha = wl * (0.5 * a + b) / left
        gamma = wr * (0.5 * a) / right
        beta = wl * (a2 + 0.5 * a) / left + wr * (0.5 * a + b + b2) / right
        return np.asarray(
            alpha[:, None] * self.prev[sl] + beta[:, None] * self.cur[sl]
            + gamma[:, None] * self.nxt[sl]
        )

    def edge(self, sl: slice) -> FloatArray:
        """b(u_i, m_i, u_{i+1}) between each centre in ``sl`` and the next one."""
        a, b, b2 = self.a[sl], self.b[sl], self.b2[sl]
        den = 2.0 * (a + b + b2)
        return np.asarray(
            ((b + 2.0 * b2) / den)[:, None] * self.cur[sl]
            + ((2.0 * a + b) / den)[:, None] * self.nxt[sl]
        )


def limit_rows(spline: NonUniformSpline) -> tuple[IntArray, FloatArray]:
    u = breakpoints(spline)
    at = u[:-1] if spline.closed else u
    return spline_rows(spline, np.repeat(at[:, None], DEGREE, axis=1))


def limit_points(spline: NonUniformSpline) -> FloatArray:
    """The curve at its breakpoints: closed (m, D) at u_0..u_{m-1}; open (N + 1, D)."""
    points = Centres(spline).limit()
    if not spline.closed:  # the clamped ends are the end control points, exactly
        points[0], points[-1] = spline.control_mm[0], spline.control_mm[-1]
    return points


def evaluate(spline: NonUniformSpline, u: FloatArray) -> FloatArray:
    """The curve at parameters u (K,) (closed: taken modulo the period) -> (K, D)."""
    x = np.asarray(u, dtype=np.float64)
    if spline.closed:
        start, period = spline.knots[0], spline.knots[-1] - spline.knots[0]
        x = start + np.mod(x - start, period)
    cols, weights = spline_rows(spline, np.repeat(x[:, None], DEGREE, axis=1))
    return apply_rows(cols, weights, spline.control_mm)


def scipy_form(spline: NonUniformSpline) -> tuple[FloatArray, FloatArray]:
    """(t, c) for ``scipy.interpolate.BSpline(t, c, 3)`` on [u_0, u_end] (closed: extended)."""
    ext, shift = _extended_knots(spline)
    if not spline.closed:
        return ext, spline.control_mm
    m = len(spline.control_mm)
    index = (np.arange(m + DEGREE) + shift) % m
    return ext, spline.control_mm[index]


def second_derivative_at_breakpoints(spline: NonUniformSpline) -> FloatArray:
    """C'' at every breakpoint (B, D) (closed: u_0..u_{m-1}); C is C2 there."""
    return Centres(spline).second_derivative()


def interval_bounds(spline: NonUniformSpline) -> FloatArray:
    """Per breakpoint interval, the bound on chord-to-curve distance (mm), (B - 1,).

    ``h^2 / 8 * max(|C''|)`` at the interval's two ends (C'' is linear on the interval).
    """
    u = breakpoints(spline)
    h = np.diff(u)
    d2 = np.linalg.norm(second_derivative_at_breakpoints(spline), axis=1)
    ring = np.concatenate([d2, d2[:1]]) if spline.closed else d2
    return np.asarray(h * h / 8.0 * np.maximum(ring[:-1], ring[1:]))
