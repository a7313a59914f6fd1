"""Fixed-chord trajectory generation on a cubic B-spline (the NURBS baseline), as plain
Python loops that numba compiles unchanged (:mod:`subtraj.core.nurbs_sampler` loads them).

The curve is ``C(u) = sum_i N_i,3(u) P_i`` on a clamped knot vector ``t`` (weights all 1:
an interpolating NURBS is non-rational).  Evaluation is de Boor's algorithm on the knot span
``t[k] <= u < t[k+1]``, the span found incrementally from the previous one (one or two knot
comparisons per step), with the first and second derivatives read off the de Boor triangle.

Three generators, all with the rules of the subdivision walk
(:func:`subtraj.core.walk_kernel.walk`): start on the curve's first point, progress only
forward, and land the last step on the end:

* :func:`newton_walk` — the exact chord step: the first crossing, beyond p_i, of the circle of
  radius L around the centre (p_i, or the measured position with ``offsets``), by safeguarded
  Newton iteration on ``g(u) = |C(u) - centre| - L`` to ``|g| <= 1e-9 L``.
* :func:`taylor_walk` — the Taylor interpolators at constant feed (no root finding, so the
  chord is only approximately L; they take no measured position).
"""

from __future__ import annotations

import math

import numpy as np

#: Newton stops when |C(u) - centre| is within this fraction of L from L.
NEWTON_TOL = 1e-9
#: Bound on Newton (+ bisection) iterations of one step.
NEWTON_MAX_ITER = 60


def span_at(t: np.ndarray, span: int, u: float, last_span: int) -> int:
    """The knot span k (3 <= k <= last_span) with t[k] <= u < t[k+1], searched from ``span``."""
    while span < last_span and u >= t[span + 1]:
        span += 1
    while span > 3 and u < t[span]:
        span -= 1
    return span


def deboor(
    t: np.ndarray,
    ctrl: np.ndarray,
    k: int,
    u: float,
    nderiv: int,
    c: np.ndarray,
    d1: np.ndarray,
    d2: np.ndarray,
) -> None:
    """C(u) into ``c`` (D,), and C'(u), C''(u) into ``d1``, ``d2`` when ``nderiv`` >= 1, 2.

    t : knots; ctrl : (n, D) control points; k : the span of u.  From the de Boor triangle
    (level-1 points e1..e3, level-2 points f2, f3):
    ``C' = 3 (f3 - f2) / (t[k+1] - t[k])`` and
    ``C'' = 6 ((e3 - e2) / (t[k+2] - t[k]) - (e2 - e1) / (t[k+1] - t[k-1])) / (t[k+1] - t[k])``.
    """
    tkm2 = t[k - 2]
    tkm1 = t[k - 1]
    tk = t[k]
    tk1 = t[k + 1]
    tk2 = t[k + 2]
    tk3 = t[k + 3]
    a11 = (u - tkm2) / (tk1 - tkm2)
    a12 = (u - tkm1) / (tk2 - tkm1)
    a13 = (u - tk) / (tk3 - tk)
    a22 = (u - tkm1) / (tk1 - tkm1)
    a23 = (u - tk) / (tk2 - tk)
    h = tk1 - tk
    a33 = (u - tk) / h
    for d in range(ctrl.shape[1]):
        p0 = ctrl[k - 3, d]
        p1 = ctrl[k - 2, d]
        p2 = ctrl[k - 1, d]
        p3 = ctrl[k, d]
        e1 = p0 + a11 * (p1 - p0)
        e2 = p1 + a12 * (p2 - p1)
        e3 = p2 + a13 * (p3 - p2)
        f2 = e1 + a22 * (e2 - e1)
        f3 = e2 + a23 * (e3 - e2)
        c[d] = f2 + a33 * (f3 - f2)
        if nderiv >= 1:
            d1[d] = 3.0 * (f3 - f2) / h
        if nderiv >= 2:
            d2[d] = 6.0 * ((e3 - e2) / (tk2 - tk) - (e2 - e1) / (tk1 - tkm1)) / h


def newton_walk(
    t: np.ndarray,
    ctrl: np.ndarray,
    chord: float,
    u0: float,
    p0: np.ndarray,
    offsets: np.ndarray,
    use_offsets: bool,
    max_steps: int,
    out_p: np.ndarray,
    out_u: np.ndarray,
    out_span: np.ndarray,
) -> tuple[int, bool]:
    """Exact fixed-chord steps by safeguarded Newton iteration; returns (n, done).

    t : (n + 4,) clamped knots; ctrl : (n, D) control points; chord : L in mm; u0, p0 : the
    start parameter and point C(u0) (D,).  offsets : (max_steps, D); with ``use_offsets`` the
    circle of step i is centred at p_i + offsets[i] (the measured position).  out_p
    (max_steps, D), out_u (max_steps,), out_span (max_steps,) int64 receive p_1, p_2, ... with
    their parameter and knot span.  ``done`` when the last point written is the end C(t[-1]).

    One step: the guess ``u + L / |C'(u)|`` (C' known from the previous step; with an offset
    centre o, L becomes ``L + o.T - |o_perp|^2 / (2 L)``, about where the tangent line meets
    the circle), then Newton on ``g(u) = |C(u) - centre| - L`` inside a bracket [lo, hi] with
    g(lo) < 0 <= g(hi): lo starts at p_i's parameter (progress is monotone); while no hi is
    known a forward move is capped at an arc of about L / 2, so the walk cannot jump past an
    exit of the disc and a re-entry to a later crossing (another branch) — and the first
    guess, at an arc of about L, cannot either, since no point at an arc below L from p_i is
    outside its circle (a chord is never longer than its arc; below L - |o| with an offset
    centre).  An iterate outside the bracket is replaced by bisection.  Stops at
    ``|g| <= 1e-9 L``.  If g < 0 still holds at the end of the curve, the last step lands on
    the end point.
    """
    n_ctrl = ctrl.shape[0]
    dim = ctrl.shape[1]
    last_span = n_ctrl - 1
    u_end = float(t[n_ctrl])
    tol = NEWTON_TOL * chord
    half_inv_chord = 0.5 / chord
    c = np.empty(dim)
    d1 = np.empty(dim)
    d2 = np.empty(dim)
    centre = np.empty(dim)
    p = p0.copy()
    u = u0
    span = span_at(t, 3, u, last_span)
    deboor(t, ctrl, span, u, 1, c, d1, d2)
    speed = 0.0
    for d in range(dim):
        speed += d1[d] * d1[d]
    speed = math.sqrt(speed)
    n = 0
    while n < max_steps:
        for d in range(dim):
            centre[d] = p[d] + offsets[n, d] if use_offsets else p[d]
        lo = u
        hi = -1.0
        cap = 0.5 * chord / speed if speed > 0.0 else u_end - u
        reach = chord
        if use_offsets and speed > 0.0:
            # where the tangent line at p_i meets the circle, o.T + sqrt(L^2 - |o_perp|^2),
            # to first order in |o_perp|^2 / L^2 (no square root on the step's critical path)
            along = 0.0
            off2 = 0.0
            for d in range(dim):
                o = centre[d] - p[d]
                along += o * d1[d]
                off2 += o * o
            along /= speed
            reach = chord + along - (off2 - along * along) * half_inv_chord
            if not reach > 0.0:
                reach = chord
        x = u + reach / speed if speed > 0.0 else u_end
        if x > u_end:
            x = u_end
        at_end = False
        fresh = False  # c, d1 hold C(x), C'(x)
        for _ in range(NEWTON_MAX_ITER):
            span = span_at(t, span, x, last_span)
            deboor(t, ctrl, span, x, 1, c, d1, d2)
            dist2 = 0.0
            dot = 0.0
            for d in range(dim):
                e = c[d] - centre[d]
                dist2 += e * e
                dot += e * d1[d]
            dist = math.sqrt(dist2)
            g = dist - chord
            fresh = True
            if abs(g) <= tol:
                break
            if g < 0.0:
                lo = x
                if x >= u_end:
                    at_end = True
                    break
            else:
                hi = x
            slope = dot / dist if dist > 0.0 else 0.0
            newton = x - g / slope if slope != 0.0 else -1.0
            if hi < 0.0:
                # no crossing seen yet: move forward, at most an arc of about L / 2 at a time
                sp = 0.0
                for d in range(dim):
                    sp += d1[d] * d1[d]
                step_cap = 0.5 * chord / math.sqrt(sp) if sp > 0.0 else cap
                if not newton > lo or newton > lo + step_cap:
                    newton = lo + step_cap
                if newton > u_end:
                    newton = u_end
                x = newton
                fresh = False
            else:
                if not (lo < newton < hi):
                    newton = 0.5 * (lo + hi)
                if newton == x or hi - lo <= 1e-16 * (1.0 + abs(hi)):
                    break
                x = newton
                fresh = False
        if not fresh:  # the iteration bound ran out (never seen in practice): evaluate x
            span = span_at(t, span, x, last_span)
            deboor(t, ctrl, span, x, 1, c, d1, d2)
        if at_end:
            for d in range(dim):
                out_p[n, d] = ctrl[n_ctrl - 1, d]
            out_u[n] = u_end
            out_span[n] = last_span
            return n + 1, True
        u = x
        speed = 0.0
        for d in range(dim):
            p[d] = c[d]
            out_p[n, d] = c[d]
            speed += d1[d] * d1[d]
        speed = math.sqrt(speed)
        out_u[n] = u
        out_span[n] = span
        n += 1
    return n, False


def taylor_walk(
    t: np.ndarray,
    ctrl: np.ndarray,
    chord: float,
    order: int,
    u0: float,
    max_steps: int,
    out_p: np.ndarray,
    out_u: np.ndarray,
    out_span: np.ndarray,
) -> tuple[int, bool]:
    """Taylor-interpolator steps at constant feed, order 1 or 2; returns (n, done).

    With ``sigma = |C'(u)|`` and the step length L = V Ts (V constant):

    * order 1:  ``u_{i+1} = u_i + L / sigma``;
    * order 2:  ``u_{i+1} = u_i + L / sigma - L^2 (C' . C'') / (2 sigma^4)``,

    the second-order term of ``u(t)`` from ``du/dt = V / sigma``:
    ``d2u/dt2 = dV/dt / sigma - V^2 (C' . C'') / sigma^4`` (Farouki & Tsai, "Accurate
    feedrate interpolators for parametric curves", Computer-Aided Design 33, 2001, who
    corrected the quadratic coefficient of earlier interpolators; here dV/dt = 0).  Should the
    second-order increment not be positive (curvature far beyond the step), the first-order
    one is used, so progress stays monotone.  The step that would pass the end lands on it.
    Outputs as :func:`newton_walk`.
    """
    n_ctrl = ctrl.shape[0]
    dim = ctrl.shape[1]
    last_span = n_ctrl - 1
    u_end = float(t[n_ctrl])
    c = np.empty(dim)
    d1 = np.empty(dim)
    d2 = np.empty(dim)
    u = u0
    span = span_at(t, 3, u, last_span)
    deboor(t, ctrl, span, u, order, c, d1, d2)
    chord2 = chord * chord
    n = 0
    while n < max_steps:
        sp2 = 0.0
        for d in range(dim):
            sp2 += d1[d] * d1[d]
        speed = math.sqrt(sp2)
        du = chord / speed
        if order >= 2:
            dot = 0.0
            for d in range(dim):
                dot += d1[d] * d2[d]
            du2 = du - chord2 * dot / (2.0 * sp2 * sp2)
            if du2 > 0.0:
                du = du2
        u = u + du
        if u >= u_end:
            for d in range(dim):
                out_p[n, d] = ctrl[n_ctrl - 1, d]
            out_u[n] = u_end
            out_span[n] = last_span
            return n + 1, True
        span = span_at(t, span, u, last_span)
        deboor(t, ctrl, span, u, order, c, d1, d2)
        for d in range(dim):
            out_p[n, d] = c[d]
        out_u[n] = u
        out_span[n] = span
        n += 1
    return n, False
