"""Runs of moves -> windows of points to fit: arcs sampled, corners pinned, long runs cut.

The one place where memory is bounded for long runs.  A run arrives whole (a short one) or in
bounded parts (a long G-code chain, a long point list: ``Run.continues``); :class:`Preparer`
keeps at most a tail of the current run between parts.  A closed run in parts (a long ring)
carries its own ends across its seam as context (``Run.context``).  Each run is

* turned into one polyline (arcs sampled inside :data:`~subtraj.core.budget.ARC_SHARE` of the
  band, :mod:`.moves`), repeated points dropped;
* cut at its corners (joins that turn by more than the corner angle, :mod:`.corners`): the
  pieces meet exactly there, and no curve crosses a corner;
* cut into windows of about :data:`WINDOW_POINTS` points that each fit :data:`OVERLAP_POINTS`
  more points of context on both sides; a window's curve is cut at the data points that bound
  the part it owns, where the neighbouring windows' curves agree to rounding;
* for G-code, whose moves are the path, given evenly growing spacing where a segment is much
  longer than its neighbours (:mod:`.spacing`), so that the spline does not overshoot.  A point
  list samples a curve: points on its chords would pull the spline off that curve.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from subtraj.core.budget import ARC_SHARE
from subtraj.core.geometry import REPEAT_MM, point_segment_distance
from subtraj.core.job import Job
from subtraj.core.prepare.corners import corner_mask
from subtraj.core.prepare.moves import polyline_of
from subtraj.core.prepare.spacing import graded_points
from subtraj.core.toolpath import FloatArray, IntArray, Run, Verbatim

__all__ = ["Window", "RunEnd", "Preparer", "PartWindows", "WINDOW_POINTS", "OVERLAP_POINTS",
           "STRAIGHT_MM"]

#: Points a window owns (about; the last windows of a run share the rest evenly).
WINDOW_POINTS = 4096
#: Points of context fitted on each side of a window.
OVERLAP_POINTS = 48
#: A window is straight where its owned points lie this close to the chord of its ends.
STRAIGHT_MM = 1e-9


@dataclass(frozen=True)
class Window:
    """A stretch of a run fitted as one curve.

    points_mm : (M, D) float64 points to fit (D = the run's dims), context included.
    lines : (M,) int64 input line of each point.
    own : (first, last) indices of the points this window stands for; the points outside are
        context, fitted so that neighbouring windows join smoothly, and owned by a neighbour.
    closed : the whole of a closed run, fitted as a closed curve.
    reference_error_mm : distance bound between the polyline and the programmed moves.
    run : the run (part) the window comes from.  starts_run : the run's first window.
    """

    points_mm: FloatArray
    lines: IntArray
    own: tuple[int, int]
    closed: bool
    reference_error_mm: float
    run: Run
    starts_run: bool

    @cached_property
    def straight(self) -> bool:
        """The owned points lie on one straight segment, in order (a plunge, a straight
        line): every one within 1e-9 mm of the chord from the first to the last, going
        forwards."""
        if self.closed:
            return False
        a, b = self.own
        pts = self.points_mm[a : b + 1]
        if len(pts) == 2:
            return True
        if not _off_chord(pts[len(pts) // 2].tolist(), pts[0].tolist(),
                          pts[-1].tolist()) <= STRAIGHT_MM:
            return False  # most windows curve: one point off the line says so
        dist, t = point_segment_distance(pts, pts[0], pts[-1])
        return bool(dist.max() <= STRAIGHT_MM and np.all(np.diff(t) >= 0))


def _off_chord(p: list[float], a: list[float], b: list[float]) -> float:
    """:func:`~subtraj.core.geometry.point_segment_distance` of one point, in Python floats
    (the same operations in the same order: the same number, without numpy's per-call
    cost)."""
    ab = [y - x for x, y in zip(a, b, strict=True)]
    denom = 0.0
    along = 0.0
    for index, (x, y, d) in enumerate(zip(p, a, ab, strict=True)):
        denom = d * d if index == 0 else denom + d * d
        along = (x - y) * d if index == 0 else along + (x - y) * d
    t = min(max(along / denom, 0.0), 1.0) if denom > 0.0 else 0.0
    total = 0.0
    for index, (x, y, d) in enumerate(zip(p, a, ab, strict=True)):
        e = x - (y + t * d)
        total = e * e if index == 0 else total + e * e
    return math.sqrt(total)


@dataclass(frozen=True)
class RunEnd:
    """After the last window of a run (runs that gave no window get none)."""

    run: Run


@dataclass
class _Tail:
    """The unfinished end of a run that continues: its points, lines, joins, the number of
    leading points that are context only, and the reference error so far."""

    points: FloatArray
    lines: IntArray
    joins: IntArray
    context: int
    error_mm: float


_NO_RANGES = np.zeros((0, 4), dtype=np.int64)


@dataclass
class PartWindows:
    """The windows of one run part before grading (:meth:`Preparer.part`).

    points (N, D), lines (N,) : the part's polyline (with the tail of the part before,
    repeats dropped); ranges : (K, 4) int64 its open windows, rows (first, last, a, b): the
    points first..last fitted, owning a..b of them; whole : closed windows, as (points,
    lines, own, closed); error_mm : the reference error; starts : the first window starts
    its run; ends : the run ends with this part (a RunEnd follows its windows)."""

    points: FloatArray
    lines: IntArray
    ranges: IntArray
    whole: list[tuple[FloatArray, IntArray, tuple[int, int], bool]]
    error_mm: float
    starts: bool
    ends: bool


class Preparer:
    """Items in, windows (and the verbatim blocks between them) out, in order."""

    def __init__(self, job: Job) -> None:
        self.corner_angle_deg = job.curve.corner_angle_deg
        self.straights = job.output.controller.junction_deviation_mm is not None
        self.arc_error_mm = job.curve.tolerance_mm * ARC_SHARE
        self.graded = job.source.programmed
        self._tail: _Tail | None = None
        self._started = False  # a window of the current run has been given out

    @property
    def idle(self) -> bool:
        """Nothing of a run's earlier part is pending: the next run starts afresh."""
        return self._tail is None and not self._started

    def windows(self, items: Iterable[Run | Verbatim]) -> Iterator[Window | RunEnd | Verbatim]:
        """Every verbatim block as it is, every run as its windows."""
        for item in items:
            if isinstance(item, Verbatim):
                yield item
            else:
                yield from self.run(item)

    def run(self, part: Run) -> Iterator[Window | RunEnd]:
        """The windows of one run part (a whole run when ``part.continues`` is False).

        A closed run in parts (a long point list that is a ring) is windowed as an open one
        that carries the ring's end as context before its start and the ring's start as
        context after its end (``Run.context``); one that ends before any window was due is
        windowed whole, as a closed run that came in one piece."""
        windows = self.part(part)
        first = windows.starts
        for lo, hi, a, b in windows.ranges.tolist():
            yield _window(windows.points[lo : hi + 1], windows.lines[lo : hi + 1], (a, b),
                          False, windows.error_mm, part, first, self.graded)
            first = False
        for points, lines, own, closed in windows.whole:
            yield _window(points, lines, own, closed, windows.error_mm, part, first,
                          self.graded)
            first = False
        if windows.ends:
            yield RunEnd(part)

    def part(self, part: Run) -> PartWindows:
        """The windows of one run part as :meth:`run` gives them, before grading: index
        ranges into the part's polyline (open windows), or whole windows (a closed run)."""
        points, lines, joins, error = polyline_of(part, self.arc_error_mm)
        context, trail = part.context
        tail, self._tail = self._tail, None
        ring = part.closed and (part.continues or tail is not None)
        if tail is not None:  # the part starts where the tail ends: that vertex joins moves
            joins = joins.copy()
            joins[0] = 1
            points = np.vstack([tail.points, points[1:]])
            lines = np.concatenate([tail.lines, lines[1:]])
            joins = np.concatenate([tail.joins[:-1], joins])
            context, error = tail.context, max(tail.error_mm, error)
        points, lines, joins, context, trail = _without_repeats(points, lines, joins, context,
                                                                trail)
        final = not part.continues
        whole: list[tuple[FloatArray, IntArray, tuple[int, int], bool]] = []
        ranges = _NO_RANGES
        if part.closed and not ring:
            whole = list(self._closed_spans(points, lines, joins))
        elif ring and final and not self._started:  # all of the ring is here: as one piece
            stop = len(points) - 1 - trail  # the first point again
            whole = list(self._closed_spans(points[context:stop], lines[context:stop],
                                            joins[context:stop]))
        else:
            points, lines, ranges = self._open_ranges(points, lines, joins, context, trail,
                                                      final, error)
        some = bool(len(ranges) or whole)
        starts = some and not self._started
        self._started = self._started or some
        ends = final and self._started
        if ends:
            self._started = False
        return PartWindows(points, lines, ranges, whole, error, starts, ends)

    def _open_ranges(
        self, points: FloatArray, lines: IntArray, joins: IntArray, context: int, trail: int,
        final: bool, error: float,
    ) -> tuple[FloatArray, IntArray, IntArray]:
        """Windows between corners, as (points, lines, ranges): rows ``(first, last, a, b)``
        of ``ranges`` (K, 4) fit points first..last, owning a..b of them; with more to come,
        the unfinished end becomes the tail.

        context : leading points that are context only; trail : trailing points that are
        context only (a ring's start after its end; its last part only).  A corner is a wall
        for context too: context stops at the corner nearest the walked points."""
        corners = corner_mask(points, joins, self.corner_angle_deg, straights=self.straights)
        walls = corners[corners <= context]
        if context and len(walls):  # the ring's end turns a corner before its start
            cut = int(walls[-1])
            points, lines, joins = points[cut:], lines[cut:], joins[cut:]
            corners, context = corners[corners > cut] - cut, context - cut
        last = len(points) - 1
        stop = last - trail  # the last point walked
        if stop - context < 1:
            if not final:
                self._tail = _Tail(points, lines, joins, context, error)
            return points, lines, _NO_RANGES
        walls = corners[corners >= stop]
        end = int(walls[0]) if trail and len(walls) else last  # context after stops at one
        cuts = np.concatenate([[context], corners[(corners > context) & (corners < stop)],
                               [stop]]).astype(np.int64)
        a, b = cuts[:-1], cuts[1:]
        start = a.copy()  # context before the first span only: a corner is a wall
        start[0] = 0
        reach = b.copy()
        reach[-1] = end
        if final:
            return points, lines, _span_ranges(start, a, b, reach)
        # the last span's whole windows only; the rest of it becomes the tail
        keep, unfinished = _unfinished_ranges(int(start[-1]), int(a[-1]), int(b[-1]))
        begin = max(int(start[-1]), keep - OVERLAP_POINTS)
        self._tail = _Tail(points[begin:].copy(), lines[begin:].copy(),  # not views: the
                           joins[begin:].copy(), keep - begin, error)  # part goes
        return points, lines, np.concatenate([_span_ranges(start[:-1], a[:-1], b[:-1],
                                                           reach[:-1]), unfinished])

    def _closed_spans(
        self, points: FloatArray, lines: IntArray, joins: IntArray,
    ) -> Iterator[tuple[FloatArray, IntArray, tuple[int, int], bool]]:
        """A closed run: whole, cut at its corners (starting at the first), or, when long,
        windowed around the ring with context taken across the seam."""
        count = len(points)
        ring = np.vstack([points[-1:], points, points[:1]])
        every = np.ones(len(ring), dtype=np.int64)
        corners = corner_mask(ring, every, self.corner_angle_deg, straights=self.straights) - 1
        if len(corners):
            order = np.roll(np.arange(count), -int(corners[0]))
            loop = np.concatenate([order, order[:1]])
            cut_at = np.concatenate([(corners - corners[0]) % count, [count]])
            pts, lns = points[loop], lines[loop]
            for a, b in zip(cut_at[:-1].tolist(), cut_at[1:].tolist(), strict=True):
                yield from _windows(pts, lns, a, a, b, b)
            return
        if count <= 2 * WINDOW_POINTS:
            yield points, lines, (0, count - 1), True
            return
        # around the ring: the first window's context before it is the ring's end
        lead = OVERLAP_POINTS
        loop = np.concatenate([np.arange(count - lead, count), np.arange(count),
                               np.arange(lead + 1)])
        pts, lns = points[loop], lines[loop]
        yield from _windows(pts, lns, 0, lead, lead + count, len(loop) - 1)


def _span_ranges(start: IntArray, a: IntArray, b: IntArray, end: IntArray) -> IntArray:
    """The windows of spans owning points a..b (each (S,)), with context reaching back to
    ``start`` and on to ``end``: rows (first, last, a, b) as in :meth:`Preparer.part`, (K, 4)
    int64.  A span of up to about 1.5 windows is one window; a longer one is cut evenly."""
    count = b - a
    single = np.rint(count / WINDOW_POINTS) <= 1.0  # round(count / WINDOW_POINTS) <= 1
    first = np.maximum(start, a - OVERLAP_POINTS)
    last = np.minimum(end, b + OVERLAP_POINTS)
    rows = np.column_stack([first, last, a - first, b - first]).astype(np.int64)
    if single.all():
        return rows
    parts = []
    done = 0
    for index in np.flatnonzero(~single).tolist():
        parts.append(rows[done:index])
        pieces = round(int(count[index]) / WINDOW_POINTS)
        bounds = np.linspace(a[index], b[index], pieces + 1).round().astype(int).tolist()
        parts.append(_bounded_ranges(int(start[index]), bounds, int(end[index])))
        done = index + 1
    parts.append(rows[done:])
    return np.concatenate(parts)


def _unfinished_ranges(start: int, a: int, b: int) -> tuple[int, IntArray]:
    """(where the unfinished part begins, the windows before it) of a span a..b whose end is
    still to come: only whole windows, leaving at least one window's worth."""
    bounds = [a]
    while bounds[-1] + 2 * WINDOW_POINTS + OVERLAP_POINTS <= b:
        bounds.append(bounds[-1] + WINDOW_POINTS)
    return bounds[-1], _bounded_ranges(start, bounds, b)


def _bounded_ranges(start: int, bounds: list[int], end: int) -> IntArray:
    """The windows between consecutive ``bounds``, with context back to ``start`` and on to
    ``end``, as :func:`_span_ranges` rows."""
    rows = []
    for lo, hi in zip(bounds[:-1], bounds[1:], strict=True):
        fit_lo, fit_hi = max(start, lo - OVERLAP_POINTS), min(end, hi + OVERLAP_POINTS)
        rows.append((fit_lo, fit_hi, lo - fit_lo, hi - fit_lo))
    return np.array(rows, dtype=np.int64).reshape(-1, 4)


def _windows(
    points: FloatArray, lines: IntArray, start: int, a: int, b: int, end: int,
) -> Iterator[tuple[FloatArray, IntArray, tuple[int, int], bool]]:
    """The windows of a span owning points a..b, with context back to ``start`` and on to
    ``end``, as (points, lines, own, closed)."""
    ranges = _span_ranges(np.array([start]), np.array([a]), np.array([b]), np.array([end]))
    for lo, hi, own_a, own_b in ranges.tolist():
        yield points[lo : hi + 1], lines[lo : hi + 1], (own_a, own_b), False


def _window(
    points: FloatArray, lines: IntArray, own: tuple[int, int], closed: bool, error: float,
    run: Run, starts: bool, graded: bool,
) -> Window:
    """A window, its spacing graded if asked (the owned range follows the inserted points)."""
    pts = np.ascontiguousarray(points[:, : run.dims])
    if graded and not closed:
        pts, lines, index = graded_points(pts, lines)
        own = (int(index[own[0]]), int(index[own[1]]))
    return Window(points_mm=pts, lines=lines, own=own, closed=closed, reference_error_mm=error,
                  run=run, starts_run=starts)


def _without_repeats(
    points: FloatArray, lines: IntArray, joins: IntArray, context: int, trail: int,
) -> tuple[FloatArray, IntArray, IntArray, int, int]:
    """Drop points that repeat the one before (a zero-length move; an arc's first sample that
    rounds onto its start): a dropped point's join goes to the point it repeats.  The counts
    of leading (``context``) and trailing (``trail``) context points follow."""
    step = np.sqrt((np.diff(points, axis=0) ** 2).sum(axis=1))
    keep = np.concatenate([[True], step > REPEAT_MM])
    if keep.all():
        return points, lines, joins, context, trail
    starts = np.flatnonzero(keep)
    joins = np.maximum.reduceat(joins, starts)
    context = int(keep[: context + 1].sum()) - 1
    trail = int(keep[len(keep) - trail :].sum()) if trail else 0
    return points[keep], lines[keep], joins, context, trail
