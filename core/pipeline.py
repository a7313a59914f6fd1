"""The pipeline: a reader's items in, certified pieces out to a sink, one window at a time.

::

    items (runs, verbatim blocks)          from a reader: subtraj.gcode.reader / .points
      └─ prepare   arcs sampled, corners pinned, spacing graded, cut into windows  core/prepare
           └─ fit + subdivide   the spline through the window's points, to a level  core/curves
           └─ feed              Eq. (1) limit and acceleration look-ahead           core/feed
           └─ walk              one point per servo period, one chord apart         core/walk
           └─ certify           proven inside the band, or refined and redone      core/certify
      └─ sink      G-code blocks or a CSV table (gcode/gcode_writer.py, csv_writer.py)

Verbatim blocks go straight to the sink, in their place.  Memory is one window (and the
reader's bounded part of a long run), whatever the size of the input.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field, replace
from typing import Protocol, TypeVar

import numpy as np

from subtraj.core.budget import Budget, budget_for, decimals_for_chord
from subtraj.core.certify import certify, refine, straight
from subtraj.core.curves import build_curve
from subtraj.core.curves.polyline import SubdividedCurve, polyline_curve
from subtraj.core.errors import SubtrajError, UsageError
from subtraj.core.feed import limited_curve
from subtraj.core.feed.gouge import Gouge, gouges
from subtraj.core.job import MAX_DECIMALS, Job
from subtraj.core.prepare import Preparer, RunEnd, Window
from subtraj.core.servo import Output as ServoOutput
from subtraj.core.servo import RunStart, ServoRuns, streams_servo, with_servo_tolerance
from subtraj.core.stream import Piece, Stream
from subtraj.core.toolpath import FloatArray, IntArray, Item, Run, Verbatim, frozen

__all__ = ["Sink", "Passing", "Recorder", "tee", "Summary", "Certified", "WindowMap", "convert",
           "certify_window", "light_window", "light_run", "with_run", "writes_blocks",
           "curve_of"]


class Sink(Protocol):
    """Where the pipeline's output goes (the writers, or a collector for the metrics)."""

    def verbatim(self, block: Verbatim) -> None:
        """A block written back as it came, in its place."""

    def run_start(self, run: Run) -> None:
        """Before the first piece of a run."""

    def piece(self, piece: Piece) -> None:
        """A certified piece of the current run (pieces of a run join end to start)."""

    def run_end(self, run: Run) -> None:
        """After the last piece of a run."""


def tee(first: Sink | None, then: Sink) -> Sink:
    """``then`` after ``first`` in a chain of sinks: ``first`` if it passes everything on to
    the end of its chain (``tee``), else ``then`` alone (``first`` is None)."""
    if first is None:
        return then
    chain = getattr(first, "tee", None)
    if chain is None:
        raise TypeError(f"{type(first).__name__} passes nothing on")
    return chain(then)


_Chain = TypeVar("_Chain", bound="Passing")


class Passing:
    """A sink that passes everything on to ``inner`` (a writer, or a chain of sinks) if given;
    subclasses look at the stream and call these methods to pass it on."""

    def __init__(self, inner: Sink | None = None) -> None:
        self.inner = inner

    def tee(self: _Chain, inner: Sink) -> _Chain:
        """This sink, passing everything on to ``inner`` (after the sink it already passes
        to, if that one tees too: a chain, :func:`tee`)."""
        self.inner = tee(self.inner, inner)
        return self

    def verbatim(self, block: Verbatim) -> None:
        if self.inner is not None:
            self.inner.verbatim(block)

    def run_start(self, run: Run) -> None:
        if self.inner is not None:
            self.inner.run_start(run)

    def piece(self, piece: Piece) -> None:
        if self.inner is not None:
            self.inner.piece(piece)

    def run_end(self, run: Run) -> None:
        if self.inner is not None:
            self.inner.run_end(run)


class Recorder(Passing):
    """A sink that keeps the stream of every piece (for the metrics report), passing
    everything on to ``inner`` (a writer) if given.  Pieces cut from one stream record it
    once."""

    def __init__(self, inner: Sink | None = None) -> None:
        super().__init__(inner)
        self.streams: list[Stream] = []
        self._seen: set[int] = set()

    def piece(self, piece: Piece) -> None:
        if piece.stream is not None and id(piece.stream) not in self._seen:
            self._seen.add(id(piece.stream))
            self.streams.append(piece.stream)
        super().piece(piece)


@dataclass
class Summary:
    """What a conversion did.  lines : the last input line that reached the output;
    max_bound_mm : the largest proven distance of a piece to the input (rounding included);
    levels : the lowest and highest subdivision level used; gouges : where the tool would
    gouge (warnings); left_alone : reason -> (count, first line) of the feed moves written
    back verbatim."""

    lines: int = 0
    verbatim: int = 0
    runs: int = 0
    pieces: int = 0
    steps: int = 0
    max_bound_mm: float = 0.0
    levels: tuple[int, int] = (0, 0)
    gouges: list[Gouge] = field(default_factory=list)
    left_alone: dict[str, tuple[int, int]] = field(default_factory=dict)

    def add(self, stream: Stream, bound_mm: float) -> None:
        """Count a certified piece of ``stream``, ``bound_mm`` its proven distance."""
        choice = stream.curve.choice
        low, high = (choice.min_level, choice.max_level)
        self.levels = (low, high) if self.pieces == 0 else (
            min(self.levels[0], low), max(self.levels[1], high))
        self.pieces += 1
        self.max_bound_mm = max(self.max_bound_mm, bound_mm)

    def merge(self, other: Summary) -> None:
        """Add the pieces, steps and gouges of ``other`` (one window's, from a worker)."""
        if other.pieces:
            self.levels = other.levels if self.pieces == 0 else (
                min(self.levels[0], other.levels[0]), max(self.levels[1], other.levels[1]))
        self.pieces += other.pieces
        self.steps += other.steps
        self.max_bound_mm = max(self.max_bound_mm, other.max_bound_mm)
        self.gouges.extend(other.gouges)


class Certified:
    """One window's certified output, as :func:`certify_window` gives it: its pieces, what it
    adds to the summary, or the error (located) that stopped it."""

    def __init__(self, pieces: list[Piece], summary: Summary,
                 error: SubtrajError | None = None) -> None:
        self.pieces = pieces
        self.summary = summary
        self.error = error


def certify_window(window: Window, job: Job, *, streams: bool = True) -> Certified:
    """:func:`convert`'s work on one window, whole (for a worker process: the pieces and the
    summary come back together, an error too).  ``window.run`` may be a light copy of the
    run (:func:`light_window`): the window holds everything the fit needs.  streams=False:
    the pieces leave their stream out (a writer needs none; it is most of their size)."""
    summary = Summary()
    try:
        pieces = list(_certified(window, job, summary))
    except SubtrajError as err:
        return Certified([], summary, _located(err, window))
    if not streams:
        pieces = [replace(piece, stream=None) for piece in pieces]
    return Certified(pieces, summary)


_WithRun = TypeVar("_WithRun", Window, Piece)


def light_run(run: Run) -> Run:
    """``run`` with its point arrays left out (a run can be a whole part of a long program):
    what a window's certification needs of it, cheap to send."""
    dims = run.points_mm.shape[1] if run.points_mm.ndim == 2 else 3
    return replace(run, points_mm=frozen(np.zeros((0, dims))),
                   lines=frozen(np.zeros(0, np.int64)), arcs=None)


def light_window(window: Window, run: Run | None = None) -> Window:
    """``window`` with :func:`light_run` of its run (or ``run``, that already): what a worker
    needs to certify it.  Windows of one run sent together share one light run, which pickle
    then sends once."""
    return with_run(window, light_run(window.run) if run is None else run)


def with_run(item: _WithRun, run: Run) -> _WithRun:
    """A window or piece as it is but for its run: a shallow copy (its other fields are
    already checked, and ``dataclasses.replace`` would check them again, at a few µs an item
    that thousands of small windows add up)."""
    new = object.__new__(type(item))
    new.__dict__.update(item.__dict__)  # a frozen dataclass keeps its fields there
    new.__dict__["run"] = run
    return new


class WindowMap(Protocol):
    """Certifies the windows among ``events`` elsewhere (worker processes), giving every event
    back in order, each window with its :class:`Certified` (other events with None)."""

    def __call__(self, events: Iterable[Window | Verbatim | RunEnd],
                 job: Job) -> Iterator[tuple[Window | Verbatim | RunEnd, Certified | None]]:
        ...


def convert(items: Iterable[Item], job: Job, sink: Sink, *,
            window_map: WindowMap | None = None, batched: bool = True) -> Summary:
    """Convert a reader's items into ``sink``; raises SubtrajError (located) on bad input.

    window_map : certify the windows elsewhere, a whole window at a time (the output is the
        same); None: here, piece by piece as they are made (memory stays one piece's).
    batched : G-code blocks into a sink that takes tables go through the batch stage
        (:mod:`subtraj.core.batch`: windows in groups, the same output; a window_map that
        runs tasks certifies the groups); False: window by window."""
    if batched:
        from subtraj.core.batch.stage import TaskMap, batchable, convert_batched

        if batchable(job, sink):
            tasks = window_map if isinstance(window_map, TaskMap) else None
            summary: Summary = convert_batched(items, job, sink, tasks=tasks)
            return summary
    summary = Summary()
    events: Iterable[Window | Verbatim | RunEnd] = Preparer(job).windows(items)
    servo = _servo_runs(job) if streams_servo(job) else None
    if servo is not None:
        window_map = None  # a run's windows are streamed in order, each after the one before
    mapped = ((event, None) for event in events) if window_map is None else window_map(
        events, job)
    for event, done in mapped:
        if isinstance(event, Verbatim):
            if servo is not None and job.output.whole_motion:
                # the rows before it, then it, then the rows of its own motion
                _servo_pieces(servo.before(event), sink, summary, job)
                try:
                    _servo_pieces(servo.verbatim(event), sink, summary, job)
                except SubtrajError as err:
                    raise err.located(line=event.line) from None
            else:
                sink.verbatim(event)
            summary.verbatim += 0 if event.again else 1  # a line run again is not written
            summary.lines = max(summary.lines, event.line)
            if event.reason:
                count, first = summary.left_alone.get(event.reason, (0, event.line))
                summary.left_alone[event.reason] = (count + 1, first)
        elif isinstance(event, RunEnd):
            if servo is not None:  # the run's end after its last rows
                _servo_pieces(servo.run_end(event), sink, summary, job)
            else:
                sink.run_end(event.run)
            summary.runs += 1
        else:
            if event.starts_run:
                if servo is not None:  # after the rows before it
                    _servo_pieces(servo.run_start(event.run), sink, summary, job)
                else:
                    sink.run_start(event.run)
            if servo is not None:
                try:
                    _servo_pieces(servo.window(event), sink, summary, job)
                except SubtrajError as err:
                    raise _located(err, event) from None
            elif done is None:
                try:
                    for piece in _certified(event, job, summary):
                        sink.piece(piece)
                except SubtrajError as err:
                    raise _located(err, event) from None
            else:
                if done.error is not None:
                    raise done.error
                summary.merge(done.summary)
                for piece in done.pieces:
                    sink.piece(with_run(piece, event.run))
            summary.lines = max(summary.lines, int(event.lines[event.own[1]]))
    if servo is not None:
        _servo_pieces(servo.finish(), sink, summary, job)
    return summary


def _servo_runs(job: Job) -> ServoRuns:
    """The servo stream's stage for ``job``: its windows' curves and budgets as here (the
    feed profile without its acceleration passes: the stream keeps the limits itself)."""
    fitted = with_servo_tolerance(job)

    def curve(window: Window, feed: float, fit_mm: float) -> Stream:
        return curve_of(window.points_mm, window.closed, fitted, feed_mm_min=feed,
                        fit_mm=fit_mm, lines=window.lines, run=window.run)

    def budget(window: Window, feed: float) -> Budget:
        return (_budget if job.source.programmed else _points_budget)(window, job, feed)

    return ServoRuns(job, curve, budget)


def _servo_pieces(pieces: Iterable[ServoOutput], sink: Sink, summary: Summary,
                  job: Job) -> None:
    """The servo stream's pieces into ``sink``, counted (and the tool's gouges warned of;
    a verbatim move's piece has no curve), and the runs' starts and ends and the blocks in
    their place."""
    for item in pieces:
        if isinstance(item, RunEnd):
            sink.run_end(item.run)
            continue
        if isinstance(item, RunStart):
            sink.run_start(item.run)
            continue
        if isinstance(item, Verbatim):
            sink.verbatim(item)
            continue
        piece, stream, bound = item
        if stream is not None:
            summary.add(stream, bound)
            _gouges(stream, job, summary)
        else:
            summary.max_bound_mm = max(summary.max_bound_mm, bound)
        summary.steps += piece.steps
        sink.piece(piece)


def _located(err: SubtrajError, window: Window) -> SubtrajError:
    """``err`` at the input line of the window's first own move."""
    first = window.own[0] + (1 if window.own[0] + 1 < len(window.lines) else 0)
    return err.located(line=int(window.lines[first]))


def _certified(window: Window, job: Job, summary: Summary) -> Iterator[Piece]:
    """The certified output of one window: its curve fitted, subdivided and feed-limited,
    walked and proven inside the band, or the window refined and done again."""
    run = window.run
    feed = job.run_feed_mm_min(run.feed_mm_min)
    programmed = job.source.programmed
    budget = _budget(window, job, feed) if programmed else None
    points = budget is None
    work = [(window, 0)]
    while work:
        piece_window, rounds = work.pop()
        if budget is None:  # a point list: digits first, the curve gets what they leave
            budget = _points_budget(piece_window, job, feed)
        if budget.merge_short and _plain_blocks(job) and straight(piece_window):
            # a straight stretch is written as its one segment: no curve to fit
            stream = _stream(polyline_curve(piece_window.points_mm), piece_window.points_mm,
                             False, job, feed, piece_window.lines, run)
        else:
            stream = curve_of(piece_window.points_mm, piece_window.closed, job,
                              feed_mm_min=feed, fit_mm=budget.fit_mm, lines=piece_window.lines,
                              run=run)
        used = budget if programmed else _finer_for(stream, budget, job)
        verdict = certify(piece_window, stream, used)
        if verdict.pieces is not None:
            summary.add(stream, verdict.bound_mm + piece_window.reference_error_mm
                        + used.rounding_mm)
            _gouges(stream, job, summary)
            for piece in verdict.pieces:
                summary.steps += piece.steps
                yield piece
            continue
        assert not points  # point lists are certified by construction
        pieces = refine(piece_window, verdict, budget, rounds)
        work.extend((w, rounds + 1) for w in reversed(pieces))


def _budget(window: Window, job: Job, feed: float) -> Budget:
    """A G-code window's share of the tolerance, and its output digits."""
    run = window.run
    return budget_for(
        job, chord_mm=job.chord_mm(feed), step_s=job.step_s(feed),
        max_abs_mm=float(np.abs(window.points_mm).max()), dims=run.dims, unit_mm=run.unit_mm,
        reference_error_mm=window.reference_error_mm, feed=feed / run.unit_mm,
    )


def _points_budget(window: Window, job: Job, feed: float) -> Budget:
    """A point list's budget: digits for the programmed chord and the tolerance."""
    return budget_for(job, chord_mm=job.chord_mm(feed), step_s=job.step_s(feed),
                      max_abs_mm=float(np.abs(window.points_mm).max()),
                      dims=window.run.dims, unit_mm=1.0, reference_error_mm=0.0, feed=0.0)


def _finer_for(stream: Stream, budget: Budget, job: Job) -> Budget:
    """``budget`` with more automatic decimals if the feed limit asks for shorter chords
    (rounding only shrinks, so the curve's share stays valid)."""
    if job.output.decimals is not None:
        return budget
    shortest = float(stream.chord_mm.min())
    need = min(decimals_for_chord(shortest, stream.run.dims, 1.0), MAX_DECIMALS)
    if need <= budget.decimals:
        return budget
    rounding = 0.5 * 10.0 ** (-need) * math.sqrt(stream.run.dims)
    return replace(budget, decimals=need, rounding_mm=rounding)


def curve_of(
    points_mm: FloatArray,
    closed: bool,
    job: Job,
    *,
    feed_mm_min: float,
    fit_mm: float,
    lines: IntArray,
    run: Run,
) -> Stream:
    """Fit, subdivide and limit the feed of one curve through ``points_mm`` (M, D) as
    ``job.curve`` and ``job.feed`` say: the stream that walks it (lazily, in chunks).
    fit_mm : the polyline's tolerance (the budget's); lines : (M,) their input lines."""
    step_s = job.step_s(feed_mm_min)
    chord = feed_mm_min / 60.0 * step_s
    options = job.curve
    if job.feed.chord_error_mm is not None:
        curve, profile = limited_curve(points_mm, closed, feed_mm_min, period_s=step_s,
                                       tolerance_mm=fit_mm, options=options, limit=job.feed)
        return Stream(data_mm=points_mm, closed=closed, curve=curve, chord_mm=profile.chord_mm,
                      feed_mm_min_v=profile.feed_mm_min, step_s=step_s, interp=options.interp,
                      lines=lines, run=run, profile=profile)
    curve = build_curve(points_mm, closed, options, min_chord_mm=chord, tolerance_mm=fit_mm)
    if not options.nurbs:
        return _stream(curve, points_mm, closed, job, feed_mm_min, lines, run)
    from subtraj.core.baseline.nurbs_fit import fit_nurbs
    from subtraj.core.baseline.nurbs_sampler import sample_nurbs

    nurbs = fit_nurbs(points_mm, closed)
    return replace(_stream(curve, points_mm, closed, job, feed_mm_min, lines, run),
                   nurbs=nurbs, nurbs_samples=sample_nurbs(nurbs, chord, options.method))


def _plain_blocks(job: Job) -> bool:
    """G-code blocks at one feed along the subdivision curve (no feed limit, no baseline)."""
    return job.feed.chord_error_mm is None and not job.curve.nurbs


def writes_blocks(job: Job) -> bool:
    """The output is G-code blocks as long as the band allows, a few per window (not a block
    or a row per servo period)."""
    return job.output.blocks and _plain_blocks(job)


def _stream(curve: SubdividedCurve, points_mm: FloatArray, closed: bool, job: Job,
            feed_mm_min: float, lines: IntArray, run: Run) -> Stream:
    """The stream of ``curve`` through ``points_mm`` at one feed (chords ``f T``)."""
    step_s = job.step_s(feed_mm_min)
    count = len(curve.vertices_mm)
    return Stream(data_mm=points_mm, closed=closed, curve=curve,
                  chord_mm=frozen(np.full(count, feed_mm_min / 60.0 * step_s)),
                  feed_mm_min_v=frozen(np.full(count, feed_mm_min)), step_s=step_s,
                  interp=job.curve.interp, lines=lines, run=run)


def _gouges(stream: Stream, job: Job, summary: Summary) -> None:
    """Where the tool would gouge: a warning in the summary, or with ``strict`` an error."""
    if stream.profile is None:
        return
    for gouge in gouges(stream.curve, stream.profile, stream.lines):
        if job.feed.strict:
            raise UsageError(
                f"the tool radius {job.feed.tool_radius_mm:.4f} mm is larger than the radius "
                f"of curvature {gouge.radius_mm:.5f} mm on the {job.feed.tool_side}: the "
                "tool would gouge", line=gouge.line or None,
            )
        summary.gouges.append(gouge)
