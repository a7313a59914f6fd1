"""Windows certified in worker processes, on every core, for a big conversion.

The pipeline's windows are independent: each is fitted, walked and proven on its own
(:func:`subtraj.core.pipeline.certify_window`).  :class:`WindowWorkers` sends them, light
(:func:`~subtraj.core.pipeline.light_window`), to forked worker processes in turn and takes
the results back in the same order, so the writer and the output are exactly those of a
conversion in one process.  Windows go in batches of about :data:`BATCH_POINTS` points (a
CAM program's many short runs make many small windows, which cost more to send one by one
than to certify), and at most :data:`AHEAD` batches per worker are out at a time: memory
stays a few batches'.  The batch stage (:mod:`subtraj.core.batch`) sends its groups as
tasks instead (:meth:`WindowWorkers.ordered`): a group's windows as flat arrays in one
message, their certified records back in another.  A worker reads what it is sent in a
thread of its own, so the parent never waits on a worker that waits on the parent.

Workers share nothing but what they are sent.  They ignore SIGINT (the parent handles it and
stops them), and on Linux die with the parent however it dies, so a stopped or killed
conversion leaves no process behind.  A worker that dies (the out-of-memory killer, say)
fails the conversion with exit status 2 and says how it died.  Workers are used only where
``fork`` exists, the kernels were built ahead of time (numba's threads must not be forked),
the process is not itself a worker (a batch's), and the job is big: :func:`worker_count`.
"""

from __future__ import annotations

import collections
import contextlib
import importlib
import os
import queue
import signal
import sys
import threading
from collections.abc import Iterable, Iterator
from types import TracebackType
from typing import Any

import click

from subtraj.cli.processes import death, die_with, usable_cpus
from subtraj.cli.signals import deferred, forked
from subtraj.core.errors import SubtrajError
from subtraj.core.jit import ahead_of_time
from subtraj.core.job import Job
from subtraj.core.pipeline import Certified, certify_window, light_run, light_window
from subtraj.core.prepare import RunEnd, Window
from subtraj.core.toolpath import Run, Verbatim

__all__ = ["WindowWorkers", "WorkerDied", "worker_count", "asked_workers",
           "MIN_POINTS_PER_WORKER", "AHEAD",
           "BATCH_POINTS",
           "MAX_WAITING"]

#: A conversion is shared among workers only with at least this many points to fit per worker
#: (below, starting the workers and sending the windows cost more than they save).
MIN_POINTS_PER_WORKER = 40_000
#: Batches sent to one worker and not yet given back, at most.
AHEAD = 2
#: Points of the windows of one batch (a window bigger than that is a batch of its own).
BATCH_POINTS = 8192
#: Events (verbatim lines, run ends) held back behind windows still out, at most.
MAX_WAITING = 4096

Event = Window | Verbatim | RunEnd


class WorkerDied(SubtrajError):
    """A worker process ended before it gave its window back."""


def worker_count(points: int) -> int:
    """How many worker processes a conversion with ``points`` points to fit should use (0:
    none, certify here): one per usable CPU, one per :data:`MIN_POINTS_PER_WORKER` points.
    ``SUBTRAJ_WORKERS=N`` sets it (0 or 1: none), at most one per usable CPU; a value that is
    not a whole number of 0 or more is named on stderr, and the default holds."""
    cpus = usable_cpus()
    asked = asked_workers(os.environ.get("SUBTRAJ_WORKERS"))
    wanted = min(cpus, points // MIN_POINTS_PER_WORKER) if asked is None else min(asked, cpus)
    if wanted < 2 or not hasattr(os, "fork") or not ahead_of_time():
        return 0
    import multiprocessing  # only here: a small conversion does without its import

    if multiprocessing.parent_process() is not None:  # a batch's worker: the batch shares
        return 0
    return wanted


def asked_workers(value: str | None) -> int | None:
    """The number of workers ``SUBTRAJ_WORKERS`` asks for (None: unset, empty or not a whole
    number of 0 or more, which is said on stderr)."""
    if value is None or not value.strip():
        return None
    text = value.strip()
    if text.isdigit() and text.isascii():
        return int(text)
    click.echo(f"subtraj: warning: SUBTRAJ_WORKERS={value!r} is not a number of worker "
               "processes (0 or more); one per CPU is used", err=True)
    return None


class WindowWorkers:
    """``count`` forked workers for one conversion's ``job``: a
    :class:`~subtraj.core.pipeline.WindowMap` (they start when the first windows come).  Use
    it as a context manager: leaving it stops the workers (at once after a failure or a stop
    signal)."""

    def __init__(self, job: Job, count: int) -> None:
        self.job = job
        self.count = count
        self._workers: list[tuple[Any, Any]] = []  # (process, the parent's end of its pipe)

    def start(self) -> None:
        """Fork the workers."""
        import multiprocessing

        context: Any = multiprocessing.get_context("fork")
        for stream in (sys.stdout, sys.stderr):  # a worker must not write a copy of their
            with contextlib.suppress(Exception):  # buffers when it ends
                stream.flush()
        try:
            for number in range(self.count):
                with deferred():  # a stop now would leave a worker unrecorded
                    conn, child_conn = context.Pipe()
                    process = context.Process(target=_serve, daemon=True,
                                              name=f"subtraj-window-worker-{number}",
                                              args=(child_conn, os.getpid(), self.job))
                    try:
                        process.start()
                    finally:
                        child_conn.close()
                    self._workers.append((process, conn))
        except BaseException:
            self.close(failed=True)
            raise

    def __enter__(self) -> WindowWorkers:
        return self

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None,
                 trace: TracebackType | None) -> None:
        self.close(failed=kind is not None)

    def close(self, *, failed: bool = False) -> None:
        """Stop the workers: tell them to end, or after a failure kill them; wait for them."""
        workers, self._workers = self._workers, []
        with deferred():
            for process, conn in workers:
                if failed:
                    process.kill()
                else:
                    try:
                        conn.send(None)
                    except OSError:  # it is gone already
                        pass
            for process, conn in workers:
                process.join()
                conn.close()

    def __call__(self, events: Iterable[Event],
                 job: Job) -> Iterator[tuple[Event, Certified | None]]:
        """Every event of ``events`` in order, each window with its certified output."""
        count = self.count
        ahead: collections.deque[tuple[Event, int | None]] = collections.deque()  # batch no.
        sending: list[Window] = []  # the batch being filled
        points = 0
        sent = 0  # batches sent
        taken: dict[int, collections.deque[Certified | BaseException]] = {}  # batch -> results
        for event in events:
            if not isinstance(event, Window):
                if not ahead:
                    yield event, None
                    continue
                ahead.append((event, None))
                if len(ahead) > MAX_WAITING:  # a long stretch of verbatim lines: the batch
                    if sending:  # goes now, and what waits on it is given back
                        self._send(sent % count, sending)
                        sent, sending, points = sent + 1, [], 0
                    while ahead:
                        yield self._back(ahead.popleft(), taken, count)
                continue
            if not self._workers:  # the first window: the workers start
                self.start()
            if sending and points + len(event.points_mm) > BATCH_POINTS:
                self._send(sent % count, sending)
                sent, sending, points = sent + 1, [], 0
            # what is ready first (an event with no window before it), then the oldest batch
            # while too many are out
            while ahead and (ahead[0][1] is None or sent - ahead[0][1] >= AHEAD * count):
                yield self._back(ahead.popleft(), taken, count)
            sending.append(event)
            points += len(event.points_mm)
            ahead.append((event, sent))
        if sending:
            self._send(sent % count, sending)
        while ahead:
            yield self._back(ahead.popleft(), taken, count)

    def ordered(self, function: str, tasks: Iterable[tuple[Any, tuple[Any, ...] | None]]
                ) -> Iterator[tuple[Any, Any]]:
        """``(key, function(*arguments))`` for each ``(key, arguments)`` of ``tasks``, in
        order, the calls made by the workers in turn (a
        :class:`~subtraj.core.batch.stage.TaskMap`; ``function`` is ``"module:name"``, found
        in the worker, the arguments go as arrays).  At most :data:`AHEAD` tasks per worker
        are out at a time; a key without arguments waits behind them (at most
        :data:`MAX_WAITING`)."""
        count = self.count
        ahead: collections.deque[tuple[Any, int | None]] = collections.deque()
        sent = 0
        for key, arguments in tasks:
            if arguments is None:
                if not ahead:
                    yield key, None
                    continue
                ahead.append((key, None))
                while len(ahead) > MAX_WAITING:
                    yield self._task_back(ahead.popleft())
                continue
            if not self._workers:  # the first task: the workers start
                self.start()
            while ahead and (ahead[0][1] is None or sent - ahead[0][1] >= AHEAD * count):
                yield self._task_back(ahead.popleft())
            process, conn = self._workers[sent % count]
            try:
                conn.send(("call", function, arguments))
            except OSError:  # a broken pipe: it died
                raise self._died(process) from None
            ahead.append((key, sent))
            sent += 1
        while ahead:
            yield self._task_back(ahead.popleft())

    def _task_back(self, entry: tuple[Any, int | None]) -> tuple[Any, Any]:
        """A task's result, from its worker (each gives its results in the order sent)."""
        key, number = entry
        if number is None:
            return key, None
        process, conn = self._workers[number % self.count]
        try:
            done = conn.recv()
        except (EOFError, OSError):
            raise self._died(process) from None
        if isinstance(done, BaseException):  # a bug in the worker: raised here, as it was
            raise done
        return key, done

    def _send(self, worker: int, windows: list[Window]) -> None:
        process, conn = self._workers[worker]
        try:
            conn.send(_light_batch(windows))
        except OSError:  # a broken pipe: it died
            raise self._died(process) from None

    def _back(self, entry: tuple[Event, int | None],
              taken: dict[int, collections.deque[Certified | BaseException]],
              count: int) -> tuple[Event, Certified | None]:
        event, batch = entry
        if batch is None:
            return event, None
        if batch not in taken:  # batches come back from each worker in the order sent
            process, conn = self._workers[batch % count]
            try:
                taken[batch] = collections.deque(conn.recv())
            except (EOFError, OSError):
                raise self._died(process) from None
        results = taken[batch]
        done = results.popleft()
        if not results:
            del taken[batch]
        if isinstance(done, BaseException):  # a bug in the worker: raised here, as it was
            raise done
        return event, done

    @staticmethod
    def _died(process: Any) -> WorkerDied:
        process.join(5.0)
        return WorkerDied(f"{death(process.exitcode)} while converting")


def _light_batch(windows: list[Window]) -> list[Window]:
    """The windows as a worker gets them: the windows of one run share one light run (pickle
    sends a shared object once)."""
    light: dict[int, Run] = {}  # by the id of the run, alive for the whole list
    batch = []
    for window in windows:
        run = light.get(id(window.run))
        if run is None:
            run = light[id(window.run)] = light_run(window.run)
        batch.append(light_window(window, run))
    return batch


def _serve(conn: Any, parent: int, job: Job) -> None:
    """A worker: certify each batch of windows it is sent and send the results back (a
    result, or the exception that stopped a window, per window), until it is sent None or
    the parent is gone."""
    try:
        forked()
    except KeyboardInterrupt:  # a stop that reached the parent as it forked: the parent's
        os._exit(1)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C: the parent stops the workers
    for signum in (signal.SIGTERM, signal.SIGHUP, signal.SIGQUIT):
        signal.signal(signum, signal.SIG_DFL)
    die_with(parent, signal.SIGKILL)  # it holds nothing to clean up
    batches: queue.SimpleQueue[Any] = queue.SimpleQueue()
    threading.Thread(target=_read, args=(conn, batches), daemon=True).start()
    while (batch := batches.get()) is not None:
        if isinstance(batch, tuple):  # a task: ("call", "module:name", arguments)
            _, name, arguments = batch
            try:
                module, attribute = name.split(":")
                result = getattr(importlib.import_module(module), attribute)(*arguments)
            except Exception as error:  # noqa: BLE001 - the parent raises it at its task
                result = error
            conn.send(result)
            continue
        done: list[Certified | BaseException] = []
        for window in batch:
            try:
                done.append(certify_window(window, job, streams=False))
            except Exception as error:  # noqa: BLE001 - the parent raises it at its window
                done.append(error)
        try:
            conn.send(done)
        except Exception as error:  # noqa: BLE001 - could not be pickled: its text, then
            conn.send([RuntimeError(f"{type(error).__name__} in a window worker: {error}")]
                      * len(batch))


def _read(conn: Any, batches: queue.SimpleQueue[Any]) -> None:
    """Read what the parent sends as it comes (so its sends never wait on this worker's)."""
    try:
        while True:
            batch = conn.recv()
            batches.put(batch)
            if batch is None:
                return
    except (EOFError, OSError):  # the parent is gone
        batches.put(None)

