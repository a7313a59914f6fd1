"""``subtraj convert``: a toolpath in, a fixed-chord stream out.

The command line becomes a :class:`~subtraj.cli.options.CommandLine`; each input is converted
by :func:`~subtraj.cli.conversion.convert_input`, which makes its
:class:`~subtraj.gcode.settings.Settings` and runs the program API
(:mod:`subtraj.gcode.program`: read, then write in the output's format,
:mod:`subtraj.gcode.formats`).  Several inputs go into a directory (:mod:`subtraj.cli.batch`).
Outputs are written safely (:mod:`subtraj.cli.output`): an output that is an input (the profile
too) or another output, or that cannot be written, is refused before anything is read
(:mod:`subtraj.cli.files`).
"""

from __future__ import annotations

import os
from typing import Any

import click

from subtraj.cli.conversion import convert_input, output_format, summary_line, warn
from subtraj.cli.files import check_files, run_inputs
from subtraj.cli.options import CommandLine, job_options
from subtraj.cli.version import package_version
from subtraj.core.errors import UsageError
from subtraj.core.pipeline import Recorder
from subtraj.gcode.formats import FORMATS

__all__ = ["convert"]


@click.command()
@click.argument(
    "input_paths", metavar="INPUT...", nargs=-1, required=True, type=click.Path(allow_dash=True)
)
@click.option("-o", "--output", default="-", metavar="OUTPUT",
              help="Output file ('-' = stdout; DIR/ for several inputs).")
@click.option("--to", "to", type=click.Choice([fmt.name for fmt in FORMATS]),
              help="Output format: " + "; ".join(f"{fmt.name}, {fmt.help}" for fmt in FORMATS)
              + " (default: from OUTPUT's suffix, else gcode).")
@click.option("--blocks", type=click.Choice(["band", "chord"]), default="band",
              show_default=True,
              help="G-code output: blocks as long as the band allows (for the controller's "
                   "planner), or one per servo period, one chord of the servo stream each.")
@click.option("--decimals", type=click.IntRange(0, 12),
              help="Digits after the point (default: enough for the chord and the band).")
@job_options
@click.option("--metrics", "metrics_path", metavar="FILE.json",
              help="Write the metrics report (JSON) to this file.")
@click.option("--jobs", type=click.IntRange(1), help="Several inputs: parallel processes.")
def convert(input_paths: tuple[str, ...], output: str, to: str | None,
            metrics_path: str | None, jobs: int | None, **values: Any) -> None:
    """Convert INPUT (point list or G-code; '-' = stdin) into a fixed-chord stream.

    Several inputs convert into a directory: ``-o DIR/`` (in parallel with --jobs).
    """
    line = CommandLine.take(values)
    if len(input_paths) > 1 or output.endswith(("/", os.sep)):
        if metrics_path is not None:
            raise UsageError("the metrics report takes one INPUT at a time")
        from subtraj.cli.batch import convert_batch

        convert_batch(input_paths, output, line, to=to, jobs=jobs)
        return
    if jobs is not None:
        raise UsageError("--jobs converts several inputs in parallel: give several INPUTs "
                         "and -o DIR/")
    if output != "-" and os.path.isdir(output):
        raise UsageError(f"{output} is a directory; give a file name (or DIR/ for a batch)")
    outputs = [("output", output)]
    if metrics_path is not None:
        outputs.append(("metrics report", metrics_path))
    check_files(run_inputs(input_paths, line.values.get("profile"),
                           line.values.get("tool_table")), outputs)
    recorder = tap = None
    if metrics_path is not None:
        from subtraj.cli.report import TableTap, deliver

        recorder = Recorder()
        tap = TableTap(recorder)  # a servo table's rows, for the report
    outcome = convert_input(input_paths[0], output, line, fmt=output_format(to, output),
                            version=package_version(), recorder=recorder, tap=tap)
    warn(outcome)
    click.echo(summary_line(outcome), err=True)
    if recorder is not None and tap is not None:
        deliver(recorder.streams, outcome.settings.job, outcome.name, metrics_path=metrics_path,
                left_alone=outcome.summary.left_alone, rows=tap.close())
