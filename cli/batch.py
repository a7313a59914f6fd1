"""Several inputs converted into a directory, in parallel processes.

Each input is converted on its own (:func:`~subtraj.cli.conversion.convert_input`) and
written atomically to ``DIR/<its name>``; an input that fails is reported and leaves no file,
the others are written, and the exit status is 2.
"""

from __future__ import annotations

import os
from concurrent.futures import ProcessPoolExecutor

import click

from subtraj.cli.conversion import convert_input, output_kind, summary_line
from subtraj.cli.options import CommandLine
from subtraj.cli.version import package_version
from subtraj.core.errors import SubtrajError, UsageError

__all__ = ["convert_batch", "batch_outputs"]


def _one(path: str, output: str, line: CommandLine, kind: str) -> tuple[str, str | None]:
    """Worker: (summary line, None) on success, (path, error) on a user error."""
    try:
        outcome = convert_input(path, output, line, kind=kind, version=package_version(),
                                show=False)
    except SubtrajError as err:
        return path, str(err.located(file=path))
    return summary_line(outcome), None


def batch_outputs(inputs: tuple[str, ...], directory: str) -> list[str]:
    """DIR/<input's name> for every input; refuses stdin, repeats and writing over an input."""
    outputs = []
    for path in inputs:
        if path == "-":
            raise UsageError("'-' (stdin) cannot be one of several inputs")
        outputs.append(os.path.join(directory, os.path.basename(path)))
    if len(set(outputs)) != len(outputs):
        raise UsageError("two inputs have the same name; their outputs would collide")
    for path, out in zip(inputs, outputs, strict=True):
        if os.path.exists(out) and os.path.samefile(path, out):
            raise UsageError(f"{out} would overwrite its input {path}")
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
    outputs = batch_outputs(inputs, directory)
    workers = min(jobs if jobs is not None else os.cpu_count() or 1, len(inputs))
    kinds = [output_kind(to, out) for out in outputs]
    if workers == 1:
        results = [_one(i, o, line, k) for i, o, k in zip(inputs, outputs, kinds, strict=True)]
    else:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            futures = [pool.submit(_one, i, o, line, k)
                       for i, o, k in zip(inputs, outputs, kinds, strict=True)]
            results = [f.result() for f in futures]
    failed = 0
    for message, error in results:
        if error is None:
            click.echo(message, err=True)
        else:
            failed += 1
            click.echo(f"subtraj: {error}", err=True)
    if failed:
        raise UsageError(f"{failed} of {len(inputs)} inputs failed (no output written for them)")
