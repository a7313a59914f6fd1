"""Opening inputs and deciding their kind (point list or G-code)."""

from __future__ import annotations

import collections
import contextlib
import errno
import io
import os
import re
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from typing import IO

from subtraj.cli.output import NamedFile
from subtraj.cli.scratch import scratch_file
from subtraj.core.errors import InputError, UsageError
from subtraj.core.job import Source
from subtraj.gcode.points import (
    POINT_SUFFIXES,
    SNIFFED_SUFFIXES,
    looks_like_gcode,
    looks_like_points,
)

__all__ = ["Input", "PointLines", "open_input", "kind_by_name", "kind_by_content"]

#: Bytes of a file's head read to decide its kind by content.
_SNIFF_BYTES = 4096
#: The UTF-8 byte-order mark that some editors put first; skipped (inputs are latin-1 text).
BOM = b"\xef\xbb\xbf"
#: The input buffer (its first fill is peeked to decide the kind and the line ending).
_BUFFER_BYTES = 1 << 16
#: Line ends of a point list (as the text stream splits its lines).
_LINE_END = re.compile(r"\r\n|\r|\n")


@dataclass
class Input:
    """An opened input: its name, kind, size in bytes (0 = unknown), line ending, a text
    stream of its lines (latin-1, so every byte round-trips; line endings kept), and the same
    input as a byte stream (``binary``: the G-code reader reads it a buffer at a time)."""

    name: str
    kind: Source
    size: int
    newline: str
    stream: IO[str]
    binary: IO[bytes]


def kind_by_name(path: str, kind: str | None) -> Source | None:
    """``--from`` if given, else the suffix's kind, else None (the content decides: no
    suffix, stdin, or a suffix that both kinds use, ``.txt``)."""
    if kind in ("points", "gcode"):
        return kind  # type: ignore[return-value]
    suffix = os.path.splitext(path)[1].lower() if path != "-" else ""
    if suffix in SNIFFED_SUFFIXES:
        return None
    if suffix in POINT_SUFFIXES:
        return "points"
    return "gcode" if suffix else None


def kind_by_content(path: str, head: str) -> Source:
    """The kind of an input that its name does not tell, from its first bytes: rows of
    numbers are a point list; a ``.txt`` is G-code only where it reads as G-code (a CAM
    program saved as text), so that a broken point list is still read, and refused, as one;
    anything else without a suffix is G-code."""
    if os.path.splitext(path)[1].lower() in SNIFFED_SUFFIXES:
        return "gcode" if looks_like_gcode(head) and not looks_like_points(head) else "points"
    return "points" if looks_like_points(head) else "gcode"


def _open(path: str) -> io.BufferedReader:
    try:
        handle = NamedFile(path, "rb", label=path)  # closed by open_input
    except FileNotFoundError:
        raise UsageError(f"no such file: {path}") from None
    except IsADirectoryError:
        raise UsageError(f"{path} is a directory, not a file") from None
    except PermissionError:
        raise UsageError(f"cannot read {path}: permission denied") from None
    return io.BufferedReader(handle, buffer_size=_BUFFER_BYTES)


def _stdin() -> io.BufferedReader:
    """stdin as a buffered byte stream that can be peeked (read whole when it has no file
    descriptor, as under a test runner)."""
    if sys.stdin is None:  # the shell closed it (`<&-`)
        raise OSError(errno.EBADF, os.strerror(errno.EBADF), "stdin")
    try:
        fd = sys.stdin.fileno()
    except (AttributeError, OSError, ValueError):
        data = sys.stdin.buffer.read() if hasattr(sys.stdin, "buffer") else sys.stdin.read()
        raw = io.BytesIO(data if isinstance(data, bytes) else data.encode("latin-1"))
        return io.BufferedReader(raw, buffer_size=_BUFFER_BYTES)
    named = NamedFile(fd, "rb", label="stdin", closefd=False)
    return io.BufferedReader(named, buffer_size=_BUFFER_BYTES)


@contextlib.contextmanager
def open_input(path: str, kind: str | None = None) -> Iterator[Input]:
    """Open ``path`` ('-' = stdin) and decide its kind: ``kind`` if given, else the suffix,
    else the content (rows of numbers are a point list, anything else is G-code).

    Nothing is read ahead but the first buffer (peeked, not consumed), so pipes, FIFOs and
    stdin stream like files.  A UTF-8 byte-order mark at the start is skipped.
    """
    if path == "-":
        raw = _stdin()
        name = "<stdin>"
    else:
        raw = _open(path)
        name = path
    with raw:
        try:
            size = os.fstat(raw.fileno()).st_size
        except OSError:
            size = 0
        head = raw.peek(_BUFFER_BYTES)[:_BUFFER_BYTES]
        if head.startswith(BOM):  # a UTF-8 byte-order mark is not part of the text
            raw.read(len(BOM))
            head = head[len(BOM):] or raw.peek(_BUFFER_BYTES)[:_BUFFER_BYTES]
        if not head.strip() and len(head) < _BUFFER_BYTES:
            raise InputError("the input is empty", file=name)
        text = head[:_SNIFF_BYTES].decode("latin-1")
        decided = kind_by_name(path, kind)
        if decided is None:
            decided = kind_by_content(path, text)
        end = text.find("\n")
        newline = "\r\n" if end > 0 and text[end - 1] == "\r" else "\n"
        stream = io.TextIOWrapper(raw, encoding="latin-1", newline="")
        try:
            yield Input(name=name, kind=decided, size=size, newline=newline, stream=stream,
                        binary=raw)
        finally:
            stream.detach()


class PointLines:
    """The lines of a point-list input, and its end on demand for the reader (a long list
    may be a ring: :data:`subtraj.gcode.points.Ending`).

    A file's (anything seekable) last bytes are read where they are and the position put
    back.  A pipe's rest is first copied to an anonymous temporary file (it has no name, so
    nothing is left behind however the process ends), after the last :data:`KEEP_LINES`
    lines already given (a short rest still shows the rows before it), and the lines then
    come from there: memory stays flat either way.  Iterate once.
    """

    #: Lines of a pipe kept as they are given, for an end that is mostly read already.
    KEEP_LINES = 4096

    def __init__(self, source: Input) -> None:
        self._stream = source.stream
        self._binary: IO[bytes] | None = None
        self._origin = -1  # where the text starts (after a byte-order mark); -1: unknown
        self._spool: IO[str] | None = None
        self._kept: collections.deque[str] | None = None
        if source.binary.seekable():
            self._binary = source.binary
            self._origin = source.binary.tell()
        else:
            self._kept = collections.deque(maxlen=self.KEEP_LINES)

    def __iter__(self) -> Iterator[str]:
        kept = self._kept
        if kept is None:  # not `yield from`: closing this generator would close the stream
            for line in self._stream:  # noqa: UP028
                yield line
        else:
            for line in self._stream:  # ends early once the rest is spooled
                kept.append(line)
                yield line
        spool = self._spool
        if spool is not None:
            with spool:
                yield from spool

    def ending(self, size: int) -> tuple[list[str], bool] | None:
        """The complete lines among the input's last ``size`` bytes, and whether they are
        all of it; None where no temporary file can be made for a pipe's rest."""
        if self._binary is None:
            try:
                spool = scratch_file()
            except UsageError:  # no temporary file: the list is read whole, in memory
                return None
            assert self._kept is not None
            spool.write("".join(self._kept).encode("latin-1"))
            start = spool.tell()  # the lines go on from here
            for text in iter(lambda: self._stream.read(1 << 20), ""):
                spool.write(text.encode("latin-1"))
            spool.seek(start)
            self._binary, self._kept = spool, None
            self._spool = io.TextIOWrapper(spool, encoding="latin-1", newline="")
        return _last_lines(self._binary, size, self._origin)


def _last_lines(binary: IO[bytes], size: int, origin: int) -> tuple[list[str], bool]:
    """The complete lines among the last ``size`` bytes of ``binary`` (its position is put
    back), and whether they reach back to ``origin`` (-1: never, a pipe's spooled end)."""
    here = binary.tell()
    try:
        end = binary.seek(0, io.SEEK_END)
        begin = max(origin, end - size, 0)
        binary.seek(begin)
        data = binary.read(end - begin)
    finally:
        binary.seek(here)
    lines = _LINE_END.split(data.decode("latin-1"))
    whole = begin == origin
    return (lines if whole else lines[1:]), whole
