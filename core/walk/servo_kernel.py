"""The servo stream's walk: one row per period along a polyline, each step one chord, as a
loop that numba compiles unchanged (:mod:`subtraj.core.jit`).

The chord of each step is what the speed profile covers in one period from where the row
is: the time at the row's arc length is read off the profile, one period is added, and the
arc length the profile reaches then, less the row's, is the chord.  The step itself is the
fixed-chord walk of section 3.2 (:func:`subtraj.core.walk.kernel.walk`, exact circle and
segment intersection), so at a constant speed every chord is exactly ``F * Ts``.  A chord
is never longer than the arc it spans, so the rows keep up with the profile's clock: the
time is read from each row anew, and nothing drifts.
"""

from __future__ import annotations

import math

import numpy as np

from .kernel import walk


def time_in_cell(distance: float, speed: float, accel: float) -> float:
    """The time to cover ``distance`` from ``speed`` at constant ``accel`` (stable roots)."""
    if distance <= 0.0:
        return 0.0
    if accel == 0.0:
        return distance / speed
    disc = speed * speed + 2.0 * accel * distance
    root = math.sqrt(disc) if disc > 0.0 else 0.0
    both = speed + root
    return 2.0 * distance / both if both > 0.0 else 0.0


def stream_walk(x: np.ndarray, s: np.ndarray, grid_arc: np.ndarray, grid_speed: np.ndarray,
                grid_time: np.ndarray, grid_accel: np.ndarray, period: float, land: bool,
                j0: int, sig0: float, p0: np.ndarray, max_steps: int, out_p: np.ndarray,
                out_seg: np.ndarray, out_sig: np.ndarray) -> tuple[int, int]:
    """Walk up to ``max_steps`` rows along a polyline under a speed profile.

    x : (P, D) float64 vertices, s : (P,) their arc lengths.  grid_arc, grid_speed,
    grid_time : (G,) the profile's grid (arc lengths on the same polyline), speed and time;
    grid_accel : (G - 1,) s'' per cell.  period : Ts.  land : the profile ends at rest, so
    the step that would pass its end lands on the polyline's last vertex instead.
    j0, sig0, p0 : the current row (D,) on segment j0 at arc length sig0.
    out_p (max_steps, D), out_seg, out_sig (max_steps,) receive the next rows.
    Returns (n, state): n rows written; state 0 = max_steps reached, 1 = landed on the end
    vertex, 2 = the profile ends (moving) within the next period: no row there.
    """
    last = x.shape[0] - 1
    dim = x.shape[1]
    cells = grid_arc.shape[0] - 1
    end_time = grid_time[cells]
    chord_v = np.ones(x.shape[0])  # per step, the chord at both ends of the row's segment
    offsets = np.zeros((1, dim))
    one_p = np.empty((1, dim))
    one_seg = np.empty(1, dtype=np.int64)
    one_sig = np.empty(1)
    p = p0.copy()
    j = j0
    sig = sig0
    m = 0
    n = 0
    while n < max_steps:
        while m < cells - 1 and grid_arc[m + 1] <= sig:
            m += 1
        then = grid_time[m] + time_in_cell(sig - grid_arc[m], grid_speed[m], grid_accel[m])
        then += period
        if then >= end_time:
            if not land:
                return n, 2
            for d in range(dim):
                out_p[n, d] = x[last, d]
            out_seg[n] = last - 1
            out_sig[n] = s[last]
            return n + 1, 1
        k = m
        while k < cells - 1 and grid_time[k + 1] <= then:
            k += 1
        tau = then - grid_time[k]
        target = grid_arc[k] + tau * (grid_speed[k] + 0.5 * grid_accel[k] * tau)
        if target > grid_arc[k + 1]:
            target = grid_arc[k + 1]
        chord = target - sig
        if not chord > 0.0:  # a clock that cannot move on (rounding at a stop)
            chord = 1e-12 * (1.0 + abs(sig))
        chord_v[j] = chord
        chord_v[j + 1] = chord
        _, done = walk(x, s, chord_v, True, j, sig, p, offsets, False, 1, one_p, one_seg,
                       one_sig)
        for d in range(dim):
            p[d] = one_p[0, d]
            out_p[n, d] = p[d]
        j = one_seg[0] if one_seg[0] < last - 1 else last - 1
        sig = one_sig[0]
        out_seg[n] = j
        out_sig[n] = sig
        n += 1
        if done:
            return n, 1
    return n, 0
