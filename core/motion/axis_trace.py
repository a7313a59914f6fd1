"""The axes of a servo table as its consumer sees them, in bounded memory: :class:`AxisTrace`.

Rows come in order, a piece at a time, as they were written (rounded).  Each axis's velocity
``(p[n] - p[n-1]) / Ts`` and acceleration ``(p[n+1] - 2 p[n] + p[n-1]) / Ts^2`` are taken
across the pieces' joins, with the machine at rest on the first row before it and on the last
after it, exactly as :func:`~subtraj.core.motion.check.limit_ratios` takes them of the whole
table (same operations, so the worst ratios are the same numbers).  For a figure they are kept
as min/max bins (:class:`~subtraj.core.motion.bins.MinMaxBins`: no peak is lost), and marks
(a program's events) as rows, merged to a coarser row grid once there are too many to keep.
Jerk is not traced.
"""

from __future__ import annotations

import numpy as np

from subtraj.core.errors import GeometryError
from subtraj.core.motion.bins import BINS, MinMaxBins
from subtraj.core.motion.check import LimitRatios
from subtraj.core.motion.limits import AxisLimits
from subtraj.core.toolpath import FloatArray, IntArray, frozen

__all__ = ["AxisTrace", "MARKS"]

#: Marks kept at most, over all kinds, before they merge onto a coarser row grid.
MARKS = 4096


class AxisTrace:
    """The rows of a servo table given piece by piece (:meth:`add`), then :meth:`finish`.

    limits : the axes' limits ((D,) each); period_s : Ts.  After :meth:`finish`:
    ``rows`` the rows seen; ``velocity`` min/max bins of (N + 1) samples (D channels, mm/s),
    sample n the step that ends on row n (n = N: the rest after the last row);
    ``accel`` min/max bins of N samples (mm/s^2), sample n the one centred on row n;
    :meth:`ratios` the worst ratios to the limits; :meth:`marks` the marked rows by kind.
    """

    def __init__(self, limits: AxisLimits, period_s: float, *, bins: int = BINS,
                 most_marks: int = MARKS) -> None:
        if not period_s > 0.0:
            raise GeometryError(f"the servo period must be greater than zero, got {period_s} s")
        self.limits = limits
        self.period_s = period_s
        axes = limits.axes
        self.velocity = MinMaxBins(axes, bins)
        self.accel = MinMaxBins(axes, bins)
        self.rows = 0
        self.finished = False
        self._tail: FloatArray | None = None  # the last two rows (with the rest before)
        self._v_scale = period_s * limits.velocity_mm_s  # as limit_ratios divides
        self._a_scale = period_s**2 * limits.accel_mm_s2
        self._v_worst = np.zeros(axes)
        self._a_worst = np.zeros(axes)
        self._v_row = np.zeros(axes, dtype=np.int64)
        self._a_row = np.zeros(axes, dtype=np.int64)
        self._marks: dict[str, IntArray] = {}
        self._most_marks = most_marks
        self.mark_grid = 1  # marks are rows rounded down to a multiple of this

    def add(self, rows_mm: FloatArray) -> None:
        """The next rows written, (K, D) float64 mm (K may be 0)."""
        rows = np.asarray(rows_mm, dtype=np.float64)
        if rows.ndim != 2 or rows.shape[1] != self.limits.axes:
            raise GeometryError(f"rows must be (K, {self.limits.axes}), got shape {rows.shape}")
        if self.finished:
            raise GeometryError("rows after the table's end")
        if len(rows) == 0:
            return
        tail = rows[:1] if self._tail is None else self._tail  # at rest on the first row
        self._differences(np.vstack([tail, rows]), len(tail))
        self.rows += len(rows)

    def finish(self) -> None:
        """The table ends: the machine stays on its last row."""
        if self._tail is not None and not self.finished:
            self._differences(np.vstack([self._tail, self._tail[-1:]]), len(self._tail))
        self.finished = True

    def mark(self, row: int, kind: str) -> None:
        """A mark of ``kind`` (an event: 'spindle', 'dwell', ...) on ``row``."""
        have = self._marks.get(kind, np.zeros(0, dtype=np.int64))
        grid = row - row % self.mark_grid
        if len(have) and have[-1] == grid:
            return
        self._marks[kind] = np.append(have, grid)
        while sum(len(m) for m in self._marks.values()) > self._most_marks:
            self.mark_grid *= 2
            self._marks = {k: np.unique(m - m % self.mark_grid) for k, m in self._marks.items()}

    def marks(self) -> dict[str, IntArray]:
        """Kind -> (M,) int64 rows marked, ascending (rounded down to ``mark_grid``)."""
        return {kind: rows.copy() for kind, rows in self._marks.items()}

    def ratios(self) -> LimitRatios:
        """The worst ratio of each axis's velocity and acceleration to its limit, and its row
        (as :func:`~subtraj.core.motion.check.limit_ratios` of all rows, at rest before and
        after; jerk None)."""
        return LimitRatios(velocity=frozen(self._v_worst.copy()),
                           accel=frozen(self._a_worst.copy()), jerk=None,
                           velocity_row=frozen(self._v_row.copy()),
                           accel_row=frozen(self._a_row.copy()))

    def _differences(self, joined: FloatArray, known: int) -> None:
        """The differences that ``joined`` (the ``known`` rows already seen, then new ones)
        adds: its steps ending on the new rows, its second differences centred on the rows
        after the first."""
        step = np.diff(joined, axis=0)
        second = np.diff(step, axis=0)
        new_steps = step[known - 1:]  # they end on rows ``rows`` on
        # the seconds are centred on joined[1:-1], the first on row rows - known + 1
        self._worst(new_steps, self._v_scale, self.rows, self._v_worst, self._v_row)
        self._worst(second, self._a_scale, self.rows - known + 1, self._a_worst, self._a_row)
        self.velocity.add(new_steps / self.period_s)
        self.accel.add(second / self.period_s**2)
        self._tail = joined[-2:].copy()

    @staticmethod
    def _worst(diff: FloatArray, scale: FloatArray, first_row: int, worst: FloatArray,
               where: IntArray) -> None:
        if len(diff) == 0:
            return
        ratio = np.abs(diff) / scale
        at = np.argmax(ratio, axis=0)
        best = ratio[at, np.arange(ratio.shape[1])]
        better = best > worst
        worst[better] = best[better]
        where[better] = at[better] + first_row
