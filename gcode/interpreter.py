"""Modal G-code interpreter: lines in, one :mod:`~subtraj.gcode.events` event per line out.

:func:`interpret` reads lines of text one at a time by the general path (every line tokenized
into a block); :func:`interpret_chunks` reads the lexer's chunks (:mod:`subtraj.gcode.source`):
the same events, with the lines CAM programs are made of read from the lexer's tables by the
fast paths of :mod:`subtraj.gcode.fastpath` (runs of plain ``G1`` lines as one
:class:`~subtraj.gcode.events.FeedLines` batch), and every other line as a block built from
the tables.  :func:`interpret_batched` does that for lines of text.  The state and the
handlers are :class:`subtraj.gcode.machine.Machine`'s.  Everything the interpreter does not
know is refused with an InputError naming file, line and column (see
:mod:`subtraj.gcode.codes` for the codes refused on purpose).
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator

from subtraj.gcode import fastpath
from subtraj.gcode.events import BatchedEvent, Event
from subtraj.gcode.lexer import Chunk
from subtraj.gcode.machine import Machine
from subtraj.gcode.source import text_chunks

__all__ = ["interpret", "interpret_batched", "interpret_chunks"]


def interpret(lines: Iterable[str], *, name: str) -> Iterator[Event]:
    """Yield one event per input line (line endings stripped; CRLF is fine).

    A generator: it holds one line at a time.  Raises InputError (file ``name``, line,
    column) for anything it does not know or LinuxCNC would reject.
    """
    machine = Machine(name)
    for number, raw in enumerate(lines, start=1):
        yield machine.line(raw, number)


def interpret_batched(lines: Iterable[str], *, name: str) -> Iterator[BatchedEvent]:
    """Like :func:`interpret`, by :func:`interpret_chunks` (exactly the same events, a
    FeedLines batch standing for the Feed events of its lines; the tests compare).  Holds
    :data:`~subtraj.gcode.fastpath.BATCH_LINES` lines at a time."""
    return interpret_chunks(text_chunks(lines, fastpath.BATCH_LINES), name=name)


def interpret_chunks(chunks: Iterable[Chunk], *, name: str) -> Iterator[BatchedEvent]:
    """The events of the lexed lines of ``chunks`` (consecutive, from line 1)."""
    machine = Machine(name)
    for chunk in chunks:
        yield from _chunk_events(machine, chunk, name)


def _chunk_events(machine: Machine, chunk: Chunk, name: str) -> Iterator[BatchedEvent]:
    table = fastpath.MoveTable(chunk)
    texts = chunk.texts()
    plain, fast, cells = table.plain, table.fast, table.cells
    first = chunk.first_line
    index, count = 0, len(texts)
    while index < count:
        number = first + index
        if machine.ended:
            yield machine.after_end(texts[index], number)
            index += 1
            continue
        if plain[index] and fastpath.batchable(machine):
            batch = fastpath.plain_lines(machine, table, texts, index, number)
            if batch is not None:
                yield batch
                index += len(batch.texts)
                continue
        if fast[index]:
            event = fastpath.fast_move(machine, cells[index].tolist(), number, texts[index])
            if event is not None:
                yield event
                index += 1
                continue
        yield machine.step(chunk.block(index, name))
        index += 1
