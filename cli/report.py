"""The metrics report: computed from the streams, shown as a rich table, written as JSON.

JSON layout: ``{"subtraj", "input", "settings", "metrics", "left_alone", "runs", "table",
"warnings", "notes"}``; ``metrics`` has ``eps1`` ... ``eps5`` (each ``{"rms_mm",
"rms_pct_of_step", "max_abs_mm"}``), ``chord_error_max_mm``, ``steps``,
``feed_limited_steps``, ``subdivision_level`` and more; ``table`` is None, or for a servo
table its rows and each axis's worst ratios to the limits (:func:`table_entry`).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from subtraj.cli.output import atomic_text_output
from subtraj.cli.version import package_version
from subtraj.core.job import Job
from subtraj.core.motion.limits import AXIS_NAMES
from subtraj.core.paper.machine import simulate
from subtraj.core.paper.metrics import RunMetrics, run_metrics, summary
from subtraj.core.pipeline import Recorder
from subtraj.core.stream import Stream
from subtraj.core.trace import Trace
from subtraj.core.units import plain, plural
from subtraj.gcode.settings import Settings
from subtraj.gcode.table_rows import TableRows

if TYPE_CHECKING:  # rich is imported when a table is drawn
    from rich.console import Console

__all__ = ["build_report", "table_entry", "TableTap", "render_table", "deliver", "NOTES"]

NOTES = [
    "eps1..eps5 are root-mean-square values: the paper writes <a-b> as the root of a sum, "
    "which grows with the number of steps; its figures (Fig. 7: a 10 % bubble gives eps1 of "
    "about 5 %) are an RMS in % of the step length, so both are given here: in mm and in % "
    "of l_step = f*Ts.",
    "eps1 = L_actual - L_commanded, eps2 = L_actual - l_step, eps3 = L_commanded - l_step, "
    "eps4 = arc - chord between consecutive targets, eps5 = |s_i - p_i|; the last step of a "
    "run (shorter: it lands on the end point) is left out of eps1, eps2, eps3, eps5.",
    "the curve is the run's interpolating spline evaluated a few levels finer than the walked "
    "polyline; chord_error_max_mm is the largest distance of that curve from any chord.",
    "gouge warnings: 'chord' where eps4 implies a chord error above the limit (on a circle "
    "arc - chord = 8 e^2 / (3 c)), 'tool' where the tool radius exceeds the contour's radius "
    "on the concave side.",
]

_MEANING = {
    "eps1": "L_actual - L_commanded (machine following error)",
    "eps2": "L_actual - l_step (machine or algorithm)",
    "eps3": "L_commanded - l_step (trajectory algorithm)",
    "eps4": "arc - chord (discretisation, gouging)",
    "eps5": "|s_i - p_i| (following error)",
}


def _ball(dims: int) -> str:
    return "disc (2-D run)" if dims == 2 else "ball (3-D run)"


def build_report(
    streams: Sequence[Stream], job: Job, source_name: str,
    left_alone: dict[str, tuple[int, int]] | None = None,
    rows: TableRows | None = None,
) -> tuple[dict[str, Any], list[RunMetrics]]:
    """Compute every stream's metrics (simulated if the job asks) and the JSON-ready report
    (``left_alone``: reason -> (moves, first line) of the feed moves written verbatim;
    ``rows``: a servo table's rows as read, for its ``table`` entry)."""
    runs: list[RunMetrics] = []
    bubble = job.simulation.bubble
    measured = [stream for stream in streams if stream.nurbs is None]  # the NURBS baseline
    for index, stream in enumerate(measured):  # has no subdivided curve to measure against
        simulation = None
        if bubble is not None:
            profile = stream.profile
            chord = profile.chord_mm if profile is not None else stream.chord_mm
            simulation = simulate(stream.curve, chord, bubble=bubble,
                                  seed=job.simulation.seed + index, interp=job.curve.interp)
        runs.append(run_metrics(stream, job, simulation=simulation, run_index=index))
    dims = measured[0].run.dims if measured else 2
    limit = job.feed
    report: dict[str, Any] = {
        "subtraj": package_version(),
        "input": source_name,
        "settings": {
            "period_s": job.period_s,
            "feed_mm_min": job.feed_mm_min,
            "tolerance_mm": job.curve.tolerance_mm,
            "chord_error_mm": limit.chord_error_mm,
            "tool_radius_mm": limit.tool_radius_mm,
            "tool_side": limit.tool_side,
            "max_accel_mm_s2": limit.max_accel_mm_s2,
            "interp": job.curve.interp,
            "scheme": job.curve.scheme,
            "adaptive": job.curve.adaptive,
            "simulate_error_pct": None if bubble is None else 100.0 * bubble,
            "simulate_ball": None if bubble is None else _ball(dims),
            "seed": job.simulation.seed,
        },
        "metrics": summary(runs),
        "left_alone": [{"reason": reason, "moves": count, "first_line": first}
                       for reason, (count, first) in (left_alone or {}).items()],
        "runs": [_run_entry(r, s) for r, s in zip(runs, measured, strict=True)],
        "table": None if rows is None else table_entry(rows),
        "warnings": [
            {
                "kind": w.kind,
                "run": w.run,
                "first_step": w.first_step,
                "last_step": w.last_step,
                "point": w.point,
                "line": w.line,
                ("chord_error_estimate_mm" if w.kind == "chord" else "contour_radius_mm"):
                    w.value_mm,
            }
            for r in runs
            for w in r.warnings
        ],
        "notes": NOTES,
    }
    return report, runs


class TableTap:
    """The tap of :func:`~subtraj.cli.conversion.convert_input` for a report: where the output
    is a servo table, its rows as read (:class:`~subtraj.gcode.table_rows.TableRows`) are
    teed from ``recorder``; :meth:`close` ends them after the run and gives them (None: no
    table)."""

    def __init__(self, recorder: Recorder) -> None:
        self.recorder = recorder
        self.rows: TableRows | None = None

    def __call__(self, settings: Settings) -> None:
        if settings.format.streams_motion:
            self.rows = TableRows(settings)
            self.recorder.tee(self.rows)

    def close(self) -> TableRows | None:
        if self.rows is not None:
            self.rows.close()
        return self.rows


def table_entry(rows: TableRows) -> dict[str, Any]:
    """The ``table`` entry of a report: a servo table's rows, decimals, limits and each axis's
    worst velocity and acceleration ratio to its limit with its row (finite differences of
    the written rows, at rest before the first and after the last), and its events."""
    trace = rows.trace
    entry: dict[str, Any] = {"format": rows.settings.format.name,
                             "rows": 0 if trace is None else trace.rows,
                             "period_s": rows.period_s, "decimals": rows.decimals,
                             "events": rows.events, "event_kinds": dict(rows.kinds)}
    if trace is None:
        return entry
    ratios = trace.ratios()
    entry.update({
        "duration_s": (trace.rows - 1) * rows.period_s,
        "axes": [AXIS_NAMES[a].lower() for a in range(trace.limits.axes)],
        "velocity_limit_mm_s": trace.limits.velocity_mm_s.tolist(),
        "accel_limit_mm_s2": trace.limits.accel_mm_s2.tolist(),
        "velocity_ratio": ratios.velocity.tolist(),
        "velocity_ratio_row": ratios.velocity_row.tolist(),
        "accel_ratio": ratios.accel.tolist(),
        "accel_ratio_row": ratios.accel_row.tolist(),
        "within_limits": ratios.within,
    })
    return entry


def _run_entry(metrics: RunMetrics, stream: Stream) -> dict[str, Any]:
    entry = summary([metrics])
    entry.pop("subdivision_levels", None)
    entry.pop("reference_levels", None)
    entry["label"] = stream.run.label
    entry["first_line"] = int(stream.lines[0]) if len(stream.lines) else 0
    entry["programmed_feed_mm_min"] = metrics.programmed_feed_mm_min
    entry["reference_level"] = metrics.reference_level
    return entry


def _um(value: float) -> str:
    return f"{value * 1000.0:.4f}"


def render_table(report: dict[str, Any], console: Console) -> None:
    """The report as a rich table (and a few lines) on ``console``."""
    from rich.table import Table

    m = report["metrics"]
    table = Table(title=f"subtraj metrics: {report['input']}", title_justify="left")
    table.add_column("metric")
    table.add_column("RMS (um)", justify="right")
    table.add_column("RMS (% of step)", justify="right")
    table.add_column("max |.| (um)", justify="right")
    table.add_column("what it measures")
    for key in ("eps1", "eps2", "eps3", "eps4", "eps5"):
        e = m[key]
        table.add_row(key, _um(e["rms_mm"]), f"{e['rms_pct_of_step']:.4f}",
                      _um(e["max_abs_mm"]), _MEANING[key])
    console.print(table)
    limit = m["chord_error_limit_mm"]
    console.print(
        f"steps {m['steps']}, feed-limited {m['feed_limited_steps']} "
        f"({100.0 * m['feed_limited_fraction']:.1f} %), feed {m['feed_min_mm_min']:.1f} to "
        f"{m['feed_max_mm_min']:.1f} mm/min, subdivision level {m['subdivision_level']}"
    )
    console.print(
        f"chord error max {_um(m['chord_error_max_mm'])} um (limit {_um(limit)} um); "
        f"walked polyline within {_um(m['polyline_bound_mm'])} um of the curve"
    )
    sim = report["settings"]["simulate_error_pct"]
    if sim is not None:
        console.print(f"simulated machine: {sim:.1f} % of the step, uniform in a "
                      f"{report['settings']['simulate_ball']}, seed {report['settings']['seed']}")
    console.print("RMS, not the paper's root of a sum: see 'notes' in --json.", style="dim")
    for w in report["warnings"][:20]:
        where = f"line {w['line']}" if w["line"] else f"point {w['point']}"
        if w["kind"] == "chord":
            console.print(
                f"[yellow]warning[/]: steps {w['first_step']}-{w['last_step']} near {where}: "
                f"chord error about {_um(w['chord_error_estimate_mm'])} um (from eps4) "
                f"> {_um(limit)} um: possible gouge"
            )
        else:
            console.print(
                f"[yellow]warning[/]: {where}: contour radius "
                f"{w['contour_radius_mm']:.4f} mm < tool radius: the tool would gouge"
            )
    if len(report["warnings"]) > 20:
        console.print(f"... {len(report['warnings']) - 20} more warnings in --json")
    if report.get("table") is not None:
        _render_limits(report["table"], console)


def _render_limits(entry: dict[str, Any], console: Console) -> None:
    """A servo table's worst velocity and acceleration per axis against its limits."""
    from rich.table import Table

    if "axes" not in entry:
        console.print(f"{entry['format']} table: no row")
        return
    period = entry["period_s"]
    table = Table(title=f"{entry['format']} table: {plural(entry['rows'], 'row')} "
                        f"({plain(entry['duration_s'], 6)} s at {plain(period * 1000)} ms), "
                        f"{entry['decimals']} decimals; the worst velocity v and "
                        f"acceleration a of each axis (limits in mm/s, mm/s^2; at: when)",
                  title_justify="left")
    for column in ("axis", "v limit", "|v| / limit", "at s", "a limit", "|a| / limit", "at s"):
        table.add_column(column, justify="left" if column == "axis" else "right")
    for a, axis in enumerate(entry["axes"]):
        table.add_row(axis.upper(), plain(entry["velocity_limit_mm_s"][a]),
                      f"{entry['velocity_ratio'][a]:.4f}",
                      plain(entry["velocity_ratio_row"][a] * period, 6),
                      plain(entry["accel_limit_mm_s2"][a]), f"{entry['accel_ratio'][a]:.4f}",
                      plain(entry["accel_ratio_row"][a] * period, 6))
    console.print(table)
    verdict = ("within the limits" if entry["within_limits"]
               else "[red]beyond a limit[/]: a consumer would refuse or distort it")
    console.print(f"finite differences of the written rows (at rest before the first and "
                  f"after the last): {verdict}; {plural(entry['events'], 'event')}")


def deliver(
    streams: Sequence[Stream],
    job: Job,
    source_name: str,
    *,
    metrics_path: str | None = None,
    json_stdout: bool = False,
    table: bool = False,
    plot_path: str | None = None,
    left_alone: dict[str, tuple[int, int]] | None = None,
    trace: Trace | None = None,
    rows: TableRows | None = None,
) -> None:
    """Compute the report and send it where it was asked for (file, stdout, table, plot: of
    the whole program from ``trace`` for G-code, the paper's figures for a point list; a
    servo table's axes from ``rows`` beside it, :func:`~subtraj.cli.figures.axes_plot_path`)."""
    report, runs = build_report(streams, job, source_name, left_alone, rows)
    text = json.dumps(report, indent=2, allow_nan=False, default=_jsonable) + "\n"
    if metrics_path is not None:
        with atomic_text_output(metrics_path, encoding="utf-8") as out:
            out.write(text)
    if json_stdout:  # through the safe writer: a closed or full stdout is an error
        with atomic_text_output("-", encoding="utf-8") as out:
            out.write(text)
    elif table:
        from rich.console import Console

        render_table(report, Console(stderr=True))
    if plot_path is not None:
        from subtraj.cli.plots import plot_program, plot_report

        if trace is not None and job.source.programmed:
            plot_program(plot_path, trace, job, source_name)
        else:
            plot_report(plot_path, streams, runs, job)
        if rows is not None:
            from subtraj.cli.axes_plot import plot_axes
            from subtraj.cli.figures import axes_plot_path

            plot_axes(axes_plot_path(plot_path), rows, source_name)


def _jsonable(value: Any) -> Any:
    if hasattr(value, "item"):
        return value.item()
    raise TypeError(f"not JSON: {type(value).__name__}")
