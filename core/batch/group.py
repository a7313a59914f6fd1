"""Items gathered for one pass of the batch stage: their points as sources, in order.

A :class:`Group` takes a reader's items one by one.  Runs of straight moves that come whole
become one source each, cut into windows by the prepare kernel; any other run part is cut
by the :class:`~subtraj.core.prepare.windows.Preparer` (arcs sampled, the tail of a long
run carried), and its windows become sources to grade (open) or whole windows (closed,
which the per-window path certifies).  The events (verbatim blocks and run parts) keep the
program's order.
"""

from __future__ import annotations

from collections.abc import Generator
from dataclasses import dataclass

import numpy as np

from subtraj.core.batch.prepare_kernel import RANGE, RUN, SOURCE, WINDOW
from subtraj.core.prepare.windows import Preparer, Window, _window
from subtraj.core.toolpath import FloatArray, IntArray, Run, Verbatim

__all__ = ["Group", "Part", "GROUP_POINTS", "GROUP_EVENTS", "DIMS"]

#: A group holds about this many points (its windows are certified together).
GROUP_POINTS = 16384
#: A group holds at most this many events (verbatim blocks, run parts).
GROUP_EVENTS = 4096
#: The coordinates of a G-code run's points.
DIMS = 3


@dataclass
class Part:
    """A run part's sources ``first .. stop - 1`` of its group.  starts : its first window
    (if any) starts the run; ends : the run ends after it; whole : a run the prepare kernel
    cuts (no window: no start, no end)."""

    run: Run
    first: int
    stop: int
    starts: bool
    ends: bool
    whole: bool


class Group:
    """The sources and events of one pass.  points : (S, D) chunks of every source's points,
    lines likewise; sources : (M, SOURCE) int64 blocks of rows (see
    :func:`~subtraj.core.batch.prepare_kernel.prepare_windows`); runs, errors : each
    source's run and reference error; closed : the Window of each closed source (by source
    index: the per-window path certifies it); events : Verbatim and Part, in order."""

    def __init__(self) -> None:
        self.points: list[FloatArray] = []
        self.lines: list[IntArray] = []
        self.sources: list[IntArray] = []
        self.runs: list[Run] = []
        self.errors: list[float] = []
        self.closed: dict[int, Window] = {}
        self.events: list[Verbatim | Part] = []
        self.size = 0
        self.count = 0  # sources

    @property
    def full(self) -> bool:
        return self.size >= GROUP_POINTS or len(self.events) >= GROUP_EVENTS

    def add(self, run: Run, preparer: Preparer, graded: bool) -> Generator[Group, None, Group]:
        """``run`` as sources: whole by the prepare kernel where it can, else by the
        Preparer (which raises its errors, located), its windows spread over groups of
        about :data:`GROUP_POINTS`: yields each group it fills, and returns the one that
        goes on."""
        if (not run.continues and not run.closed and run.context == (0, 0)
                and run.dims == DIMS and (run.arcs is None or not run.arcs.direction.any())
                and preparer.idle):
            first = self.count
            self._block(run.points_mm, run.lines,
                        np.array([[RUN, 0, len(run.points_mm), 0, 0]], dtype=np.int64),
                        run, 0.0)
            self.events.append(Part(run, first, self.count, True, True, True))
            return self
        windows = preparer.part(run)
        ranges = windows.ranges
        group = self
        done = 0
        starts = windows.starts
        while True:  # the ranges, as many as a group takes at a time
            if group.full:
                yield group
                group = Group()
            take = _fitting(ranges[done:], GROUP_POINTS - group.size)
            chunk = ranges[done : done + take]
            done += take
            last = done == len(ranges) and not windows.whole
            first = group.count
            if len(chunk):
                lo, hi = int(chunk[0, 0]), int(chunk[-1, 1])
                rows = np.empty((len(chunk), SOURCE), dtype=np.int64)
                rows[:, 0] = RANGE
                rows[:, 1] = chunk[:, 0] - lo
                rows[:, 2] = chunk[:, 1] + 1 - lo
                rows[:, 3] = chunk[:, 2]
                rows[:, 4] = chunk[:, 3]
                group._block(windows.points[lo : hi + 1, : run.dims],
                             windows.lines[lo : hi + 1], rows, run, windows.error_mm)
            group.events.append(Part(run, first, group.count, starts and bool(len(chunk)),
                                     windows.ends and last, False))
            starts = starts and not len(chunk)
            if done == len(ranges):
                break
        for index, (points, lines, own, closed) in enumerate(windows.whole):
            if group.full:
                yield group
                group = Group()
            window = _window(points, lines, own, closed, windows.error_mm, run,
                             starts and index == 0, graded)
            first = group.count
            if closed:  # the per-window path certifies it
                group.closed[group.count] = window
            a, b = window.own
            group._block(window.points_mm, window.lines,
                         np.array([[WINDOW, 0, len(window.points_mm), a, b]], dtype=np.int64),
                         run, windows.error_mm)
            group.events.append(Part(run, first, group.count, starts and index == 0,
                                     windows.ends and index == len(windows.whole) - 1, False))
        return group

    def _block(self, points: FloatArray, lines: IntArray, rows: IntArray, run: Run,
               error: float) -> None:
        """Sources ``rows`` (their points relative to ``points``) of ``run``."""
        rows[:, 1:3] += self.size
        self.points.append(points)
        self.lines.append(lines)
        self.sources.append(rows)
        self.runs.extend([run] * len(rows))
        self.errors.extend([error] * len(rows))
        self.size += len(points)
        self.count += len(rows)


def _fitting(ranges: IntArray, room: int) -> int:
    """How many of the windows ``ranges`` (rows first, last, a, b) fit in ``room`` points
    (at least one)."""
    if not len(ranges):
        return 0
    reach = ranges[:, 1] + 1 - ranges[0, 0]  # the points up to each window's last
    return max(1, int(np.searchsorted(reach, room, side="right")))
