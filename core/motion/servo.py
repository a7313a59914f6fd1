"""The servo stream: one row per servo period along a polyline, within per-axis limits as a
consumer sees them.

:func:`servo_stream` plans the speed (:func:`~subtraj.core.motion.profile.time_parameterise`)
within the limits less what rounding to the written decimals can add
(:func:`~subtraj.core.motion.limits.rounding_allowance`), less what the polyline's kinks can
add, and less a small share; walks the rows (one chord per period,
:mod:`subtraj.core.walk.servo_kernel`); and counts every row's finite differences.  Where a
row still exceeds the limits less the rounding allowance (a polyline coarser than the steps,
say), the speed cap around it is lowered and the piece planned again, so the written, rounded
rows are within the limits whatever the rounding: the rows returned are checked.  Stops
(sharp corners) split the path into pieces streamed from rest to rest.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from subtraj.core import jit
from subtraj.core.errors import GeometryError, UsageError
from subtraj.core.motion.check import LimitRatios, limit_ratios, row_ratios
from subtraj.core.motion.limits import AxisLimits, decimals_for, rounding_allowance
from subtraj.core.motion.path import PathGrid, path_grid
from subtraj.core.motion.profile import SpeedProfile, time_parameterise
from subtraj.core.toolpath import FloatArray, IntArray, frozen
from subtraj.core.units import plain
from subtraj.core.walk.servo_kernel import stream_walk, time_in_cell

__all__ = ["ServoStream", "servo_stream", "entry_speed_mm_s", "walk_profile", "ACCEL_SHARE",
           "VELOCITY_SHARE", "MAX_REPAIRS"]

#: The share of the acceleration limit (less the rounding allowance) the planner uses: the
#: rest covers the difference between its smooth model and the rows on the polyline.
ACCEL_SHARE = 0.99
#: The share of the velocity limit (less the rounding allowance) the planner uses: a step at
#: the limit must not come out a rounding error above it.
VELOCITY_SHARE = 1.0 - 1e-6
#: How often the caps around offending rows may be lowered before the stream is refused.
MAX_REPAIRS = 12
#: Rows per chunk of the walk.
CHUNK_ROWS = 1 << 16


@dataclass(frozen=True)
class ServoStream:
    """A servo stream along a polyline.

    points_mm : (N + 1, D) float64 one row per period (row 0 at ``phase_s`` into the path;
    unrounded: written with ``decimals`` digits, any rounding keeps the limits).
    arc_mm : (N + 1,) arc length of each row on the polyline; segment : (N + 1,) int64 its
    segment.  feed_mm_min : (N,) each step's chord / Ts.  period_s, decimals : Ts and the
    digits the limits were planned for.  profiles : the speed profiles walked, one per piece
    between stops.  ratios : the
    worst ratio of each axis's finite differences, of the rows rounded to ``decimals``, to
    its limits.  repairs : how often the caps were lowered around offending rows.
    leftover_s : the time from the last row to the path's end (0 when the stream lands on
    the end at rest): the next piece's first row comes ``period_s - leftover_s`` into it.
    """

    points_mm: FloatArray
    arc_mm: FloatArray
    segment: IntArray
    feed_mm_min: FloatArray
    period_s: float
    decimals: int
    profiles: tuple[SpeedProfile, ...]
    ratios: LimitRatios
    repairs: int
    leftover_s: float

    @property
    def steps(self) -> int:
        return len(self.points_mm) - 1

    @property
    def duration_s(self) -> float:
        """The time from the first row to the last."""
        return self.steps * self.period_s

    def rounded(self) -> FloatArray:
        """(N + 1, D) the rows as written with ``decimals`` digits."""
        return np.round(self.points_mm, self.decimals)


def walk_profile(vertices_mm: FloatArray, arc_mm: FloatArray, profile: SpeedProfile, *,
                 period_s: float, land: bool = True, phase_s: float = 0.0,
                 exact: bool = True) -> tuple[FloatArray, FloatArray, IntArray, float]:
    """The rows of one speed profile along its polyline: (points (N + 1, D), arc (N + 1,),
    segment (N + 1,), leftover_s).  Row 0 is where the profile is ``phase_s`` after its
    start; land : the last row is the end vertex (the profile ends at rest); exact : the
    exact chord step, else the paper's Eq. (5)-(6)."""
    x = np.ascontiguousarray(vertices_mm, dtype=np.float64)
    s = np.ascontiguousarray(arc_mm, dtype=np.float64)
    grid = profile.grid
    g_arc, g_speed = grid.arc_mm, profile.speed_mm_s
    g_time, g_accel = profile.time_s, profile.accel_mm_s2
    if phase_s > 0.0:
        cell = max(0, min(int(np.searchsorted(g_time, phase_s, side="right")) - 1,
                          len(g_arc) - 2))
        tau = phase_s - g_time[cell]
        sig = min(g_arc[cell] + tau * (g_speed[cell] + 0.5 * g_accel[cell] * tau),
                  g_arc[cell + 1])
    else:
        sig = 0.0
    seg = max(0, min(int(np.searchsorted(s, sig, side="right")) - 1, len(s) - 2))
    u = (sig - s[seg]) / (s[seg + 1] - s[seg])
    start = x[seg] + u * (x[seg + 1] - x[seg])
    estimate = int(profile.duration_s / period_s) + 2 if np.isfinite(profile.duration_s) \
        else CHUNK_ROWS
    kernel = jit.kernel_for(stream_walk, estimate)
    rows, arcs, segs = [start[None, :]], [np.array([sig])], [np.array([seg], dtype=np.int64)]
    chunk = max(16, min(CHUNK_ROWS, estimate))
    out_p = np.empty((chunk, x.shape[1]))
    out_seg = np.empty(chunk, dtype=np.int64)
    out_sig = np.empty(chunk)
    p, j = start, seg
    state = 0
    while state == 0:
        n, state = kernel(x, s, g_arc, g_speed, g_time, g_accel, float(period_s), land, exact,
                          int(j), float(sig), np.ascontiguousarray(p), chunk, out_p, out_seg,
                          out_sig)
        if n:
            rows.append(out_p[:n].copy())
            arcs.append(out_sig[:n].copy())
            segs.append(out_seg[:n].copy())
            p, j, sig = out_p[n - 1].copy(), int(out_seg[n - 1]), float(out_sig[n - 1])
        elif state == 0:  # pragma: no cover - a chunk always moves
            raise GeometryError("the stream's walk made no progress")
    leftover = 0.0
    if state == 2:
        cell = max(0, min(int(np.searchsorted(g_arc, sig, side="right")) - 1, len(g_arc) - 2))
        now = g_time[cell] + time_in_cell(sig - g_arc[cell], g_speed[cell], g_accel[cell])
        leftover = float(profile.duration_s - now)
    return (np.vstack(rows), np.concatenate(arcs), np.concatenate(segs), leftover)


def _lower_caps(grid: PathGrid, profile: SpeedProfile, arc: FloatArray, rows: IntArray,
                factors: FloatArray, reach: int) -> PathGrid:
    """``grid`` with the cap of every grid point within ``reach`` rows of each offending row
    lowered to its ``factor`` times the speed planned there."""
    last = len(arc) - 1
    lo = np.searchsorted(grid.arc_mm, arc[np.clip(rows - reach, 0, last)], side="left") - 1
    hi = np.searchsorted(grid.arc_mm, arc[np.clip(rows + reach, 0, last)], side="right") + 1
    lo, hi = np.maximum(lo, 0), np.minimum(hi, len(grid.arc_mm))
    width = hi - lo
    point = np.repeat(lo - np.cumsum(width) + width, width) + np.arange(int(width.sum()))
    scale = np.ones(len(grid.arc_mm))
    np.minimum.at(scale, point, np.repeat(factors, width))
    cap = np.minimum(grid.cap_mm_s, np.where(scale < 1.0, scale * profile.speed_mm_s, np.inf))
    return replace(grid, cap_mm_s=frozen(cap))


def _stream_piece(x: FloatArray, s: FloatArray, cap: FloatArray, target: AxisLimits,
                  plan: AxisLimits, *, period_s: float, closed: bool, spacing_mm: float,
                  start_mm_s: float, end_mm_s: float, phase_s: float, exact: bool = True
                  ) -> tuple[FloatArray, FloatArray, IntArray, float, SpeedProfile, int]:
    """The rows of one piece between stops, checked against ``target`` (the limits less the
    rounding allowance) and repaired: (points, arc, segment, leftover, profile, repairs)."""
    grid = path_grid(x, s, cap, spacing_mm=spacing_mm, closed=closed)
    land = end_mm_s == 0.0
    at_rest = (start_mm_s == 0.0 and phase_s == 0.0, land)
    offset = 1 if at_rest[0] else 0
    repairs = 0
    while True:
        profile = time_parameterise(grid, plan, start_mm_s=start_mm_s, end_mm_s=end_mm_s,
                                    period_s=period_s)
        points, arc, segment, leftover = walk_profile(x, s, profile, period_s=period_s,
                                                      land=land, phase_s=phase_s, exact=exact)
        velocity, accel = row_ratios(points, period_s, target, start_at_rest=at_rest[0],
                                     end_at_rest=at_rest[1])
        bad_v = np.flatnonzero(velocity > 1.0)
        bad_a = np.flatnonzero(accel > 1.0)
        if len(bad_v) == 0 and len(bad_a) == 0:
            return points, arc, segment, leftover, profile, repairs
        if repairs == MAX_REPAIRS:
            worst = max(float(velocity.max()), float(accel.max()))
            raise GeometryError(f"no servo stream within the limits was found: after "
                                f"{repairs} repairs a row is still at {worst:.4f} of a limit")
        rows = np.concatenate([bad_v - offset, bad_a - offset])
        # linear in the ratio: a kink's share of the acceleration is linear in the speed
        factors = np.concatenate([0.995 / velocity[bad_v], 0.98 / accel[bad_a]])
        grid = _lower_caps(grid, profile, arc, rows, factors, 2 + repairs)
        repairs += 1


def _planned_limits(limits: AxisLimits, period_s: float, decimals: int | None,
                    accel_share: float) -> tuple[int, AxisLimits, AxisLimits]:
    """(digits, target, plan): the decimals written, the limits less what rounding to them
    can add (every row is checked against those), and the limits the planner aims at."""
    digits = decimals_for(limits, period_s) if decimals is None else int(decimals)
    allow_v, allow_a, _ = rounding_allowance(digits, period_s)
    if allow_v >= limits.velocity_mm_s.min() or allow_a >= limits.accel_mm_s2.min():
        raise UsageError(f"{digits} decimals are too few at a period of {period_s} s: "
                         f"rounding alone can add {plain(allow_a, 6)} mm/s^2 to an axis's "
                         f"acceleration (at least {decimals_for(limits, period_s)} decimals)")
    target = limits.reduced(allow_v, allow_a)
    plan = AxisLimits(velocity_mm_s=frozen(target.velocity_mm_s * VELOCITY_SHARE),
                      accel_mm_s2=frozen(target.accel_mm_s2 * accel_share))
    return digits, target, plan


def entry_speed_mm_s(vertices_mm: FloatArray, arc_mm: FloatArray, limits: AxisLimits, *,
                     period_s: float, feed_cap_mm_s: float | FloatArray,
                     decimals: int | None = None, accel_share: float = ACCEL_SHARE) -> float:
    """The fastest speed (mm/s) at which a stream may enter this polyline and still come to
    rest at its end within the limits: what a piece before it may end at (the look-ahead of
    a run streamed piece by piece).  Arguments as for :func:`servo_stream`."""
    _, _, plan = _planned_limits(limits, period_s, decimals, accel_share)
    s = np.ascontiguousarray(arc_mm, dtype=np.float64)
    cap = np.broadcast_to(np.asarray(feed_cap_mm_s, dtype=np.float64), s.shape)
    top = float(min(cap.max(), plan.velocity_mm_s.max()))
    grid = path_grid(vertices_mm, s, cap, spacing_mm=top * period_s)
    profile = time_parameterise(grid, plan, start_mm_s=float(cap[0]), end_mm_s=0.0,
                                period_s=period_s)
    return float(profile.speed_mm_s[0])


def servo_stream(vertices_mm: FloatArray, arc_mm: FloatArray, limits: AxisLimits, *,
                 period_s: float, feed_cap_mm_s: float | FloatArray, closed: bool = False,
                 stops: IntArray | None = None, decimals: int | None = None,
                 start_mm_s: float = 0.0, end_mm_s: float = 0.0, phase_s: float = 0.0,
                 accel_share: float = ACCEL_SHARE, spacing_mm: float | None = None,
                 exact: bool = True) -> ServoStream:
    """The servo stream of a polyline within ``limits``, from ``start_mm_s`` to ``end_mm_s``
    (default: from rest to rest).

    vertices_mm : (P, D) float64, arc_mm : (P,) the polyline and its cumulative length (a
    closed one repeats vertex 0 at the end and says ``closed``).  feed_cap_mm_s : the speed
    cap, one value or (P,) per vertex (the programmed F and Eq. (1)'s chord-error limit,
    mm/s).  stops : (K,) int64 interior vertices to come to rest at (sharp corners): each is
    a row, reached exactly, and the pieces between them are streamed from rest to rest.
    decimals : the digits the rows are written with (default :func:`decimals_for`).
    phase_s : the time of row 0 after the path's start (a piece joined on to a moving one).
    accel_share : the share of the acceleration limit the planner aims at.  spacing_mm :
    the longest grid cell (default: one step at the top speed).  exact : each row one exact
    chord from the last (circle-segment intersection), else the paper's Eq. (5)-(6).

    Raises UsageError where rounding to ``decimals`` alone could break a limit, and
    GeometryError where no stream within the limits is found.
    """
    if not period_s > 0.0:
        raise UsageError(f"the servo period must be greater than zero, got {period_s} s")
    if limits.jerk_mm_s3 is not None:
        raise UsageError("the servo stream plans velocity and acceleration; a jerk limit is "
                         "not supported (limit_ratios reports it)")
    if not 0.0 < accel_share <= 1.0:
        raise UsageError(f"the acceleration share must be in (0, 1], got {accel_share}")
    digits, target, plan = _planned_limits(limits, period_s, decimals, accel_share)
    x = np.ascontiguousarray(vertices_mm, dtype=np.float64)
    s = np.ascontiguousarray(arc_mm, dtype=np.float64)
    cap = np.broadcast_to(np.asarray(feed_cap_mm_s, dtype=np.float64), s.shape)
    top = float(min(cap.max(), plan.velocity_mm_s.max()))
    spacing = top * period_s if spacing_mm is None else float(spacing_mm)
    inner = np.unique(np.asarray([] if stops is None else stops, dtype=np.int64))
    if len(inner) and (inner.min() < 1 or inner.max() > len(s) - 2):
        raise GeometryError(f"a stop must be an interior vertex (1 to {len(s) - 2}), got "
                            f"{int(inner.min() if inner.min() < 1 else inner.max())}")
    cuts = [0, *inner.tolist(), len(s) - 1]
    parts: list[tuple[FloatArray, FloatArray, IntArray]] = []
    profiles, repairs, leftover = [], 0, 0.0
    for n, (a, b) in enumerate(zip(cuts[:-1], cuts[1:], strict=True)):
        first, last = n == 0, b == cuts[-1]
        points, arc, segment, leftover, profile, fixed = _stream_piece(
            x[a:b + 1], s[a:b + 1] - s[a], cap[a:b + 1], target, plan, period_s=period_s,
            closed=closed and len(cuts) == 2, spacing_mm=spacing,
            start_mm_s=start_mm_s if first else 0.0, end_mm_s=end_mm_s if last else 0.0,
            phase_s=phase_s if first else 0.0, exact=exact)
        skip = 0 if first else 1  # a piece starts on the stop the one before ended on
        parts.append((points[skip:], arc[skip:] + s[a], segment[skip:] + a))
        profiles.append(profile)
        repairs += fixed
    points = np.vstack([p for p, _, _ in parts])
    arc = np.concatenate([q for _, q, _ in parts])
    segment = np.concatenate([g for _, _, g in parts])
    at_rest = (start_mm_s == 0.0 and phase_s == 0.0, end_mm_s == 0.0)
    if len(parts) > 1:  # the joins: half a step of rest on either side (never more)
        velocity, accel = row_ratios(points, period_s, target, start_at_rest=at_rest[0],
                                     end_at_rest=at_rest[1])
        if max(float(velocity.max()), float(accel.max())) > 1.0:
            raise GeometryError("the pieces between the stops do not join within the limits")
    steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
    ratios = limit_ratios(np.round(points, digits), period_s, limits,
                          start_at_rest=at_rest[0], end_at_rest=at_rest[1])
    for array in (points, arc, segment, steps):
        array.setflags(write=False)
    return ServoStream(points_mm=points, arc_mm=arc, segment=segment,
                       feed_mm_min=frozen(steps / period_s * 60.0), period_s=float(period_s),
                       decimals=digits, profiles=tuple(profiles), ratios=ratios,
                       repairs=repairs, leftover_s=leftover)
