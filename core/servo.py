"""The servo stream of a run: its windows in, one row per servo period out, within the
machine's limits as the consumer sees them, from rest to rest.

Where the output is one point per servo period (a table, or one G-code block a period) and
the controller's axis limits are known, the pipeline hands each run's windows here instead of
walking each at a fixed chord.  A window's curve is fitted finely enough that the polyline's
kinks cost the rows almost nothing (:func:`~subtraj.core.motion.profile.polyline_tolerance_mm`),
its speed capped by the feed (and Eq. (1) with ``--chord-error``), and its owned stretch is
streamed by :func:`~subtraj.core.motion.servo.servo_stream`, one window behind: a window
ends no faster than the next one can be entered and still come to rest at its own end, so
memory stays a window or two, and the next window starts where, how fast and at which phase
of the period the previous one ended.  A window that ends at a corner or at the run's end
ends at rest there.  Every row is checked as it is written, with its neighbours across the
joins (:class:`RowCheck`): the stream is within the limits, or refused.
"""

from __future__ import annotations

import collections
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, replace

import numpy as np

from subtraj.core.budget import Budget
from subtraj.core.certify import Verdict, curve_check, refine
from subtraj.core.errors import GeometryError
from subtraj.core.job import MAX_DECIMALS, Job
from subtraj.core.motion.check import limit_ratios
from subtraj.core.motion.limits import AxisLimits, axis_limits, decimals_for
from subtraj.core.motion.profile import polyline_tolerance_mm
from subtraj.core.motion.servo import entry_speed_mm_s, servo_stream
from subtraj.core.prepare import Window
from subtraj.core.stream import Piece, Stream
from subtraj.core.toolpath import FloatArray

__all__ = ["ServoRuns", "RowCheck", "streams_servo", "STRETCH_ROWS"]

#: A window is streamed in stretches of at most this many periods at its speed cap (a long
#: move at a low feed would otherwise be walked, planned and held whole).
STRETCH_ROWS = 1 << 16


def streams_servo(job: Job) -> bool:
    """The job's output is one point per servo period for a machine whose axis limits are
    known: the runs are streamed here (without them: the paper's fixed-chord walk)."""
    return not job.output.blocks and job.output.controller.has_limits and not job.curve.nurbs


def run_limits(job: Job, dims: int) -> AxisLimits:
    """The controller's limits of the first ``dims`` axes (X, Y[, Z])."""
    controller = job.output.controller
    assert controller.max_velocity_mm_s is not None and controller.axis_accel_mm_s2 is not None
    return axis_limits(np.array(controller.max_velocity_mm_s[:dims]),
                       np.array(controller.axis_accel_mm_s2[:dims]), axes=dims)


class RowCheck:
    """The rows of a stream written piece by piece, checked as they come against the limits
    as a consumer sees them (their finite differences, rounded to the written decimals,
    the rest before the first row and after the last counted): the last two rows are kept
    so that the joins between pieces are checked too."""

    def __init__(self, limits: AxisLimits, period_s: float, decimals: int) -> None:
        self.limits = limits
        self.period_s = period_s
        self.decimals = decimals
        self._tail: FloatArray | None = None  # the last rows written (at most two)

    def rows(self, points_mm: FloatArray) -> None:
        """The next rows (K, D); the first repeats the last one written where the stream
        goes on from it (it is not written twice)."""
        rows = np.round(points_mm, self.decimals)
        fresh = self._tail is None
        if not fresh:
            assert self._tail is not None
            rows = np.vstack([self._tail, rows[1:]]) if np.array_equal(
                rows[0], self._tail[-1]) else np.vstack([self._tail, rows])
        self._check(rows, start_at_rest=fresh, end_at_rest=False)
        self._tail = rows[-2:]

    def rest(self) -> None:
        """The stream stops: the machine stays on the last row."""
        if self._tail is not None:
            self._check(self._tail, start_at_rest=len(self._tail) == 1, end_at_rest=True)
        self._tail = None

    def _check(self, rows: FloatArray, *, start_at_rest: bool, end_at_rest: bool) -> None:
        ratios = limit_ratios(rows, self.period_s, self.limits, start_at_rest=start_at_rest,
                              end_at_rest=end_at_rest)
        if not ratios.within:
            raise GeometryError(f"internal: a servo row is at {ratios.worst:.4f} of an axis "
                                "limit; the stream is refused")


@dataclass
class _Planned:
    """A window ready to stream: its owned stretch of polyline (vertices (P, D), arc (P,),
    speed cap (P,) mm/s), whether it is a closed ring, whether it ends at rest (a corner,
    the run's end), its stream (for the metrics), bound and budget."""

    window: Window
    vertices_mm: FloatArray
    arc_mm: FloatArray
    cap_mm_s: FloatArray
    closed: bool
    stops_at_end: bool
    stream: Stream
    bound_mm: float
    budget: Budget


class ServoRuns:
    """The servo stream of a job's runs, window by window (see the module docstring).

    :meth:`window` takes a run's next window and gives the rows of the one before it;
    :meth:`run_end` the rows of the run's last window.  ``curve_of`` and ``budget_of`` make
    a window's curve and budget as the pipeline does (``curve_of(window, feed, fit_mm)``,
    ``budget_of(window, feed)``)."""

    def __init__(self, job: Job, curve_of: Callable[[Window, float, float], Stream],
                 budget_of: Callable[[Window, float], Budget]) -> None:
        self.job = job
        self._curve_of = curve_of
        self._budget_of = budget_of
        self._pending: collections.deque[_Planned] = collections.deque()
        self._speed = 0.0  # the speed the stream goes on at (mm/s); 0 at rest
        self._phase = 0.0  # the time into the next stretch of its first row
        self._check: RowCheck | None = None
        self._decimals: int | None = None  # the run's digits, fixed at its first window
        self._last: FloatArray | None = None  # the last row, where the stream goes on moving

    def window(self, window: Window) -> Iterator[tuple[Piece, Stream, float]]:
        """The rows of what came before ``window`` (pieces with their stream and bound):
        every stretch but the last, which waits for the one after it."""
        self._pending.extend(self._plan(window))
        while len(self._pending) > 1:
            yield from self._stream(self._pending.popleft(), following=self._pending[0])

    def run_end(self) -> Iterator[tuple[Piece, Stream, float]]:
        """The rows of the run's last window, to rest."""
        while self._pending:
            planned = self._pending.popleft()
            yield from self._stream(planned, self._pending[0] if self._pending else None)
        if self._check is not None:
            self._check.rest()
        self._speed = self._phase = 0.0
        self._check = self._decimals = self._last = None

    # ------------------------------------------------------------------ the steps
    def _plan(self, window: Window) -> list[_Planned]:
        """The window's owned stretch of polyline, proven inside the band where the input is
        the programmed path, in stretches of at most :data:`STRETCH_ROWS` periods at the
        speed cap (a long move at a low feed)."""
        planned: list[_Planned] = []
        for piece, stream, bound, budget, stops in self._proven(window):
            planned.extend(self._stretches(piece, stream, bound, budget, stops))
        return planned

    def _proven(self, window: Window) -> Iterator[tuple[Window, Stream, float, Budget, bool]]:
        """The window's curve, fitted fine enough for the stream; for the programmed path its
        polyline proven inside the band (the rows lie on it), the window refined where it is
        not (:func:`~subtraj.core.certify.refine`; a window split there stops at the split):
        (window, stream, bound, budget, stops at its end) for each proven piece."""
        job = self.job
        run = window.run
        feed = job.run_feed_mm_min(run.feed_mm_min)
        tolerance = max(polyline_tolerance_mm(run_limits(job, run.dims), job.period_s), 1e-9)
        ends_at_wall = window.closed or window.own[1] == len(window.points_mm) - 1
        work = [(window, 0, ends_at_wall)]
        while work:
            piece, rounds, stops = work.pop()
            budget = self._budget_of(piece, feed)
            stream = self._curve_of(piece, feed, min(budget.fit_mm, tolerance))
            bound = stream.curve.choice.bound_mm
            if job.source.programmed and not piece.closed:
                check = curve_check(piece, stream)
                if not check.distance_mm <= budget.band_mm:
                    verdict = Verdict(None, check.distance_mm, check.interval_mm)
                    parts = refine(piece, verdict, budget, rounds)
                    walls = [True] * (len(parts) - 1) + [stops]  # a split is a stop
                    work.extend((p, rounds + 1, w) for p, w in
                                zip(reversed(parts), reversed(walls), strict=True))
                    continue
                bound = check.distance_mm + piece.reference_error_mm
            yield piece, stream, bound, budget, stops

    def _stretches(self, window: Window, stream: Stream, bound: float, budget: Budget,
                   stops: bool) -> list[_Planned]:
        job = self.job
        limits = run_limits(job, window.run.dims)
        curve = stream.curve
        x = curve.vertices_mm
        cap = np.asarray(stream.feed_mm_min_v, dtype=np.float64) / 60.0
        if window.closed:
            v0, v1 = 0, len(x) - 1
            first = last = stream.data_mm[0]
        else:
            v0, v1 = int(curve.data_index[window.own[0]]), int(curve.data_index[window.own[1]])
            first, last = stream.data_mm[window.own[0]], stream.data_mm[window.own[1]]
        vertices = np.array(x[v0:v1 + 1], dtype=np.float64)
        vertices[0], vertices[-1] = first, last  # the data points, exactly
        arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(vertices, axis=0),
                                                              axis=1))])
        keep = np.concatenate([[True], np.diff(arc) > 0.0])  # a vertex on the data point
        vertices, arc, cap = vertices[keep], arc[keep], cap[v0:v1 + 1][keep]
        if len(vertices) < 2:  # nothing owned to move along
            return []
        cuts = _stretch_cuts(arc, np.minimum(cap, float(limits.velocity_mm_s.max())),
                             STRETCH_ROWS * job.period_s)
        if not cuts:
            return [_Planned(window, vertices, arc, cap, window.closed, stops, stream, bound,
                             budget)]
        x_cut, s_cut, c_cut = _split(vertices, arc, cap, cuts)
        return [_Planned(window, xs, ss - ss[0], cs, False, stops and n == len(x_cut) - 1,
                         stream, bound, budget)
                for n, (xs, ss, cs) in enumerate(zip(x_cut, s_cut, c_cut, strict=True))]

    def _stream(self, planned: _Planned, following: _Planned | None
                ) -> Iterator[tuple[Piece, Stream, float]]:
        job = self.job
        limits = run_limits(job, planned.window.run.dims)
        if self._decimals is None:  # asked for (--decimals), else enough for the limits too
            self._decimals = planned.budget.decimals if job.output.decimals is not None else \
                min(MAX_DECIMALS, max(planned.budget.decimals, decimals_for(limits, job.period_s)))
            self._check = RowCheck(limits, job.period_s, self._decimals)
        decimals, check = self._decimals, self._check
        assert check is not None
        end = 0.0
        if following is not None and not planned.stops_at_end:
            end = min(float(planned.cap_mm_s[-1]), entry_speed_mm_s(
                following.vertices_mm, following.arc_mm, limits, period_s=job.period_s,
                feed_cap_mm_s=following.cap_mm_s, decimals=decimals))
        stream = servo_stream(planned.vertices_mm, planned.arc_mm, limits,
                              period_s=job.period_s, feed_cap_mm_s=planned.cap_mm_s,
                              closed=planned.closed, decimals=decimals,
                              start_mm_s=self._speed, end_mm_s=end, phase_s=self._phase,
                              exact=job.curve.interp == "exact")
        reached = float(stream.profiles[-1].speed_mm_s[-1]) if end > 0.0 else 0.0
        self._speed = reached
        self._phase = job.period_s - stream.leftover_s if reached > 0.0 else 0.0
        points, feeds = stream.points_mm, stream.feed_mm_min
        if self._last is not None and not np.array_equal(points[0], self._last):
            # joined moving: the first row is a period after the last one; the piece starts
            # where the tool is (the last row), as every piece does
            step = float(np.linalg.norm(points[0] - self._last)) / job.period_s * 60.0
            points = np.vstack([self._last[None, :], points])
            feeds = np.concatenate([[step], feeds])
        self._last = None if reached == 0.0 else points[-1]
        check.rows(points)
        if reached == 0.0:
            check.rest()
        rounding = 0.5 * 10.0 ** (-decimals) * math.sqrt(planned.vertices_mm.shape[1])
        piece = Piece(points_mm=points, feed_mm_min=feeds,
                      bound_mm=planned.bound_mm, decimals=decimals, run=planned.window.run,
                      stream=planned.stream)
        yield piece, planned.stream, planned.bound_mm + rounding


def _stretch_cuts(arc_mm: FloatArray, speed_mm_s: FloatArray, most_s: float) -> list[float]:
    """Arc lengths where a polyline is cut so that no stretch takes more than ``most_s`` at
    the speed cap ``speed_mm_s`` (P,) (it takes longer only where it is slower); [] where
    it already does not."""
    slow = np.minimum(speed_mm_s[:-1], speed_mm_s[1:])
    time = np.concatenate([[0.0], np.cumsum(np.diff(arc_mm) / slow)])
    if time[-1] <= most_s:
        return []
    marks = np.arange(most_s, time[-1] - 0.5 * most_s, most_s)
    return np.interp(marks, time, arc_mm).tolist()


def _split(vertices: FloatArray, arc: FloatArray, cap: FloatArray, cuts: list[float]
           ) -> tuple[list[FloatArray], list[FloatArray], list[FloatArray]]:
    """The polyline cut at the arc lengths ``cuts`` (a vertex is added on its segment where
    a cut falls inside one): each stretch's vertices, arc lengths and caps."""
    xs, ss, cs = [], [], []
    start = 0
    here_x, here_s, here_c = vertices[:1], arc[:1], cap[:1]
    for cut in cuts:
        seg = int(np.searchsorted(arc, cut, side="right")) - 1
        if cut <= arc[seg] or seg < start:
            continue
        u = (cut - arc[seg]) / (arc[seg + 1] - arc[seg])
        point = vertices[seg] + u * (vertices[seg + 1] - vertices[seg])
        speed = cap[seg] + u * (cap[seg + 1] - cap[seg])
        xs.append(np.vstack([here_x, vertices[start + 1:seg + 1], point[None, :]]))
        ss.append(np.concatenate([here_s, arc[start + 1:seg + 1], [cut]]))
        cs.append(np.concatenate([here_c, cap[start + 1:seg + 1], [speed]]))
        here_x, here_s, here_c = point[None, :], np.array([cut]), np.array([speed])
        start = seg
    xs.append(np.vstack([here_x, vertices[start + 1:]]))
    ss.append(np.concatenate([here_s, arc[start + 1:]]))
    cs.append(np.concatenate([here_c, cap[start + 1:]]))
    return xs, ss, cs


def with_servo_tolerance(job: Job) -> Job:
    """``job`` as the servo stream fits its curves: no acceleration passes on the feed
    profile (the stream's planner keeps the limits itself)."""
    return replace(job, feed=replace(job.feed, max_accel_mm_s2=None))
