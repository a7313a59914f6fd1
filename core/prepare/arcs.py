"""Circular and helical arcs as exact geometry, sampled to a polyline with a known error.

An arc lies in a plane spanned by axes ``(u, v)`` with normal axis ``w`` (indices into xyz);
positive angles turn from u towards v (counter-clockwise seen from +w).  Between its start and
end the radius changes linearly with the angle (a spiral, as LinuxCNC moves an arc whose end
radius differs slightly from its start radius) and the w coordinate changes linearly (helix).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from subtraj.core.errors import GeometryError
from subtraj.core.toolpath import Arcs, FloatArray, IntArray

__all__ = ["ArcMove", "arc_sweep", "sample_arc", "sample_arcs", "sampled_arcs",
           "run_length_mm", "MAX_STEP_RAD"]

#: No sampled piece of an arc turns by more than this (keeps tiny arcs several points long).
MAX_STEP_RAD = math.radians(10.0)


class ArcMove(NamedTuple):
    """One circular or helical move.  start_mm, end_mm, centre_mm : (3,) float64 (the
    centre's coordinate along the normal is any); axes : (u, v, normal) indices of the arc
    plane; clockwise : G2; turns : full turns (the P word, 1 = an ordinary arc)."""

    start_mm: FloatArray
    end_mm: FloatArray
    centre_mm: FloatArray
    axes: tuple[int, int, int]
    clockwise: bool
    turns: int = 1


def arc_sweep(arc: ArcMove) -> float:
    """Signed swept angle (rad, > 0 counter-clockwise) of an arc, full turns included.

    An arc whose end coincides with its start in the plane is a full circle (LinuxCNC's rule);
    ``turns`` > 1 adds ``turns - 1`` full circles.
    """
    start, end, centre = arc.start_mm, arc.end_mm, arc.centre_mm
    u, v, _ = arc.axes
    a0 = math.atan2(start[v] - centre[v], start[u] - centre[u])
    a1 = math.atan2(end[v] - centre[v], end[u] - centre[u])
    two_pi = 2.0 * math.pi
    sweep = (a0 - a1) % two_pi if arc.clockwise else (a1 - a0) % two_pi
    if sweep < 1e-12:
        sweep = two_pi
    sweep += two_pi * (max(arc.turns, 1) - 1)
    return -sweep if arc.clockwise else sweep


def sample_arc(arc: ArcMove, *, max_error_mm: float) -> tuple[FloatArray, float]:
    """Points along an arc and the distance bound of their polyline to it.

    Returns ``(points, error_mm)``: points (K, 3) float64 after the start, the last one
    exactly ``arc.end_mm``; every chord of the polyline
    start, points... stays within ``error_mm <= max_error_mm`` of the arc and the arc within it
    of the chord.  The bound: a chord over an angle step h misses a C2 curve by at most
    ``max|p''| h^2 / 8`` with ``|p''| <= r_max + 2 |dr/dθ|`` (the w motion is linear in θ).
    """
    if not max_error_mm > 0:
        raise GeometryError(f"arc error must be greater than zero, got {max_error_mm}")
    start = np.asarray(arc.start_mm, dtype=np.float64)
    end = np.asarray(arc.end_mm, dtype=np.float64)
    centre = np.asarray(arc.centre_mm, dtype=np.float64)
    plan = _arc_plan(start.tolist(), end.tolist(), centre.tolist(), arc.axes, arc.clockwise,
                     arc.turns, max_error_mm)
    points = sampled_arcs(start[None, :], end[None, :], centre[None, :], [plan], arc.axes)
    return points, plan[-1]


class _ArcPlan(NamedTuple):
    """How one arc is sampled: its start angle, sweep, start and end radius, points, and the
    distance bound of their polyline to it."""

    a0: float
    sweep: float
    r0: float
    r1: float
    samples: int
    error_mm: float


def _arc_plan(start: list[float], end: list[float], centre: list[float],
              axes: tuple[int, int, int], clockwise: bool, turns: int,
              max_error_mm: float) -> _ArcPlan:
    """:func:`sample_arc`'s choice of points for one arc, in Python floats."""
    u, v, _ = axes
    r0 = math.hypot(start[u] - centre[u], start[v] - centre[v])
    r1 = math.hypot(end[u] - centre[u], end[v] - centre[v])
    if not (math.isfinite(r0) and math.isfinite(r1)) or r0 <= 0.0 or r1 <= 0.0:
        raise GeometryError("an arc needs a radius greater than zero")
    sweep = arc_sweep(ArcMove(start, end, centre, axes, clockwise, turns))  # type: ignore[arg-type]
    drdt = abs(r1 - r0) / abs(sweep)
    curvature = max(r0, r1) + 2.0 * drdt
    step = min(MAX_STEP_RAD, math.sqrt(8.0 * max_error_mm / curvature))
    count = max(2, math.ceil(abs(sweep) / step))
    h = abs(sweep) / count
    error = curvature * h * h / 8.0
    a0 = math.atan2(start[v] - centre[v], start[u] - centre[u])
    return _ArcPlan(a0, sweep, r0, r1, count, error)


def sampled_arcs(start: FloatArray, end: FloatArray, centre: FloatArray,
                 plans: list[_ArcPlan], axes: tuple[int, int, int]) -> FloatArray:
    """The points of arcs ``start`` .. ``end`` (A, 3) about ``centre`` (A, 3), each sampled
    as its plan says, back to back (each arc's last point exactly its end): the operations
    of :func:`sample_arc` on all of them at once."""
    u, v, w = axes
    counts = np.array([plan.samples for plan in plans], dtype=np.int64)
    total = int(counts.sum())
    first = np.cumsum(counts) - counts
    of = np.repeat(np.arange(len(plans)), counts)
    frac = (np.arange(total) - first[of] + 1).astype(np.float64) / counts[of]
    a0 = np.array([plan.a0 for plan in plans])[of]
    sweep = np.array([plan.sweep for plan in plans])[of]
    r0 = np.array([plan.r0 for plan in plans])[of]
    rise = np.array([plan.r1 - plan.r0 for plan in plans])[of]
    angle = a0 + sweep * frac
    radius = r0 + rise * frac
    points = np.empty((total, 3))
    points[:, u] = centre[of, u] + radius * np.cos(angle)
    points[:, v] = centre[of, v] + radius * np.sin(angle)
    points[:, w] = start[of, w] + (end[of, w] - start[of, w]) * frac
    points[first + counts - 1] = end
    return points


def sample_arcs(points_mm: FloatArray, arcs: Arcs, moves: IntArray, lines: IntArray, *,
                max_error_mm: float) -> tuple[FloatArray, IntArray, float]:
    """:func:`sample_arc` of every arc move ``moves`` (from ``points_mm[i]`` to
    ``points_mm[i + 1]``) of a run: (their points back to back, how many each has, the
    largest error).  A bad arc raises GeometryError at its line (``lines[i + 1]``)."""
    if not max_error_mm > 0:
        raise GeometryError(f"arc error must be greater than zero, got {max_error_mm}")
    start, end, centre = points_mm[moves], points_mm[moves + 1], arcs.centre_mm[moves]
    plans = []
    turns = arcs.turns[moves].tolist()
    clockwise = (arcs.direction[moves] < 0).tolist()
    for k, (a, b, c) in enumerate(zip(start.tolist(), end.tolist(), centre.tolist(),
                                      strict=True)):
        try:
            plans.append(_arc_plan(a, b, c, arcs.plane, clockwise[k], int(turns[k]),
                                   max_error_mm))
        except GeometryError as exc:
            raise exc.located(line=int(lines[moves[k] + 1]), col=1) from None
    counts = np.array([plan.samples for plan in plans], dtype=np.int64)
    error = max(plan.error_mm for plan in plans)
    return sampled_arcs(start, end, centre, plans, arcs.plane), counts, error


def run_length_mm(points_mm: FloatArray, arcs: Arcs | None) -> float:
    """Length (mm) of a run's moves: chords for lines; for arcs and helices the mean radius
    times the sweep, combined with the rise along the normal.

    points_mm : (N, 3) float64, move i from point i to point i + 1; arcs : as in
    :class:`~subtraj.core.toolpath.Arcs`, or None."""
    steps = np.diff(points_mm, axis=0)
    chords = np.sqrt((steps * steps).sum(axis=1))
    if arcs is None or not arcs.direction.any():
        return float(chords.sum())
    u, v, w = arcs.plane
    total = float(chords[arcs.direction == 0].sum())
    for i in np.flatnonzero(arcs.direction).tolist():
        start, end, centre = points_mm[i], points_mm[i + 1], arcs.centre_mm[i]
        sweep = abs(arc_sweep(ArcMove(start, end, centre, arcs.plane,
                                      bool(arcs.direction[i] < 0), int(arcs.turns[i]))))
        radius = 0.5 * (math.hypot(start[u] - centre[u], start[v] - centre[v])
                        + math.hypot(end[u] - centre[u], end[v] - centre[v]))
        total += math.hypot(radius * sweep, end[w] - start[w])
    return total
