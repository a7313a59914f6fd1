"""Sharp corners: stop at them, or round them inside the band.

A corner where the direction turns by phi can be replaced by a circular arc tangent to both
of its segments.  The arc's farthest point from the two segments is its middle, at
``R (1 - cos(phi / 2))``, so within a band ``delta`` the largest radius is
``R = delta / (1 - cos(phi / 2))`` (less where a segment is too short for the arc's tangent
points, ``R tan(phi / 2)`` from the corner, to fit in half of it).  The machine can then
take the corner at up to ``sqrt(A R)`` instead of stopping; :func:`fillet_corners` builds
the rounded polyline so that the two can be planned and compared.
"""

from __future__ import annotations

import math

import numpy as np

from subtraj.core.errors import GeometryError
from subtraj.core.geometry import cumulative_length
from subtraj.core.toolpath import FloatArray, IntArray

__all__ = ["fillet_corners", "fillet_radius_mm"]


def fillet_radius_mm(turn_rad: float, band_mm: float) -> float:
    """The radius of the arc that rounds a corner turning by ``turn_rad`` and strays
    ``band_mm`` from its two segments (inf for a straight join)."""
    sag = 1.0 - math.cos(0.5 * turn_rad)
    return band_mm / sag if sag > 0.0 else math.inf


def fillet_corners(vertices_mm: FloatArray, corners: IntArray, band_mm: float, *,
                   sagitta_mm: float) -> tuple[FloatArray, FloatArray]:
    """The polyline (P, D) with each corner vertex (K,) replaced by an arc tangent to its
    two segments, within ``band_mm`` of them, sampled so that its chords stray at most
    ``sagitta_mm`` from it (a servo stream wants
    :func:`~subtraj.core.motion.profile.polyline_tolerance_mm`).

    Returns (vertices (Q, D), arc lengths (Q,)).  The arc's tangent points lie at most half
    way along each segment (the radius is lowered to fit)."""
    x = np.asarray(vertices_mm, dtype=np.float64)
    if not (band_mm > 0.0 and sagitta_mm > 0.0):
        raise GeometryError(f"the band and the sagitta must be greater than zero, got "
                            f"{band_mm} and {sagitta_mm} mm")
    keep = np.ones(len(x), dtype=bool)
    pieces: dict[int, FloatArray] = {}
    for k in np.asarray(corners, dtype=np.int64):
        if not 0 < k < len(x) - 1:
            raise GeometryError(f"a corner must be an interior vertex, got {k}")
        before, after = x[k] - x[k - 1], x[k + 1] - x[k]
        len0, len1 = float(np.linalg.norm(before)), float(np.linalg.norm(after))
        d0, d1 = before / len0, after / len1
        turn = math.acos(max(-1.0, min(1.0, float(d0 @ d1))))
        if turn < 1e-9 or turn > math.pi - 1e-6:
            continue  # straight, or a reversal (no arc can round it)
        reach = 0.5 * min(len0, len1)
        radius = min(fillet_radius_mm(turn, band_mm), reach / math.tan(0.5 * turn))
        tangent = radius * math.tan(0.5 * turn)
        start, end = x[k] - tangent * d0, x[k] + tangent * d1
        # the centre lies on the bisector of the inner side, R / cos(turn / 2) from the corner
        inner = d1 - d0
        inner /= np.linalg.norm(inner)
        centre = x[k] + inner * (radius / math.cos(0.5 * turn))
        step = 2.0 * math.acos(max(0.0, 1.0 - sagitta_mm / radius))
        count = max(2, math.ceil(turn / step))
        u0, u1 = start - centre, end - centre
        # slerp between the two radius vectors (they are ``turn`` apart)
        t = np.linspace(0.0, 1.0, count + 1)[:, None]
        sin = math.sin(turn)
        arc = centre + (np.sin((1.0 - t) * turn) * u0 + np.sin(t * turn) * u1) / sin
        pieces[int(k)] = arc
        keep[k] = False
    parts = []
    for k in range(len(x)):
        if keep[k]:
            parts.append(x[k:k + 1])
        else:
            parts.append(pieces[k])
    out = np.ascontiguousarray(np.vstack(parts))
    step = np.linalg.norm(np.diff(out, axis=0), axis=1)
    out = np.ascontiguousarray(out[np.concatenate([[True], step > 1e-12])])
    return out, cumulative_length(out)
