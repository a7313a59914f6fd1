"""The pipeline for G-code blocks, windows in batches: :func:`convert_batched`.

:func:`subtraj.core.pipeline.convert` takes a run's windows one at a time, and each costs
some 0.2 ms of Python around its compiled kernels; a CAM program of thousands of short runs
(corners, rapids, retracts between them) pays that thousands of times.  Here the items are
gathered into groups of about :data:`~subtraj.core.batch.group.GROUP_POINTS` points
(:class:`~subtraj.core.batch.group.Group`), and each group goes through the stages as flat
arrays, one compiled call a stage:

* prepare: windows cut and graded (:func:`~subtraj.core.batch.prepare_kernel.prepare_windows`;
  the :class:`~subtraj.core.prepare.windows.Preparer` cuts the runs that are not whole
  straight moves, as index ranges);
* budget: one :func:`~subtraj.core.budget.budget_for` per kind of window
  (:func:`~subtraj.core.batch.budgets.window_budgets`);
* fit, plan and prove: :func:`~subtraj.core.batch.certify_kernel.certify_windows`;
* write: each stretch of runs with nothing between them goes to the writer as one
  :class:`~subtraj.core.batch.pieces.PieceTable` (:class:`~subtraj.core.batch.emit.Emitter`).

A window the kernels leave alone (or whose budget or feed is refused, or that is closed) goes
through the per-window path (:func:`~subtraj.core.pipeline.certify_window`) in its place, so
errors are raised where and as that path raises them.  The output is byte for byte
:func:`~subtraj.core.pipeline.convert`'s.  Memory is one group.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from typing import Any

import numpy as np

from subtraj.core.batch.budgets import window_budgets
from subtraj.core.batch.certify_kernel import (
    DONE,
    FALLBACK,
    L_BACKTRACK,
    L_BLOCK_SAFETY,
    L_DENSE,
    L_DENSIFY_ROUNDS,
    L_MAX_LEVEL,
    L_MAX_VERTICES,
    L_REPEAT,
    L_STRAIGHT,
    LIMITS,
    R_HIGH,
    R_LOW,
    R_START,
    R_WINDOW,
    RECORD,
    V_BLEND,
    V_BOUND,
    VALUES,
    certify_windows,
)
from subtraj.core.batch.emit import _NO_RECORDS, Emitter, Records, Windows
from subtraj.core.batch.group import Group
from subtraj.core.batch.pieces import TableSink
from subtraj.core.batch.prepare_kernel import (
    SOURCE,
    W_OWN_A,
    W_OWN_B,
    W_SOURCE,
    W_START,
    WINDOW_FIELDS,
    prepare_windows,
)
from subtraj.core.certify.check import BLOCK_SAFETY, DENSE_MM, DENSIFY_ROUNDS
from subtraj.core.certify.pairs_kernel import BACKTRACK
from subtraj.core.curves.levels import MAX_VERTICES
from subtraj.core.errors import SubtrajError
from subtraj.core.geometry import REPEAT_MM
from subtraj.core.jit import ahead_of_time, compiled
from subtraj.core.job import MAX_LEVEL, Job
from subtraj.core.prepare.spacing import GROWTH
from subtraj.core.prepare.windows import OVERLAP_POINTS, STRAIGHT_MM, WINDOW_POINTS, Preparer
from subtraj.core.toolpath import FloatArray, Item, Verbatim

__all__ = ["convert_batched", "batchable"]


def batchable(job: Job, sink: object) -> bool:
    """Whether :func:`convert_batched` does ``job`` into ``sink``: G-code in, G-code blocks
    at one feed out (adaptive levels, no servo stream), a sink that takes tables, and kernels
    built ahead of time."""
    from subtraj.core.pipeline import writes_blocks
    from subtraj.core.servo import streams_servo

    curve = job.curve
    return (job.source.programmed and writes_blocks(job) and not streams_servo(job)
            and curve.scheme == "nonuniform" and curve.adaptive and curve.level is None
            and isinstance(sink, TableSink) and ahead_of_time())


def convert_batched(items: Iterable[Item], job: Job, sink: Any) -> Any:
    """:func:`subtraj.core.pipeline.convert` of a :func:`batchable` job, in groups."""
    from subtraj.core.pipeline import Summary

    summary = Summary()
    prepare = compiled(prepare_windows, check=False)
    certify = compiled(certify_windows, check=False)
    assert prepare is not None and certify is not None
    preparer = Preparer(job)
    emitter = Emitter(job, sink, summary)
    group = Group()
    for item in items:
        if type(item) is Verbatim:
            if group.count:
                group.events.append(item)
            else:
                emitter.verbatim(item)
            continue
        try:
            group.add(item, preparer, job.source.programmed)
        except SubtrajError:
            _pass(group, job, emitter, prepare, certify)  # what came before goes first
            raise
        if group.full:
            _pass(group, job, emitter, prepare, certify)
            group = Group()
    _pass(group, job, emitter, prepare, certify)
    emitter.flush()
    return summary


def _pass(group: Group, job: Job, emitter: Emitter, prepare: Callable[..., int],
          certify: Callable[..., int]) -> None:
    """One group through the stages into the sink."""
    if not group.count:  # verbatim blocks, and the ends of runs whose windows went before
        emitter.group(group, _NO_WINDOWS, _NO_RECORDS, np.zeros((0, 1)),
                      np.zeros(0, dtype=np.int64), [])
        return
    windows = _prepared(group, job, prepare)
    feeds: list[float] = []
    known: dict[int, float] = {}
    for run in group.runs:
        feed = known.get(id(run))
        if feed is None:
            try:
                feed = job.run_feed_mm_min(run.feed_mm_min)
            except SubtrajError:  # the per-window path raises it, in its place
                feed = math.nan
            known[id(run)] = feed
        feeds.append(feed)
    max_abs = np.maximum.reduceat(np.abs(windows.points).max(axis=1), windows.starts[:-1])
    errors = np.array(group.errors)[windows.source]
    params, decimals, fallback = window_budgets(
        job, group.runs, [None if math.isnan(f) else f for f in feeds], windows.source,
        errors, max_abs)
    if group.closed:
        fallback |= np.isin(windows.source, np.fromiter(group.closed, dtype=np.int64))
    records = _certified(windows, params, fallback, certify)
    emitter.group(group, windows, records, params, decimals, feeds)


def _limits() -> FloatArray:
    """The constants of :func:`certify_windows` (``L_*``), from where they are defined."""
    limits = np.empty(LIMITS)
    limits[L_MAX_LEVEL] = MAX_LEVEL
    limits[L_MAX_VERTICES] = MAX_VERTICES
    limits[L_BLOCK_SAFETY] = BLOCK_SAFETY
    limits[L_BACKTRACK] = BACKTRACK
    limits[L_DENSIFY_ROUNDS] = DENSIFY_ROUNDS
    limits[L_REPEAT] = REPEAT_MM
    limits[L_STRAIGHT] = STRAIGHT_MM
    limits[L_DENSE] = DENSE_MM
    return limits


def _more(array: np.ndarray, used: int) -> np.ndarray:
    """``array`` twice as long, its first ``used`` rows kept."""
    bigger = np.empty((2 * len(array) + 64,) + array.shape[1:], dtype=array.dtype)
    bigger[:used] = array[:used]
    return bigger


def _prepared(group: Group, job: Job, kernel: Callable[..., int]) -> Windows:
    """The windows of a group's sources (:func:`prepare_windows`)."""
    points = np.ascontiguousarray(np.concatenate(group.points), dtype=np.float64)
    lines = np.ascontiguousarray(np.concatenate(group.lines), dtype=np.int64)
    sources = np.ascontiguousarray(np.concatenate(group.sources), dtype=np.int64)
    assert sources.shape[1] == SOURCE
    dims = points.shape[1]
    angle = job.curve.corner_angle_deg
    limit = math.cos(math.radians(angle))
    out_points = np.empty((2 * len(points) + 64, dims))
    out_lines = np.empty(len(out_points), dtype=np.int64)
    out_windows = np.empty((2 * len(sources) + 16, WINDOW_FIELDS), dtype=np.int64)
    used = np.zeros(2, dtype=np.int64)
    first = 0
    while True:
        first = kernel(points, lines, sources, limit, angle < 180.0, REPEAT_MM, GROWTH,
                       WINDOW_POINTS, OVERLAP_POINTS, first, out_points, out_lines,
                       out_windows, used)
        if first == len(sources):
            break
        out_points = _more(out_points, int(used[0]))
        out_lines = _more(out_lines, int(used[0]))
        out_windows = _more(out_windows, int(used[1]))
    table = out_windows[: used[1]]
    return Windows(out_points[: used[0]], out_lines[: used[0]],
                   np.append(table[:, W_START], used[0]),
                   np.ascontiguousarray(table[:, [W_OWN_A, W_OWN_B]]), table[:, W_SOURCE].copy())


def _certified(windows: Windows, params: FloatArray, fallback: np.ndarray,
               kernel: Callable[..., int]) -> Records:
    """Every window certified by :func:`certify_windows`, or marked for the per-window
    path."""
    count = len(windows.own)
    status = np.where(fallback, FALLBACK, DONE).astype(np.int64)
    out_points = np.empty((len(windows.points) + 64, windows.points.shape[1]))
    out_records = np.empty((count + 16, RECORD), dtype=np.int64)
    out_values = np.empty((count + 16, VALUES))
    used = np.zeros(4, dtype=np.int64)
    limits = _limits()
    first = 0
    while True:
        first = kernel(windows.points, windows.starts, windows.own, params, limits, first,
                       out_points, out_records, out_values, status, used)
        if first == count:
            break
        out_points = _more(out_points, int(used[0]))
        out_records = _more(out_records, int(used[1]))
        out_values = _more(out_values, int(used[1]))
    table = out_records[: used[1]]
    values = out_values[: used[1]]
    return Records(status, out_points[: used[0]], np.append(table[:, R_START], used[0]),
                   table[:, R_WINDOW].copy(), table[:, R_LOW].copy(), table[:, R_HIGH].copy(),
                   values[:, V_BOUND].copy(), values[:, V_BLEND].copy(), int(used[2]),
                   int(used[3]))


_NO_WINDOWS = Windows(np.zeros((0, 3)), np.zeros(0, dtype=np.int64),
                      np.zeros(1, dtype=np.int64), np.zeros((0, 2), dtype=np.int64),
                      np.zeros(0, dtype=np.int64))
