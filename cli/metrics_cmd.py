"""``subtraj metrics``: the metrics report of a conversion, without its output.

It takes the options of ``convert`` that describe the conversion (:mod:`subtraj.cli.options`)
and runs the pipeline into a collecting sink; the report goes to stderr as a table, or to
stdout as JSON with ``--json``, and ``--plot`` draws the figures.  With ``--to csv`` or
``--to hal`` the conversion is the servo table's: its rows are made (not written) and read as
the consumer reads them (:class:`~subtraj.gcode.table_rows.TableRows`): the report adds each
axis's worst velocity and acceleration against the limits, and ``--plot FILE.png`` draws
them over time in ``FILE-axes.png`` too.
"""

from __future__ import annotations

from typing import Any

import click

from subtraj.cli.conversion import convert_input, warn
from subtraj.cli.figures import axes_plot_path, plot_format, require_matplotlib
from subtraj.cli.files import check_files, run_inputs
from subtraj.cli.options import CommandLine, job_options
from subtraj.cli.report import TableTap, deliver
from subtraj.cli.version import package_version
from subtraj.core.pipeline import Recorder
from subtraj.core.trace import Trace
from subtraj.gcode.formats import FORMATS, format_named
from subtraj.gcode.output_format import Format
from subtraj.gcode.settings import Settings

__all__ = ["metrics"]


def _check_files(input_path: str, profile: str | None, tool_table: str | None,
                 json_stdout: bool, plot_path: str | None, table: bool) -> None:
    """Refuse, before the run, outputs that could not be written or that are inputs."""
    outputs = [("JSON report", "-")] if json_stdout else []
    if plot_path is not None:
        plot_format(plot_path)
        outputs.append(("plot", plot_path))
        if table:
            outputs.append(("plot of the axes", axes_plot_path(plot_path)))
    check_files(run_inputs([input_path], profile, tool_table), outputs)
    if plot_path is not None:
        require_matplotlib()


class _Taps(TableTap):
    """The sinks the metrics add once the settings are known: the trace of the whole program
    (for ``--plot``), and a servo table's rows (:class:`~subtraj.cli.report.TableTap`)."""

    def __init__(self, recorder: Recorder, plot: bool) -> None:
        super().__init__(recorder)
        self.plot = plot
        self.trace: Trace | None = None

    def __call__(self, settings: Settings) -> None:
        if self.plot:
            self.trace = Trace(machine=settings.job.output.whole_motion)
            self.recorder.tee(self.trace)
        super().__call__(settings)


@click.command()
@click.argument("input_path", metavar="INPUT", type=click.Path(allow_dash=True))
@click.option("--to", "to", type=click.Choice([fmt.name for fmt in FORMATS]),
              help="The output whose numbers are measured: gcode (the default), or a servo "
                   "table (csv, hal: its rows are made, not written, and measured as the "
                   "consumer reads them).")
@click.option("--decimals", type=click.IntRange(0, 12),
              help="Digits after the point of the output measured (default: as convert's).")
@job_options
@click.option("--json", "json_stdout", is_flag=True,
              help="Print the JSON report on stdout instead of the table.")
@click.option("--plot", "plot_path", metavar="FILE.png|.svg",
              help="Draw the figures (needs matplotlib: pip install 'subtraj[plot]'); a "
                   "servo table's axes go to FILE-axes.png as well.")
def metrics(input_path: str, to: str | None, json_stdout: bool, plot_path: str | None,
            **values: Any) -> None:
    """Report eps1..eps5, the chord error and gouge warnings for INPUT (the options of convert;
    the program itself is not written).  --plot draws a G-code program whole (the output
    coloured by its distance to the programmed path), a point list as the paper's figures;
    with --to csv|hal each axis's velocity and acceleration over time as well."""
    line = CommandLine.take(values)
    fmt: Format | None = format_named(to) if to is not None else None
    table = fmt is not None and fmt.streams_motion
    _check_files(input_path, line.values.get("profile"), line.values.get("tool_table"),
                 json_stdout, plot_path, table)
    recorder = Recorder()
    taps = _Taps(recorder, plot_path is not None)
    outcome = convert_input(input_path, None, line, fmt=fmt, version=package_version(),
                            recorder=recorder, tap=taps)
    rows = taps.close()
    warn(outcome)
    deliver(recorder.streams, outcome.settings.job, outcome.name,
            left_alone=outcome.summary.left_alone, json_stdout=json_stdout,
            table=not json_stdout, plot_path=plot_path, trace=taps.trace, rows=rows)
