"""A program's items kept on disk between the scan that reads it and the conversion.

The scan (:func:`subtraj.gcode.scan.scan_gcode`) reads the whole program first, so that a
program that will be refused is refused before any curve is fitted; its items wait in an
anonymous temporary file (pickled a batch at a time, about 32 bytes a point), never in
memory beyond a batch; a program whose items fit in one batch never goes to disk.  The file
has no name on disk: nothing is left behind, whatever stops the process.
"""

from __future__ import annotations

import gc
import pickle
from collections.abc import Iterator
from types import TracebackType
from typing import BinaryIO

from subtraj.cli.scratch import scratch_file
from subtraj.core.toolpath import Item, Run, frozen

__all__ = ["Spool"]

#: Items pickled together, at most (a CAM program's many short runs and the lines between
#: them go in few pickles) ...
BATCH_ITEMS = 2048
#: ... and points of runs.
BATCH_POINTS = 65536


class Spool:
    """Items written in order, then read back once in the same order."""

    def __init__(self) -> None:
        self._file = scratch_file()  # its errors name the temporary folder
        self._batch: list[Item] = []
        self._points = 0
        self._pickled = False

    def __enter__(self) -> Spool:
        return self

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None,
                 traceback: TracebackType | None) -> None:
        self._file.close()

    def keep(self, item: Item) -> None:
        """Add ``item`` (after the ones before it)."""
        self._batch.append(item)
        if isinstance(item, Run):
            self._points += len(item.points_mm)
        if self._points >= BATCH_POINTS or len(self._batch) >= BATCH_ITEMS:
            self._flush()

    def _flush(self) -> None:
        if self._batch:
            pickle.dump(self._batch, self._file, protocol=pickle.HIGHEST_PROTOCOL)
            self._pickled = True
            self._batch = []
            self._points = 0

    def items(self) -> Iterator[Item]:
        """Every item kept, in order (read-only arrays, as the reader made them)."""
        if not self._pickled:  # all in one batch: as kept
            batch, self._batch = self._batch, []
            yield from batch
            return
        self._flush()
        self._file.seek(0)
        while True:
            try:
                batch = _unpickled(self._file)
            except EOFError:
                return
            for item in batch:
                yield _refrozen(item) if isinstance(item, Run) else item


def _unpickled(file: BinaryIO) -> list[Item]:
    """The next batch of ``file``, unpickled with the cyclic garbage collector paused: the
    thousands of objects of a batch (items that hold no cycle) would otherwise start
    collections that go through every object of the process, many times a batch."""
    paused = gc.isenabled()
    if paused:
        gc.disable()
    try:
        batch: list[Item] = pickle.load(file)
    finally:
        if paused:
            gc.enable()
    return batch


def _refrozen(run: Run) -> Run:
    """``run`` with its arrays read-only again (pickling does not keep the flag; the arrays
    are the unpickled ones, the run's own)."""
    frozen(run.points_mm)
    frozen(run.lines)
    arcs = run.arcs
    if arcs is not None:
        for array in (arcs.direction, arcs.centre_mm, arcs.turns):
            frozen(array)
    return run
