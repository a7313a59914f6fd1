"""What the tests that stop, kill and watch processes share: the signals this test run
ignores (a child inherits them ignored, so they cannot stop it: ``nohup`` ignores SIGHUP, a
background job of a non-interactive shell SIGINT), waiting for a marker instead of for a
while, and the processes and files to look at."""

from __future__ import annotations

import fcntl
import os
import signal
import struct
import termios
import time
from collections.abc import Callable
from pathlib import Path

import pytest

#: Long enough for any process of these tests to reach its marker or to end.
PATIENCE_S = 60.0


def ignored_signals() -> set[int]:
    """The signals this process ignores, which every process it starts inherits ignored (a
    child's handlers are reset at exec, its ignored signals are not)."""
    try:
        with open("/proc/self/status") as status:
            mask = next(int(line.split()[1], 16) for line in status
                        if line.startswith("SigIgn:"))
    except (OSError, StopIteration):  # pragma: no cover - not Linux
        return {s for s in signal.Signals if signal.getsignal(s) is signal.SIG_IGN}
    return {number for number in range(1, 65) if mask & (1 << (number - 1))}


def skip_if_ignored(signum: int) -> None:
    """Skip a test that stops a child with ``signum`` where this run ignores it."""
    if signum in ignored_signals():
        name = signal.Signals(signum).name
        pytest.skip(f"{name} is ignored by this test run (nohup, or a background job), and so "
                    "by the processes it starts: it cannot stop them")


def wait_for(condition: Callable[[], object], what: str) -> object:
    """The first true value of ``condition()``, polled until :data:`PATIENCE_S` is up."""
    deadline = time.monotonic() + PATIENCE_S
    while time.monotonic() < deadline:
        found = condition()
        if found:
            return found
        time.sleep(0.005)
    raise AssertionError(f"timed out waiting for {what}")


def unread_bytes(fd: int) -> int:
    """How many bytes written into the pipe ``fd`` (its writing end) are not read yet."""
    return int(struct.unpack("i", fcntl.ioctl(fd, termios.FIONREAD, b"\0\0\0\0"))[0])


def temporary_files(folder: Path) -> list[Path]:
    return list(folder.glob(".subtraj-*.part"))


def children(pid: int) -> list[int]:
    """The processes whose parent is ``pid``."""
    found = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as stat:
                    fields = stat.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                found.append(int(entry))
    return found


def alive(pid: int) -> bool:
    """Running (not gone, not a zombie waiting for its parent)."""
    try:
        with open(f"/proc/{pid}/stat") as stat:
            return stat.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def holding(pids: list[int], path: Path) -> int | None:
    """The one of ``pids`` that has ``path`` open."""
    target = str(path.resolve())
    for pid in pids:
        try:
            fds = os.listdir(f"/proc/{pid}/fd")
            if any(os.readlink(f"/proc/{pid}/fd/{fd}") == target for fd in fds):
                return pid
        except OSError:
            continue
    return None
