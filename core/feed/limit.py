"""The chord-error feed limit of Eq. (1), corrected, with an acceleration look-ahead.

Eq. (1) as corrected in the design notes: a chord of length ``c = f Ts`` on a circle of radius
R strays ``delta = R - sqrt(R^2 - c^2/4)`` from it, so ``delta <= delta_max`` is

    f <= (2 / Ts) sqrt(R^2 - (R - delta_max)^2)

with R the radius of curvature of the **tool-centre path** (``rho - r`` on the concave side of
the contour, ``rho + r`` on the convex side, ``rho`` when the points already are the tool-centre
path).  A curve whose curvature is at most 1/R along a chord stays inside the lens of the two
circles of radius R through the chord's ends (Schur's comparison theorem), so its distance from
the chord is at most that circle's sagitta.  The limiter therefore uses, at each vertex, the
*smallest* radius within one chord (and a half) of it, not the local one.

The feed profile is then made continuous: a forward and a backward pass cap every change so
``|v_b^2 - v_a^2| <= 2 a_max |s_b - s_a|`` (the look-ahead of a CNC), which only lowers feeds
and so keeps every chord within ``delta_max``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from subtraj.core.curves import SubdividedCurve, build_curve
from subtraj.core.curves.polyline import with_ramp_vertices
from subtraj.core.errors import UsageError
from subtraj.core.feed.curvature import orientation, vertex_curvature, window_max
from subtraj.core.job import CurveOptions, FeedLimit, ToolSide
from subtraj.core.toolpath import FloatArray, IntArray

__all__ = [
    "FeedProfile",
    "block_chords",
    "limit_feed",
    "limited_curve",
    "chord_limit_mm",
    "accel_passes",
]

#: Half-width of the curvature window, in chords (plus the adjacent segments).
WINDOW_CHORDS = 1.5
#: Share of delta_max given to curvature (the rest covers curvature-estimate rounding).
DELTA_SAFETY = 0.98
#: How often the curve may be rebuilt so that its segments stay shorter than the smallest chord.
MAX_REBUILDS = 3
#: The level rule is not pushed past about this many polyline vertices.
MAX_LEVEL_VERTICES = 2_000_000


@dataclass(frozen=True)
class FeedProfile:
    """The commanded feed along a run's polyline, one value per vertex.

    feed_mm_min, chord_mm : (P,) commanded feed and chord ``f Ts``.
    radius_mm : (P,) smallest tool-centre radius of curvature within the window (inf: straight).
    limited : (P,) bool, the feed is below the programmed one.
    gouge_vertices : (G,) int64 vertices where the tool radius exceeds the contour's radius on
        the concave side (the tool cannot follow the contour: it would gouge).
    programmed_mm_min : the programmed feed (after the machine's maximum).
    delta_mm : the chord-error budget Eq. (1) was given (delta_max less the polyline bound).
    """

    feed_mm_min: FloatArray
    chord_mm: FloatArray
    radius_mm: FloatArray
    limited: np.ndarray
    gouge_vertices: IntArray
    programmed_mm_min: float
    delta_mm: float


def chord_limit_mm(radius_mm: FloatArray, delta_mm: float) -> FloatArray:
    """Longest chord whose sagitta on a circle of ``radius_mm`` is ``delta_mm``: Eq. (1) * Ts.

    ``2 sqrt(R^2 - (R - delta)^2)``; where ``R <= delta`` any chord up to the diameter is
    within delta, so the limit is 2R.  (P,) -> (P,), inf for R = inf.
    """
    r = np.asarray(radius_mm, dtype=np.float64)
    with np.errstate(invalid="ignore"):
        half = np.where(r > delta_mm, np.sqrt(delta_mm * (2.0 * r - delta_mm)), r)
    return 2.0 * half


def accel_passes(
    speed_mm_s: FloatArray, arc_mm: FloatArray, accel_mm_s2: float, closed: bool
) -> FloatArray:
    """Forward and backward look-ahead: the largest profile <= ``speed_mm_s`` with
    ``|v_b^2 - v_a^2| <= 2 a |s_b - s_a|`` between any two vertices.  (P,) -> (P,).

    Each pass is a running minimum: ``v_j^2 <= min_{k<=j} (v_k^2 - 2 a s_k) + 2 a s_j``.
    Closed runs wrap (the pass runs over a lap before and after).
    """
    v2 = np.asarray(speed_mm_s, dtype=np.float64) ** 2
    s = np.asarray(arc_mm, dtype=np.float64)
    two_a = 2.0 * accel_mm_s2
    if closed and len(s) > 1:
        total = float(s[-1])
        core_v, core_s = v2[:-1], s[:-1]
        ext_v = np.concatenate([core_v, core_v, core_v, v2[-1:]])
        ext_s = np.concatenate([core_s - total, core_s, core_s + total, s[-1:] + total])
        fwd = np.minimum.accumulate(ext_v - two_a * ext_s) + two_a * ext_s
        ext_v = np.minimum(ext_v, fwd)
        bwd = np.minimum.accumulate((ext_v + two_a * ext_s)[::-1])[::-1] - two_a * ext_s
        ext_v = np.minimum(ext_v, bwd)
        n = len(core_v)
        # the middle lap has seen a whole lap on both sides: the nearest copy of every vertex
        mid = ext_v[n : 2 * n]
        out = np.concatenate([mid, mid[:1]])
    else:
        fwd = np.minimum.accumulate(v2 - two_a * s) + two_a * s
        v2 = np.minimum(v2, fwd)
        bwd = np.minimum.accumulate((v2 + two_a * s)[::-1])[::-1] - two_a * s
        out = np.minimum(v2, bwd)
    return np.sqrt(np.maximum(out, 0.0))


def _tool_radius_of_curvature(
    curve: SubdividedCurve, tool_radius_mm: float, tool_side: ToolSide
) -> tuple[FloatArray, IntArray]:
    """(P,) radius of curvature of the tool-centre path, and the gouging vertices."""
    x = curve.vertices_mm
    if tool_side == "centre" or tool_radius_mm == 0.0:
        kappa = vertex_curvature(x, curve.closed)
        with np.errstate(divide="ignore"):
            return 1.0 / kappa, np.zeros(0, dtype=np.int64)
    if x.shape[1] != 2:
        raise UsageError("--tool-side inside/outside needs a planar (2-D) run")
    kappa = vertex_curvature(x, curve.closed, signed=True)
    # side of the tool: +1 left of travel, -1 right; inside = the closed contour's interior
    # (the left of a counter-clockwise contour); open runs: inside = left (G41)
    left = orientation(x) if curve.closed else 1.0
    side = left if tool_side == "inside" else -left
    concave = side * kappa > 0.0
    with np.errstate(divide="ignore"):
        rho = 1.0 / np.abs(kappa)
    radius = np.where(concave, rho - tool_radius_mm, rho + tool_radius_mm)
    gouge = np.flatnonzero(concave & (radius <= 0.0)).astype(np.int64)
    # where the tool cannot follow the contour the program is wrong (reported); the feed there
    # is limited by the contour's own radius
    radius = np.where(radius <= 0.0, rho, radius)
    return radius, gouge


def _chords_within(
    curve: SubdividedCurve, radius: FloatArray, chord_mm: float | FloatArray, delta_mm: float,
) -> tuple[FloatArray, FloatArray]:
    """(P,) chords no longer than ``chord_mm`` whose sagitta on the sharpest bend from one
    and a half chords before the vertex before to one and a half after the vertex after is at
    most ``delta_mm``, and (P,) that sharpest radius.  (The walk interpolates the chord
    between vertices, so a step from anywhere on the two segments of a vertex uses at most
    that vertex's chord or its neighbour's.)

    Pass 1: the local radius bounds each chord; pass 2: the sharpest bend in that window of
    those chords (the chords only get shorter, so the window stays valid).
    """
    arc = curve.arc_mm
    seg = np.diff(arc)
    if curve.closed and len(seg):
        before = np.concatenate([seg[-1:], seg])
        after = np.concatenate([seg, seg[:1]])
    else:
        before = np.concatenate([[0.0], seg])
        after = np.concatenate([seg, [0.0]])
    with np.errstate(divide="ignore"):
        bend = 1.0 / radius
    chord = np.minimum(chord_mm, chord_limit_mm(radius, delta_mm))
    reach = WINDOW_CHORDS * chord
    sharpest = window_max(bend, arc, reach + before, curve.closed, after_mm=reach + after)
    with np.errstate(divide="ignore"):
        window_radius = 1.0 / sharpest
    return np.minimum(chord, chord_limit_mm(window_radius, delta_mm)), window_radius


def block_chords(
    curve: SubdividedCurve,
    chord_mm: FloatArray,
    feed_mm_min: FloatArray,
    *,
    delta_mm: float,
    accel_mm_s2: float | None,
    block_rate: int | None,
) -> FloatArray:
    """(P,) G-code block lengths: as long as a block may be and stray at most ``delta_mm``
    from the curve (``chord_mm``, f T, at the most), but never so short that, at the
    speed the machine can take the bend (``sqrt(a R)``, or the feed), more than half of
    ``block_rate`` blocks a second are needed, nor shorter than ``chord_mm`` (f T) needs.
    The feed stays the programmed one: a planner slows down for the bend by itself, the block
    only has to follow it."""
    radius = 1.0 / np.maximum(vertex_curvature(curve.vertices_mm, curve.closed), 1e-300)
    chord, window_radius = _chords_within(curve, radius, chord_mm, delta_mm * DELTA_SAFETY)
    if block_rate and accel_mm_s2:
        speed = np.minimum(feed_mm_min / 60.0, np.sqrt(accel_mm_s2 * window_radius))
        chord = np.maximum(chord, np.minimum(chord_mm, 2.0 * speed / block_rate))
    return chord


def limit_feed(
    curve: SubdividedCurve,
    feed_mm_min: float,
    *,
    period_s: float,
    budget_mm: float,
    limit: FeedLimit,
) -> FeedProfile:
    """The feed profile of a run on ``curve``: Eq. (1), never above ``feed_mm_min``, and
    accelerations within the limit's ``max_accel_mm_s2`` (None: no limit), for its tool
    radius and side.

    budget_mm : the budget for the curvature sagitta (the limit's delta_max less the
    polyline's distance from the curve, see :func:`limited_curve`).
    """
    if not budget_mm > 0.0:
        raise UsageError(f"chord error must be greater than zero, got {budget_mm} mm")
    radius, gouge = _tool_radius_of_curvature(curve, limit.tool_radius_mm, limit.tool_side)
    programmed_chord = feed_mm_min / 60.0 * period_s
    chord, window_radius = _chords_within(curve, radius, programmed_chord,
                                          budget_mm * DELTA_SAFETY)
    speed = chord / period_s  # mm/s
    if limit.max_accel_mm_s2 is not None:
        speed = accel_passes(speed, curve.arc_mm, limit.max_accel_mm_s2, curve.closed)
    floor = programmed_chord * 1e-6
    chord = np.maximum(speed * period_s, floor)
    feed = chord / period_s * 60.0
    limited = feed < feed_mm_min * (1.0 - 1e-9)
    for array in (feed, chord, window_radius, limited, gouge):
        array.setflags(write=False)
    return FeedProfile(
        feed_mm_min=feed,
        chord_mm=chord,
        radius_mm=window_radius,
        limited=limited,
        gouge_vertices=gouge,
        programmed_mm_min=feed_mm_min,
        delta_mm=budget_mm,
    )


def limited_curve(
    points_mm: FloatArray,
    closed: bool,
    feed_mm_min: float,
    *,
    period_s: float,
    tolerance_mm: float,
    options: CurveOptions,
    limit: FeedLimit,
) -> tuple[SubdividedCurve, FeedProfile]:
    """Build a run's curve (``options``, as :func:`~subtraj.core.curves.build_curve`) and its
    feed profile (``limit``, whose ``chord_error_mm`` must be set) together.

    The polyline must lie well inside delta_max of the curve (its tolerance is at most
    delta_max / 8), and the profile gets what is left of the budget.  The paper's level rule
    wants every segment shorter than the *smallest* chord, so the curve is rebuilt while the
    profile's smallest chord is shorter than the longest segment (a forced level is kept).
    The profile needs only the polyline, so any scheme works.
    """
    chord_error = limit.chord_error_mm
    assert chord_error is not None, "the feed limit needs a chord error"
    tol = min(tolerance_mm, chord_error / 8.0)
    min_chord = feed_mm_min / 60.0 * period_s
    for _ in range(MAX_REBUILDS + 1):
        curve = build_curve(points_mm, closed, options, min_chord_mm=min_chord,
                            tolerance_mm=tol)
        curve = with_ramp_vertices(curve, feed_mm_min / 60.0 * period_s)
        budget = chord_error - curve.choice.bound_mm
        if budget <= 0.0:  # only with a forced, too coarse level
            raise UsageError(
                f"level {curve.level} leaves the polyline {curve.choice.bound_mm:.6f} mm from "
                f"the curve, more than the chord error {chord_error:.6f} mm; "
                "choose a higher --level or none"
            )
        profile = limit_feed(curve, feed_mm_min, period_s=period_s, budget_mm=budget,
                             limit=limit)
        # never more than about MAX_LEVEL_VERTICES vertices for the level rule: near a cusp of
        # the tool-centre path the chord goes to zero, and the exact walk does not need it
        smallest = max(float(profile.chord_mm.min()), curve.length_mm / MAX_LEVEL_VERTICES)
        if (not options.paper_rule or options.level is not None
                or curve.choice.max_segment_mm < smallest or smallest >= min_chord):
            break
        min_chord = smallest
    return curve, profile
