"""One input converted: open it, make its settings, and run the program API into a file.

This is where files meet the conversion: the input is opened (and its kind decided), the
settings made from the command line (:class:`~subtraj.cli.options.CommandLine`), the program
read and written by :mod:`subtraj.gcode.program` (a G-code program's scan kept in a
temporary file, the windows of a big one certified by worker processes) into an output
written atomically, and the outcome summarised on stderr.
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from typing import IO, TextIO

import click

from subtraj.cli import sizes
from subtraj.cli.inputs import Input, PointLines, open_input
from subtraj.cli.options import CommandLine
from subtraj.cli.output import atomic_text_output
from subtraj.cli.spool import Spool
from subtraj.cli.workers import WindowWorkers, worker_count
from subtraj.core.pipeline import Recorder, Summary, writes_blocks
from subtraj.core.units import plain, plural
from subtraj.gcode import program
from subtraj.gcode.formats import format_for
from subtraj.gcode.output_format import Format
from subtraj.gcode.settings import Settings

__all__ = ["Outcome", "convert_input", "output_format", "summary_line", "warnings_of", "warn"]

#: Inputs at least this big show a progress bar (by bytes read) when stderr is a terminal.
PROGRESS_MIN_BYTES = 1 << 20


@dataclass(frozen=True)
class Outcome:
    """What converting one input did: its name, settings and summary; the sizes (bytes) of
    its input (0: unknown) and of the output written; the warnings of its reading."""

    name: str
    settings: Settings
    summary: Summary
    input_bytes: int = 0
    output_bytes: int = 0
    warnings: tuple[str, ...] = ()


def output_format(to: str | None, output: str) -> Format:
    """``--to`` if given, else from OUTPUT's suffix (.csv = table), else G-code."""
    return format_for(to, output)


def convert_input(
    path: str,
    output: str | None,
    line: CommandLine,
    *,
    fmt: Format | None,
    version: str,
    recorder: Recorder | None = None,
    show: bool = True,
    tap: Callable[[Settings], None] | None = None,
) -> Outcome:
    """Convert ``path`` ('-' = stdin) to ``output`` ('-' = stdout; None = nothing written,
    for the metrics alone) in format ``fmt`` (None: the metrics alone, with the default
    format's numbers).  tap : told the settings before the conversion runs (the metrics add
    their sinks to ``recorder`` there)."""
    with open_input(path, line.input_kind) as opened:
        settings = line.settings(opened.kind, fmt, version=version,
                                 metrics=recorder is not None)
        if tap is not None:
            tap(settings)
        with contextlib.ExitStack() as stack:
            advance = stack.enter_context(_progress(opened, show))
            source = _source(opened, advance)
            spool = stack.enter_context(Spool()) if opened.kind == "gcode" else None
            read = program.read_program(source, settings, store=spool)
            workers = stack.enter_context(_workers(settings, read.points, recorder))
            if output is None:
                assert recorder is not None
                summary, written = program.write_program(read, settings, None,
                                                         recorder=recorder), 0
            else:
                with atomic_text_output(output) as out:
                    counted = _CountedText(out)
                    summary = program.write_program(read, settings, counted,
                                                    newline=opened.newline, recorder=recorder,
                                                    window_map=workers)
                    written = counted.chars
    return Outcome(opened.name, settings, summary, opened.size, written, read.warnings)


def _source(opened: Input, advance: Callable[[int], None] | None) -> program.Source:
    """The program API's view of an opened input (``advance``: told the bytes read, for a
    progress bar)."""
    if opened.kind == "gcode":
        binary = opened.binary if advance is None else _Counted(opened.binary, advance)
        return program.Source(opened.name, "gcode", binary=binary, size=opened.size,
                              newline=opened.newline)
    rows = PointLines(opened)
    lines: Iterable[str] = rows if advance is None else _counted(rows, advance)
    return program.Source(opened.name, "points", lines=lines, size=opened.size,
                          newline=opened.newline, ending=rows.ending)


class _CountedText:
    """A text stream that counts the characters written (one byte each: latin-1)."""

    def __init__(self, stream: TextIO) -> None:
        self.stream = stream
        self.chars = 0

    def write(self, text: str) -> int:
        self.chars += len(text)
        return self.stream.write(text)


@contextlib.contextmanager
def _workers(settings: Settings, points: int, recorder: Recorder | None
             ) -> Iterator[WindowWorkers | None]:
    """Worker processes for a big conversion whose pieces are small (G-code blocks; a servo
    table's window is too big to send whole) and not recorded for the metrics; else None."""
    count = worker_count(points)
    if count == 0 or recorder is not None or not writes_blocks(settings.job):
        yield None
        return
    with WindowWorkers(settings.job, count) as workers:
        yield workers


class _Counted:
    """A byte stream that tells ``advance`` how many bytes each read gave."""

    def __init__(self, stream: IO[bytes], advance: Callable[[int], None]) -> None:
        self.stream = stream
        self.advance = advance

    def read(self, size: int = -1) -> bytes:
        data = self.stream.read(size)
        self.advance(len(data))
        return data


def _counted(lines: Iterable[str], advance: Callable[[int], None]) -> Iterator[str]:
    """``lines``, telling ``advance`` the characters (bytes) read every 4096 lines."""
    done = 0
    for number, text in enumerate(lines):
        done += len(text)
        if number % 4096 == 4095:
            advance(done)
            done = 0
        yield text


@contextlib.contextmanager
def _progress(source: Input, show: bool) -> Iterator[Callable[[int], None] | None]:
    """A transient progress bar by bytes read, on a terminal for big inputs: a function that
    advances it by so many bytes (None: no bar)."""
    if not (show and sys.stderr.isatty() and source.size >= PROGRESS_MIN_BYTES):
        yield None
        return
    from rich.console import Console  # only for a terminal: rich costs 50 ms to import
    from rich.progress import BarColumn, DownloadColumn, Progress, TextColumn, TimeElapsedColumn

    bar = Progress(
        TextColumn(f"[bold]{os.path.basename(source.name)}"), BarColumn(), DownloadColumn(),
        TimeElapsedColumn(), console=Console(stderr=True), transient=True,
    )
    with bar:
        task = bar.add_task("reading", total=source.size)
        yield lambda count: bar.advance(task, count)


def summary_line(outcome: Outcome) -> str:
    """The one stderr line that says what a conversion did."""
    s = outcome.summary
    against = ("of the programmed path" if outcome.settings.job.source.programmed
               else "of the curve")
    levels = (f"level {s.levels[0]}" if s.levels[0] == s.levels[1]
              else f"levels {s.levels[0]}-{s.levels[1]}") if s.pieces else "no curve"
    return (
        f"subtraj: {outcome.name}: {plural(s.lines, 'line')}, {s.verbatim} verbatim, "
        f"{plural(s.runs, 'run')} ({plural(s.pieces, 'piece')}), {plural(s.steps, 'step')}, "
        f"{levels}, within "
        f"{plain(s.max_bound_mm * 1000)} um {against}"
        f"{sizes.size_note(outcome.input_bytes, outcome.output_bytes)}"
    )


def warnings_of(outcome: Outcome) -> list[str]:
    """The warnings of a conversion, one line each: the scan's, the feed moves left alone
    (with why, how many, and the first line), the tool's gouges, and an output far bigger
    than its input."""
    name, s = outcome.name, outcome.summary
    lines = list(outcome.warnings)
    if s.left_alone:
        total = sum(count for count, _ in s.left_alone.values())
        what = ("nothing was smoothed: every feed move" if s.runs == 0
                else f"{total} feed move{'s' * (total != 1)}")
        lines.append(f"{name}: {what} left verbatim:")
        for reason, (count, first) in sorted(s.left_alone.items(), key=lambda kv: kv[1][1]):
            lines.append(f"{name}:{first}: {count} move{'s' * (count != 1)}: {reason}")
    lines.extend(_gouge_lines(outcome))
    size = sizes.size_warning(name, outcome.settings, outcome.input_bytes,
                              outcome.output_bytes)
    if size is not None:
        lines.append(size)
    return lines


def _gouge_lines(outcome: Outcome) -> list[str]:
    job = outcome.settings.job
    return [
        f"{outcome.name}:{gouge.line or '?'}: warning: the tool radius "
        f"{job.feed.tool_radius_mm:.4f} mm is larger than the radius of curvature "
        f"{gouge.radius_mm:.5f} mm on the {job.feed.tool_side}: the tool would gouge"
        for gouge in outcome.summary.gouges
    ]


def warn(outcome: Outcome) -> None:
    """Every warning of :func:`warnings_of` on stderr."""
    for text in warnings_of(outcome):
        click.echo(text, err=True)
