"""The whole program read before any curve is fitted: every refusal found first.

:func:`scan_gcode` reads a program to its end (lexer, interpreter and run builder, no curve
work), hands its items to ``keep`` (the conversion spools them and fits them after), and
says what it found: the first refusal and how many more follow it, whether the program
ends (``M2``, ``M30`` or a closing ``%``), and how long its feed moves are.  A refused
program is thus refused in about the time an interpreter takes to read it, not after the
curves before the refused line were fitted.

After the first refusal nothing more is kept; the scan goes on to count the lines refused
after it, over as many lines again as came before it (at least :data:`COUNT_LINES`), so
that counting never costs much more than finding the first one did.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass, field

import numpy as np

from subtraj.core.errors import InputError
from subtraj.core.job import Job
from subtraj.core.prepare.arcs import run_length_mm
from subtraj.core.toolpath import Item, Run
from subtraj.gcode.events import BatchedEvent, FeedLines
from subtraj.gcode.fresh_machine import FreshMachine
from subtraj.gcode.interpreter import interpret_chunks
from subtraj.gcode.machine import Machine
from subtraj.gcode.profiles import Profile, check_line
from subtraj.gcode.reader import runs_of
from subtraj.gcode.source import ByteStream, lexed_chunks

__all__ = ["LineRules", "Scan", "scan_gcode", "COUNT_LINES", "KEEP_REFUSALS", "ARC_POINTS"]

#: After the first refusal, at least this many more lines are scanned to count the others.
COUNT_LINES = 2_000
#: Refusals kept (the count goes on).
KEEP_REFUSALS = 100
#: An arc is sampled into about this many points (a typical CAM arc within the band).
ARC_POINTS = 16


@dataclass(frozen=True)
class LineRules:
    """How the lines of a program are read for the target controller: the longest line
    (characters; None: no limit of its own) and whether ``*NN`` checksums are allowed."""

    max_line: int | None = None
    checksums: bool = True


@dataclass
class Scan:
    """What reading a program found.

    lines : lines read; ended : the program ends (M2, M30, closing '%'); refused : the first
    refusals (file, line, col), in line order; refusals : how many lines were refused in the
    lines scanned; scanned_to : the last line scanned; complete : the whole input was
    scanned; feed_mm : length of the feed moves of its runs (mm); feed_periods : servo
    periods those runs take at the job's feeds; points : the points of its runs, an arc
    counted as :data:`ARC_POINTS` (the work of fitting them); feeds : the distinct programmed
    feeds of its runs (mm/min)."""

    lines: int = 0
    ended: bool = False
    refused: list[InputError] | None = None
    refusals: int = 0
    scanned_to: int = 0
    complete: bool = True
    feed_mm: float = 0.0
    feed_periods: float = 0.0
    points: int = 0
    feeds: set[float] = field(default_factory=set)

    @property
    def first(self) -> InputError | None:
        return self.refused[0] if self.refused else None


def scan_gcode(stream: ByteStream, *, name: str, size: int = 0,
               rules: LineRules = LineRules(), keep: Callable[[Item], None],
               job: Job | None = None, profile: Profile | None = None,
               start_mm: tuple[float, float, float] | None = None,
               tool_lengths: Mapping[int, float] | None = None) -> Scan:
    """Read the program in ``stream`` to its end; ``keep`` gets its items in order until the
    first refusal.  job : the servo periods of its runs at the job's feeds are summed in
    ``feed_periods``.  profile : every verbatim line is checked against it
    (:func:`~subtraj.gcode.profiles.check_line`): a line it refuses is refused here.
    start_mm : read it as a fresh machine does that starts there (machine coordinates:
    :class:`~subtraj.gcode.fresh_machine.FreshMachine`), for an output that streams every
    motion; None: as the controller's own machine, whose offsets are not known.
    tool_lengths : its tool table's length offsets (tool -> mm)."""
    found: list[InputError] = []
    machine = Machine(name) if start_mm is None else FreshMachine(
        name, start_mm=start_mm, tool_lengths=tool_lengths)
    chunks = lexed_chunks(stream, size=size, name=name, max_line=rules.max_line,
                          checksums=rules.checksums)
    writing = None if profile is None else profile.writing
    check = profile is not None and writing is not None and (
        writing.codes is not None or bool(writing.refuse) or writing.max_line_length is not None)
    events = interpret_chunks(chunks, name=name, refused=found, machine=machine,
                              every_motion=start_mm is not None)
    scan = Scan()
    try:
        for item in runs_of(_until_refused(events, found), name=name):
            if isinstance(item, Run):
                length = run_length_mm(item.points_mm, item.arcs)
                scan.points += len(item.points_mm) + (
                    0 if item.arcs is None else ARC_POINTS * int(np.count_nonzero(
                        item.arcs.direction)))
                scan.feed_mm += length
                if item.feed_mm_min is not None:
                    scan.feeds.add(item.feed_mm_min)
                if job is not None:
                    scan.feed_periods += job.periods(item.feed_mm_min, length)
                scan.lines = max(scan.lines, int(item.lines[-1]))
            else:
                if check:
                    assert profile is not None
                    check_line(profile, item.text, file=name, line=item.line, codes=item.codes)
                scan.lines = max(scan.lines, item.line)
            keep(item)
    except InputError as err:  # the run builder's, or a line the lexer would not end
        found.insert(0, err)
    if found:
        _count_more(scan, events, found)
    else:
        scan.ended = machine.ended
    scan.refused = found
    scan.refusals = max(scan.refusals, len(found))
    scan.scanned_to = max(scan.scanned_to, scan.lines)
    return scan


def _until_refused(events: Iterable[BatchedEvent], found: list[InputError]
                   ) -> Iterator[BatchedEvent]:
    """``events`` while no line has been refused."""
    for event in events:
        if found:
            return
        yield event


def _count_more(scan: Scan, events: Iterator[BatchedEvent], found: list[InputError]) -> None:
    """Go on reading ``events`` to count the refused lines after the first."""
    first = found[0].line or 0
    stop = first + max(first, COUNT_LINES)
    last, dropped = first, 0
    try:
        for event in events:
            last = (event.first_line + len(event.texts) - 1 if isinstance(event, FeedLines)
                    else event.line)
            if len(found) > KEEP_REFUSALS:
                dropped += len(found) - KEEP_REFUSALS
                del found[KEEP_REFUSALS:]
            if last >= stop:
                break
        else:
            scan.scanned_to = scan.lines = max(last, found[-1].line or 0)
            scan.refusals = len(found) + dropped
            return
    except InputError as err:  # a line that never ends: the scan stops there
        found.append(err)
    scan.complete = False
    scan.scanned_to = last
    scan.refusals = len(found) + dropped
