"""Anonymous temporary files (a G-code program's items between the scan and the conversion, a
piped point list's rest): no name on disk, so nothing is left behind however the process
ends, and every error names the temporary folder and how to choose another (``TMPDIR``)."""

from __future__ import annotations

import contextlib
import errno
import io
import os
import tempfile
from collections.abc import Iterator
from typing import Any

from subtraj.core.errors import UsageError

__all__ = ["scratch_file"]

#: Bytes buffered before a write reaches the file.
_BUFFER_BYTES = 1 << 16


def _folder() -> str:
    try:
        return tempfile.gettempdir()
    except OSError:  # every candidate failed: no usable temporary folder
        return os.environ.get("TMPDIR") or "/tmp"


def _refusal(err: OSError, doing: str) -> UsageError:
    reason = {errno.ENOSPC: "no space left on the device (the disk is full)",
              errno.EDQUOT: "disk quota exceeded",
              errno.EFBIG: "the file is too large (the file size limit)"}.get(
        err.errno or 0, (err.strerror or str(err)).lower())
    return UsageError(f"cannot {doing} a temporary file in {_folder()}: {reason} (set TMPDIR "
                      "to a folder with room)")


@contextlib.contextmanager
def _scratch_errors(doing: str) -> Iterator[None]:
    """An OSError of the block (a write or read of a scratch file) as a UsageError that
    names the temporary folder."""
    try:
        yield
    except OSError as err:
        raise _refusal(err, doing) from None


class _Scratch(io.FileIO):
    """A scratch file's raw stream: its write and read errors name the temporary folder."""

    def write(self, data: Any) -> int:
        with _scratch_errors("write"):
            return super().write(data)

    def readinto(self, buffer: Any) -> int:
        with _scratch_errors("read"):
            return super().readinto(buffer)


def scratch_file() -> io.BufferedRandom:
    """A new anonymous temporary file, read and written as bytes (UsageError naming the
    temporary folder where none can be made)."""
    try:
        fd, path = tempfile.mkstemp(prefix="subtraj-scratch-")
    except OSError as err:
        raise _refusal(err, "make") from None
    try:
        os.unlink(path)  # no name on disk: it goes when it is closed, or the process ends
        raw = _Scratch(fd, "r+b")
    except BaseException:
        os.close(fd)
        raise
    return io.BufferedRandom(raw, _BUFFER_BYTES)
