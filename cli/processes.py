"""What the CLI's worker processes share (a batch's, one per input; a conversion's, a window
at a time): the CPUs there are, a worker that dies with its parent, and what to say of a
worker that died."""

from __future__ import annotations

import contextlib
import os
import signal
import sys

from subtraj.cli.main import EXIT_SIGNAL_BASE

__all__ = ["usable_cpus", "die_with", "death"]

#: prctl(2): the signal a process gets when its parent dies.
_PR_SET_PDEATHSIG = 1


def usable_cpus() -> int:
    """The CPUs this process may run on (its affinity mask where the system has one)."""
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def die_with(parent: int, signum: int) -> None:
    """Linux: send this worker ``signum`` when its parent dies, however it dies (and at once
    if it is already gone)."""
    if sys.platform != "linux":  # pragma: no cover
        return
    with contextlib.suppress(Exception):  # best effort: the parent stops its workers itself
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signum)
    if os.getppid() != parent:  # the parent died before prctl took effect
        os.kill(os.getpid(), signum)


def death(exitcode: int | None) -> str:
    """What to say of a worker that ended with ``exitcode`` (multiprocessing's: -N for a
    signal) before it reported."""
    if exitcode is not None and exitcode < 0:
        name = signal.Signals(-exitcode).name
        hint = "; out of memory?" if -exitcode == signal.SIGKILL else ""
        return f"worker died (signal {-exitcode}, {name}{hint})"
    if exitcode is not None and exitcode > EXIT_SIGNAL_BASE:
        with contextlib.suppress(ValueError):
            return f"worker stopped by {signal.Signals(exitcode - EXIT_SIGNAL_BASE).name}"
    return f"worker died (exit status {exitcode})"
