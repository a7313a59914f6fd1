"""Every file a run reads is an input, every file it writes is an output: no output may be an
input or another output, by any name.

A run names its files once, before anything is read (:func:`check_files`): the inputs (the
toolpath, the profile, the bench's curves) and the outputs (the program or table, the metrics
report, a plot, the bench's JSON, the JSON report on stdout).  Two of them are the same file
when they are the same inode (a hard link, a symbolic link, stdin or stdout redirected to it,
``/dev/stdout``, ``/dev/fd/N``, ``/proc/self/fd/N``), the same path once every link is followed
(a file still to be made), or the same stream (``-`` twice).  Character devices (``/dev/null``,
a terminal) take any number of writers and are never a collision.

An output is also refused where it cannot be written: its name is empty, its folder is
missing, it is a folder or a socket, its name cannot be followed (a link loop, too long), an
existing file has no write permission (mode 0444: refused as ``cp`` and ``>`` refuse it,
and for root too, who could write it: a file nobody may write is a file to keep), or it is a
descriptor (``/dev/stdout``) that is closed.

:func:`descriptor_of` tells which open descriptor a path such as ``/dev/stdout`` stands for:
such an output is written through that descriptor (:mod:`subtraj.cli.output`), so that
``-o /dev/stdout >> log`` appends to the log the shell opened, as ``-o -`` does.
"""

from __future__ import annotations

import errno
import fcntl
import os
import re
import stat
import sys
from collections.abc import Sequence
from dataclasses import dataclass

from subtraj.core.errors import UsageError
from subtraj.gcode.profiles import profile_path

__all__ = ["check_files", "descriptor_of", "run_inputs", "standard_stream_closed"]

#: ``/dev/fd/N``, ``/proc/self/fd/N``, ``/proc/thread-self/fd/N``, ``/proc/<pid>/fd/N``.
_FD_PATH = re.compile(r"/dev/fd/(\d+)|/proc/(self|thread-self|\d+)(?:/task/\d+)?/fd/(\d+)")
#: The standard streams' devices.
_STANDARD = {"/dev/stdin": 0, "/dev/stdout": 1, "/dev/stderr": 2}
#: Symbolic links followed at most (the system's own limit is 40).
_MAX_LINKS = 40
#: The standard streams' names by descriptor.
STREAM_NAMES = {0: "stdin", 1: "stdout", 2: "stderr"}


def standard_stream_closed(fd: int) -> bool:
    """Whether the standard stream ``fd`` (0, 1, 2) was closed when the process started
    (Python then sets ``sys.__stdout__`` and the others to None; the descriptor itself may
    since have been given to /dev/null, :func:`subtraj.cli.main.main` does so)."""
    return getattr(sys, f"__{STREAM_NAMES[fd]}__") is None


def descriptor_of(path: str) -> int | None:
    """The descriptor of this process that ``path`` names (``/dev/stdout`` -> 1,
    ``/dev/fd/5`` -> 5, a symbolic link to one of them), or None for any other path."""
    for _ in range(_MAX_LINKS):
        if path in _STANDARD:
            return _STANDARD[path]
        folder, name = os.path.split(path)
        if folder:
            try:
                folder = os.path.realpath(folder)  # /dev/fd is a link to /proc/self/fd
            except (OSError, ValueError):
                return None
        whole = os.path.join(folder, name)
        found = _FD_PATH.fullmatch(whole)
        if found is not None:
            pid = found.group(2)
            if pid is None:
                return int(found.group(1))
            if pid in ("self", "thread-self") or int(pid) == os.getpid():
                return int(found.group(3))
            return None
        try:
            target = os.readlink(whole)
        except (OSError, ValueError):  # not a link (or not there)
            return None
        path = os.path.join(folder, target)
    return None


@dataclass(frozen=True)
class _File:
    """One file of the run: what it is ('input', 'profile', 'output', 'metrics report', ...),
    how it is shown in messages, and the identities by which another could be the same."""

    what: str
    shown: str
    identities: frozenset[tuple[object, ...]]


def _stat_identity(info: os.stat_result) -> frozenset[tuple[object, ...]]:
    if stat.S_ISCHR(info.st_mode):  # /dev/null, a terminal: any number of writers
        return frozenset()
    return frozenset({("inode", info.st_dev, info.st_ino)})


def _closed(shown: str) -> OSError:
    return OSError(errno.EBADF, os.strerror(errno.EBADF), shown)


def _stream(fd: int, what: str, path: str, *, output: bool) -> _File:
    """A descriptor: '-' (stdin, stdout) or a path such as /dev/stdout."""
    shown = STREAM_NAMES.get(fd, path) if path == "-" else path
    ids: set[tuple[object, ...]] = {("fd", fd)}
    if fd in STREAM_NAMES and standard_stream_closed(fd):
        if output:
            raise _closed(shown)
        return _File(what, shown, frozenset(ids))
    stream = {0: sys.stdin, 1: sys.stdout, 2: sys.stderr}.get(fd)
    try:
        real = stream.fileno() if stream is not None and path == "-" else fd
    except (AttributeError, OSError, ValueError):  # a stream without a descriptor (a test
        return _File(what, shown, frozenset(ids))  # runner's): known by its number alone
    try:
        info = os.fstat(real)
        access = fcntl.fcntl(real, fcntl.F_GETFL) & os.O_ACCMODE
    except OSError:
        if output:
            raise _closed(shown) from None
        return _File(what, shown, frozenset(ids))
    if output and access == os.O_RDONLY:
        raise UsageError(f"{shown}: the descriptor {fd} is open for reading only")
    return _File(what, shown, frozenset(ids | _stat_identity(info)))


def _place(what: str, path: str, *, output: bool) -> _File:
    """The identities of ``path`` ('-': stdin for an input, stdout for an output)."""
    if not path:
        raise UsageError(f"the {what} has an empty name: give it a file name (or '-')")
    if path == "-":
        return _stream(1 if output else 0, what, path, output=output)
    fd = descriptor_of(path)
    if fd is not None:
        return _stream(fd, what, path, output=output)
    try:
        name = ("name", os.path.realpath(path))
    except (OSError, ValueError):
        name = ("name", os.path.abspath(path))
    try:
        info = os.stat(path)
    except FileNotFoundError:
        if output:
            _check_folder(path)
        return _File(what, path, frozenset({name}))
    except (OSError, ValueError) as err:  # a link loop, a name too long, a NUL in it
        if output:
            raise OSError(getattr(err, "errno", None) or errno.EINVAL,
                          getattr(err, "strerror", None) or str(err), path) from None
        return _File(what, path, frozenset({name}))
    if output:
        _check_writable(path, info)
    if stat.S_ISCHR(info.st_mode):  # /dev/null, a terminal: by no name a collision
        return _File(what, path, frozenset())
    return _File(what, path, frozenset({name}) | _stat_identity(info))


def _check_folder(path: str) -> None:
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise FileNotFoundError(errno.ENOENT, os.strerror(errno.ENOENT), path)


def _check_writable(path: str, info: os.stat_result) -> None:
    """An existing output: not a folder, and a regular file that may be written."""
    if stat.S_ISDIR(info.st_mode):
        raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR), path)
    if stat.S_ISSOCK(info.st_mode):  # a socket cannot be opened as a file
        raise OSError(errno.ENXIO, os.strerror(errno.ENXIO), path)
    if stat.S_ISREG(info.st_mode) and (not info.st_mode & 0o222
                                       or not os.access(path, os.W_OK)):
        raise UsageError(f"{path}: permission denied: the file is read-only (as cp and > "
                         f"would, subtraj refuses to replace it; chmod u+w {path} first)")


def check_files(inputs: Sequence[tuple[str, str]], outputs: Sequence[tuple[str, str]]) -> None:
    """Refuse, before anything is read, an output that cannot be written, or that is an
    input or another output by any name.

    inputs, outputs : (what, path) pairs; ``what`` names the file in messages ('input',
    'profile', 'output', 'metrics report', 'plot', ...), ``path`` is as the user gave it
    ('-': stdin for an input, stdout for an output).  Raises UsageError (a collision, a
    read-only file) or OSError naming the path (a missing folder, a folder, a closed
    stream)."""
    read = [_place(what, path, output=False) for what, path in inputs]
    written: list[_File] = []
    for what, path in outputs:
        out = _place(what, path, output=True)
        for source in read:
            if out.identities & source.identities:
                raise UsageError(f"the {out.what} {out.shown} is the {source.what} "
                                 f"{source.shown}: refusing to write over it (the inputs "
                                 "are never modified)")
        for other in written:
            if out.identities & other.identities:
                same = (f"both go to {out.shown}" if out.shown == other.shown
                        else f"go to the same file ({other.shown}, {out.shown})")
                raise UsageError(f"the {other.what} and the {out.what} {same}: one would "
                                 "be lost in the other; give each a file of its own")
        written.append(out)


def run_inputs(paths: Sequence[str], profile: str | None,
               tool_table: str | None = None) -> list[tuple[str, str]]:
    """The inputs of a conversion as :func:`check_files` takes them: the toolpaths, the
    profile's file where ``--profile`` names one, and the tool table."""
    files = [("input", path) for path in paths]
    path = profile_path(profile) if profile else None
    if path is not None:
        files.append(("profile", path))
    if tool_table is not None:
        files.append(("tool table", tool_table))
    return files
