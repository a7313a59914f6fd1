"""One input converted, from its source to a writer: the program-level API.

::

    Source ──► read_program ──► Program ──► write_program ──► Summary
                 G-code: scan (lexer, interpreter, runs; every refusal first) → store
                         → verdict (refusals, --max-steps, warnings)
                 points: the parts of the list, each counted against --max-steps
                                       format's writer ◄── core pipeline (windows, workers)

:func:`convert` does both steps; :func:`convert_text` is text in, text out (tests, library
use).  The caller owns files, terminals and processes: it hands in the input as streams
(:class:`Source`), where to keep a scanned program (:class:`ItemStore`; default: memory),
where the windows are certified (``window_map``: worker processes) and the output stream.
Errors are :class:`~subtraj.core.errors.SubtrajError` named by the input's file.
"""

from __future__ import annotations

import contextlib
import io
import os
import threading
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from subtraj.core import geometry
from subtraj.core.curves import banded_solve
from subtraj.core.errors import InputError, SubtrajError
from subtraj.core.jit import ahead_of_time, preload, use_compiled
from subtraj.core.pipeline import Recorder, Sink, Summary, WindowMap
from subtraj.core.pipeline import convert as run_pipeline
from subtraj.core.toolpath import Item
from subtraj.core.walk import jit as walk_jit
from subtraj.gcode import formatting, lexer
from subtraj.gcode.output_format import TextOut
from subtraj.gcode.points import Ending, looks_like_points, read_points
from subtraj.gcode.scan import scan_gcode
from subtraj.gcode.settings import Settings, make_settings
from subtraj.gcode.source import BYTES_PER_STEP, ByteStream
from subtraj.gcode.verdict import StepBudget, verdict

__all__ = ["Source", "ItemStore", "Program", "Outcome", "read_program", "write_program",
           "convert", "convert_text", "WORK_PER_POINT"]

#: Servo steps' worth of work (the unit of the compiled-kernel rule) per point of a G-code
#: run: fitting, subdividing and planning blocks through it in plain Python.
WORK_PER_POINT = 4


@dataclass
class Source:
    """An input to convert: its name (for messages and the header) and kind ('gcode' or
    'points'), its bytes (G-code is read a buffer at a time) or its lines (a point list's,
    line endings kept or not), its size in bytes (0: unknown), its line ending, and for a
    point list its end on demand (:data:`~subtraj.gcode.points.Ending`)."""

    name: str
    kind: str
    binary: ByteStream | None = None
    lines: Iterable[str] | None = None
    size: int = 0
    newline: str = "\n"
    ending: Ending | None = None


class ItemStore(Protocol):
    """Where a scanned program's items wait until they are converted (in order, read once)."""

    def keep(self, item: Item) -> None: ...

    def items(self) -> Iterator[Item]: ...


class _Memory:
    """An :class:`ItemStore` in memory (a small program, tests)."""

    def __init__(self) -> None:
        self._items: list[Item] = []

    def keep(self, item: Item) -> None:
        self._items.append(item)

    def items(self) -> Iterator[Item]:
        items, self._items = self._items, []
        yield from items


@dataclass
class Program:
    """An input read and judged, ready to write: its items in order, the warnings of its
    reading, the points to fit (the work: the caller sizes its workers by it) and the
    thread loading the compiled kernels (None: none needed)."""

    name: str
    items: Iterable[Item]
    warnings: tuple[str, ...] = ()
    points: int = 0
    loader: threading.Thread | None = field(default=None, repr=False)


@dataclass(frozen=True)
class Outcome:
    """What converting one input did: its summary and the warnings of its reading."""

    summary: Summary
    warnings: tuple[str, ...] = ()


@contextlib.contextmanager
def _named(name: str) -> Iterator[None]:
    """Errors name the input they are about; numbers out of float range are refused by the
    checks that name them (numpy's own warnings about them are not for the user)."""
    try:
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            yield
    except SubtrajError as err:
        raise err.located(file=name) from None


def read_program(source: Source, settings: Settings, *,
                 store: ItemStore | None = None) -> Program:
    """Read ``source`` for ``settings``: a G-code program is scanned whole into ``store``
    (every refusal found before any curve is fitted) and judged (:func:`verdict`); a point
    list is read in parts as it is converted, each part counted against ``max_steps``."""
    loader = _load_kernels(source.size // BYTES_PER_STEP, source.kind)
    with _named(source.name):
        if source.kind != "gcode":
            assert source.lines is not None
            budget = StepBudget(settings, source.name)
            runs = read_points(source.lines, name=source.name, closed=settings.job.curve.closed,
                               ending=source.ending)
            return Program(source.name, (budget.take(run) for run in runs),
                           points=source.size // BYTES_PER_STEP, loader=loader)
        assert source.binary is not None
        kept = _Memory() if store is None else store
        scan = scan_gcode(source.binary, name=source.name, size=source.size,
                          rules=settings.line_rules, keep=kept.keep, job=settings.job,
                          profile=settings.profile if settings.format.uses_profile else None,
                          start_mm=settings.start_mm if settings.format.streams_motion
                          else None, tool_lengths=dict(settings.tool_lengths))
        warnings = verdict(scan, settings, source.name)
    if loader is None:  # a small file with much to fit (arcs, long runs)
        loader = _load_kernels(scan.points * WORK_PER_POINT, "gcode")
    return Program(source.name, kept.items(), warnings, scan.points, loader)


def write_program(program: Program, settings: Settings, out: TextOut | None, *,
                  newline: str = "\n", recorder: Recorder | None = None,
                  window_map: WindowMap | None = None) -> Summary:
    """Convert ``program``'s items into ``out`` in the settings' format (None: nothing is
    written; ``recorder`` then keeps the streams, for the metrics).  recorder : also keep
    every piece's stream; window_map : certify the windows elsewhere (the output is the
    same)."""
    with _named(program.name):
        if out is None:
            assert recorder is not None, "nothing to write to"
            summary = run_pipeline(program.items, settings.job, recorder)
        else:
            writer = settings.format.writer(out, settings, source_name=program.name,
                                            newline=newline)
            sink: Sink = writer if recorder is None else recorder.tee(writer)
            summary = run_pipeline(program.items, settings.job, sink, window_map=window_map)
            writer.close()
    # only a conversion that went through waits for the loader: a refusal ends at once (the
    # loader is a daemon thread)
    if program.loader is not None:
        program.loader.join()
    return summary


def convert(source: Source, settings: Settings, out: TextOut | None, *,
            store: ItemStore | None = None, recorder: Recorder | None = None,
            window_map: WindowMap | None = None) -> Outcome:
    """:func:`read_program`, then :func:`write_program` into ``out``."""
    program = read_program(source, settings, store=store)
    summary = write_program(program, settings, out, newline=source.newline, recorder=recorder,
                            window_map=window_map)
    return Outcome(summary, program.warnings)


def convert_text(text: str, *, name: str = "<input>", kind: str | None = None,
                 **options: Any) -> str:
    """Convert the program or point list ``text`` and give the output as text.

    kind : 'gcode' or 'points' (None: from the content, as for stdin).  options : those of
    :func:`~subtraj.gcode.settings.make_settings` (``to='csv'``, ``profile='grbl'``,
    ``tolerance_mm=0.01``, ...)."""
    if kind is None:
        kind = "points" if looks_like_points(text[:4096]) else "gcode"
    settings = make_settings(kind, **options)
    newline = "\r\n" if "\r\n" in text[:4096] else "\n"
    try:  # the reader reads bytes, one character each
        data = text.encode("latin-1")
    except UnicodeEncodeError as err:
        line = text.count("\n", 0, err.start) + 1
        col = err.start - text.rfind("\n", 0, err.start)
        raise InputError(f"{text[err.start]!r} is not a character of a G-code program or point "
                         "list (Latin-1)", file=name, line=line, col=col) from None
    source = Source(name, kind, size=len(data), newline=newline,
                    binary=io.BytesIO(data) if kind == "gcode" else None,
                    lines=text.splitlines(keepends=True) if kind != "gcode" else None)
    out = io.StringIO()
    convert(source, settings, out)
    return out.getvalue()


def _load_kernels(work_steps: int, kind: str) -> threading.Thread | None:
    """A big input runs compiled: load the kernels in a thread, in the order they are needed
    (G-code: the lexer, which the reader waits for; then the walk and the formatter, while the
    first runs are read and fitted).  Kernels built ahead of time need no loading."""
    if ahead_of_time() or not use_compiled(work_steps) or os.environ.get("SUBTRAJ_JIT") == "0":
        return None
    first: tuple[Callable[[], None], ...] = (lexer.warm_up,) if kind == "gcode" else ()
    loader = threading.Thread(target=preload,
                              args=(*first, walk_jit.warm_up, geometry.warm_up,
                                    formatting.warm_up, banded_solve.warm_up),
                              name="subtraj-kernel-loader", daemon=True)
    loader.start()
    return loader
