"""The standard streams of the command, made safe before it runs.

* A standard stream that the shell closed (``<&-``, ``>&-``, ``2>&-``) is given to
  ``/dev/null``: otherwise the first file the run opens would take its number, and whatever
  writes to that number (a message, a library's warning) would write into that file.  Python
  has already set ``sys.stdin``, ``sys.stdout`` or ``sys.stderr`` to None for it, which is how
  the run still knows that stdout was closed (:func:`subtraj.cli.files.standard_stream_closed`).
* stdout's errors name it, wherever they happen (``--help`` to a full disk).
* stderr carries the messages, as far as it takes them: a full (``2>/dev/full``), closed or
  gone stderr drops them instead of failing the run, so the exit status tells what happened to
  the output, not to the messages about it.  A stderr closed at the start is a stream to
  /dev/null (code that asks it whether it is a terminal gets an answer).
"""

from __future__ import annotations

import contextlib
import io
import os
import sys
from typing import Any

from subtraj.cli.output import NamedFile

__all__ = ["guard_standard_streams", "silence_stdout", "QuietWriter"]


class QuietWriter(io.RawIOBase):
    """The raw stream of a descriptor whose write errors are dropped (stderr's messages)."""

    def __init__(self, fd: int) -> None:
        super().__init__()
        self._fd = fd

    def writable(self) -> bool:
        return True

    def fileno(self) -> int:
        return self._fd

    def isatty(self) -> bool:
        try:
            return os.isatty(self._fd)
        except OSError:
            return False

    def write(self, data: Any) -> int:
        size = len(memoryview(data))
        try:
            return os.write(self._fd, data)
        except OSError:  # full, closed, gone, would block: the message is lost, the run
            return size  # goes on


def guard_standard_streams() -> None:
    """Fill closed standard descriptors with /dev/null, make stdout's errors name it, and
    make stderr quiet on errors."""
    for fd in (0, 1, 2):
        try:
            os.fstat(fd)
        except OSError:
            with contextlib.suppress(OSError):
                null = os.open(os.devnull, os.O_RDWR)
                if null != fd:
                    os.dup2(null, fd)
                    os.close(null)
    _name_stdout()
    stderr = sys.stderr
    fd = 2
    if stderr is not None:
        try:
            fd = stderr.fileno()
        except (AttributeError, OSError, ValueError):  # a test runner's stream: left alone
            return
        with contextlib.suppress(Exception):
            stderr.flush()
    # closed at the start, stderr is /dev/null now: a stream again, for the code that asks
    # it whether it is a terminal (sys.__stderr__ stays None)
    encoding = getattr(stderr, "encoding", None) or "utf-8"
    sys.stderr = io.TextIOWrapper(io.BufferedWriter(QuietWriter(fd)), encoding=encoding,
                                  errors="backslashreplace", line_buffering=True,
                                  write_through=True)


def _name_stdout() -> None:
    """stdout anew over a raw stream whose errors name it ('stdout'), wherever they happen
    (click's help on a full disk, a report, the program): the message says which stream."""
    stdout = sys.stdout
    if stdout is None:
        return
    try:
        fd = stdout.fileno()
        stdout.flush()
    except (AttributeError, OSError, ValueError):  # a test runner's stream: left alone
        return
    raw = NamedFile(fd, "wb", label="stdout", closefd=False)
    sys.stdout = io.TextIOWrapper(
        io.BufferedWriter(raw), encoding=getattr(stdout, "encoding", None) or "utf-8",
        errors=getattr(stdout, "errors", None) or "strict",
        line_buffering=bool(getattr(stdout, "line_buffering", False)))


def silence_stdout() -> None:
    """Point stdout at /dev/null: what is still buffered for it goes nowhere, quietly (the
    reader went away, or stdout failed and the run says so)."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (AttributeError, OSError, ValueError):  # stdout without a descriptor
        pass
