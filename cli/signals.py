"""Stop signals: SIGINT, SIGTERM, SIGHUP and SIGQUIT all stop a run the way Ctrl-C does.

Each raises :class:`Stopped` (a :class:`KeyboardInterrupt`) in the main thread, so the
``finally`` and ``except BaseException`` blocks on the way out run: the temporary output file
is removed, batch workers are stopped, and the command exits with 128 + the signal's number
(130, 143, 129, 131).  A signal that was ignored when the process started (``nohup`` ignores
SIGHUP) stays ignored.  A stop that arrives during an import is raised just after it (an
exception inside importlib would leave the import lock held).  Cleanup that must not be cut
short runs inside :func:`deferred`, which holds these signals back until it is done.
"""

from __future__ import annotations

import contextlib
import signal
from collections.abc import Iterator
from types import FrameType

__all__ = [
    "STOP_SIGNALS", "Stopped", "deferred", "forked", "handle_stop_signals", "signal_number",
]

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGQUIT)


class Stopped(KeyboardInterrupt):
    """A stop signal arrived; ``signum`` says which."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


def signal_number(stop: KeyboardInterrupt) -> int:
    """The signal behind ``stop`` (a plain KeyboardInterrupt is SIGINT)."""
    return getattr(stop, "signum", signal.SIGINT)


#: A stop that is held back (by :func:`deferred`, or an import), raised as soon as it may be.
_pending: list[int] = []
#: How many :func:`deferred` blocks are running.
_holding = [0]
#: How soon a stop held back by an import is tried again (seconds).
_RETRY_S = 0.01


def _importing(frame: FrameType | None) -> bool:
    """Whether ``frame`` runs inside importlib: an exception there could leave the global
    import lock held, and every thread that imports afterwards (the kernel loader) hangs."""
    while frame is not None:
        if frame.f_code.co_filename.startswith("<frozen importlib"):
            return True
        frame = frame.f_back
    return False


def _stop(signum: int, frame: FrameType | None) -> None:
    if _holding[0] or _importing(frame):
        _pending[:] = [signum]
        if not _holding[0]:
            signal.setitimer(signal.ITIMER_REAL, _RETRY_S)  # SIGALRM: _retry
        return
    _raise(signum)


def _raise(signum: int) -> None:
    _pending.clear()
    signal.setitimer(signal.ITIMER_REAL, 0)  # no retry left to fire (at exit, SIGALRM kills)
    raise Stopped(signum)


def _retry(_signum: int, frame: FrameType | None) -> None:
    if _pending:
        _stop(_pending[0], frame)


def handle_stop_signals() -> None:
    """Make every stop signal raise :class:`Stopped` (main thread of the command only)."""
    for signum in STOP_SIGNALS:
        if signal.getsignal(signum) is not signal.SIG_IGN:
            signal.signal(signum, _stop)
    signal.signal(signal.SIGALRM, _retry)


@contextlib.contextmanager
def deferred() -> Iterator[None]:
    """Hold the stop signals back while the block runs; one that arrived is raised as the
    block ends.  (The handler runs in the main thread whichever thread the system chose, so
    the signals are held here, not masked: a mask would only steer them to another thread.)"""
    _holding[0] += 1
    try:
        yield
    finally:
        _holding[0] -= 1
        if _pending and not _holding[0]:
            _raise(_pending[0])


def forked() -> None:
    """In a process just forked inside :func:`deferred`: stop holding the signals back (and
    raise a stop that is already pending)."""
    _holding[0] = 0
    if _pending:
        _raise(_pending[0])
