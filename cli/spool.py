"""A program's items kept on disk between the scan that reads it and the conversion.

The scan (:func:`subtraj.gcode.scan.scan_gcode`) reads the whole program first, so that a
program that will be refused is refused before any curve is fitted; its items wait in an
anonymous temporary file (pickled a batch at a time, about 32 bytes a point), never in
memory.  The file has no name on disk: nothing is left behind, whatever stops the process.
"""

from __future__ import annotations

import dataclasses
import pickle
from collections.abc import Iterator
from types import TracebackType

from subtraj.cli.scratch import scratch_file
from subtraj.core.toolpath import Arcs, Item, Run, frozen

__all__ = ["Spool"]

#: Verbatim blocks pickled together.
BATCH_ITEMS = 2048


class Spool:
    """Items written in order, then read back once in the same order."""

    def __init__(self) -> None:
        self._file = scratch_file()  # its errors name the temporary folder
        self._batch: list[Item] = []

    def __enter__(self) -> Spool:
        return self

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None,
                 traceback: TracebackType | None) -> None:
        self._file.close()

    def keep(self, item: Item) -> None:
        """Add ``item`` (after the ones before it)."""
        self._batch.append(item)
        if isinstance(item, Run) or len(self._batch) >= BATCH_ITEMS:
            self._flush()

    def _flush(self) -> None:
        if self._batch:
            pickle.dump(self._batch, self._file, protocol=pickle.HIGHEST_PROTOCOL)
            self._batch = []

    def items(self) -> Iterator[Item]:
        """Every item kept, in order (read-only arrays, as the reader made them)."""
        self._flush()
        self._file.seek(0)
        while True:
            try:
                batch = pickle.load(self._file)
            except EOFError:
                return
            for item in batch:
                yield _refrozen(item) if isinstance(item, Run) else item


def _refrozen(run: Run) -> Run:
    """``run`` with its arrays read-only again (pickling does not keep the flag)."""
    arcs = run.arcs
    if arcs is not None:
        arcs = Arcs(direction=frozen(arcs.direction), centre_mm=frozen(arcs.centre_mm),
                    turns=frozen(arcs.turns), plane=arcs.plane)
    return dataclasses.replace(run, points_mm=frozen(run.points_mm), lines=frozen(run.lines),
                               arcs=arcs)
