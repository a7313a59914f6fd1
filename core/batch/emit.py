"""A group's certified windows and verbatim blocks into the sink, in the program's order.

Every stretch of the program without a window the per-window path does goes to the sink as
one :class:`~subtraj.core.batch.pieces.PieceTable` (its runs' pieces and the verbatim blocks
between them); a window the kernels left alone goes through
:func:`~subtraj.core.pipeline.certify_window` in its place, its pieces one by one.  The
summary gets what :func:`subtraj.core.pipeline.convert` would count.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from subtraj.core.batch.certify_kernel import DONE, P_REFERENCE, P_ROUNDING
from subtraj.core.batch.group import GROUP_EVENTS, Group, Part
from subtraj.core.batch.pieces import PieceTable
from subtraj.core.job import Job
from subtraj.core.prepare.windows import Window
from subtraj.core.toolpath import FloatArray, IntArray, Run, Verbatim

__all__ = ["Emitter", "Windows", "Records", "NO_RECORDS"]


@dataclass
class Windows:
    """A group's windows laid out flat: points (P, D), lines (P,), starts (K + 1,), own
    (K, 2) the first and last point each owns, source (K,) its source."""

    points: FloatArray
    lines: IntArray
    starts: IntArray
    own: IntArray
    source: IntArray

    def window(self, w: int, run: Run, error: float) -> Window:
        """Window ``w`` as the per-window path takes it."""
        lo, hi = int(self.starts[w]), int(self.starts[w + 1])
        a, b = self.own[w].tolist()
        return Window(points_mm=self.points[lo:hi], lines=self.lines[lo:hi], own=(a, b),
                      closed=False, reference_error_mm=error, run=run, starts_run=False)


@dataclass
class Records:
    """The certified windows (and parts of windows, in order) of a group: status (K,) of each
    window; points (Q, D), record r's at starts[r] .. starts[r + 1] - 1 (starts (N + 1,));
    window (N,), low / high (N,) its levels, bound (N,) its proven bound, blend (N,) its
    blend, end_blend (N, 2) the blends of its first and last join (NaN: none); tried, refined :
    windows and parts of windows tried and refined."""

    status: IntArray
    points: FloatArray
    starts: IntArray
    window: IntArray
    low: IntArray
    high: IntArray
    bound: FloatArray
    blend: FloatArray
    end_blend: FloatArray
    tried: int = 0
    refined: int = 0


class _Stretch:
    """The table being filled: its runs, their start and end, and the records (a
    contiguous range) of their pieces."""

    def __init__(self, record: int) -> None:
        self.runs: list[Run] = []
        self.begins: list[bool] = []
        self.ends: list[bool] = []
        self.feeds: list[float] = []
        self.first: list[int] = []  # each run's first record
        self.verbatims: list[Verbatim] = []
        self.verbatim_at: list[int] = []  # the run entry each comes before
        self.lo = self.hi = record

    @property
    def empty(self) -> bool:
        return not self.runs and not self.verbatims

    def run(self, run: Run, begins: bool, feed: float) -> None:
        """Go on with ``run`` (a new entry unless it is the last one, not ended)."""
        if self.runs and self.runs[-1] is run and not self.ends[-1]:
            return
        self.runs.append(run)
        self.begins.append(begins)
        self.ends.append(False)
        self.feeds.append(feed)
        self.first.append(self.hi)


class Emitter:
    """Groups into ``sink`` (a :class:`~subtraj.core.batch.pieces.TableSink`), counted in
    ``summary``."""

    def __init__(self, job: Job, sink: Any, summary: Any) -> None:
        self.job = job
        self.sink = sink
        self.summary = summary
        self.stretch = _Stretch(0)
        self._records = NO_RECORDS
        self._decimals = np.zeros(0, dtype=np.int64)

    def verbatim(self, block: Verbatim) -> None:
        """A verbatim block, after the pieces before it."""
        stretch = self.stretch
        stretch.verbatims.append(block)
        stretch.verbatim_at.append(len(stretch.runs))
        if len(stretch.verbatims) >= GROUP_EVENTS:
            self.flush()
        summary = self.summary
        summary.verbatim += 1
        summary.lines = max(summary.lines, block.line)
        if block.reason:
            count, first = summary.left_alone.get(block.reason, (0, block.line))
            summary.left_alone[block.reason] = (count + 1, first)

    def group(self, group: Group, windows: Windows, records: Records, params: FloatArray,
              decimals: IntArray, feeds: list[float]) -> None:
        """Every event of ``group`` in order (``params``, ``decimals``: each window's
        budget; ``feeds``: each source's feed, NaN where refused)."""
        self.flush()  # what an earlier group left (verbatim blocks)
        self._records, self._decimals = records, decimals
        self.stretch = _Stretch(0)
        self._count(windows, records, params)
        status = records.status
        source_windows = np.searchsorted(windows.source, np.arange(group.count + 1))
        window_records = np.searchsorted(records.window, np.arange(len(windows.own) + 1))
        done = bool((status == DONE).all())
        for event in group.events:
            if type(event) is Verbatim:
                self.verbatim(event)
                continue
            assert type(event) is Part
            lo, hi = int(source_windows[event.first]), int(source_windows[event.stop])
            if event.whole and lo == hi:  # a run that gives no window: no start, no end
                continue
            run = event.run
            feed = feeds[event.first] if event.first < event.stop else math.nan
            stretch = self.stretch
            if lo < hi:
                stretch.run(run, event.starts, feed)
            if done or (status[lo:hi] == DONE).all():
                stretch.hi = int(window_records[hi])
            else:
                for w in range(lo, hi):
                    if status[w] != DONE:
                        self.flush()
                        source = int(windows.source[w])
                        window = group.closed.get(source) or windows.window(
                            w, run, group.errors[source])
                        self._fallback(window)
                        self.stretch = _Stretch(int(window_records[w + 1]))
                        self.stretch.run(run, False, feed)
                    self.stretch.hi = int(window_records[w + 1])
            if event.ends:
                self.stretch.run(run, False, feed)
                self.stretch.ends[-1] = True
                self.summary.runs += 1
        self.flush()

    def _count(self, windows: Windows, records: Records, params: FloatArray) -> None:
        """What the group's certified records add to the summary (the per-window path's
        windows add theirs as they are done)."""
        from subtraj.core.pipeline import Summary

        if len(windows.own):
            ends = windows.lines[windows.starts[:-1] + windows.own[:, 1]]
            self.summary.lines = max(self.summary.lines, int(ends.max()))
        if not len(records.window):
            return
        done = Summary()
        done.pieces = len(records.window)
        done.steps = int(np.diff(records.starts).sum()) - len(records.window)
        done.levels = (int(records.low.min()), int(records.high.max()))
        which = records.window
        done.max_bound_mm = float(((records.bound + params[which, P_REFERENCE])
                                   + params[which, P_ROUNDING]).max())
        self.summary.merge(done)

    def _fallback(self, window: Window) -> None:
        """One window by the per-window path, its pieces to the sink one by one."""
        from subtraj.core.pipeline import certify_window

        done = certify_window(window, self.job, streams=False)
        if done.error is not None:
            raise done.error
        self.summary.merge(done.summary)
        for piece in done.pieces:
            self.sink.piece(piece)

    def flush(self) -> None:
        """The stretch so far to the sink, as one table."""
        stretch = self.stretch
        if stretch.empty:
            return
        self.stretch = _Stretch(stretch.hi)
        records, decimals = self._records, self._decimals
        lo, hi = stretch.lo, stretch.hi
        starts = records.starts[lo : hi + 1]
        counts = np.diff(starts)
        owner = np.searchsorted(np.array(stretch.first, dtype=np.int64) - lo,
                                np.arange(hi - lo), side="right") - 1
        whole = counts >= 2  # a record of one point is counted, not written
        chosen = np.arange(lo, hi)
        if whole.all():
            points = records.points[starts[0] : starts[-1]]
            piece_starts = starts - starts[0]
        else:
            keep = np.flatnonzero(whole)
            rows = [np.arange(starts[k], starts[k + 1]) for k in keep.tolist()]
            points = records.points[np.concatenate(rows) if rows else np.zeros(0, np.int64)]
            piece_starts = np.concatenate([[0], np.cumsum(counts[keep])])
            owner, chosen = owner[keep], chosen[keep]
        table = PieceTable(
            runs=tuple(stretch.runs), begins=np.array(stretch.begins, dtype=bool),
            ends=np.array(stretch.ends, dtype=bool),
            feed_mm_min=np.array(stretch.feeds, dtype=np.float64), points_mm=points,
            starts=piece_starts.astype(np.int64), run=owner.astype(np.int64),
            decimals=decimals[records.window[chosen]].astype(np.int64),
            blend_mm=records.blend[chosen], end_blend_mm=records.end_blend[chosen],
            verbatims=tuple(stretch.verbatims),
            verbatim_at=np.array(stretch.verbatim_at, dtype=np.int64))
        for array in (table.begins, table.ends, table.feed_mm_min, table.points_mm,
                      table.starts, table.run, table.decimals, table.blend_mm,
                      table.end_blend_mm, table.verbatim_at):
            array.setflags(write=False)
        self.sink.piece_table(table)


NO_RECORDS = Records(np.zeros(0, dtype=np.int64), np.zeros((0, 3)), np.zeros(1, dtype=np.int64),
                     np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64),
                     np.zeros(0, dtype=np.int64), np.zeros(0), np.zeros(0), np.zeros((0, 2)))
