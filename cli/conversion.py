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
from typing import IO, Any, TextIO

import click
import numpy as np

from subtraj.cli import prescan
from subtraj.cli.inputs import Input, PointLines, open_input
from subtraj.cli.options import CommandLine
from subtraj.cli.output import atomic_text_output
from subtraj.cli.spool import Spool
from subtraj.cli.workers import WindowWorkers, worker_count
from subtraj.core import geometry
from subtraj.core.curves import banded_solve
from subtraj.core.errors import SubtrajError, UsageError
from subtraj.core.jit import ahead_of_time, preload, use_compiled
from subtraj.core.job import Job
from subtraj.core.pipeline import Recorder, Sink, Summary, convert, writes_blocks
from subtraj.core.toolpath import Item, Run, Verbatim
from subtraj.core.walk import jit as walk_jit
from subtraj.gcode import formatting, lexer
from subtraj.gcode.csv_writer import CsvWriter
from subtraj.gcode.gcode_writer import GcodeWriter
from subtraj.gcode.points import read_points
from subtraj.gcode.profiles import check_line
from subtraj.gcode.scan import Dialect, Scan, scan_gcode
from subtraj.gcode.source import BYTES_PER_STEP

__all__ = ["Outcome", "convert_input", "output_kind", "summary_line", "warnings_of", "warn"]

#: Inputs at least this big show a progress bar (by bytes read) when stderr is a terminal.
PROGRESS_MIN_BYTES = 1 << 20
#: Servo steps' worth of work (the unit of the compiled-kernel rule) per point of a G-code
#: run: fitting, subdividing and planning blocks through it in plain Python.
WORK_PER_POINT = 4
#: Codes the generated blocks use; the profile must accept them.
GENERATED_CODES = ("G1", "G90", "G91")


@dataclass(frozen=True)
class Outcome:
    """What converting one input did: its name, job and summary; the sizes (bytes) of its
    input (0: unknown) and of the output written; the warnings of the scan."""

    name: str
    job: Job
    summary: Summary
    input_bytes: int = 0
    output_bytes: int = 0
    warnings: tuple[str, ...] = ()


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
        with contextlib.ExitStack() as stack:
            stack.enter_context(_named(source.name))
            # numbers out of float range are refused by the checks that name them; numpy's
            # own warnings about them are not for the user
            stack.enter_context(np.errstate(over="ignore", invalid="ignore",
                                            divide="ignore"))
            advance = stack.enter_context(_progress(source, show))
            warnings: tuple[str, ...] = ()
            to_fit = source.size // BYTES_PER_STEP  # a point list: about a point a row
            if source.kind == "gcode":
                spool = stack.enter_context(Spool())
                scan = _scan(source, job, spool, advance)
                warnings = prescan.verdict(scan, job, source.name, max_steps=line.max_steps)
                if loader is None:  # a small file with much to fit (arcs, long runs)
                    loader = _preload(scan.points * WORK_PER_POINT * BYTES_PER_STEP, "gcode")
                items: Iterable[Item] = spool.items()
                to_fit = scan.points
            else:
                items = _points(source, job, advance)
            workers = stack.enter_context(_workers(job, to_fit, recorder))
            if output is None:
                assert recorder is not None
                summary, written = convert(items, job, recorder), 0
            else:
                with atomic_text_output(output) as out:
                    counted = _CountedText(out)
                    summary = _write(items, job, source, counted, kind, recorder, workers)
                    written = counted.chars
        # only a conversion that went through waits for the loader: a refusal exits at once
        # (the loader is a daemon thread)
        if loader is not None:
            loader.join()
    return Outcome(source.name, job, summary, source.size, written, warnings)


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


def _points(source: Input, job: Job, advance: Callable[[int], None] | None) -> Iterable[Item]:
    """A point list's items, read in parts (``advance``: called with the bytes read, for a
    progress bar)."""
    rows = PointLines(source)
    lines = rows if advance is None else _counted(rows, advance)
    return read_points(lines, name=source.name, closed=job.curve.closed, ending=rows.ending)


def _scan(source: Input, job: Job, spool: Spool, advance: Callable[[int], None] | None
          ) -> Scan:
    """Read the whole G-code program into ``spool``: what :func:`scan_gcode` found."""
    binary = source.binary if advance is None else _Counted(source.binary, advance)
    profile = job.output.profile
    dialect = Dialect(max_line=profile.max_line_length if job.output.kind == "gcode" else None,
                      checksums=profile.checksums)
    keep = spool.keep
    if job.output.kind == "gcode" and (profile.codes is not None or profile.refuse
                                       or profile.max_line_length is not None):
        def keep(item: Item) -> None:
            if isinstance(item, Verbatim):
                check_line(profile, item.text, file=source.name, line=item.line,
                           codes=item.codes)
            spool.keep(item)

    def periods(run: Run, length_mm: float) -> float:
        return length_mm / (job.run_feed_mm_min(run.feed_mm_min) / 60.0 * job.period_s)

    return scan_gcode(binary, name=source.name, size=source.size, dialect=dialect, keep=keep,
                      periods=periods)


class _CountedText:
    """A text stream that counts the characters written (one byte each: latin-1)."""

    def __init__(self, stream: TextIO) -> None:
        self.stream = stream
        self.chars = 0

    def write(self, text: str) -> int:
        self.chars += len(text)
        return self.stream.write(text)


@contextlib.contextmanager
def _workers(job: Job, points: int, recorder: Recorder | None) -> Iterator[WindowWorkers | None]:
    """Worker processes for a big conversion whose pieces are small (G-code blocks; a servo
    table's window is too big to send whole) and not recorded for the metrics; else None."""
    count = worker_count(points)
    if count == 0 or recorder is not None or not writes_blocks(job):
        yield None
        return
    with WindowWorkers(job, count) as workers:
        yield workers


def _write(items: Iterable[Item], job: Job, source: Input, out: Any, kind: str,
           recorder: Recorder | None, workers: WindowWorkers | None = None) -> Summary:
    writer: GcodeWriter | CsvWriter
    if kind == "csv":
        writer = CsvWriter(out, period_s=job.period_s)
    else:
        writer = GcodeWriter(out, job, source_name=source.name, newline=source.newline,
                             standalone=source.kind == "points")
    sink: Sink = writer if recorder is None else recorder.tee(writer)
    summary = convert(items, job, sink, window_map=workers)
    writer.close()
    return summary


def _preload(size_bytes: int, kind: str) -> threading.Thread | None:
    """A big input runs compiled: load the kernels in a thread, in the order they are needed
    (G-code: the lexer, which the reader waits for; then the walk and the formatter, while the
    first runs are read and fitted).  A point list's row is about as long as a CAM line, so
    the one rule reads its size the same way (its windows alone are too small to ask for
    compiled kernels, though the list is big).  Kernels built ahead of time need no loading."""
    if (ahead_of_time() or not use_compiled(size_bytes // BYTES_PER_STEP)
            or os.environ.get("SUBTRAJ_JIT") == "0"):
        return None
    first = (lexer.warm_up,) if kind == "gcode" else ()  # a point list has no lexer
    loader = threading.Thread(target=preload,
                              args=(*first, walk_jit.warm_up, geometry.warm_up,
                                    formatting.warm_up, banded_solve.warm_up),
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
        f"{prescan.size_note(outcome.input_bytes, outcome.output_bytes)}"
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
    size = prescan.size_warning(name, outcome.job, outcome.input_bytes, outcome.output_bytes)
    if size is not None:
        lines.append(size)
    return lines


def _gouge_lines(outcome: Outcome) -> list[str]:
    job = outcome.job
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
