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
from collections.abc import Generator, Iterable, Iterator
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

__all__ = ["Window", "RunEnd", "Preparer", "WINDOW_POINTS", "OVERLAP_POINTS"]

#: Points a window owns (about; the last windows of a run share the rest evenly).
WINDOW_POINTS = 4096
#: Points of context fitted on each side of a window.
OVERLAP_POINTS = 48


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
                          pts[-1].tolist()) <= 1e-9:
            return False  # most windows curve: one point off the line says so
        dist, t = point_segment_distance(pts, pts[0], pts[-1])
        return bool(dist.max() <= 1e-9 and np.all(np.diff(t) >= 0))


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


class Preparer:
    """Items in, windows (and the verbatim blocks between them) out, in order."""

    def __init__(self, job: Job) -> None:
        self.corner_angle_deg = job.curve.corner_angle_deg
        self.straights = job.output.controller.junction_deviation_mm is not None
        self.arc_error_mm = job.curve.tolerance_mm * ARC_SHARE
        self.graded = job.source.programmed
        self._tail: _Tail | None = None
        self._started = False  # a window of the current run has been given out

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
        if part.closed and not ring:
            spans = self._closed_spans(points, lines, joins)
        elif ring and final and not self._started:  # all of the ring is here: as one piece
            stop = len(points) - 1 - trail  # the first point again
            spans = self._closed_spans(points[context:stop], lines[context:stop],
                                       joins[context:stop])
        else:
            spans = self._open_spans(points, lines, joins, context, trail, final, error)
        for window in spans:
            yield _window(*window, error, part, not self._started, self.graded)
            self._started = True
        if final and self._started:
            self._started = False
            yield RunEnd(part)

    def _open_spans(
        self, points: FloatArray, lines: IntArray, joins: IntArray, context: int, trail: int,
        final: bool, error: float,
    ) -> Generator[tuple[FloatArray, IntArray, tuple[int, int], bool], None, None]:
        """Windows between corners; with more to come, the unfinished end becomes the tail.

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
            return
        walls = corners[corners >= stop]
        end = int(walls[0]) if trail and len(walls) else last  # context after stops at one
        cuts = [context, *corners[(corners > context) & (corners < stop)].tolist(), stop]
        spans = list(zip(cuts[:-1], cuts[1:], strict=True))
        for index, (a, b) in enumerate(spans):
            lead = 0 if index else a  # context before the first span only: a corner is a wall
            is_last = index == len(spans) - 1
            if is_last and not final:
                keep = yield from _windows(points, lines, a - lead, a, b, b, final=False)
                start = max(a - lead, keep - OVERLAP_POINTS)
                self._tail = _Tail(points[start:].copy(), lines[start:].copy(),  # not views:
                                   joins[start:].copy(), keep - start, error)  # the part goes
            else:
                yield from _windows(points, lines, a - lead, a, b, end if is_last else b,
                                    final=True)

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
                yield from _windows(pts, lns, a, a, b, b, final=True)
            return
        if count <= 2 * WINDOW_POINTS:
            yield points, lines, (0, count - 1), True
            return
        # around the ring: the first window's context before it is the ring's end
        lead = OVERLAP_POINTS
        loop = np.concatenate([np.arange(count - lead, count), np.arange(count),
                               np.arange(lead + 1)])
        pts, lns = points[loop], lines[loop]
        yield from _windows(pts, lns, 0, lead, lead + count, len(loop) - 1, final=True)


def _windows(
    points: FloatArray, lines: IntArray, start: int, a: int, b: int, end: int, *, final: bool,
) -> Generator[tuple[FloatArray, IntArray, tuple[int, int], bool], None, int]:
    """Windows owning points a..b, with context reaching back to ``start`` and on to ``end``.

    final : b is the end of the span; otherwise only whole windows are given out, leaving at
    least one window's worth, and the return value is where the unfinished part begins.
    """
    count = b - a
    if final:
        pieces = max(1, round(count / WINDOW_POINTS))
        bounds = [a, b] if pieces == 1 else np.linspace(a, b, pieces + 1).round().astype(
            int).tolist()
    else:
        bounds = [a]
        while bounds[-1] + 2 * WINDOW_POINTS + OVERLAP_POINTS <= b:
            bounds.append(bounds[-1] + WINDOW_POINTS)
    for lo, hi in zip(bounds[:-1], bounds[1:], strict=True):
        fit_lo, fit_hi = max(start, lo - OVERLAP_POINTS), min(end, hi + OVERLAP_POINTS)
        own = (lo - fit_lo, hi - fit_lo)
        yield points[fit_lo : fit_hi + 1], lines[fit_lo : fit_hi + 1], own, False
    return bounds[-1]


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
