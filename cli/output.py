"""Safe output: a failed or stopped run leaves no partial file and never touches an existing one.

Every file subtraj writes (the program or table, ``--metrics``, ``--plot``, ``bench --json``)
goes through here:

* A regular file (or a new one) is written to a temporary ``.subtraj-*.part`` file beside it
  and renamed over it only when everything was written; on any error or stop signal the
  temporary file is removed.  An existing file keeps its permissions.
* A symbolic link is followed: its target is replaced atomically in the target's own folder,
  so the link stays a link (and points at the new content).
* A device (``/dev/null``, a serial port), a FIFO and stdout (``-``) are written straight
  through and never replaced; what was written before an error stays written there.
* A path that names an open descriptor (``/dev/stdout``, ``/dev/stderr``, ``/dev/fd/N``,
  ``/proc/self/fd/N``, or a link to one) is written through that descriptor, whatever it
  leads to: the file that the shell opened is appended to (``>> log``) or written on from
  where it stands (``{ ...; } > f``), never renamed over.
* An output that is an input or another output (the same file by any name), that cannot be
  written (a read-only file, a missing folder, a closed stream) is refused before anything is
  read (:func:`subtraj.cli.files.check_files`; :func:`check_output` for one output).
* Batch workers write into a temporary file that the parent made (:func:`stage`) and only the
  parent renames it into place (:func:`commit`), so no output appears once the parent is gone.

An OS error names the user's path (not the temporary file's) and is turned into a message and
an exit status by :mod:`subtraj.cli.main`.
"""

from __future__ import annotations

import contextlib
import errno
import io
import os
import stat
import sys
import tempfile
from collections.abc import Iterator, Sequence
from typing import IO, Any, BinaryIO, TextIO, TypeVar

from subtraj.cli.files import check_files, descriptor_of, standard_stream_closed
from subtraj.cli.signals import deferred

__all__ = [
    "NamedFile", "Staged", "atomic_bytes_output", "atomic_text_output", "check_output",
    "commit", "discard", "stage",
]

_Stream = TypeVar("_Stream", bound=IO[Any])

#: Bytes buffered before a write reaches the file.
_BUFFER_BYTES = 1 << 16


@contextlib.contextmanager
def _naming(name: str) -> Iterator[None]:
    """Re-raise an OSError of the block as one about ``name`` (the path the user gave)."""
    try:
        yield
    except OSError as err:
        if err.errno is None:
            raise
        raise OSError(err.errno, err.strerror, name) from None


class NamedFile(io.FileIO):
    """A raw file whose read and write errors name ``label`` (the user's path or stream)."""

    def __init__(self, file: str | int, mode: str, *, label: str, closefd: bool = True) -> None:
        super().__init__(file, mode, closefd=closefd)
        self.label = label

    def readinto(self, buffer: Any) -> int:
        with _naming(self.label):
            return super().readinto(buffer)

    def write(self, data: Any) -> int:
        with _naming(self.label):
            return super().write(data)


class Staged(str):
    """An output path whose bytes go to ``temp``, a temporary file beside ``target`` made by
    the process that will rename it (:func:`stage`, :func:`commit`).  Everywhere else it is
    the path the user asked for: its suffix picks the output kind, messages name it."""

    temp: str
    target: str


def _regular_target(path: str) -> str | None:
    """The file that ``path`` will replace (symlinks followed), or None for a device, FIFO
    or socket, which is written straight."""
    try:
        with _naming(path):
            info = os.stat(path)
    except FileNotFoundError:
        return os.path.realpath(path)  # a new file (or the missing target of a link)
    if stat.S_ISDIR(info.st_mode):
        raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR), path)
    return os.path.realpath(path) if stat.S_ISREG(info.st_mode) else None


def _make_temp(target: str, name: str) -> str:
    with _naming(name):
        fd, temp = tempfile.mkstemp(prefix=".subtraj-", suffix=".part",
                                    dir=os.path.dirname(target))
    os.close(fd)
    return temp


def stage(path: str) -> str:
    """Prepare ``path`` for a writer: a :class:`Staged` path with its temporary file made, or
    ``path`` itself when it is written straight (device, FIFO).  Call it inside
    :func:`~subtraj.cli.signals.deferred` and keep the result before the block ends, so that
    a stop cannot come between making the file and knowing it."""
    target = _regular_target(path)
    if target is None:
        return path
    staged = Staged(path)
    staged.target = target
    staged.temp = _make_temp(target, path)
    return staged


def commit(staged: Staged) -> None:
    """Rename the staged temporary file over its target (keeping an existing file's mode and,
    when allowed, its owner)."""
    with deferred(), _naming(str(staged)):
        try:
            old = os.stat(staged.target)
        except FileNotFoundError:
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(staged.temp, 0o666 & ~umask)
        else:
            os.chmod(staged.temp, stat.S_IMODE(old.st_mode))
            if (old.st_uid, old.st_gid) != (os.geteuid(), os.getegid()):
                with contextlib.suppress(OSError):
                    os.chown(staged.temp, old.st_uid, old.st_gid)
        os.replace(staged.temp, staged.target)


def discard(staged: str) -> None:
    """Remove a staged temporary file (nothing for a path that is written straight)."""
    if isinstance(staged, Staged):
        with deferred(), contextlib.suppress(FileNotFoundError):
            os.unlink(staged.temp)


def _stdout_buffer() -> BinaryIO | None:
    """stdout's byte stream (None for a text-only one, as a test runner's)."""
    if sys.stdout is None:  # the shell closed it (`>&-`)
        raise OSError(errno.EBADF, os.strerror(errno.EBADF), "stdout")
    return getattr(sys.stdout, "buffer", None)


@contextlib.contextmanager
def _to_stdout(stream: _Stream) -> Iterator[_Stream]:
    """Write to stdout: its OS errors name it; a reader that went away (``| head``) is not
    an error of ours and is left to the caller (exit 0)."""
    try:
        yield stream
    except OSError as err:
        if err.filename is not None or err.errno is None or isinstance(err, BrokenPipeError):
            raise
        raise OSError(err.errno, err.strerror, "stdout") from None
    finally:
        with contextlib.suppress(ValueError, BrokenPipeError):
            stream.flush()  # on an error too: what was written goes out (a pipe keeps it)


@contextlib.contextmanager
def _through_descriptor(fd: int, path: str) -> Iterator[BinaryIO]:
    """Write to the open descriptor ``fd`` that ``path`` names (a duplicate of it, so that
    its offset and its append mode are the shell's)."""
    if fd <= 2 and standard_stream_closed(fd):
        raise OSError(errno.EBADF, os.strerror(errno.EBADF), path)
    if fd in (1, 2):  # what the process wrote there before goes first
        with contextlib.suppress(Exception):
            (sys.stdout if fd == 1 else sys.stderr).flush()
    with _naming(path):
        duplicate = os.dup(fd)
    with io.BufferedWriter(NamedFile(duplicate, "wb", label=path), _BUFFER_BYTES) as stream:
        yield stream


def _open_straight(path: str) -> BinaryIO:
    with _naming(path):
        fd = os.open(path, os.O_WRONLY | os.O_NOCTTY | os.O_CLOEXEC)  # never O_CREAT
    return io.BufferedWriter(NamedFile(fd, "wb", label=path), _BUFFER_BYTES)


@contextlib.contextmanager
def atomic_bytes_output(path: str) -> Iterator[BinaryIO]:
    """Yield a byte stream for ``path`` ('-' = stdout), written as the module says."""
    if path == "-":
        buffer = _stdout_buffer()
        if buffer is None:
            raise OSError(errno.EBADF, "stdout takes no bytes here", "stdout")
        with _to_stdout(buffer) as stream:
            yield stream
        return
    own = not isinstance(path, Staged)
    fd = descriptor_of(path) if own else None
    if fd is not None:
        with _through_descriptor(fd, path) as through:
            yield through
        return
    staged = path
    try:
        if own:
            with deferred():  # a stop now is raised as this block ends: inside the try,
                staged = stage(path)  # with the temporary file known to the except below
        if not isinstance(staged, Staged):  # a device or FIFO
            with _open_straight(path) as straight:
                yield straight
            return
        with _naming(str(staged)):
            raw = NamedFile(staged.temp, "wb", label=str(staged))
        with io.BufferedWriter(raw, _BUFFER_BYTES) as stream:
            yield stream
        if own:
            commit(staged)
    except BaseException:
        discard(staged)
        raise


@contextlib.contextmanager
def atomic_text_output(path: str, *, encoding: str = "latin-1") -> Iterator[TextIO]:
    """Yield a text stream for ``path`` ('-' = stdout), written as the module says.

    ``latin-1`` round-trips any byte that came in (comments with degree signs, Ø) unchanged.
    """
    if path == "-" and _stdout_buffer() is None:
        with _to_stdout(sys.stdout) as text_only:
            yield text_only
        return
    with atomic_bytes_output(path) as raw:
        text = io.TextIOWrapper(raw, encoding=encoding, newline="\n")
        try:
            yield text
            text.flush()  # a full disk shows here, while the temporary file can still go
        finally:
            with contextlib.suppress(ValueError, OSError):  # the first error is the one to tell
                text.flush()
                text.detach()


def check_output(output: str, inputs: Sequence[str], *, what: str = "output") -> None:
    """Refuse, before anything is read, an ``output`` ('-' = stdout) that is one of the
    ``inputs`` ('-' = stdin) by any name, or that cannot be written
    (:func:`subtraj.cli.files.check_files`)."""
    check_files([("input", path) for path in inputs], [(what, output)])
