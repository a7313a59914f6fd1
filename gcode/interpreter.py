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

from subtraj.core.errors import InputError
from subtraj.gcode import fastpath
from subtraj.gcode.events import BatchedEvent, Event, FeedLines
from subtraj.gcode.language.stage import Stage
from subtraj.gcode.lexer import Chunk
from subtraj.gcode.machine import Machine
from subtraj.gcode.source import text_chunks

__all__ = ["interpret", "interpret_batched", "interpret_chunks"]


def interpret(lines: Iterable[str], *, name: str,
              machine: Machine | None = None) -> Iterator[Event]:
    """Yield one event per input line (line endings stripped; CRLF is fine), every line by
    the general path (a block, :meth:`~subtraj.gcode.machine.Machine.step`); ``machine``:
    the state to run on (a new one if None).

    A generator: it holds one line at a time.  Raises InputError (file ``name``, line,
    column) for anything it does not know or LinuxCNC would reject.
    """
    machine = Machine(name) if machine is None else machine
    stage = Stage(machine, name=name, plain=_general_events)
    for event in stage.events(text_chunks(lines, 1)):
        assert not isinstance(event, FeedLines)
        yield event


def interpret_batched(lines: Iterable[str], *, name: str) -> Iterator[BatchedEvent]:
    """Like :func:`interpret`, by :func:`interpret_chunks` (exactly the same events, a
    FeedLines batch standing for the Feed events of its lines; the tests compare).  Holds
    :data:`~subtraj.gcode.fastpath.BATCH_LINES` lines at a time."""
    return interpret_chunks(text_chunks(lines, fastpath.BATCH_LINES), name=name)


def interpret_chunks(chunks: Iterable[Chunk], *, name: str,
                     refused: list[InputError] | None = None,
                     machine: Machine | None = None,
                     every_motion: bool = False) -> Iterator[BatchedEvent]:
    """The events of the lexed lines of ``chunks`` (consecutive, from line 1).

    refused : None, the first error is raised; a list, every line's error is appended to it
    and the line skipped (as if it were not there), for a scan that counts them.
    machine : the state to run on (a new one if None), for a caller that reads it after.
    every_motion : the events of an output that streams every motion (the moves run inside
    O-word blocks too: :class:`~subtraj.gcode.language.stage.Stage`).
    The language (parameters, expressions, O-words) is read by
    :class:`~subtraj.gcode.language.stage.Stage`, which gives the runs of plain lines to the
    fast paths here."""
    machine = Machine(name) if machine is None else machine
    stage = Stage(machine, name=name, plain=_FastPaths(), refused=refused,
                  every_motion=every_motion)
    return stage.events(chunks)


def _general_events(machine: Machine, chunk: Chunk, name: str,
                    refused: list[InputError] | None, start: int,
                    stop: int) -> Iterator[BatchedEvent]:
    """Lines ``start:stop`` of ``chunk`` by the general path, one block each."""
    texts = chunk.texts()
    for index in range(start, stop):
        number = chunk.first_line + index
        if machine.ended:
            yield machine.after_end(texts[index], number)
        else:
            yield machine.step(chunk.block(index, name))


class _FastPaths:
    """Lines ``start:stop`` of a chunk by the fast paths where they apply (its
    :class:`~subtraj.gcode.fastpath.MoveTable` made once per chunk)."""

    def __init__(self) -> None:
        self._chunk: Chunk | None = None
        self._table: fastpath.MoveTable | None = None

    def __call__(self, machine: Machine, chunk: Chunk, name: str,
                 refused: list[InputError] | None, start: int,
                 stop: int) -> Iterator[BatchedEvent]:
        if chunk is not self._chunk or self._table is None:
            self._chunk, self._table = chunk, fastpath.MoveTable(chunk)
        return _chunk_events(machine, chunk, self._table, name, refused, start, stop)


def _chunk_events(machine: Machine, chunk: Chunk, table: fastpath.MoveTable, name: str,
                  refused: list[InputError] | None, start: int,
                  stop: int) -> Iterator[BatchedEvent]:
    texts = chunk.texts()
    plain, fast, cells, extra = table.plain, table.fast, table.cells, table.extra
    first = chunk.first_line
    index, count = start, stop
    while index < count:
        number = first + index
        try:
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
                event = fastpath.fast_move(machine, cells[index].tolist(), number,
                                           texts[index], extra[index])
                if event is not None:
                    yield event
                    index += 1
                    continue
            yield machine.step(chunk.block(index, name))
        except InputError as err:
            if refused is None:
                raise
            refused.append(err)
        index += 1
