"""The lines a program may read again: the text of its subroutines and loops, kept in an
anonymous temporary file so that memory stays flat however big they are.

LinuxCNC reads a loop again by seeking its file back to the line that opened it, and a call
by seeking to the sub.  The input here is a stream read a buffer at a time, so the lines
from each sub or loop on (:meth:`LineStore.keep`) are written to the store as they stream
by, and read back from it (:meth:`LineStore.line_at`), lexed a window of up to
:data:`WINDOW_BYTES` at a time: a loop whose body fits in the window runs without reading or
lexing anything again.  The store is an anonymous file (in memory up to
:data:`MEMORY_BYTES`): nothing is left behind however the process ends.
"""

from __future__ import annotations

import bisect
from typing import IO

from subtraj.core.jit import kernel_for
from subtraj.gcode import lex_kernel as k
from subtraj.gcode.lex_kernel import lex
from subtraj.gcode.lexer import Chunk, lex_buffer
from subtraj.gcode.source import BYTES_PER_STEP

__all__ = ["LineStore", "WINDOW_BYTES", "MEMORY_BYTES"]

#: Bytes of the store lexed at a time when lines are read back.
WINDOW_BYTES = 1 << 18
#: The store stays in memory up to this many bytes, then goes to a temporary file.
MEMORY_BYTES = 1 << 22


class LineStore:
    """Lines kept to be read again, by byte offset.

    size : bytes kept (the offset the next kept line gets); ``live``: the line number of
    the input line that follows the last kept one, while no line has streamed by unkept
    since (None otherwise): reading past the end of the store then goes on with the input."""

    def __init__(self) -> None:
        self._file: IO[bytes] | None = None
        self.size = 0
        self.live: int | None = None
        self._window: Chunk | None = None
        self._window_start = 0
        self._window_end = 0
        self._starts: list[int] = []  # the window's line offsets (absolute)
        # where each run of consecutive input lines starts in the store (lines that streamed
        # by unkept lie between two): a window never spans two, so its lines are numbered
        # on from its first
        self._segments: list[int] = []

    def keep(self, texts: list[str], first_line: int) -> list[int]:
        """Keep lines ``texts`` (lines ``first_line ..``, without their endings); their
        offsets."""
        if self._file is None:
            import tempfile  # (only a program with subs or loops needs it)

            self._file = tempfile.SpooledTemporaryFile(max_size=MEMORY_BYTES,  # noqa: SIM115
                                                       prefix="subtraj-lines-")
        if self.live != first_line:
            self._segments.append(self.size)
        data = ("\n".join(texts) + "\n").encode("latin-1")
        offsets = []
        at = self.size
        for text in texts:
            offsets.append(at)
            at += len(text) + 1
        self._file.seek(self.size)
        self._file.write(data)
        self.size += len(data)
        self.live = first_line + len(texts)
        return offsets

    def follows(self, offset: int) -> bool:
        """Whether the kept line at ``offset`` follows the one before it in the input (False:
        input lines that were not kept lie between them)."""
        index = bisect.bisect_left(self._segments, offset)
        return index == len(self._segments) or self._segments[index] != offset

    def passed(self) -> None:
        """An input line streamed by without being kept: the store no longer ends where the
        input is."""
        self.live = None

    def line_at(self, offset: int, line: int) -> tuple[Chunk, int, int]:
        """The kept line at ``offset`` (number ``line``): (its chunk, its index there, the
        offset of the next line)."""
        if not self._window_start <= offset < self._window_end or self._window is None:
            self._load(offset, line)
        assert self._window is not None
        index = bisect.bisect_left(self._starts, offset)
        if index == len(self._starts) or self._starts[index] != offset:
            self._load(offset, line)
            index = 0
        chunk = self._window
        assert chunk is not None and chunk.first_line + index == line
        following = (self._starts[index + 1] if index + 1 < len(self._starts)
                     else self._window_end)
        return chunk, index, following

    def _load(self, offset: int, line: int) -> None:
        assert self._file is not None and offset < self.size
        following = bisect.bisect_right(self._segments, offset)
        end = self._segments[following] if following < len(self._segments) else self.size
        self._file.seek(offset)
        data = self._file.read(min(WINDOW_BYTES, end - offset))
        cut = data.rfind(b"\n") + 1
        while cut == 0:  # a line longer than the window
            more = self._file.read(WINDOW_BYTES)
            data += more
            cut = data.rfind(b"\n") + 1
        data = data[:cut]
        kernel = kernel_for(lex, len(data) // BYTES_PER_STEP)
        chunks = list(lex_buffer(data, line, kernel, lines=data.count(b"\n")))
        assert len(chunks) == 1
        chunk = chunks[0]
        self._window = chunk
        self._window_start = offset
        self._window_end = offset + len(data)
        self._starts = (chunk.lines[:, k.L_START] + offset).tolist()

    def close(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None
