"""One input converted: open it, build its job, read it, run the pipeline into a writer.

This is where files meet the pipeline: the input is opened (and its kind decided), the job
built from the command line (:class:`~subtraj.cli.options.CommandLine`), the reader chosen
(G-code or point list), the writer chosen (G-code program or CSV table) and written
atomically, and the outcome summarised on stderr.
"""

from __future__ import annotations

import contextlib
import os
import sys
import threading
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from typing import IO, TextIO

import click

from subtraj.cli.inputs import Input, PointLines, open_input
from subtraj.cli.options import CommandLine
from subtraj.cli.output import atomic_text_output
from subtraj.core.errors import SubtrajError, UsageError
from subtraj.core.jit import preload, use_compiled
from subtraj.core.job import Job
from subtraj.core.pipeline import Recorder, Sink, Summary, convert
from subtraj.core.toolpath import Item
from subtraj.core.walk import jit as walk_jit
from subtraj.gcode import formatting, lexer
from subtraj.gcode.csv_writer import CsvWriter
from subtraj.gcode.gcode_writer import GcodeWriter
from subtraj.gcode.points import read_points
from subtraj.gcode.reader import read_gcode
from subtraj.gcode.source import BYTES_PER_STEP

__all__ = ["Outcome", "convert_input", "output_kind", "summary_line"]

#: Inputs at least this big show a progress bar (by bytes read) when stderr is a terminal.
PROGRESS_MIN_BYTES = 1 << 20
#: Codes the generated blocks use; the profile must accept them.
GENERATED_CODES = ("G1", "G90", "G91")


@dataclass(frozen=True)
class Outcome:
    """What converting one input did: its name, job and summary."""

    name: str
    job: Job
    summary: Summary


def output_kind(to: str | None, output: str) -> str:
    """``--to`` if given, else from OUTPUT's suffix (.csv = table), else gcode."""
    if to:
        return to
    if output != "-" and os.path.splitext(output)[1].lower() == ".csv":
        return "csv"
    return "gcode"


def convert_input(
    path: str,
    output: str | None,
    line: CommandLine,
    *,
    kind: str,
    version: str,
    recorder: Recorder | None = None,
    show: bool = True,
) -> Outcome:
    """Convert ``path`` ('-' = stdin) to ``output`` ('-' = stdout; None = nothing written,
    for the metrics alone) as ``kind`` ('gcode' or 'csv')."""
    with open_input(path, line.input_kind) as source:
        if source.kind == "gcode" and kind == "csv":
            raise UsageError("G-code input converts to G-code (--to csv takes point lists)")
        job = line.job(source.kind, output=kind if output is not None else "none",
                       version=version, metrics=recorder is not None)
        _check_profile(job)
        loader = _preload(source.size, source.kind)
        try:
            with _progress(source, show) as advance, _named(source.name):
                items = _items(source, job, advance)
                if output is None:
                    assert recorder is not None
                    summary = convert(items, job, recorder)
                else:
                    with atomic_text_output(output) as out:
                        summary = _write(items, job, source, out, kind, recorder)
        finally:
            if loader is not None:
                loader.join()
    return Outcome(source.name, job, summary)


@contextlib.contextmanager
def _named(name: str) -> Iterator[None]:
    """Errors of the pipeline name the input they are about."""
    try:
        yield
    except SubtrajError as err:
        raise err.located(file=name) from None


def _check_profile(job: Job) -> None:
    profile = job.output.profile
    if job.output.kind != "gcode":
        return
    for code in GENERATED_CODES:
        if not profile.accepts(code):
            raise UsageError(f"profile {profile.name!r} does not accept {code}, "
                             "which the converted program needs")


def _items(source: Input, job: Job, advance: Callable[[int], None] | None) -> Iterable[Item]:
    """The input's items (``advance``: called with the bytes read, for a progress bar)."""
    if source.kind == "points":
        rows = PointLines(source)
        lines = rows if advance is None else _counted(rows, advance)
        return read_points(lines, name=source.name, closed=job.curve.closed, ending=rows.ending)
    binary = source.binary if advance is None else _Counted(source.binary, advance)
    return read_gcode(binary, name=source.name, size=source.size)


def _write(items: Iterable[Item], job: Job, source: Input, out: TextIO, kind: str,
           recorder: Recorder | None) -> Summary:
    writer: GcodeWriter | CsvWriter
    if kind == "csv":
        writer = CsvWriter(out, period_s=job.period_s)
    else:
        writer = GcodeWriter(out, job, source_name=source.name, newline=source.newline,
                             standalone=source.kind == "points")
    sink: Sink = writer if recorder is None else recorder.tee(writer)
    summary = convert(items, job, sink)
    writer.close()
    return summary


def _preload(size_bytes: int, kind: str) -> threading.Thread | None:
    """A big input runs compiled: load the kernels in a thread, in the order they are needed
    (G-code: the lexer, which the reader waits for; then the walk and the formatter, while the
    first runs are read and fitted).  A point list's row is about as long as a CAM line, so
    the one rule reads its size the same way (its windows alone are too small to ask for
    compiled kernels, though the list is big)."""
    if not use_compiled(size_bytes // BYTES_PER_STEP) or os.environ.get("SUBTRAJ_JIT") == "0":
        return None
    lex = (lexer.warm_up,) if kind == "gcode" else ()
    loader = threading.Thread(target=preload,
                              args=(*lex, walk_jit.warm_up, formatting.warm_up),
                              name="subtraj-kernel-loader", daemon=True)
    loader.start()
    return loader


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
    s, job = outcome.summary, outcome.job
    against = "of the programmed path" if job.source == "gcode" else "of the curve"
    levels = (f"level {s.levels[0]}" if s.levels[0] == s.levels[1]
              else f"levels {s.levels[0]}-{s.levels[1]}") if s.pieces else "no curve"
    return (
        f"subtraj: {outcome.name}: {s.lines} lines, {s.verbatim} verbatim, {s.runs} runs "
        f"({s.pieces} pieces), {s.steps} steps, {levels}, within "
        f"{s.max_bound_mm * 1000:.3g} um {against}"
    )


def warn_gouges(outcome: Outcome) -> None:
    """One warning line per place where the tool would gouge."""
    job = outcome.job
    for gouge in outcome.summary.gouges:
        where = gouge.line or "?"
        click.echo(
            f"{outcome.name}:{where}: warning: the tool radius {job.feed.tool_radius_mm:.4f} mm "
            f"is larger than the radius of curvature {gouge.radius_mm:.5f} mm on the "
            f"{job.feed.tool_side}: the tool would gouge", err=True,
        )
