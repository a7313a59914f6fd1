"""Opening inputs and deciding their kind (point list or G-code)."""

from __future__ import annotations

import contextlib
import errno
import io
import os
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from typing import IO

from subtraj.cli.output import NamedFile
from subtraj.core.errors import InputError, UsageError
from subtraj.core.job import Source
from subtraj.gcode.points import POINT_SUFFIXES, looks_like_points

__all__ = ["Input", "open_input", "kind_by_name"]

#: Bytes of a file's head read to decide its kind by content.
_SNIFF_BYTES = 4096
#: The UTF-8 byte-order mark that some editors put first; skipped (inputs are latin-1 text).
BOM = b"\xef\xbb\xbf"
#: The input buffer (its first fill is peeked to decide the kind and the line ending).
_BUFFER_BYTES = 1 << 16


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
    """``--from`` if given, else the suffix's kind, else None (the content decides)."""
    if kind in ("points", "gcode"):
        return kind  # type: ignore[return-value]
    suffix = os.path.splitext(path)[1].lower() if path != "-" else ""
    if suffix in POINT_SUFFIXES:
        return "points"
    return "gcode" if suffix else None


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
            decided = "points" if looks_like_points(text) else "gcode"
        end = text.find("\n")
        newline = "\r\n" if end > 0 and text[end - 1] == "\r" else "\n"
        stream = io.TextIOWrapper(raw, encoding="latin-1", newline="")
        try:
            yield Input(name=name, kind=decided, size=size, newline=newline, stream=stream,
                        binary=raw)
        finally:
            stream.detach()
