"""The limits as a consumer sees them: finite differences of the rows it reads.

A consumer (a drive in cyclic position mode, LinuxCNC's ``limit3``) computes each axis's
velocity as ``(p[n] - p[n-1]) / Ts`` and its acceleration as
``(p[n+1] - 2 p[n] + p[n-1]) / Ts^2``.  A stream that starts at rest has the machine standing
at its first row before it (``p[-1] = p[0]``); one that ends at rest stays on its last row
after it (``p[N+1] = p[N]``): the checker counts those differences too.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from subtraj.core.errors import GeometryError
from subtraj.core.motion.limits import AxisLimits
from subtraj.core.toolpath import FloatArray, IntArray, frozen

__all__ = ["LimitRatios", "limit_ratios", "row_ratios", "padded"]


@dataclass(frozen=True)
class LimitRatios:
    """The worst ratio of each axis's finite differences to its limit (1 = at the limit).

    velocity, accel : (D,) float64; jerk : (D,) or None (no jerk limit).
    velocity_row, accel_row : (D,) int64, the row where each worst value is: a velocity
    between rows n-1 and n counts at n, an acceleration at its middle row n (0 is the first
    row; -1 and N+1 are the rest before and after).
    """

    velocity: FloatArray
    accel: FloatArray
    jerk: FloatArray | None
    velocity_row: IntArray
    accel_row: IntArray

    @property
    def worst(self) -> float:
        """The largest of all ratios."""
        parts = [self.velocity.max(initial=0.0), self.accel.max(initial=0.0)]
        if self.jerk is not None:
            parts.append(self.jerk.max(initial=0.0))
        return float(max(parts))

    @property
    def within(self) -> bool:
        """True when no axis exceeds a limit."""
        return self.worst <= 1.0


def padded(rows_mm: FloatArray, start_at_rest: bool, end_at_rest: bool) -> FloatArray:
    """``rows_mm`` (N, D) with the rest it starts and ends at: its first row repeated before
    it, its last after it (as a consumer standing still there sees them)."""
    rows = np.asarray(rows_mm, dtype=np.float64)
    if rows.ndim != 2 or len(rows) == 0:
        raise GeometryError(f"rows must be (N, D) with N >= 1, got shape {rows.shape}")
    parts = [rows[:1]] if start_at_rest else []
    parts.append(rows)
    if end_at_rest:
        parts.append(rows[-1:])
    return np.concatenate(parts)


def row_ratios(rows_mm: FloatArray, period_s: float, limits: AxisLimits, *,
               start_at_rest: bool = True,
               end_at_rest: bool = True) -> tuple[FloatArray, FloatArray]:
    """Per-row worst ratios over the axes: (velocity (N + 1,), acceleration (N + 2,)) for
    the padded rows (:func:`padded`); element n of either is about padded row n."""
    rows = padded(rows_mm, start_at_rest, end_at_rest)
    step = np.diff(rows, axis=0)
    velocity = np.abs(step) / (period_s * limits.velocity_mm_s)
    accel = np.abs(np.diff(step, axis=0)) / (period_s**2 * limits.accel_mm_s2)
    return (velocity.max(axis=1, initial=0.0),
            np.concatenate([[0.0], accel.max(axis=1, initial=0.0), [0.0]]))


def limit_ratios(rows_mm: FloatArray, period_s: float, limits: AxisLimits, *,
                 start_at_rest: bool = True, end_at_rest: bool = True) -> LimitRatios:
    """The worst ratio to each axis's limits of the rows' finite differences.

    rows_mm : (N, D) float64, one position per servo period (as written: round them first).
    period_s : Ts.  start_at_rest / end_at_rest : the machine stands at the first / last row
    before / after the stream (its differences with the rest count).
    """
    if not period_s > 0.0:
        raise GeometryError(f"the servo period must be greater than zero, got {period_s} s")
    rows = padded(rows_mm, start_at_rest, end_at_rest)
    if rows.shape[1] != limits.axes:
        raise GeometryError(f"rows have {rows.shape[1]} axes, the limits {limits.axes}")
    offset = 1 if start_at_rest else 0  # padded row k is row k - offset
    step = np.diff(rows, axis=0)
    second = np.diff(step, axis=0)

    def worst(diff: FloatArray, scale: FloatArray, first_row: int) -> tuple[FloatArray,
                                                                           IntArray]:
        if len(diff) == 0:
            return np.zeros(limits.axes), np.zeros(limits.axes, dtype=np.int64)
        ratio = np.abs(diff) / scale
        where = np.argmax(ratio, axis=0)
        return (ratio[where, np.arange(limits.axes)],
                where.astype(np.int64) + first_row)

    velocity, velocity_row = worst(step, period_s * limits.velocity_mm_s, 1 - offset)
    accel, accel_row = worst(second, period_s**2 * limits.accel_mm_s2, 1 - offset)
    jerk = None
    if limits.jerk_mm_s3 is not None:
        jerk = worst(np.diff(second, axis=0), period_s**3 * limits.jerk_mm_s3, 1 - offset)[0]
        frozen(jerk)
    return LimitRatios(velocity=frozen(velocity), accel=frozen(accel), jerk=jerk,
                       velocity_row=frozen(velocity_row), accel_row=frozen(accel_row))
