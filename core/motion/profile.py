"""The time parameterisation of a path under per-axis limits: the speed at every grid point,
and the time it is reached.

:func:`time_parameterise` runs the passes of :mod:`.topp_kernel` (compiled, or the plain
Python they are written in, by the rule of :mod:`subtraj.core.jit`) under the speed cap of
the grid (programmed feed, chord error, stops), each axis's velocity limit along the
segments' directions, and each axis's acceleration limit with its centripetal part.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from subtraj.core import jit
from subtraj.core.errors import GeometryError
from subtraj.core.motion.limits import AxisLimits
from subtraj.core.motion.path import PathGrid
from subtraj.core.motion.topp_kernel import topp_passes
from subtraj.core.toolpath import FloatArray, frozen

__all__ = ["SpeedProfile", "time_parameterise", "speed_caps", "kink_allowance",
           "kink_speed_mm_s", "polyline_tolerance_mm", "KINK_CAP", "KINK_SHARE"]

#: The kink allowance takes at most this share of an axis's acceleration limit: where a kink
#: would take more, the speed there is capped so that it does not (:func:`kink_speed_mm_s`).
KINK_CAP = 0.9
#: The share of the acceleration limit a polyline of :func:`polyline_tolerance_mm` costs.
KINK_SHARE = 0.01


@dataclass(frozen=True)
class SpeedProfile:
    """The speed along a path's grid: constant s'' in each cell.

    grid : the :class:`~subtraj.core.motion.path.PathGrid` planned on.  speed_mm_s : (G,)
    float64 s' at each grid point.  time_s : (G,) when each point is reached (time_s[0] = 0).
    accel_mm_s2 : (G - 1,) s'' in each cell.  lowered_start : the start speed asked for was
    more than the path allows at its first point (it was lowered).
    """

    grid: PathGrid
    speed_mm_s: FloatArray
    time_s: FloatArray
    accel_mm_s2: FloatArray
    lowered_start: bool

    @property
    def duration_s(self) -> float:
        return float(self.time_s[-1])


def speed_caps(grid: PathGrid, limits: AxisLimits,
               period_s: float | None = None) -> FloatArray:
    """(G,) the speed cap at each grid point: the grid's own, and each axis's velocity limit
    along the directions it moves in there.

    period_s : the rows' period.  A row's step is one chord, and on a curve of curvature k the
    arc it spans is longer than the chord by ``(L k)^2 / 24``: the rows move on by that much
    more than the profile in one period, so an axis's cap is lowered by that factor."""
    with np.errstate(divide="ignore", over="ignore"):
        axis = (limits.velocity_mm_s[None, :] / grid.direction).min(axis=1)
    if period_s is not None:
        bend = np.linalg.norm(grid.second, axis=1) * period_s
        with np.errstate(invalid="ignore", over="ignore"):
            axis = np.where(np.isfinite(axis), axis / (1.0 + (axis * bend) ** 2 / 24.0), axis)
    return np.minimum(grid.cap_mm_s, axis)


def kink_allowance(grid: PathGrid, limits: AxisLimits, period_s: float,
                   speed_mm_s: FloatArray) -> FloatArray:
    """(G, D) what the polyline's kinks can add to each axis's acceleration, as finite
    differences of rows one period apart see it, at speeds up to ``speed_mm_s`` (G,), mm/s^2.

    Rows on a polyline see its curvature only at the vertices: the second difference of three
    rows a chord L = v Ts apart sums the direction jumps of the vertices between them,
    weighted by a triangle of half-width L.  Where a curve of curvature k is sampled every h
    (jumps ``k h``) that sum differs from the smooth ``k L^2`` by at most
    ``k L^2 (h / L)^2 / 4`` while L >= h (exact when L is a multiple of h, 12.5 % off at
    L = 4 h / 3), and by at most ``k h L`` below: so by ``jump * min(h / (4 Ts^2), v / Ts)``
    per axis, h the longer segment at the vertex.  At most KINK_CAP of each limit (the
    speeds of :func:`kink_speed_mm_s` keep it below that).
    """
    reach = np.minimum(grid.segment_mm / (4.0 * period_s**2), speed_mm_s / period_s)
    return np.minimum(grid.kink * reach[:, None], KINK_CAP * limits.accel_mm_s2[None, :])


def kink_speed_mm_s(grid: PathGrid, limits: AxisLimits, period_s: float) -> FloatArray:
    """(G,) the speed at which a kink takes at most KINK_CAP of an axis's acceleration limit
    (``jump * v / Ts <= KINK_CAP * A``) where its allowance at any speed would take more (a
    coarse polyline, a corner that is not a stop); inf elsewhere."""
    budget = KINK_CAP * limits.accel_mm_s2[None, :]
    coarse = grid.kink * (grid.segment_mm / (4.0 * period_s**2))[:, None] > budget
    with np.errstate(divide="ignore"):
        speed = np.where(coarse, budget * period_s / grid.kink, np.inf)
    return speed.min(axis=1)


def polyline_tolerance_mm(limits: AxisLimits, period_s: float, *,
                          share: float = KINK_SHARE) -> float:
    """How close to its curve a polyline must be for its kinks to cost at most ``share`` of
    the acceleration limit of every axis (:func:`kink_allowance`).

    A polyline of segments h on a curve of curvature k strays ``delta = k h^2 / 8`` from it,
    and its kinks can add ``k h^2 / (4 Ts^2) = 2 delta / Ts^2`` to the rows' accelerations: so
    ``delta <= share * A * Ts^2 / 2`` (5 nm at 1000 mm/s^2, 1 ms and 1 %).  Pass it as the
    tolerance of the curve a servo stream walks."""
    return share * float(limits.accel_mm_s2.min()) * period_s**2 / 2.0


def time_parameterise(grid: PathGrid, limits: AxisLimits, *, start_mm_s: float = 0.0,
                      end_mm_s: float = 0.0, period_s: float | None = None) -> SpeedProfile:
    """The fastest speed profile along ``grid`` within ``limits`` (velocity and acceleration;
    a jerk limit is not planned for), from ``start_mm_s`` to ``end_mm_s`` (0: from rest, to
    rest).  period_s : the rows' period: the acceleration limits are lowered by what the
    polyline's kinks can add to the rows' finite differences (:func:`kink_allowance`, at
    the speeds of a first pass without it: the second pass is slower, so the allowance it
    got is enough); None plans for the smooth path.

    An end speed above what the path allows there is lowered to it; so is a start speed
    (``lowered_start`` says so): a piece joined on where the previous one left off must
    check it.
    """
    if grid.tangent.shape[1] != limits.axes:
        raise GeometryError(f"the path has {grid.tangent.shape[1]} axes, the limits "
                            f"{limits.axes}")
    for name, value in (("start", start_mm_s), ("end", end_mm_s)):
        if not (np.isfinite(value) and value >= 0.0):
            raise GeometryError(f"the {name} speed must be finite and >= 0, got {value} mm/s")
    cap = speed_caps(grid, limits, period_s)
    if period_s is not None:
        cap = np.minimum(cap, kink_speed_mm_s(grid, limits, period_s))
    u = np.empty(len(grid.arc_mm))
    passes = jit.kernel_for(topp_passes, len(u))
    accel = np.broadcast_to(limits.accel_mm_s2, grid.tangent.shape)

    def plan(accel_mm_s2: FloatArray) -> int:
        return int(passes(grid.arc_mm, grid.tangent, grid.second, cap * cap,
                          np.ascontiguousarray(accel_mm_s2), float(start_mm_s) ** 2,
                          float(end_mm_s) ** 2, u))

    status = plan(accel)
    if period_s is not None:
        status = plan(accel - kink_allowance(grid, limits, period_s, np.sqrt(u)))
    speed = np.sqrt(u)
    ds = np.diff(grid.arc_mm)
    both = speed[:-1] + speed[1:]
    if (both <= 0.0).any():  # two zero speeds side by side: the path cannot be passed
        cell = int(np.flatnonzero(both <= 0.0)[0])
        raise GeometryError(f"the path cannot move between arc lengths "
                            f"{grid.arc_mm[cell]:.6f} and {grid.arc_mm[cell + 1]:.6f} mm "
                            "within the limits")
    time = np.concatenate([[0.0], np.cumsum(2.0 * ds / both)])
    return SpeedProfile(grid=grid, speed_mm_s=frozen(speed), time_s=frozen(time),
                        accel_mm_s2=frozen(np.diff(u) / (2.0 * ds)), lowered_start=status == 1)
