"""A machine's per-axis limits, and what rounding the written rows costs of them.

A consumer of a servo table (a drive, ``halstreamer`` into ``limit3``) sees each axis's
velocity and acceleration as finite differences of the rows it reads: ``dp / Ts`` and
``d2p / Ts^2``.  Written with ``d`` decimals, each coordinate is off by at most half a unit
of the last place, ``e = 0.5 * 10**-d`` mm, so rounding can add up to ``2 e / Ts`` to a
velocity and ``4 e / Ts^2`` to an acceleration (and ``8 e / Ts^3`` to a jerk): the stream is
planned within the limits less that allowance, so that no rounding can break them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from subtraj.core.errors import UsageError
from subtraj.core.toolpath import FloatArray, frozen

__all__ = ["AxisLimits", "axis_limits", "rounding_allowance", "decimals_for",
           "ROUNDING_SHARE", "AXIS_NAMES"]

#: Axis names for messages.
AXIS_NAMES = ("X", "Y", "Z")
#: The share of each limit that rounding may take at most (:func:`decimals_for`).
ROUNDING_SHARE = 0.005


@dataclass(frozen=True)
class AxisLimits:
    """Per-axis limits of a machine; build it with :func:`axis_limits` (checked).

    velocity_mm_s, accel_mm_s2 : (D,) float64, > 0.  jerk_mm_s3 : (D,) float64 or None (no
    jerk limit).  Read-only arrays.
    """

    velocity_mm_s: FloatArray
    accel_mm_s2: FloatArray
    jerk_mm_s3: FloatArray | None = None

    @property
    def axes(self) -> int:
        return len(self.velocity_mm_s)

    def reduced(self, velocity_mm_s: float, accel_mm_s2: float) -> AxisLimits:
        """These limits less an allowance on every axis (the jerk limit dropped), unchecked:
        the planner's limits once rounding has had its share."""
        return AxisLimits(velocity_mm_s=frozen(self.velocity_mm_s - velocity_mm_s),
                          accel_mm_s2=frozen(self.accel_mm_s2 - accel_mm_s2))


def _per_axis(value: float | FloatArray, axes: int, what: str, unit: str) -> FloatArray:
    array = np.asarray(value, dtype=np.float64)
    if array.ndim == 0:
        array = np.full(axes, float(array))
    if array.shape != (axes,):
        raise UsageError(f"the {what} needs one value or one per axis ({axes}), "
                         f"got {array.shape[0] if array.ndim == 1 else array.shape}")
    bad = np.flatnonzero(~(np.isfinite(array) & (array > 0.0)))
    if len(bad):
        axis = int(bad[0])
        raise UsageError(f"the {what} of axis {AXIS_NAMES[axis] if axis < 3 else axis} must "
                         f"be finite and greater than zero, got {array[axis]} {unit}")
    return frozen(np.ascontiguousarray(array))


def axis_limits(velocity_mm_s: float | FloatArray, accel_mm_s2: float | FloatArray,
                jerk_mm_s3: float | FloatArray | None = None, *, axes: int) -> AxisLimits:
    """The checked :class:`AxisLimits` of ``axes`` axes: each limit is one value for every
    axis or ``(axes,)``, finite and > 0 (a :class:`UsageError` names the broken rule)."""
    if axes < 1:
        raise UsageError(f"limits need at least one axis, got {axes}")
    jerk = None if jerk_mm_s3 is None else _per_axis(jerk_mm_s3, axes, "maximum jerk",
                                                     "mm/s^3")
    return AxisLimits(velocity_mm_s=_per_axis(velocity_mm_s, axes, "maximum velocity", "mm/s"),
                      accel_mm_s2=_per_axis(accel_mm_s2, axes, "maximum acceleration",
                                            "mm/s^2"),
                      jerk_mm_s3=jerk)


def rounding_allowance(decimals: int, period_s: float) -> tuple[float, float, float]:
    """The most that rounding to ``decimals`` digits can add to a finite-difference velocity
    (mm/s), acceleration (mm/s^2) and jerk (mm/s^3) of one axis."""
    half = 0.5 * 10.0 ** -decimals
    return 2.0 * half / period_s, 4.0 * half / period_s**2, 8.0 * half / period_s**3


def decimals_for(limits: AxisLimits, period_s: float, *, share: float = ROUNDING_SHARE) -> int:
    """The fewest decimals (mm) at which rounding takes at most ``share`` of every axis's
    velocity and acceleration limit (and of the jerk limit, where there is one).

    At 1 ms and 1000 mm/s^2: 6 decimals (rounding adds at most 2 mm/s^2); at 250 us: 7.
    """
    if not 0.0 < share < 1.0:
        raise UsageError(f"the rounding share must be between 0 and 1, got {share}")
    # 4 e / Ts^2 <= share * a  <=>  e <= share * a * Ts^2 / 4, e = 0.5 * 10^-d
    budgets = [float(limits.velocity_mm_s.min()) * period_s / 2.0,
               float(limits.accel_mm_s2.min()) * period_s**2 / 4.0]
    if limits.jerk_mm_s3 is not None:
        budgets.append(float(limits.jerk_mm_s3.min()) * period_s**3 / 8.0)
    half = share * min(budgets)
    return max(0, math.ceil(-math.log10(2.0 * half) - 1e-12))
