"""Windows certified in worker processes, on every core, for a big conversion.

The pipeline's windows are independent: each is fitted, walked and proven on its own
(:func:`subtraj.core.pipeline.certify_window`).  :class:`WindowWorkers` sends them, light
(:func:`~subtraj.core.pipeline.light_window`), to forked worker processes in turn and takes
the results back in the same order, so the writer and the output are exactly those of a
conversion in one process.  At most :data:`AHEAD` windows per worker are out at a time:
memory stays a few windows'.  The first few windows are certified in the parent, and the
workers start only if they were big (:data:`MIN_WINDOW_POINTS`): small windows cost more to
send than to certify.  A worker reads what it is sent in a thread of its own, so the
parent never waits on a worker that waits on the parent.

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
import os
import queue
import signal
import sys
import threading
from collections.abc import Iterable, Iterator
from types import TracebackType
from typing import Any

from subtraj.cli.processes import death, die_with, usable_cpus
from subtraj.cli.signals import deferred, forked
from subtraj.core.errors import SubtrajError
from subtraj.core.jit import ahead_of_time
from subtraj.core.job import Job
from subtraj.core.pipeline import Certified, certify_window, light_window
from subtraj.core.prepare import RunEnd, Window
from subtraj.core.toolpath import Verbatim

__all__ = ["WindowWorkers", "WorkerDied", "worker_count", "MIN_POINTS_PER_WORKER", "AHEAD",
           "MIN_WINDOW_POINTS", "PROBE_WINDOWS"]

#: A conversion is shared among workers only with at least this many points to fit per worker
#: (below, starting the workers and sending the windows cost more than they save).
MIN_POINTS_PER_WORKER = 40_000
#: Windows sent to one worker and not yet given back, at most.
AHEAD = 2
#: The workers start once the windows certified here hold :data:`PROBE_WINDOWS` times this
#: many points, this many or more on average, within the first :data:`PROBE_WINDOWS`
#: windows: smaller windows cost more to send and take back than they take to certify (a
#: program cut into short stretches by long moves runs slower in workers).
MIN_WINDOW_POINTS = 2000
PROBE_WINDOWS = 4

Event = Window | Verbatim | RunEnd


class WorkerDied(SubtrajError):
    """A worker process ended before it gave its window back."""


def worker_count(points: int) -> int:
    """How many worker processes a conversion with ``points`` points to fit should use (0:
    none, certify here): one per usable CPU, one per :data:`MIN_POINTS_PER_WORKER` points.
    ``SUBTRAJ_WORKERS=N`` sets it (0 or 1: none)."""
    asked = os.environ.get("SUBTRAJ_WORKERS", "")
    wanted = int(asked) if asked.isdigit() else min(usable_cpus(),
                                                    points // MIN_POINTS_PER_WORKER)
    if wanted < 2 or not hasattr(os, "fork") or not ahead_of_time():
        return 0
    import multiprocessing

    if multiprocessing.parent_process() is not None:  # a batch's worker: the batch shares
        return 0
    return wanted


class WindowWorkers:
    """Up to ``count`` forked workers for one conversion's ``job``: a
    :class:`~subtraj.core.pipeline.WindowMap`.  The first :data:`PROBE_WINDOWS` windows are
    certified here; the workers start after them if the windows are big enough
    (:data:`MIN_WINDOW_POINTS`), else every window is.  Use it as a context manager: leaving
    it stops the workers (at once after a failure or a stop signal)."""

    def __init__(self, job: Job, count: int) -> None:
        self.job = job
        self.count = count
        self._workers: list[tuple[Any, Any]] = []  # (process, the parent's end of its pipe)

    @property
    def started(self) -> int:
        """How many workers are running."""
        return len(self._workers)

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
        """Every event of ``events`` in order, each window with its certified output (None:
        certified by the caller, as it comes)."""
        ahead: collections.deque[tuple[Event, int | None]] = collections.deque()
        out = 0  # windows sent and not given back yet
        turn = 0
        probed: list[int] = []
        for event in events:
            if isinstance(event, Window) and not self._workers:
                if len(probed) == PROBE_WINDOWS:  # probed, and the windows are small
                    yield event, None
                    continue
                probed.append(len(event.points_mm))
                # big enough once they hold the points of PROBE_WINDOWS windows of the
                # smallest size that pays, at that size or more on average
                if sum(probed) < max(PROBE_WINDOWS, len(probed)) * MIN_WINDOW_POINTS:
                    yield event, None
                    continue
                self.start()
            if isinstance(event, Window):
                count = len(self._workers)
                while out >= AHEAD * count:
                    entry = ahead.popleft()
                    out -= entry[1] is not None
                    yield self._back(entry)
                self._send(turn, light_window(event))
                ahead.append((event, turn))
                out += 1
                turn = (turn + 1) % count
            elif ahead:
                ahead.append((event, None))
            else:
                yield event, None
        while ahead:
            yield self._back(ahead.popleft())

    def _send(self, worker: int, window: Window) -> None:
        process, conn = self._workers[worker]
        try:
            conn.send(window)
        except OSError:  # a broken pipe: it died
            raise self._died(process) from None

    def _back(self, entry: tuple[Event, int | None]) -> tuple[Event, Certified | None]:
        event, worker = entry
        if worker is None:
            return event, None
        process, conn = self._workers[worker]
        try:
            done = conn.recv()
        except (EOFError, OSError):
            raise self._died(process) from None
        if isinstance(done, BaseException):  # a bug in the worker: raised here, as it was
            raise done
        assert isinstance(done, Certified)
        return event, done

    @staticmethod
    def _died(process: Any) -> WorkerDied:
        process.join(5.0)
        return WorkerDied(f"{death(process.exitcode)} while converting")


def _serve(conn: Any, parent: int, job: Job) -> None:
    """A worker: certify each window it is sent and send the result back, until it is sent
    None or the parent is gone."""
    try:
        forked()
    except KeyboardInterrupt:  # a stop that reached the parent as it forked: the parent's
        os._exit(1)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C: the parent stops the workers
    for signum in (signal.SIGTERM, signal.SIGHUP, signal.SIGQUIT):
        signal.signal(signum, signal.SIG_DFL)
    die_with(parent, signal.SIGKILL)  # it holds nothing to clean up
    windows: queue.SimpleQueue[Window | None] = queue.SimpleQueue()
    threading.Thread(target=_read, args=(conn, windows), daemon=True).start()
    while (window := windows.get()) is not None:
        try:
            done: Certified | BaseException = certify_window(window, job, streams=False)
        except Exception as error:  # noqa: BLE001 - the parent raises it, as if it were here
            done = error
        try:
            conn.send(done)
        except Exception as error:  # noqa: BLE001 - could not be pickled: its text, then
            conn.send(RuntimeError(f"{type(error).__name__} in a window worker: {error}"))


def _read(conn: Any, windows: queue.SimpleQueue[Window | None]) -> None:
    """Read what the parent sends as it comes (so its sends never wait on this worker's)."""
    try:
        while True:
            window = conn.recv()
            windows.put(window)
            if window is None:
                return
    except (EOFError, OSError):  # the parent is gone
        windows.put(None)
