"""Modal G-code interpreter: lines in, one :mod:`~subtraj.gcode.events` event per line out.

:func:`interpret` gives one event per line; :func:`interpret_batched` the same, with runs of
plain ``G1`` lines as one :class:`~subtraj.gcode.events.FeedLines` batch (the fast path of
:mod:`subtraj.gcode.fastpath`).  The state and the handlers are
:class:`subtraj.gcode.machine.Machine`'s.  Everything the interpreter does not know is refused
with an InputError naming file, line and column (see :mod:`subtraj.gcode.codes` for the codes
refused on purpose).
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Iterator

from subtraj.gcode import fastpath
from subtraj.gcode.events import BatchedEvent, Event
from subtraj.gcode.machine import Machine

__all__ = ["interpret", "interpret_batched"]


def interpret(lines: Iterable[str], *, name: str) -> Iterator[Event]:
    """Yield one event per input line (line endings stripped; CRLF is fine).

    A generator: it holds one line at a time.  Raises InputError (file ``name``, line,
    column) for anything it does not know or LinuxCNC would reject.
    """
    machine = Machine(name)
    for number, raw in enumerate(lines, start=1):
        yield machine.line(raw, number)


def interpret_batched(lines: Iterable[str], *, name: str) -> Iterator[BatchedEvent]:
    """Like :func:`interpret`, but runs of plain ``G1`` lines come as one
    :class:`~subtraj.gcode.events.FeedLines` (exactly the Feed events they stand for; the
    tests compare).  Holds :data:`~subtraj.gcode.fastpath.BATCH_LINES` lines at a time."""
    machine = Machine(name)
    source = iter(lines)
    number = 1  # of chunk[0]
    pause = 0
    while True:
        chunk = [raw.rstrip("\r\n") for raw in itertools.islice(source, fastpath.BATCH_LINES)]
        if not chunk:
            return
        if pause:
            pause -= 1
            for index, text in enumerate(chunk):
                yield machine.line(text, number + index)
            number += len(chunk)
            continue
        plain = fastpath.PlainChunk(chunk)
        pos = batched = 0
        while pos < len(chunk):
            batch = (fastpath.plain_lines(machine, plain, pos, number + pos)
                     if fastpath.batchable(machine) else None)
            if batch is None:
                yield machine.line(chunk[pos], number + pos)
                pos += 1
            else:
                yield batch
                pos += len(batch.texts)
                batched += len(batch.texts)
        if 2 * batched < len(chunk):
            pause = fastpath.BATCH_PAUSE_CHUNKS
        number += len(chunk)
