"""``subtraj metrics``: the metrics report of a conversion, without its output.

It takes the options of ``convert`` that describe the conversion (:mod:`subtraj.cli.options`)
and runs the pipeline into a collecting sink; the report goes to stderr as a table, or to
stdout as JSON with ``--json``, and ``--plot`` draws the figures.
"""

from __future__ import annotations

from typing import Any

import click

from subtraj.cli.conversion import convert_input, warn
from subtraj.cli.figures import plot_format, require_matplotlib
from subtraj.cli.files import check_files, run_inputs
from subtraj.cli.options import CommandLine, job_options
from subtraj.cli.version import package_version
from subtraj.core.pipeline import Recorder
from subtraj.core.trace import Trace
from subtraj.gcode.formats import DEFAULT_FORMAT

__all__ = ["metrics"]

def _check_files(input_path: str, profile: str | None, tool_table: str | None,
                 json_stdout: bool, plot_path: str | None) -> None:
    """Refuse, before the run, outputs that could not be written or that are inputs."""
    outputs = [("JSON report", "-")] if json_stdout else []
    if plot_path is not None:
        plot_format(plot_path)
        outputs.append(("plot", plot_path))
    check_files(run_inputs([input_path], profile, tool_table), outputs)
    if plot_path is not None:
        require_matplotlib()


@click.command()
@click.argument("input_path", metavar="INPUT", type=click.Path(allow_dash=True))
@job_options
@click.option("--json", "json_stdout", is_flag=True,
              help="Print the JSON report on stdout instead of the table.")
@click.option("--plot", "plot_path", metavar="FILE.png|.svg",
              help="Draw the figures (needs matplotlib: pip install 'subtraj[plot]').")
def metrics(input_path: str, json_stdout: bool, plot_path: str | None, **values: Any) -> None:
    """Report eps1..eps5, the chord error and gouge warnings for INPUT (the options of convert;
    the program itself is not written).  --plot draws a G-code program whole (the output
    coloured by its distance to the programmed path), a point list as the paper's figures."""
    line = CommandLine.take(values)
    _check_files(input_path, line.values.get("profile"), line.values.get("tool_table"),
                 json_stdout, plot_path)
    recorder = Recorder()
    trace = Trace() if plot_path is not None else None  # the whole program, for its figure
    if trace is not None:
        recorder.tee(trace)
    outcome = convert_input(input_path, None, line, fmt=DEFAULT_FORMAT,
                            version=package_version(), recorder=recorder)
    warn(outcome)
    from subtraj.cli.report import deliver

    deliver(recorder.streams, outcome.settings.job, outcome.name,
            left_alone=outcome.summary.left_alone, json_stdout=json_stdout,
            table=not json_stdout, plot_path=plot_path, trace=trace)
