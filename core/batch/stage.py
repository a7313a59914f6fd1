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
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from typing import Any, Protocol, TypeVar, runtime_checkable

import numpy as np

from subtraj.core.batch.budgets import window_budgets
from subtraj.core.batch.certify_kernel import (
    DONE,
    FALLBACK,
    L_BACKTRACK,
    L_BLOCK_SAFETY,
    L_DENSE,
    L_DENSIFY_ROUNDS,
    L_KEEP_STEPS,
    L_MAX_LEVEL,
    L_MAX_VERTICES,
    L_REPEAT,
    L_STRAIGHT,
    LIMITS,
    PARAMS,
    R_HIGH,
    R_LOW,
    R_START,
    R_WINDOW,
    RECORD,
    V_BLEND,
    V_BOUND,
    V_END_FIRST,
    V_END_LAST,
    VALUES,
    certify_windows,
)
from subtraj.core.batch.emit import NO_RECORDS as _NO_RECORDS
from subtraj.core.batch.emit import Emitter, Records, Windows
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
from subtraj.core.budget import RESOLUTION
from subtraj.core.certify.check import BLOCK_SAFETY, DENSE_MM, DENSIFY_ROUNDS, KEEP_STEPS
from subtraj.core.certify.pairs_kernel import BACKTRACK
from subtraj.core.curves.levels import MAX_VERTICES
from subtraj.core.errors import SubtrajError
from subtraj.core.geometry import REPEAT_MM
from subtraj.core.jit import ahead_of_time, compiled
from subtraj.core.job import MAX_LEVEL, Job
from subtraj.core.prepare.spacing import GROWTH
from subtraj.core.prepare.windows import OVERLAP_POINTS, STRAIGHT_MM, WINDOW_POINTS, Preparer
from subtraj.core.toolpath import FloatArray, IntArray, Item, Verbatim

__all__ = ["convert_batched", "batchable", "certify_arrays", "TaskMap", "CERTIFY_TASK"]

_K = TypeVar("_K")


def batchable(job: Job, sink: object) -> bool:
    """Whether :func:`convert_batched` does ``job`` into ``sink``: G-code in, G-code blocks
    at one feed out (adaptive levels, no servo stream, a planner without a junction rule), a
    sink that takes tables, and kernels built ahead of time.  A tolerance float64 resolves
    at no coordinate goes window by window: the first window refuses it before an arc is
    sampled that finely."""
    from subtraj.core.pipeline import writes_blocks
    from subtraj.core.servo import streams_servo

    curve = job.curve
    return (job.source.programmed and writes_blocks(job) and not streams_servo(job)
            and curve.tolerance_mm > 100.0 * RESOLUTION
            and curve.scheme == "nonuniform" and curve.adaptive and curve.level is None
            and job.output.controller.junction_deviation_mm is None
            and isinstance(sink, TableSink) and ahead_of_time())


@runtime_checkable
class TaskMap(Protocol):
    """Runs tasks elsewhere (worker processes), giving their results back in order."""

    def ordered(self, function: str, tasks: Iterable[tuple[_K, tuple[Any, ...] | None]]
                ) -> Iterator[tuple[_K, Any]]:
        """``(key, function(*arguments))`` for each ``(key, arguments)`` of ``tasks``, in
        order (``(key, None)`` where the arguments are None); ``tasks`` is read ahead.
        function : ``"module:name"`` (found where the task runs: no code is sent)."""
        ...


#: The task of a group, by name (:class:`TaskMap`).
CERTIFY_TASK = f"{__name__}:certify_arrays"


@dataclass
class _Ready:
    """A group prepared and budgeted, its windows to certify (or the error that stopped the
    items after it, raised in its place)."""

    group: Group
    windows: Windows
    params: FloatArray
    decimals: IntArray
    fallback: np.ndarray
    feeds: list[float]
    error: SubtrajError | None = None

    def task(self) -> tuple[Any, ...] | None:
        """The arguments of :func:`certify_arrays` (None: nothing to certify)."""
        if not len(self.windows.own):
            return None
        windows = self.windows
        return (windows.points, windows.starts, windows.own, self.params, self.fallback)


def convert_batched(items: Iterable[Item], job: Job, sink: Any, *,
                    tasks: TaskMap | None = None) -> Any:
    """:func:`subtraj.core.pipeline.convert` of a :func:`batchable` job, in groups; tasks :
    where the groups' windows are certified (None: here)."""
    from subtraj.core.pipeline import Summary

    summary = Summary()
    emitter = Emitter(job, sink, summary)
    ready = ((prepared, prepared.task()) for prepared in _groups(items, job))
    done: Iterator[tuple[_Ready, Records | None]]
    if tasks is None:
        done = ((prepared, None if task is None else certify_arrays(*task))
                for prepared, task in ready)
    else:
        done = tasks.ordered(CERTIFY_TASK, ready)
    for prepared, records in done:
        emitter.group(prepared.group, prepared.windows,
                      _NO_RECORDS if records is None else records, prepared.params,
                      prepared.decimals, prepared.feeds)
        if prepared.error is not None:
            emitter.flush()
            raise prepared.error
    emitter.flush()
    return summary


def _groups(items: Iterable[Item], job: Job) -> Iterator[_Ready]:
    """The items in prepared groups, in order; an error of the Preparer ends the last group
    (raised after what came before it)."""
    prepare = compiled(prepare_windows, check=False)
    assert prepare is not None
    preparer = Preparer(job)
    group = Group()
    for item in items:
        if isinstance(item, Verbatim):
            group.events.append(item)
        else:
            adding = group.add(item, preparer, job.source.programmed)
            try:
                while True:
                    yield _ready(next(adding), job, prepare)
            except StopIteration as stop:
                group = stop.value
            except SubtrajError as error:
                ready = _ready(group, job, prepare)
                ready.error = error
                yield ready
                return
        if group.full:
            yield _ready(group, job, prepare)
            group = Group()
    if group.events:
        yield _ready(group, job, prepare)


def _ready(group: Group, job: Job, prepare: Callable[..., int]) -> _Ready:
    """``group``'s windows and their budgets."""
    if not group.count:  # verbatim blocks, and the ends of runs whose windows went before
        return _Ready(group, _NO_WINDOWS, np.zeros((0, PARAMS)), np.zeros(0, dtype=np.int64),
                      np.zeros(0, dtype=bool), [])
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
    return _Ready(group, windows, params, decimals, fallback, feeds)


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
    limits[L_KEEP_STEPS] = KEEP_STEPS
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


def certify_arrays(points: FloatArray, starts: IntArray, own: IntArray, params: FloatArray,
                   fallback: np.ndarray) -> Records:
    """Every window of a batch certified by :func:`certify_windows` (the arrays of
    :class:`~subtraj.core.batch.emit.Windows`, each window's budget ``params`` (K, PARAMS)),
    or marked for the per-window path (``fallback`` (K,) bool, and what the kernel leaves)."""
    kernel = compiled(certify_windows, check=False)
    assert kernel is not None
    count = len(own)
    status = np.where(fallback, FALLBACK, DONE).astype(np.int64)
    out_points = np.empty((len(points) + 64, points.shape[1]))
    out_records = np.empty((count + 16, RECORD), dtype=np.int64)
    out_values = np.empty((count + 16, VALUES))
    used = np.zeros(4, dtype=np.int64)
    limits = _limits()
    first = 0
    while True:
        first = kernel(points, starts, own, params, limits, first, out_points, out_records,
                       out_values, status, used)
        if first == count:
            break
        out_points = _more(out_points, int(used[0]))
        out_records = _more(out_records, int(used[1]))
        out_values = _more(out_values, int(used[1]))
    table = out_records[: used[1]]
    values = out_values[: used[1]]
    return Records(status, out_points[: used[0]], np.append(table[:, R_START], used[0]),
                   table[:, R_WINDOW].copy(), table[:, R_LOW].copy(), table[:, R_HIGH].copy(),
                   values[:, V_BOUND].copy(), values[:, V_BLEND].copy(),
                   np.ascontiguousarray(values[:, [V_END_FIRST, V_END_LAST]]), int(used[2]),
                   int(used[3]))


_NO_WINDOWS = Windows(np.zeros((0, 3)), np.zeros(0, dtype=np.int64),
                      np.zeros(1, dtype=np.int64), np.zeros((0, 2), dtype=np.int64),
                      np.zeros(0, dtype=np.int64))
