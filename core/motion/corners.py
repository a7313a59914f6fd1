"""Sharp corners: stop at them, or round them inside the band.

A corner where the direction turns by phi can be replaced by a circular arc tangent to both
of its segments.  Within a band ``delta`` measured both ways (every point of the arc within
``delta`` of the segments, and every point of the segments within ``delta`` of the arc), the
corner itself decides: it lies ``R (1 / cos(phi / 2) - 1)`` from the arc's middle, so the
largest radius is ``R = delta cos(phi / 2) / (1 - cos(phi / 2))`` (the arc's middle is then
``delta cos(phi / 2)`` from the segments).  The radius is lowered where a segment is too short
for the arc's tangent points, ``R tan(phi / 2)`` from the corner.  The machine can then take
the corner at up to ``sqrt(A R)`` instead of stopping; where a feed holds it to a speed ``v``
below that, the arc of ``R = v^2 / A`` takes it at ``v`` on a shorter way.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from subtraj.core.errors import GeometryError
from subtraj.core.geometry import cumulative_length, point_segment_distance
from subtraj.core.toolpath import FloatArray, IntArray

__all__ = ["fillet_corners", "fillet_radius_mm", "corner_arc", "round_corner", "RoundedCorner",
           "MAX_TURN_RAD"]

#: Corners that turn by more than this (nearly a reversal) are not rounded: no arc through
#: them is faster than a stop.
MAX_TURN_RAD = math.radians(170.0)


def fillet_radius_mm(turn_rad: float, band_mm: float) -> float:
    """The radius of the arc that rounds a corner turning by ``turn_rad`` within ``band_mm``
    both ways (the corner ``band_mm`` from the arc; inf for a straight join)."""
    half = math.cos(0.5 * turn_rad)
    sag = 1.0 - half
    return band_mm * half / sag if sag > 0.0 else math.inf


def corner_arc(before_mm: FloatArray, corner_mm: FloatArray, after_mm: FloatArray,
               band_mm: float, *, sagitta_mm: float) -> FloatArray | None:
    """The arc that rounds the corner ``corner_mm`` (D,) between the segments from
    ``before_mm`` and to ``after_mm`` (D,), within ``band_mm`` both ways, its tangent points
    at most at ``before_mm`` and ``after_mm`` (the radius is lowered to fit), sampled so that
    its chords stray at most ``sagitta_mm`` from it.

    Returns its vertices (Q, D), from the tangent point on the first segment to the one on
    the second; None where the corner is straight or nearly a reversal
    (:data:`MAX_TURN_RAD`)."""
    x0, c, x1 = (np.asarray(p, dtype=np.float64) for p in (before_mm, corner_mm, after_mm))
    if not (band_mm > 0.0 and sagitta_mm > 0.0):
        raise GeometryError(f"the band and the sagitta must be greater than zero, got "
                            f"{band_mm} and {sagitta_mm} mm")
    before, after = c - x0, x1 - c
    len0, len1 = float(np.linalg.norm(before)), float(np.linalg.norm(after))
    if not (len0 > 0.0 and len1 > 0.0):
        return None
    d0, d1 = before / len0, after / len1
    turn = math.acos(max(-1.0, min(1.0, float(d0 @ d1))))
    if turn < 1e-9 or turn > MAX_TURN_RAD:
        return None
    radius = min(fillet_radius_mm(turn, band_mm), min(len0, len1) / math.tan(0.5 * turn))
    tangent = radius * math.tan(0.5 * turn)
    start, end = c - tangent * d0, c + tangent * d1
    # the centre lies on the bisector of the inner side, R / cos(turn / 2) from the corner
    inner = d1 - d0
    inner /= np.linalg.norm(inner)
    centre = c + inner * (radius / math.cos(0.5 * turn))
    step = 2.0 * math.acos(max(0.0, 1.0 - sagitta_mm / radius))
    count = max(2, math.ceil(turn / step))
    u0, u1 = start - centre, end - centre
    # slerp between the two radius vectors (they are ``turn`` apart)
    t = np.linspace(0.0, 1.0, count + 1)[:, None]
    arc = centre + (np.sin((1.0 - t) * turn) * u0 + np.sin(t * turn) * u1) / math.sin(turn)
    arc[0], arc[-1] = start, end
    return np.ascontiguousarray(arc)


def fillet_corners(vertices_mm: FloatArray, corners: IntArray, band_mm: float, *,
                   sagitta_mm: float) -> tuple[FloatArray, FloatArray]:
    """The polyline (P, D) with each corner vertex (K,) replaced by its :func:`corner_arc`,
    the tangent points at most half way along each segment.

    Returns (vertices (Q, D), arc lengths (Q,))."""
    x = np.asarray(vertices_mm, dtype=np.float64)
    parts = []
    done = 0
    for k in np.asarray(corners, dtype=np.int64):
        if not 0 < k < len(x) - 1:
            raise GeometryError(f"a corner must be an interior vertex, got {k}")
        arc = corner_arc(0.5 * (x[k - 1] + x[k]), x[k], 0.5 * (x[k] + x[k + 1]), band_mm,
                         sagitta_mm=sagitta_mm)
        if arc is None:
            continue
        parts.extend([x[done:k], arc])
        done = k + 1
    parts.append(x[done:])
    out = np.vstack(parts)
    step = np.linalg.norm(np.diff(out, axis=0), axis=1)
    out = np.ascontiguousarray(out[np.concatenate([[True], step > 1e-12])])
    return out, cumulative_length(out)


@dataclass(frozen=True)
class RoundedCorner:
    """Two polylines that met at a corner, joined by its arc.

    tail_mm : (P', D) the first polyline up to the arc, then the arc and a little of the
    second polyline (it ends inside a segment of it); head_mm : (Q', D) the second polyline
    from there; cut_mm : how far the arc's tangent points are from the corner, along each
    polyline; head_cut_mm : the arc length cut from the second polyline's start; bound_mm :
    the arc's proven distance from the reference, both ways; radius_mm : the arc's."""

    tail_mm: FloatArray
    head_mm: FloatArray
    cut_mm: float
    head_cut_mm: float
    bound_mm: float
    radius_mm: float


#: The share of a polyline's length an arc's tangent point may reach into.
REACH_SHARE = 0.45
#: Bands tried, the first this share of the band and each half the one before, before a
#: corner is left a stop.
FIRST_SHARE = 0.95
TRIES = 4
#: The reference is sampled this share of the band apart to prove it near the rounded path.
BACK_SPACING = 0.02


def round_corner(tail_mm: FloatArray, head_mm: FloatArray, reference_mm: FloatArray,
                 band_mm: float, *, sagitta_mm: float, clear_mm: float = 0.0,
                 max_radius_mm: float = math.inf, corner_at: int | None = None
                 ) -> RoundedCorner | None:
    """Round the corner where ``tail_mm`` (P, D) ends and ``head_mm`` (Q, D) starts (the same
    point) with a :func:`corner_arc` proven within ``band_mm`` of ``reference_mm`` (K, D, the
    path the polylines follow around the corner, through it) both ways: every vertex of the
    arc near the reference, and every point of the reference the arc replaces near the
    joined polylines, each with a margin of half the sampling step (distance is 1-Lipschitz).
    The band is halved until that holds (:data:`TRIES` times); None where the corner is
    straight, nearly a reversal, or cannot be proven.  The two polylines returned meet at
    least ``clear_mm`` past the arc's end, never on a vertex of the head (so that a stream
    of each one sees every turn: its ends have none).  ``max_radius_mm`` caps the arc's
    radius: a corner held slower (by a feed) needs no wider arc than ``v^2 / A``, and a
    wider one is only longer at that speed.  ``corner_at``: the corner's vertex in
    ``reference`` (None: the vertex nearest it)."""
    tail = np.asarray(tail_mm, dtype=np.float64)
    head = np.asarray(head_mm, dtype=np.float64)
    reference = np.asarray(reference_mm, dtype=np.float64)
    if len(tail) < 2 or len(head) < 2 or len(reference) < 2 or not band_mm > 0.0:
        return None
    corner = tail[-1]
    s_tail, s_head = cumulative_length(tail), cumulative_length(head)
    reach = REACH_SHARE * min(float(s_tail[-1]), float(s_head[-1]))
    if not reach > 0.0:
        return None
    at = int(np.linalg.norm(reference - corner, axis=1).argmin()) if corner_at is None \
        else corner_at
    delta = band_mm
    for _ in range(TRIES):
        delta *= FIRST_SHARE if delta == band_mm else 0.5
        guess = min(reach, 4.0 * delta)
        turn = _turn(corner - _at(tail, s_tail, s_tail[-1] - guess),
                     _at(head, s_head, guess) - corner)
        if turn is None or turn > MAX_TURN_RAD:
            return None
        cut = min(reach, min(fillet_radius_mm(turn, delta), max_radius_mm)
                  * math.tan(0.5 * turn))
        start, end = _at(tail, s_tail, s_tail[-1] - cut), _at(head, s_head, cut)
        arc = corner_arc(start, corner, end, delta, sagitta_mm=sagitta_mm)
        if arc is None:
            return None
        rounded = np.vstack([start[None, :], arc, end[None, :]])
        rounded = rounded[np.concatenate([[True], np.linalg.norm(np.diff(rounded, axis=0),
                                                                 axis=1) > 1e-12])]
        if len(rounded) < 2:  # a cut too short to be told from the corner: it stays a stop
            return None
        kept_tail = tail[s_tail < s_tail[-1] - cut]
        kept_head = head[s_head > cut]
        bound = _both_ways(rounded, kept_tail, kept_head, reference, corner, cut, delta,
                           at)
        if bound <= band_mm:
            # where they meet, the stream sees no turn (an open end has none): past the
            # arc's end (a kink where the head curves) by ``clear_mm``, inside a segment
            meet = _meeting(s_head, cut, clear_mm)
            join = _at(head, s_head, meet)
            after = head[s_head > meet]
            between = head[(s_head > cut) & (s_head < meet)]
            # a vertex on each straight way into and out of the arc, a cut from it: a
            # stream takes a vertex's curvature from its neighbours, and a long segment's
            # from its ends, so the arc's must not reach along a long segment
            lead = s_tail[-1] - 2.0 * cut
            approach = ([_at(tail, s_tail, lead)[None, :]]
                        if len(kept_tail) and lead > s_tail[len(kept_tail) - 1] else [])
            leave = [] if len(between) else [_at(head, s_head, 0.5 * (cut + meet))[None, :]]
            return RoundedCorner(np.ascontiguousarray(np.vstack([kept_tail, *approach, rounded,
                                                                 between, *leave, join])),
                                 np.ascontiguousarray(np.vstack([join[None, :], after])),
                                 cut, meet, bound, _radius(arc))
    return None


def _radius(arc: FloatArray) -> float:
    """The radius of a sampled circular arc (Q, D), from its ends and its middle vertex."""
    a, b, c = arc[0], arc[len(arc) // 2], arc[-1]
    ab, bc, ca = (float(np.linalg.norm(v)) for v in (b - a, c - b, a - c))
    u, w = b - a, c - a
    area2 = math.sqrt(max(float(u @ u) * float(w @ w) - float(u @ w) ** 2, 0.0))
    return ab * bc * ca / (2.0 * area2) if area2 > 0.0 else math.inf


def _meeting(s_head: FloatArray, cut: float, clear: float) -> float:
    """The arc length of the head where the rounded polylines meet: ``clear`` past ``cut``
    (at most half of what is left), moved half way on to the next vertex where it is on the
    arc's end or on a vertex."""
    meet = cut + min(max(clear, 0.0), 0.5 * (float(s_head[-1]) - cut))
    following = float(s_head[int(np.searchsorted(s_head, meet, side="right"))])
    if meet == cut or bool(np.any(s_head == meet)):
        meet = 0.5 * (meet + following)
    return meet


def _turn(before: FloatArray, after: FloatArray) -> float | None:
    """The angle (rad) between two directions; None where one of them has no length."""
    len0, len1 = float(np.linalg.norm(before)), float(np.linalg.norm(after))
    if not (len0 > 0.0 and len1 > 0.0):
        return None
    return math.acos(max(-1.0, min(1.0, float(before @ after) / (len0 * len1))))


def _at(x: FloatArray, s: FloatArray, where: float) -> FloatArray:
    """The point of polyline ``x`` (arc lengths ``s``) at arc length ``where``."""
    seg = min(max(int(np.searchsorted(s, where, side="right")) - 1, 0), len(x) - 2)
    span = s[seg + 1] - s[seg]
    u = 0.0 if span <= 0.0 else min(max((where - s[seg]) / span, 0.0), 1.0)
    return np.asarray(x[seg] + u * (x[seg + 1] - x[seg]))


def _around(reference: FloatArray, corner: FloatArray, corner_at: int, near: float
            ) -> list[tuple[FloatArray, FloatArray]]:
    """The segments of ``reference`` (K, D) on its way through its vertex ``corner_at``
    while they stay within ``near`` of ``corner``, back and on from there (not a part of
    the way that only comes near again: a ring closing on its start)."""
    found = []
    for step in (-1, 1):
        seg = corner_at - 1 if step < 0 else corner_at
        while 0 <= seg < len(reference) - 1:
            a, b = reference[seg], reference[seg + 1]
            if float(point_segment_distance(corner, a, b)[0]) > near:
                break
            found.append((a, b))
            seg += step
    return found


def _both_ways(rounded: FloatArray, kept_tail: FloatArray, kept_head: FloatArray,
               reference: FloatArray, corner: FloatArray, cut: float, delta: float,
               corner_at: int) -> float:
    """The largest distance of the rounded polyline from the reference, and of the
    reference near the corner (within the cut and twice the band of it, on its way through
    its vertex ``corner_at``) from the joined path.

    Away: a point's distance from one segment is convex along a chord, so a chord is within
    the least over the reference's segments of its two ends' larger distance.  Back: the
    reference sampled at :data:`BACK_SPACING` of the band, plus half that (distance is
    1-Lipschitz)."""
    dist, _ = point_segment_distance(rounded[:, None, :], reference[None, :-1, :],
                                     reference[None, 1:, :])
    away = float(np.maximum(dist[:-1], dist[1:]).min(axis=1).max())
    near = cut + 2.0 * delta
    joined = np.vstack([_near_end(kept_tail[::-1], corner, 2.0 * near)[::-1], rounded,
                        _near_end(kept_head, corner, 2.0 * near)])
    spacing = max(BACK_SPACING * delta, 1e-8)
    samples = []
    for a, b in _around(reference, corner, corner_at, near):
        length = float(np.linalg.norm(b - a))
        if length == 0.0:
            continue
        u = np.linspace(0.0, 1.0, max(2, math.ceil(length / spacing) + 1))[:, None]
        line = a + u * (b - a)
        samples.append(line[np.linalg.norm(line - corner, axis=1) <= near])
    points = np.vstack(samples) if samples else np.zeros((0, reference.shape[1]))
    if not len(points):
        return math.inf
    back = 0.0
    for lo in range(0, len(points), 512):  # bounded memory: (512, M) distances at a time
        part = points[lo:lo + 512]
        back = max(back, float(point_segment_distance(part[:, None, :], joined[None, :-1, :],
                                                      joined[None, 1:, :])[0]
                               .min(axis=1).max()))
    return max(away, back + 0.5 * spacing)


def _near_end(x: FloatArray, corner: FloatArray, radius: float) -> FloatArray:
    """The start of polyline ``x`` (M, D) up to and including its first vertex farther than
    ``radius`` from ``corner``."""
    far = np.flatnonzero(np.linalg.norm(x - corner, axis=1) > radius)
    return x[: int(far[0]) + 1] if len(far) else x
