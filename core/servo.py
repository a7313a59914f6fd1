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

from subtraj.core.budget import ARC_SHARE, Budget
from subtraj.core.certify import Verdict, curve_check, refine
from subtraj.core.errors import GeometryError, InputError, quote
from subtraj.core.geometry import cumulative_length
from subtraj.core.job import MAX_DECIMALS, Job
from subtraj.core.motion.check import LimitRatios, limit_ratios
from subtraj.core.motion.corners import round_corner
from subtraj.core.motion.limits import AxisLimits, axis_limits, decimals_for
from subtraj.core.motion.profile import polyline_tolerance_mm
from subtraj.core.motion.servo import entry_speed_mm_s, servo_stream
from subtraj.core.prepare import RunEnd, Window
from subtraj.core.prepare.arcs import ArcMove, sample_arc
from subtraj.core.stream import Piece, Stream
from subtraj.core.toolpath import FloatArray, IntArray, Move, Run, Verbatim, frozen

__all__ = ["ServoRuns", "RowCheck", "RunStart", "Output", "streams_servo", "STRETCH_ROWS"]

#: How each kind of :class:`~subtraj.core.toolpath.Move` is streamed: 'traverse' a straight
#: line at the axes' speed, 'feed' one at the move's feed, 'arc' its arc at the feed, 'rest'
#: rows at rest; a kind not here ('other') is refused with its reason.
_PATHS = {"rapid": "traverse", "line": "feed", "arc": "arc", "dwell": "rest"}

#: A window is streamed in stretches of at most this many periods at its speed cap (a long
#: move at a low feed would otherwise be walked, planned and held whole).
STRETCH_ROWS = 1 << 16
#: Two stretches joined moving round a corner meet this many rows (at the speed cap) past
#: the corner's arc: the rows either side of a join are checked only where they meet.
JOIN_ROWS = 4
#: A corner is rounded where its arc is at least this many rows long at the speed it allows
#: (sqrt(A R) Ts <= R / ARC_ROWS: R >= ARC_ROWS^2 A Ts^2); a tighter one stays a stop (it
#: would be no faster, and the rows would jump it).
ARC_ROWS = 1.0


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
    as a consumer sees them (their finite differences, rounded to the written decimals, the
    rest before the first row and after the last counted): the last two rows are kept, so
    that the joins between pieces are checked as the consumer sees them too."""

    def __init__(self, limits: AxisLimits, period_s: float) -> None:
        self.limits = limits
        self.period_s = period_s
        self._tail: FloatArray | None = None  # the last rows written (at most two)

    def joins(self, points_mm: FloatArray, decimals: int) -> bool:
        """Whether rows (K, D) that start on the last row written (at rest, or moving on)
        join it within the limits (a stream that stopped there and starts again may not:
        the stop and the start then need a period at rest between them)."""
        return self._ratios(np.round(points_mm, decimals)).within

    def rows(self, points_mm: FloatArray, decimals: int) -> None:
        """The next rows (K, D) written with ``decimals``; the first is the last one written
        where the stream goes on from it (it is not written twice)."""
        rows = np.round(points_mm, decimals)
        ratios = self._ratios(rows)
        if not ratios.within:
            raise GeometryError(f"internal: a servo row is at {ratios.worst:.4f} of an axis "
                                "limit; the stream is refused")
        joined = rows if self._tail is None else self._joined(rows)
        self._tail = joined[-2:]

    def rest(self) -> None:
        """The stream ends: the machine stays on the last row."""
        if self._tail is not None:
            ratios = limit_ratios(self._tail, self.period_s, self.limits,
                                  start_at_rest=len(self._tail) == 1, end_at_rest=True)
            if not ratios.within:
                raise GeometryError(f"internal: the last servo row is at {ratios.worst:.4f} "
                                    "of an axis limit; the stream is refused")
        self._tail = None

    def _joined(self, rows: FloatArray) -> FloatArray:
        assert self._tail is not None
        same = np.array_equal(rows[0], self._tail[-1])
        return np.vstack([self._tail, rows[1:] if same else rows])

    def _ratios(self, rows: FloatArray) -> LimitRatios:
        fresh = self._tail is None
        return limit_ratios(rows if fresh else self._joined(rows), self.period_s, self.limits,
                            start_at_rest=fresh, end_at_rest=False)


@dataclass
class _Planned:
    """A stretch ready to stream: its polyline (vertices (P, D), arc (P,), speed cap (P,)
    mm/s, in machine coordinates), whether it is a closed ring, whether it ends at rest (a
    corner, the run's end), the arc length of its data points from its start and their input
    lines (a row's line is the one of the move it is on), its stream (for the metrics),
    bound and budget; the programmed polyline around its start and its end (machine
    coordinates, for rounding a corner there; None for a point list's); and whether it is
    a verbatim move (a rapid, a line left alone: it may join a neighbour of any run).
    after : what is given out after its rows (its run's end, the blocks the stream went on
    through, the next run's start), in order; middle_mm : where a rounded corner at its end
    has its middle (its arc length): the blocks among them are given out on the row there."""

    run: Run
    vertices_mm: FloatArray
    arc_mm: FloatArray
    cap_mm_s: FloatArray
    closed: bool
    stops_at_end: bool
    data_arc_mm: FloatArray
    data_lines: IntArray
    stream: Stream | None
    bound_mm: float
    budget: Budget | None
    near_start_mm: FloatArray | None = None
    near_end_mm: FloatArray | None = None
    moves: bool = False
    after: tuple[RunEnd | RunStart | Verbatim, ...] = ()
    middle_mm: float | None = None


@dataclass(frozen=True)
class RunStart:
    """A run's start, given out before its first rows (in a stream of every motion they may
    come after the next run has begun: the stream goes on into it moving)."""

    run: Run


#: What the stream gives out: a piece with its stream and bound, or a run's end or start, or a
#: verbatim block, each in its place among the rows (which may come after the next block is
#: known).
Output = tuple[Piece, Stream | None, float] | RunEnd | RunStart | Verbatim


class ServoRuns:
    """The servo stream of a job's runs, window by window (see the module docstring), and
    of the moves between them where the job streams every motion.

    :meth:`window` takes a run's next window and gives the rows of what came before it;
    :meth:`run_start` and :meth:`run_end` the rows before a run's start and its end, then
    them; :meth:`before` the rows before a block, then the block, and :meth:`verbatim` the
    rows of its motion (a rapid, a move left alone) or dwell.  ``curve_of`` and ``budget_of`` make a
    window's curve and budget as the pipeline does (``curve_of(window, feed, fit_mm)``,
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
        self._decimals: int | None = None  # the table's digits, fixed at its first rows
        self._last: FloatArray | None = None  # the last row, where the stream goes on moving
        # where the machine rests (machine coordinates); a whole program's starts at the start
        self._at: FloatArray | None = (np.array(job.output.start_mm)
                                       if job.output.whole_motion else None)
        self._moved = False  # a row has been given out

    def window(self, window: Window) -> Iterator[Output]:
        """The rows of what came before ``window`` (pieces with their stream and bound):
        every stretch but the last, which waits for the one after it."""
        yield from self._queue(self._plan(window))

    def run_end(self, end: RunEnd) -> Iterator[Output]:
        """The rows of the run's last window, to rest, then ``end``; in a whole program's
        stream its last stretch waits for what follows (a rapid may go on from it moving),
        and ``end`` comes after its rows."""
        if not self.job.output.whole_motion or not self._pending:
            yield from self.flush()
            yield end
            return
        while len(self._pending) > 1:
            yield from self._stream(self._pending.popleft(), following=self._pending[0])
        self._then(end)

    def run_start(self, run: Run) -> Iterator[Output]:
        """``run``'s start, after the rows still waiting (in a whole program's stream the
        last stretch waits for what follows: it may go on into this run moving)."""
        if self.job.output.whole_motion and self._pending:
            self._then(RunStart(run))
            return
        yield RunStart(run)

    def before(self, block: Verbatim) -> Iterator[Output]:
        """The rows still waiting, to rest, where ``block`` does not go on from them moving
        (an event, a dwell, a move the stream cannot join); then ``block`` itself.  A block
        that only sets the feed (:func:`_feed_only`) waits with the rows: the stream goes
        on through it, and it is given out on the row where the next move's line begins
        (on the corner's arc, where that is rounded)."""
        if self.job.output.whole_motion and self._pending and _feed_only(block):
            self._then(block)
            return
        if not self._joins(block):
            yield from self.flush()
        yield block

    def _then(self, item: RunEnd | RunStart | Verbatim) -> None:
        """``item`` given out after the rows of the last stretch waiting."""
        last = self._pending[-1]
        self._pending[-1] = replace(last, after=(*last.after, item))

    def flush(self) -> Iterator[Output]:
        """The rows of every stretch waiting, the last to rest."""
        while self._pending:
            planned = self._pending.popleft()
            yield from self._stream(planned, self._pending[0] if self._pending else None)
        self._speed = self._phase = 0.0
        self._last = None

    def _queue(self, planned: list[_Planned]) -> Iterator[Output]:
        """Add stretches; the corners where one stops and the next starts rounded where they
        can be; the rows of all but the last (it waits for the one after it)."""
        first = max(len(self._pending) - 1, 0)
        self._pending.extend(planned)
        for k in range(first, len(self._pending) - 1):
            if self._pending[k].stops_at_end:
                joined = self._round(self._pending[k], self._pending[k + 1])
                if joined is not None:
                    self._pending[k], self._pending[k + 1] = joined
        while len(self._pending) > 1:
            yield from self._stream(self._pending.popleft(), following=self._pending[0])

    def verbatim(self, block: Verbatim) -> Iterator[Output]:
        """A block's motion, from rest to rest: a rapid straight (through its point, for
        G28/G30) at the axes' speed, a move left alone at its feed (an arc within the band),
        a dwell as rows at rest; a block of several motions (:attr:`Verbatim.path`: a
        canned cycle, a NURBS curve) each in turn.  InputError where the block moves the
        tool somewhere the program alone does not say, or in a way the stream cannot follow
        (:attr:`Move.why`)."""
        if self._joins(block):
            assert block.move is not None
            yield from self._queue(self._planned_move(block.move, block.line))
            return
        if self.job.output.whole_motion and _feed_only(block):
            return  # nothing to move, and nothing to stop for
        yield from self.flush()
        if block.dwell_s > 0.0:
            yield from self._dwell(block.dwell_s, block.line)
        if not block.moves:
            return
        for move in block.path if block.path is not None else (block.move,):
            yield from self._motion(block, move)

    def _joins(self, block: Verbatim) -> bool:
        """Whether ``block`` is one straight move (a rapid, a line left alone) and nothing
        else, so that the stream may go on into it and out of it moving."""
        move = block.move
        return (self.job.output.whole_motion and block.moves and block.path is None
                and move is not None and _PATHS.get(move.kind) in ("traverse", "feed")
                and move.via_mm is None and block.dwell_s == 0.0
                and all(code in ("G0", "G1") for code in block.codes or ())
                and all(math.isfinite(v) for v in (*move.start_mm, *move.end_mm)))

    def _planned_move(self, move: Move, line: int) -> list[_Planned]:
        """A straight verbatim move as stretches to stream (none where it does not move)."""
        path = self._move_path(move, _PATHS[move.kind])
        if path is None:
            return []
        vertices, cap, _ = path
        arc = cumulative_length(vertices)
        run = _light_run(vertices.shape[1])
        top = float(run_limits(self.job, run.dims).velocity_mm_s.max())
        cuts = _stretch_cuts(arc, np.minimum(cap, top), STRETCH_ROWS * self.job.period_s)
        x_cut, s_cut, c_cut = _split(vertices, arc, cap, cuts)
        ends = np.array([0.0, float(arc[-1])])
        lines = np.array([line, line], dtype=np.int64)
        return [_Planned(run, xs, ss - ss[0], cs, False, n == len(x_cut) - 1, ends - ss[0],
                         lines, None, 0.0, None, vertices, vertices, moves=True)
                for n, (xs, ss, cs) in enumerate(zip(x_cut, s_cut, c_cut, strict=True))]

    def _motion(self, block: Verbatim, move: Move | None
                ) -> Iterator[Output]:
        """The rows of one motion of ``block`` (a move, or a dwell of a canned cycle)."""
        shape = _PATHS.get(move.kind) if move is not None else None
        if move is None or shape is None:
            what = move.why if move is not None and move.why else "this move"
            raise InputError(f"{quote(block.text.strip())}: a stream of every motion cannot "
                             f"follow {what}", line=block.line)
        ends = [move.start_mm, *([move.via_mm] if move.via_mm is not None else []),
                move.end_mm]
        if not all(math.isfinite(v) for point in ends for v in point):
            raise InputError(f"{quote(block.text.strip())}: the stream cannot place this "
                             "move: where it starts or ends is the controller's (a position "
                             "never programmed, a probe result)", line=block.line)
        if shape == "rest":
            yield from self._dwell(move.dwell_s, block.line)
            return
        path = self._move_path(move, shape)
        if path is not None:
            yield from self._stream_move(*path, block.line)

    def _dwell(self, seconds: float, line: int) -> Iterator[Output]:
        """Rows at rest where the machine stands, for ``seconds`` (none before the stream
        has placed the machine)."""
        if seconds > 0.0 and self._at is not None:
            rows = max(1, math.ceil(seconds / self.job.period_s - 1e-9))
            yield from self._rows(np.repeat(self._at[None, :], rows + 1, axis=0), line)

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
        index = curve.data_index
        if window.closed:
            v0, v1 = 0, len(x) - 1
            first = last = stream.data_mm[0]
            data_arc = np.concatenate([curve.arc_mm[index], curve.arc_mm[-1:]])
            data_lines = np.concatenate([window.lines, window.lines[:1]])
        else:
            a, b = window.own
            v0, v1 = int(index[a]), int(index[b])
            first, last = stream.data_mm[a], stream.data_mm[b]
            data_arc = curve.arc_mm[index[a:b + 1]]
            data_lines = np.asarray(window.lines[a:b + 1], dtype=np.int64)
        data_arc = data_arc - curve.arc_mm[v0]
        vertices = np.array(x[v0:v1 + 1], dtype=np.float64)
        vertices[0], vertices[-1] = first, last  # the data points, exactly
        arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(vertices, axis=0),
                                                              axis=1))])
        keep = np.concatenate([[True], np.diff(arc) > 0.0])  # a vertex on the data point
        vertices, arc, cap = vertices[keep], arc[keep], cap[v0:v1 + 1][keep]
        vertices = vertices + np.asarray(window.run.offset_mm[: vertices.shape[1]])
        if len(vertices) < 2:  # nothing owned to move along
            return []
        cuts = _stretch_cuts(arc, np.minimum(cap, float(limits.velocity_mm_s.max())),
                             STRETCH_ROWS * job.period_s)
        near_start, near_end = _programmed_ends(window) if (
            job.source.programmed and not window.closed) else (None, None)
        if not cuts:
            return [_Planned(window.run, vertices, arc, cap, window.closed, stops, data_arc,
                             data_lines, stream, bound, budget, near_start, near_end)]
        x_cut, s_cut, c_cut = _split(vertices, arc, cap, cuts)
        return [_Planned(window.run, xs, ss - ss[0], cs, False, stops and n == len(x_cut) - 1,
                         data_arc - ss[0], data_lines, stream, bound, budget, near_start,
                         near_end)
                for n, (xs, ss, cs) in enumerate(zip(x_cut, s_cut, c_cut, strict=True))]

    def _round(self, tail: _Planned, head: _Planned) -> tuple[_Planned, _Planned] | None:
        """A stop between two stretches that meet (a corner, a split, a rapid's end) rounded
        inside the band instead (:func:`~subtraj.core.motion.corners.round_corner`): the
        tail then ends on the head, moving; None where it cannot be.  Stretches of one run
        join, and a verbatim move with any neighbour; in a stream of every motion, any two
        (the blocks between them only set the feed)."""
        if (tail.closed or head.closed or tail.run.dims != head.run.dims
                or (tail.run is not head.run and not (tail.moves or head.moves)
                    and not self.job.output.whole_motion)
                or not np.array_equal(tail.vertices_mm[-1], head.vertices_mm[0])):
            return None
        limits = run_limits(self.job, tail.run.dims)
        sagitta = max(polyline_tolerance_mm(limits, self.job.period_s), 1e-9)
        band = min(self._band(tail), self._band(head))
        if tail.near_end_mm is not None and head.near_start_mm is not None:
            reference = np.vstack([tail.near_end_mm, head.near_start_mm[1:]])
            at = len(tail.near_end_mm) - 1
        else:  # a point list's band is measured from its curve
            reference = np.vstack([tail.vertices_mm, head.vertices_mm[1:]])
            at = len(tail.vertices_mm) - 1
        # they meet a few rows past the arc, so that no row near the join sees its turns;
        # the arc no wider than the speed the corner is held to needs (R = v^2 / A)
        speed = min(float(tail.cap_mm_s[-1]), float(head.cap_mm_s[0]),
                    float(limits.velocity_mm_s.max()))
        clear = JOIN_ROWS * speed * self.job.period_s
        rounded = round_corner(tail.vertices_mm, head.vertices_mm, reference, band,
                               sagitta_mm=sagitta, clear_mm=clear,
                               max_radius_mm=speed ** 2 / float(limits.accel_mm_s2.min()),
                               corner_at=at)
        if rounded is None:  # so narrow an arc cannot be proven (a nearly straight join)
            rounded = round_corner(tail.vertices_mm, head.vertices_mm, reference, band,
                                   sagitta_mm=sagitta, clear_mm=clear, corner_at=at)
        if rounded is None or rounded.radius_mm < ARC_ROWS ** 2 * float(
                limits.accel_mm_s2.min()) * self.job.period_s ** 2:
            return None  # so tight an arc is no faster than a stop, and rows would cut it
        tail_x, head_x = rounded.tail_mm, rounded.head_mm
        tail_s, head_s = cumulative_length(tail_x), cumulative_length(head_x)
        cut, end = rounded.head_cut_mm, float(tail.arc_mm[-1]) - rounded.cut_mm
        bound = max(tail.bound_mm, head.bound_mm, rounded.bound_mm)
        # the rows past the arc's middle are on the head's first move: its line
        after = np.flatnonzero(tail_s > end)
        middle = float(tail_s[after[np.linalg.norm(tail_x[after] - tail.vertices_mm[-1],
                                                   axis=1).argmin()]])
        # the arc no faster than the tail's cap where the arc starts and the head's where it
        # ends; from its middle on (the head's line) at a run's own cap, but into a verbatim
        # move (a rapid) at that speed up to where they meet (rows of a rapid sped up there
        # were no faster: pcb2gcode_iso at 2 um took 20 ms longer)
        corner_cap = min(float(np.interp(end, tail.arc_mm, tail.cap_mm_s)),
                         float(np.interp(rounded.cut_mm, head.arc_mm, head.cap_mm_s)))
        tail_cap = np.interp(np.minimum(tail_s, end), tail.arc_mm, tail.cap_mm_s)
        tail_cap = np.where(tail_s > end, np.minimum(tail_cap, corner_cap), tail_cap)
        if head.moves:
            tail_cap = np.where(tail_s > end, np.minimum(
                tail_cap, float(np.interp(cut, head.arc_mm, head.cap_mm_s))), tail_cap)
        else:
            on_head = np.maximum(tail_s - (float(tail_s[-1]) - cut), rounded.cut_mm)
            tail_cap = np.where(tail_s > middle,
                                np.interp(on_head, head.arc_mm, head.cap_mm_s), tail_cap)
        head_cap = np.interp(head_s + cut, head.arc_mm, head.cap_mm_s)
        keep = tail.data_arc_mm < middle
        corner_line = tail.data_lines[min(int(keep.sum()), len(tail.data_lines) - 1)]
        head_line = head.data_lines[min(int(np.searchsorted(head.data_arc_mm, 1e-12)),
                                        len(head.data_lines) - 1)]
        data_arc = np.concatenate([tail.data_arc_mm[keep], [middle, np.inf]])
        data_lines = np.concatenate([tail.data_lines[keep], [corner_line, head_line]])
        return (replace(tail, vertices_mm=tail_x, arc_mm=tail_s, cap_mm_s=tail_cap,
                        stops_at_end=False, bound_mm=bound, data_arc_mm=data_arc,
                        data_lines=data_lines.astype(np.int64), middle_mm=middle),
                replace(head, vertices_mm=head_x, arc_mm=head_s, cap_mm_s=head_cap,
                        data_arc_mm=head.data_arc_mm - cut, bound_mm=bound))

    def _band(self, planned: _Planned) -> float:
        """The band a stretch's corner may be rounded within: its run's, or for a verbatim
        move the job's tolerance (its rows lie on the move)."""
        return planned.budget.band_mm if planned.budget is not None else \
            self.job.curve.tolerance_mm

    def _move_path(self, move: Move, shape: str
                   ) -> tuple[FloatArray, FloatArray, list[int]] | None:
        """A verbatim move as a polyline (machine coordinates), its speed cap per vertex and
        its stops (a G28's point); None: it does not move.  shape : its :data:`_PATHS`."""
        job = self.job
        limits = run_limits(job, 3)
        start, end = np.array(move.start_mm), np.array(move.end_mm)
        if shape == "arc":
            assert move.centre_mm is not None
            tolerance = max(polyline_tolerance_mm(limits, job.period_s), 1e-9)
            arc = ArcMove(start, end, np.array(move.centre_mm), move.plane, move.clockwise,
                          move.turns)
            points, _ = sample_arc(arc, max_error_mm=min(tolerance,
                                                         ARC_SHARE * job.curve.tolerance_mm))
            vertices = np.vstack([start, points])
        elif move.via_mm is not None:
            vertices = np.vstack([start, np.array(move.via_mm), end])
        else:
            vertices = np.vstack([start, end])
        step = np.linalg.norm(np.diff(vertices, axis=0), axis=1)
        vertices = vertices[np.concatenate([[True], step > 0.0])]
        if len(vertices) < 2:
            return None
        if shape == "traverse":
            speed = float(limits.velocity_mm_s.max()) * 2.0  # the axes' limits decide
        else:
            speed = job.run_feed_mm_min(move.feed_mm_min) / 60.0
        stops = [1] if move.via_mm is not None and len(vertices) == 3 else []
        return vertices, np.full(len(vertices), speed), stops

    def _stream_move(self, vertices: FloatArray, cap: FloatArray, stops: list[int],
                     line: int) -> Iterator[Output]:
        """The rows of one verbatim move from rest to rest."""
        job = self.job
        limits = run_limits(job, 3)
        arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(vertices, axis=0),
                                                              axis=1))])
        decimals = self._digits(limits, None)
        stream = servo_stream(vertices, arc, limits, period_s=job.period_s, feed_cap_mm_s=cap,
                              stops=np.array(stops, dtype=np.int64), decimals=decimals,
                              exact=job.curve.interp == "exact")
        yield from self._rows(stream.points_mm, line, stream.feed_mm_min)

    def _rows(self, points: FloatArray, line: int, feeds: FloatArray | None = None
              ) -> Iterator[Output]:
        """Rows of a verbatim block (from rest, to rest), checked, as a piece."""
        job = self.job
        limits = run_limits(job, points.shape[1])
        decimals = self._digits(limits, None)
        check = self._row_check(limits)
        if feeds is None:
            feeds = np.zeros(len(points) - 1)
        if not check.joins(points, decimals):  # the stop and the start: a period apart
            points = np.vstack([points[:1], points])
            feeds = np.concatenate([[0.0], feeds])
        check.rows(points, decimals)
        self._at = points[-1]
        self._moved = True
        run = _light_run(points.shape[1])
        piece = Piece(points_mm=points, feed_mm_min=feeds, bound_mm=0.0, decimals=decimals,
                      run=run, stream=None, lines=np.full(len(points), line, dtype=np.int64),
                      verbatim=True)
        yield piece, None, 0.5 * 10.0 ** (-decimals) * math.sqrt(points.shape[1])

    def _digits(self, limits: AxisLimits, budget: Budget | None) -> int:
        """The table's decimals: asked for (--decimals), else enough for the limits and the
        band, fixed by the first rows."""
        if self._decimals is None:
            asked = self.job.output.decimals
            floor = budget.decimals if budget is not None else 0
            self._decimals = asked if asked is not None else min(
                MAX_DECIMALS, max(floor, decimals_for(limits, self.job.period_s)))
        return self._decimals

    def _row_check(self, limits: AxisLimits) -> RowCheck:
        if self._check is None or self._check.limits.axes != limits.axes:
            self._check = RowCheck(limits, self.job.period_s)
        return self._check

    def _stream(self, planned: _Planned, following: _Planned | None
                ) -> Iterator[Output]:
        job = self.job
        limits = run_limits(job, planned.run.dims)
        decimals = self._digits(limits, planned.budget)
        check = self._row_check(limits)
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
        points, feeds, arcs = stream.points_mm, stream.feed_mm_min, stream.arc_mm
        if self._last is not None and not np.array_equal(points[0], self._last):
            # joined moving: the first row is a period after the last one; the piece starts
            # where the tool is (the last row), as every piece does
            step = float(np.linalg.norm(points[0] - self._last)) / job.period_s * 60.0
            points = np.vstack([self._last[None, :], points])
            feeds = np.concatenate([[step], feeds])
            arcs = np.concatenate([[0.0], arcs])
        elif self._last is None and not check.joins(points, decimals):
            points = np.vstack([points[:1], points])  # a stop, then a start: a period apart
            feeds = np.concatenate([[0.0], feeds])
            arcs = np.concatenate([[0.0], arcs])
        self._last = None if reached == 0.0 else points[-1]
        check.rows(points, decimals)
        self._at = points[-1]
        self._moved = True
        index = np.searchsorted(planned.data_arc_mm, arcs, side="left")
        lines = planned.data_lines[np.clip(index, 0, len(planned.data_lines) - 1)]
        rounding = 0.5 * 10.0 ** (-decimals) * math.sqrt(planned.vertices_mm.shape[1])
        # the blocks it went on through, on the last row up to its corner's middle: the
        # rows before it and the rows after it are two pieces (the second from that row)
        split = len(points)
        if planned.middle_mm is not None and any(isinstance(item, Verbatim)
                                                 for item in planned.after):
            split = int(np.searchsorted(arcs, planned.middle_mm, side="right"))
            split = split if 1 < split < len(points) else len(points)
        parts = [(0, split)] + ([(split - 1, len(points))] if split < len(points) else [])
        for n, (lo, hi) in enumerate(parts):
            piece = Piece(points_mm=points[lo:hi], feed_mm_min=feeds[lo:hi - 1],
                          bound_mm=planned.bound_mm, decimals=decimals, run=planned.run,
                          stream=planned.stream, lines=lines[lo:hi], verbatim=planned.moves)
            yield piece, planned.stream if n == 0 else None, planned.bound_mm + rounding
            if n == 0:
                yield from planned.after

    def finish(self) -> Iterator[Output]:
        """After the last run and block: the machine stays where the stream ends.  A whole
        program that never moved is one row at its start (the row its events sit on)."""
        yield from self.flush()
        if not self._moved and self._at is not None:
            yield from self._rows(self._at[None, :], 0)
        if self._check is not None:
            self._check.rest()


def _feed_only(block: Verbatim) -> bool:
    """``block`` does nothing but set the feed (:attr:`Verbatim.feed_only`, as the reader
    found it), and runs."""
    return block.feed_only and block.acts and not block.moves


def _programmed_ends(window: Window, most: int = 64) -> tuple[FloatArray, FloatArray]:
    """The programmed polyline at the start and at the end of ``window``'s owned points
    (machine coordinates): at most ``most`` segments each, from its start and to its end."""
    start, end = window.own
    offset = np.asarray(window.run.offset_mm[: window.points_mm.shape[1]])
    return (np.ascontiguousarray(window.points_mm[start:start + 1 + most] + offset),
            np.ascontiguousarray(window.points_mm[max(end - most, 0):end + 1] + offset))


def _light_run(dims: int) -> Run:
    """The run a verbatim move's piece names (its axes; machine coordinates, mm)."""
    return Run(points_mm=frozen(np.zeros((0, dims))), dims=dims)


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
