"""The time-optimal speed along a path under per-axis limits, as loops that numba compiles
unchanged (:mod:`subtraj.core.jit`): plain Python here, the same numbers compiled.

The path is a grid of arc lengths s_g with, at each point, the unit tangent x'(s) and the
second derivative x''(s).  Along it the machine moves with ``u = s'^2``; an axis's
acceleration is ``x_i' s'' + x_i'' u`` (tangential and centripetal), so the limit
``|x_i' a + x_i'' u| <= A_i`` bounds ``a = s''`` to an interval that depends on u, and is
empty above the maximum velocity curve.  Between grid points ``u`` is linear in s (``a``
constant), and a cell's acceleration must be admissible at both of its ends: at its last
point the speed is ``u + 2 ds a``, so the limits there are linear in (u, a) too (TOPP-RA's
first-order interpolation, which keeps fast changes of curvature inside a cell honest).

Two passes, as TOPP-RA's reachability analysis solves it in closed form for box limits:
backward, the largest u at each point from which the rest of the path can still slow down in
time (the controllable set ``[0, K_g]``); forward, the greatest acceleration at each point
that stays inside those sets.
"""

from __future__ import annotations

import math

import numpy as np

#: Tangent components smaller than this are taken as zero (the axis moves only by curvature).
TINY = 1e-12


def cell_row(tangent: np.ndarray, second: np.ndarray, ds: float, g: int,
             r: int) -> tuple[float, float]:
    """Row r of the limits of cell g (from grid point g to g + 1) as ``|alpha a + beta u| <=
    A``, with u and a the speed squared at point g and the cell's s'': rows 0..D-1 hold at
    point g, rows D..2D-1 at point g + 1 (where the speed squared is ``u + 2 ds a``)."""
    dim = tangent.shape[1]
    if r < dim:
        return tangent[g, r], second[g, r]
    i = r - dim
    return tangent[g + 1, i] + 2.0 * ds * second[g + 1, i], second[g + 1, i]


def row_limit(accel: np.ndarray, g: int, r: int) -> float:
    """The acceleration limit of row r of cell g (:func:`cell_row`): accel (G, D)."""
    dim = accel.shape[1]
    return accel[g, r] if r < dim else accel[g + 1, r - dim]


def accel_bounds(tangent: np.ndarray, second: np.ndarray, accel: np.ndarray, ds: float,
                 g: int, rows: int, u: float) -> tuple[float, float]:
    """The interval [lo, hi] of s'' in cell g that keeps every axis within ``accel`` (G, D)
    from a speed squared u at point g (lo > hi above the maximum velocity curve); ``rows``
    of :func:`cell_row` (D at a last point, which has no cell)."""
    lo = -math.inf
    hi = math.inf
    for r in range(rows):
        alpha, beta = cell_row(tangent, second, ds, g, r)
        if abs(alpha) > TINY:
            c = row_limit(accel, g, r) / abs(alpha)
            ratio = beta / alpha
            if -c - ratio * u > lo:
                lo = -c - ratio * u
            if c - ratio * u < hi:
                hi = c - ratio * u
    return lo, hi


def velocity_curve(tangent: np.ndarray, second: np.ndarray, accel: np.ndarray, ds: float,
                   g: int, rows: int) -> float:
    """The largest u at point g for which some s'' in cell g keeps every axis within
    ``accel`` (inf on a straight stretch): the least over pairs of rows of where one row's
    lower bound on s'' crosses the other's upper bound, and ``A / |beta|`` for a row with no
    tangential part (an axis that moves only by curvature)."""
    best = math.inf
    for r in range(rows):
        alpha, beta = cell_row(tangent, second, ds, g, r)
        limit = row_limit(accel, g, r)
        if abs(alpha) <= TINY:
            if abs(beta) > 0.0 and limit / abs(beta) < best:
                best = limit / abs(beta)
            continue
        c = limit / abs(alpha)
        ratio = beta / alpha
        for q in range(rows):
            other, other_beta = cell_row(tangent, second, ds, g, q)
            if q == r or abs(other) <= TINY:
                continue
            # the lower bound of r, -c - ratio u, meets the upper bound of q
            slope = other_beta / other - ratio
            if slope > 0.0:
                bound = (c + row_limit(accel, g, q) / abs(other)) / slope
                if bound < best:
                    best = bound
    return best


def topp_passes(arc: np.ndarray, tangent: np.ndarray, second: np.ndarray, cap2: np.ndarray,
                accel: np.ndarray, u_start: float, u_end: float, out_u: np.ndarray) -> int:
    """The greatest admissible ``u = s'^2`` at every grid point, from ``u_start`` to
    ``u_end``.

    arc : (G,) float64 increasing arc lengths; tangent, second : (G, D) x'(s), x''(s).
    cap2 : (G,) the square of the speed cap at each point (feed, per-axis velocity; 0 where
    the path must stop).  accel : (G, D) each axis's acceleration limit at each point.
    out_u : (G,) receives u.  Returns 0, or 1 when ``u_start`` is above what the path allows
    (it is lowered), or 2 when some cell could not keep u >= 0 (it was clamped).
    """
    last = arc.shape[0] - 1
    dim = tangent.shape[1]
    status = 0
    # backward: K_g = the largest u from which u_{g+1} <= K_{g+1} is reachable
    out_u[last] = min(u_end, cap2[last], velocity_curve(tangent, second, accel, 0.0, last,
                                                        dim))
    for g in range(last - 1, -1, -1):
        ds = arc[g + 1] - arc[g]
        bound = min(cap2[g], velocity_curve(tangent, second, accel, ds, g, 2 * dim))
        # u + 2 ds lo(u) <= K_{g+1}, row by row of lo(u) = max_r (-c_r - (beta_r/alpha_r) u)
        for r in range(2 * dim):
            alpha, beta = cell_row(tangent, second, ds, g, r)
            if abs(alpha) > TINY:
                coef = 1.0 - 2.0 * ds * beta / alpha
                if coef > 0.0:
                    limit = (out_u[g + 1] + 2.0 * ds * row_limit(accel, g, r) / abs(alpha)) / coef
                    if limit < bound:
                        bound = limit
        out_u[g] = bound if bound > 0.0 else 0.0
    # forward: the greatest acceleration, clipped to the controllable sets
    if u_start > out_u[0]:
        status = 1
    else:
        out_u[0] = u_start
    for g in range(last):
        ds = arc[g + 1] - arc[g]
        hi = accel_bounds(tangent, second, accel, ds, g, 2 * dim, out_u[g])[1]
        nxt = out_u[g] + 2.0 * ds * hi
        if nxt > out_u[g + 1]:
            nxt = out_u[g + 1]
        if nxt < 0.0:
            nxt = 0.0
            status = 2
        out_u[g + 1] = nxt
    return status
