"""The fixed-chord walk of section 3.2, as one loop that numba can compile unchanged.

This module is plain Python and imports nothing heavy; :mod:`subtraj.core.walk.jit` compiles
:func:`walk` with numba for long runs.  Both give the same points (the tests check it).

The walk: from the current point p (on segment j0, at arc length sig) take the chord L at p,
skip to the first vertex whose arc length from p is >= L (no point before it can be L away,
since a chord is never longer than its arc; with a measured centre c, >= L - |c - p|), scan
forward for the first vertex farther than L from the circle's centre, and put the next point
on the segment that crosses the circle.
A disc is convex, so that crossing is the first exit of the curve from the disc: the walk
follows the curve and can never jump to another branch or step backwards.
"""

from __future__ import annotations

import math

import numpy as np


def walk(
    x: np.ndarray,
    s: np.ndarray,
    chord_v: np.ndarray,
    exact: bool,
    j0: int,
    sig0: float,
    p0: np.ndarray,
    offsets: np.ndarray,
    use_offsets: bool,
    max_steps: int,
    out_p: np.ndarray,
    out_seg: np.ndarray,
    out_sig: np.ndarray,
) -> tuple[int, bool]:
    """Walk up to ``max_steps`` fixed-chord steps along a polyline.

    x : (P, D) float64 vertices; s : (P,) float64 arc length at each vertex (s[0] = 0).
    chord_v : (P,) float64 chord L wanted at each vertex, > 0; between vertices it is
        interpolated linearly by arc length.
    exact : True = the exact circle-segment intersection; False = Eq. (5)-(6) as printed.
    j0, sig0, p0 : the start point p0 (D,) on segment j0 at arc length sig0.
    offsets : (max_steps, D) float64; with ``use_offsets`` the circle of step i is centred at
        p_i + offsets[i] (the measured spindle position, section 3.2 compensation).
    out_p : (max_steps, D), out_seg : (max_steps,) int64, out_sig : (max_steps,) float64
        receive the points p_1, p_2, ... with their segment and arc length.
    Returns (n, done): n points written; done when the last one is the end vertex.
    """
    last = x.shape[0] - 1
    dim = x.shape[1]
    j = j0
    sig = sig0
    p = p0.copy()
    c = p0.copy()
    n = 0
    while n < max_steps:
        # chord at p, interpolated along its segment
        seg_len = s[j + 1] - s[j]
        u = (sig - s[j]) / seg_len if seg_len > 0.0 else 0.0
        chord = chord_v[j] + (chord_v[j + 1] - chord_v[j]) * u
        off2 = 0.0
        for d in range(dim):
            c[d] = p[d] + offsets[n, d] if use_offsets else p[d]
            off2 += (c[d] - p[d]) * (c[d] - p[d])
        chord2 = chord * chord
        # first vertex with arc length >= chord - |c - p| from p: by the triangle inequality
        # none before it can be farther than chord from the centre c
        k = j + 1
        target = sig + chord - math.sqrt(off2)
        while k < last and s[k] < target:
            k += 1
        # first vertex from there that is farther than chord from the centre
        while k <= last:
            dist2 = 0.0
            for d in range(dim):
                e = x[k, d] - c[d]
                dist2 += e * e
            if dist2 > chord2:
                break
            k += 1
        if k > last:
            for d in range(dim):
                out_p[n, d] = x[last, d]
            out_seg[n] = last - 1
            out_sig[n] = s[last]
            return n + 1, True
        # segment a -> b that crosses the circle; a is p itself when p lies on it
        a_is_p = k - 1 <= j
        bb = 0.0
        cc = 0.0
        seg2 = 0.0
        for d in range(dim):
            a_d = p[d] if a_is_p else x[k - 1, d]
            e = x[k, d] - a_d
            w = a_d - c[d]
            seg2 += e * e
            bb += w * e
            cc += w * w
        if exact:
            # |a + t e - c|^2 = L^2: t^2 seg2 + 2 t bb + (cc - L^2) = 0, larger root, stable form
            cc -= chord2
            disc = bb * bb - seg2 * cc
            if disc < 0.0:
                disc = 0.0
            root = math.sqrt(disc)
            if bb >= 0.0:
                t = -cc / (bb + root) if bb + root > 0.0 else 1.0
            else:
                t = (root - bb) / seg2
        else:
            # Eq. (6): alpha = (L - |p_i - x_{j-1}|) / |x_j - x_{j-1}|
            t = (chord - math.sqrt(cc)) / math.sqrt(seg2)
        if t < 0.0:
            t = 0.0
        elif t > 1.0:
            t = 1.0
        for d in range(dim):
            a_d = p[d] if a_is_p else x[k - 1, d]
            p[d] = a_d + t * (x[k, d] - a_d)
            out_p[n, d] = p[d]
        # arc length is linear along a segment (no square root on the step's critical path)
        sig = sig + t * (s[k] - sig) if a_is_p else s[k - 1] + t * (s[k] - s[k - 1])
        j = k - 1
        out_seg[n] = j
        out_sig[n] = sig
        n += 1
    return n, False


def empty_offsets(dim: int) -> np.ndarray:
    """A (1, D) dummy for ``offsets`` when ``use_offsets`` is False."""
    return np.zeros((1, dim))
