"""G-code input as lexed chunks: a byte stream read a buffer at a time, or lines of text.

Line ends: a line ends at LF, and the CRs right before it belong to the ending (CRLF, and the
CR CR LF that some Windows tools write).  A CR anywhere else in a line is a control character,
refused.  An input whose first buffer holds CRs but no LF at all is a classic Mac OS file: CR
ends its lines.  Line numbers run on across buffers.

The lexer kernel is chosen by the one rule (:func:`subtraj.core.jit.use_compiled`, about one
servo step per :data:`BYTES_PER_STEP` bytes of a CAM program) for the input's size, or the
bytes read so far where that is bigger (stdin), buffer by buffer: compiled for big inputs,
plain Python for small ones.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Iterator
from typing import Protocol

from subtraj.core.errors import InputError
from subtraj.core.jit import kernel_for, loaded
from subtraj.gcode.lex_kernel import lex
from subtraj.gcode.lexer import Chunk, apply_dialect, lex_buffer, lex_text

__all__ = ["ByteStream", "lexed_chunks", "text_chunks", "BYTES_PER_STEP", "BUFFER_BYTES",
           "MAX_LINE_BYTES"]

#: Bytes of a typical CAM line (``X12.345 Y-6.789``): a program of B bytes takes about B / 20
#: servo steps (the unit of the compiled-kernel rule).
BYTES_PER_STEP = 20
#: Bytes read at a time (the first buffer is :data:`FIRST_BUFFER_BYTES`, then each twice
#: the last, up to this).
BUFFER_BYTES = 1 << 20
FIRST_BUFFER_BYTES = 1 << 16
#: The longest line read where the dialect sets no limit (characters).
MAX_LINE_BYTES = 1 << 16


class ByteStream(Protocol):
    """What the reader reads: a binary file, stdin's buffer, io.BytesIO."""

    def read(self, size: int = -1, /) -> bytes: ...


def lexed_chunks(stream: ByteStream, *, size: int = 0, name: str = "<input>",
                 max_line: int | None = MAX_LINE_BYTES, checksums: bool = True
                 ) -> Iterator[Chunk]:
    """The lines of ``stream`` as lexed chunks (``size``: its bytes, 0 = unknown).

    A line longer than ``max_line`` characters is an error of its line (None: no limit but
    :data:`MAX_LINE_BYTES`, so that an input with no line end, ``/dev/zero``, is refused
    after that many bytes, not read forever); so is a ``*NN`` checksum without
    ``checksums`` (:func:`~subtraj.gcode.lexer.apply_dialect`)."""
    longest = MAX_LINE_BYTES if max_line is None else min(max_line, MAX_LINE_BYTES)
    line, done = 1, 0
    carry: list[bytes] = []  # the start of a line that goes on in the next buffer
    carried = 0
    cr_only: bool | None = None  # decided by the first buffer that holds a line break
    size_now = FIRST_BUFFER_BYTES  # small first: a refusal near the top is found at once
    while True:
        data = stream.read(size_now)
        size_now = min(BUFFER_BYTES, 2 * size_now)
        done += len(data)
        if cr_only is None and (b"\n" in data or b"\r" in data):
            cr_only = b"\n" not in data
        if cr_only:
            data = data.replace(b"\r", b"\n")
        cut = data.rfind(b"\n") + 1
        if data and cut == 0:  # no line ends here: keep it all for the next buffer
            carry.append(data)
            carried += len(data)
            if carried > longest:
                raise InputError(f"line too long: more than {longest} characters",
                                 file=name, line=line, col=longest + 1)
            continue
        lines = b"".join([*carry, data[:cut]])
        carry = [data[cut:]]
        carried = len(carry[0])
        # the first buffer in plain Python unless compiled kernels are at hand: a program
        # refused near its top is refused before numba has loaded them (it does meanwhile, in
        # the CLI's thread)
        kernel = lex if done <= FIRST_BUFFER_BYTES and not loaded() else kernel_for(
            lex, max(size, done) // BYTES_PER_STEP)
        for chunk in lex_buffer(lines, line, kernel):
            line += len(chunk)
            yield apply_dialect(chunk, max_line=longest, checksums=checksums)
        if not data:  # the end (the last line, without its LF, was in the carry)
            return


def text_chunks(lines: Iterable[str], count: int) -> Iterator[Chunk]:
    """Lines of text (trailing CRs and LFs are dropped) as lexed chunks of ``count`` lines,
    by the plain-Python kernel."""
    source = iter(lines)
    first = 1
    while True:
        group = [raw.rstrip("\r\n") for raw in itertools.islice(source, count)]
        if not group:
            return
        yield from lex_text(group, first)
        first += len(group)
