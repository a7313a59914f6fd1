"""Several inputs converted into a directory, each in a worker process of its own.

Each input is converted (:func:`~subtraj.cli.conversion.convert_input`) by a worker into a
temporary file that the parent made beside ``DIR/<its name>`` (:func:`~subtraj.cli.output.stage`);
the parent renames it into place when the worker reports success.  So:

* a failure of one input, whatever it is (bad input, an OS error, an internal error, a worker
  that was killed or ran out of memory), costs that input only: it is reported by name and
  leaves no file, the others are written, and the exit status is 2 (1 when every failure was
  an internal error);
* a stop signal to the parent kills its workers and removes their temporary files before it
  exits (128 + N); on Linux a worker also gets SIGTERM when its parent dies without cleaning
  up, and since only the parent renames, no output appears once the parent is gone.

``--jobs`` (default: one per CPU) is capped at the number of inputs and of CPUs this process
may run on.
"""

from __future__ import annotations

import collections
import contextlib
import multiprocessing
import multiprocessing.connection
import os
import signal
import sys
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import click

from subtraj.cli.conversion import convert_input, output_format, summary_line, warnings_of
from subtraj.cli.files import check_files, run_inputs
from subtraj.cli.main import EXIT_BAD_INPUT, EXIT_INTERNAL, EXIT_OK, EXIT_SIGNAL_BASE, failure
from subtraj.cli.options import CommandLine
from subtraj.cli.output import Staged, commit, discard, stage
from subtraj.cli.processes import death, die_with, usable_cpus
from subtraj.cli.signals import deferred, forked, signal_number
from subtraj.cli.version import package_version
from subtraj.core.errors import BatchError, UsageError
from subtraj.gcode.output_format import Format

__all__ = ["convert_batch", "batch_outputs", "usable_cpus"]

#: How often a worker that is done checks that its parent is still there (seconds).
_PARENT_CHECK_S = 0.5

#: What one input came to: an exit status (0 done) and the line that says so.
Result = tuple[int, str]


def convert_one(path: str, output: str, line: CommandLine, fmt: Format) -> Result:
    """Convert one input of a batch; every failure becomes its exit status and message."""
    try:
        outcome = convert_input(path, output, line, fmt=fmt, version=package_version(),
                                show=False)
    except Exception as err:  # each input reports its own failure, whatever it is
        return failure(err, path)
    return EXIT_OK, "\n".join([*warnings_of(outcome), summary_line(outcome)])


def _work(conn: Any, parent: int, path: str, output: str, line: CommandLine,
          fmt: Format) -> None:
    """A worker process: convert one input into its staged file, send back the result and
    wait until the parent has renamed (or removed) the file; if the parent is gone instead,
    remove the file, so that nothing is left behind."""
    try:
        forked()  # the parent forked it while holding the stop signals back
        die_with(parent, signal.SIGTERM)  # the worker removes its file, then exits
        conn.send(convert_one(path, output, line, fmt))
        while not conn.poll(_PARENT_CHECK_S) and os.getppid() == parent:
            pass
        if os.getppid() == parent:
            return
    except KeyboardInterrupt as stop:
        discard(output)
        sys.exit(EXIT_SIGNAL_BASE + signal_number(stop))
    discard(output)


@dataclass
class _Task:
    path: str
    output: str
    fmt: Format


@dataclass
class _Running:
    index: int  # the task's place among the inputs
    task: _Task
    output: str  # a Staged path, or the path itself for a device or FIFO
    process: Any  # multiprocessing's process object
    conn: Any  # the parent's end of the pipe to it (the result, then the parent's word)


def _finish(done: _Running) -> Result:
    """The result of a worker that is done or dead: its file renamed into place, or removed."""
    result: Result | None = None
    with contextlib.suppress(EOFError, OSError):  # a worker that died sent nothing
        if done.conn.poll():
            result = done.conn.recv()
    path = done.task.path
    if result is not None and result[0] == EXIT_OK and isinstance(done.output, Staged):
        try:
            commit(done.output)
        except OSError as err:
            result = failure(err, path)
    if result is None or result[0] != EXIT_OK:
        discard(done.output)
    with contextlib.suppress(OSError):
        done.conn.send(True)  # the file is in place or gone: the worker may end
    done.conn.close()
    done.process.join()
    return result or (EXIT_BAD_INPUT, f"subtraj: {path}: {death(done.process.exitcode)}")


def _stop_all(running: Iterable[_Running]) -> None:
    """Kill the workers still running, wait for them and remove their staged files."""
    with deferred():
        for one in running:
            if one.process.is_alive():
                one.process.kill()
        for one in running:
            one.process.join()
            one.conn.close()
            discard(one.output)


def _run(tasks: list[_Task], line: CommandLine, workers: int) -> list[Result]:
    """Every task in a worker process, ``workers`` at a time; results in the tasks' order."""
    context: Any = multiprocessing.get_context("fork" if sys.platform == "linux" else "spawn")
    waiting = collections.deque(enumerate(tasks))
    running: dict[int, _Running] = {}
    results: dict[int, Result] = {}
    try:
        while waiting or running:
            while waiting and len(running) < workers:
                index, task = waiting.popleft()
                with deferred():  # a stop now would leave a worker or a file unrecorded
                    try:
                        output = stage(task.output)
                    except OSError as err:
                        results[index] = failure(err, task.path)
                        continue
                    conn, child_conn = context.Pipe()
                    process = context.Process(
                        target=_work, daemon=True, name=f"subtraj-{os.path.basename(task.path)}",
                        args=(child_conn, os.getpid(), task.path, output, line, task.fmt))
                    try:
                        process.start()
                    except BaseException:
                        discard(output)
                        raise
                    finally:
                        child_conn.close()
                    running[index] = _Running(index, task, output, process, conn)
            ready = multiprocessing.connection.wait(
                [one.conn for one in running.values()]
                + [one.process.sentinel for one in running.values()])
            for index, one in list(running.items()):
                if one.conn in ready or one.process.sentinel in ready:
                    with deferred():
                        results[index] = _finish(running.pop(index))
    finally:
        _stop_all(list(running.values()))
    return [results[index] for index in range(len(tasks))]


def batch_outputs(inputs: tuple[str, ...], directory: str, profile: str | None = None,
                  tool_table: str | None = None) -> list[str]:
    """DIR/<input's name> for every input; refuses stdin, two inputs of the same name, and an
    output that is an input (the profile's file too) or cannot be written."""
    outputs = []
    named: dict[str, str] = {}  # output -> the input it is for
    for path in inputs:
        if path == "-":
            raise UsageError("'-' (stdin) cannot be one of several inputs")
        out = os.path.join(directory, os.path.basename(path))
        if out in named:
            raise UsageError(f"the inputs {named[out]} and {path} have the same name "
                             f"{os.path.basename(path)}: both would be written to {out}")
        named[out] = path
        outputs.append(out)
    check_files(run_inputs(inputs, profile, tool_table), [("output", out) for out in outputs])
    return outputs


def convert_batch(
    inputs: tuple[str, ...], directory: str, line: CommandLine, *, to: str | None,
    jobs: int | None,
) -> None:
    """Convert several inputs into ``directory``, ``jobs`` processes at a time."""
    if directory.endswith(("/", os.sep)) and not os.path.exists(directory):
        os.makedirs(directory)  # `-o DIR/` names a folder: make it, as the trailing / asks
    if not os.path.isdir(directory):
        raise UsageError(f"{directory} is not a directory (several inputs need -o DIR/)")
    outputs = batch_outputs(inputs, directory, line.values.get("profile"),
                            line.values.get("tool_table"))
    cpus = usable_cpus()
    workers = min(jobs if jobs is not None else cpus, cpus, len(inputs))
    tasks = [_Task(i, o, output_format(to, o)) for i, o in zip(inputs, outputs, strict=True)]
    results = _run(tasks, line, workers)
    failed = [status for status, _ in results if status != EXIT_OK]
    for _, message in results:
        click.echo(message, err=True)
    if failed:
        internal = all(status == EXIT_INTERNAL for status in failed)
        raise BatchError(f"{len(failed)} of {len(inputs)} inputs failed "
                         "(no output written for them)", internal=internal)
