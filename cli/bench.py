"""``subtraj bench``: the paper's Figs. 5-6 — per-step generation time of the subdivision walk
against the NURBS baseline (Newton, Taylor-1, Taylor-2), with their accuracy."""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING

import click
import numpy as np

from subtraj.cli.figures import plot_format, require_matplotlib, save_figure
from subtraj.cli.files import check_files
from subtraj.cli.output import atomic_text_output
from subtraj.cli.params import FRACTION
from subtraj.core.errors import InputError, UsageError
from subtraj.core.toolpath import FloatArray
from subtraj.gcode.points import read_point_run

if TYPE_CHECKING:  # the bench's modules load when it runs, not with every subtraj command
    from rich.table import Table

    from subtraj.core.baseline.bench import BenchRow

__all__ = ["bench", "default_curves", "write_plot", "SAMPLE_NAMES"]

#: Method names, as in :data:`subtraj.core.baseline.bench.METHODS` (the JSON keys).
METHODS = ("subdivision", "nurbs_newton", "nurbs_taylor1", "nurbs_taylor2")

SAMPLE_NAMES = ("gears", "flower", "figure8", "spiral")
_SHORT = {
    "subdivision": "subdiv",
    "nurbs_newton": "newton",
    "nurbs_taylor1": "taylor1",
    "nurbs_taylor2": "taylor2",
}


def default_curves() -> list[Path]:
    """The four sample curves, shipped with the package (copies of ``samples/*.csv``)."""
    root = Path(__file__).resolve().parent / "sample_curves"
    files = [root / f"{name}.csv" for name in SAMPLE_NAMES]
    missing = [f.name for f in files if not f.is_file()]
    if missing:
        raise UsageError(
            f"the installed package lacks its sample curves ({', '.join(missing)}); "
            "name curve files instead: subtraj bench FILE..."
        )
    return files


def _load(path: Path) -> tuple[str, FloatArray, bool]:
    try:
        text = path.read_text(encoding="latin-1")
    except OSError as err:
        raise InputError(f"cannot read: {err.strerror}", file=str(path)) from err
    run = read_point_run(text.splitlines(), name=str(path))
    return path.stem, np.asarray(run.points_mm[:, : run.dims]), run.closed


def _point(row: BenchRow) -> str:
    if row.sweep == "period":
        return f"Ts {row.period_s * 1e3:.2f} ms"
    return f"f {row.feed_mm_s:.2f} mm/s"


def _table(title: str, columns: list[str]) -> Table:
    from rich import box
    from rich.table import Table

    table = Table(title=title, box=box.SIMPLE_HEAD, pad_edge=False)
    for index, name in enumerate(columns):
        table.add_column(name, justify="left" if index < 2 else "right")
    return table


def _timing_table(rows: list[BenchRow]) -> Table:
    table = _table(
        "time per step (ns, compiled kernels) and ratio to subdivision",
        ["curve", "sweep point", "L um", "level", *[f"{_SHORT[m]}" for m in METHODS],
         *[f"{_SHORT[m]}/sub" for m in METHODS[1:]]],
    )
    for row in rows:
        ratio = row.ratio_vs()
        table.add_row(
            row.curve, _point(row), f"{row.chord_mm * 1e3:.2f}", str(row.level),
            *[f"{row.figures[m].ns_per_step:.1f}" for m in METHODS],
            *[f"{ratio[m]:.2f}" for m in METHODS[1:]],
        )
    return table


def _accuracy_table(rows: list[BenchRow]) -> Table:
    table = _table(
        "accuracy: max chord error |chord - L| in % of L; max deviation from the method's "
        "own curve (nm) and between the two curves (um)",
        ["curve", "sweep point", *[f"{_SHORT[m]} %" for m in METHODS], "subdiv nm",
         "newton nm", "sub-nurbs um"],
    )
    for row in rows:
        fig = row.figures
        table.add_row(
            row.curve, _point(row),
            *[f"{fig[m].chord_err_max_mm / row.chord_mm * 100:.1e}" for m in METHODS],
            f"{fig['subdivision'].dev_own_max_mm * 1e6:.2f}",
            f"{fig['nurbs_newton'].dev_own_max_mm * 1e6:.2f}",
            f"{fig['subdivision'].dev_other_max_mm * 1e3:.3f}",
        )
    return table


def _summary(rows: list[BenchRow]) -> list[str]:
    lines = []
    for method in METHODS[1:]:
        ratios = [row.ratio_vs()[method] for row in rows]
        worst = [row.figures[method].chord_err_max_mm / row.chord_mm * 100 for row in rows]
        lines.append(
            f"{method}: {min(ratios):.2f}x to {max(ratios):.2f}x the subdivision time per step "
            f"(median {float(np.median(ratios)):.2f}x); chord error up to {max(worst):.2e} % of L"
        )
    return lines


def write_plot(rows: list[BenchRow], path: str) -> None:
    """Figs. 5-6 the paper's way: time per step vs period (top) and vs feed (bottom), drawn
    in the format of ``path``'s suffix (.png, .svg, .pdf)."""
    plot_format(path)
    plt = require_matplotlib()

    from subtraj.core.baseline.bench import SWEEP_FEED_MM_S, SWEEP_PERIOD_S

    curves = list(dict.fromkeys(row.curve for row in rows))
    fig, axes = plt.subplots(2, len(curves), figsize=(3.6 * len(curves), 6.4), squeeze=False)
    styles = {
        "subdivision": ("tab:blue", "o", "-"),
        "nurbs_newton": ("tab:red", "s", "-"),
        "nurbs_taylor1": ("tab:orange", "^", "--"),
        "nurbs_taylor2": ("tab:green", "v", ":"),
    }
    for col, name in enumerate(curves):
        for line, sweep in enumerate(("period", "feed")):
            ax = axes[line][col]
            picked = [r for r in rows if r.curve == name and r.sweep == sweep]
            xs = [r.period_s * 1e3 if sweep == "period" else r.feed_mm_s for r in picked]
            for method in METHODS:
                colour, marker, dash = styles[method]
                ax.plot(xs, [r.figures[method].ns_per_step for r in picked], color=colour,
                        marker=marker, linestyle=dash, label=method, markersize=4)
            for x, r in zip(xs, picked, strict=True):
                ax.annotate(str(r.level), (x, 0.0), xycoords=("data", "axes fraction"),
                            textcoords="offset points", xytext=(0, 4), ha="center",
                            fontsize=7, color="tab:blue")
            ax.set_ylim(bottom=0)
            ax.grid(True, alpha=0.3)
            if sweep == "period":
                ax.set_title(name)
                ax.set_xlabel(f"sampling period (ms), feed {SWEEP_FEED_MM_S:.0f} mm/s")
            else:
                ax.set_xlabel(f"feed (mm/s), period {SWEEP_PERIOD_S * 1e3:.1f} ms")
            if col == 0:
                ax.set_ylabel("time per step (ns)")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper right", ncol=len(METHODS), fontsize=8, frameon=False)
    fig.suptitle("Time per step of trajectory generation (small numbers: subdivision level)",
                 fontsize=10, x=0.01, ha="left")
    fig.tight_layout(rect=(0.0, 0.0, 1.0, 0.96))
    save_figure(fig, path, plt)


@click.command()
@click.argument("curves", nargs=-1, type=click.Path(exists=True, dir_okay=False))
@click.option("--quick", is_flag=True, help="Two points per sweep, 3 repeats (a few seconds).")
@click.option(
    "--repeats", type=click.IntRange(1, 1000),
    help="Timed repeats per point (default 7; 3 with --quick).",
)
@click.option(
    "--bubble", type=FRACTION, default=0.0, show_default=True,
    help="Simulated following error: measured positions within this fraction of L "
    "(the paper: 10%); the walk and Newton compensate, the Taylor steps do not.",
)
@click.option("--json", "json_path", metavar="FILE", help="Write the rows as JSON.")
@click.option("--plot", "plot_path", metavar="FILE.png|.svg|.pdf",
              help="Draw Figs. 5-6 (needs matplotlib).")
def bench(
    curves: tuple[str, ...],
    quick: bool,
    repeats: int | None,
    bubble: float,
    json_path: str | None,
    plot_path: str | None,
) -> None:
    """Subdivision vs NURBS: time per step and accuracy on CURVES (default: the 4 samples)."""
    if plot_path is not None:  # fail before the run, not after it
        plot_format(plot_path)
    check_files([("curve", path) for path in curves],
                [(what, path) for path, what in ((json_path, "JSON report"),
                                                 (plot_path, "plot")) if path is not None])
    if plot_path is not None:
        require_matplotlib()
    from rich.console import Console

    from subtraj.core.baseline.bench import run_bench

    files = [Path(c) for c in curves] if curves else default_curves()
    loaded = [_load(f) for f in files]
    console = Console(stderr=True)
    if not console.is_terminal:  # a log file or a pipe: do not wrap the tables at 80 columns
        console = Console(stderr=True, width=150)

    def progress(row: BenchRow) -> None:
        console.print(
            f"[dim]{row.curve} {row.sweep} Ts {row.period_s * 1e3:.2f} ms "
            f"feed {row.feed_mm_s:.2f} mm/s: level {row.level}, "
            f"newton/subdiv {row.ratio_vs()['nurbs_newton']:.2f}x[/dim]"
        )

    if not 0.0 <= bubble < 1.0:
        raise UsageError(f"--bubble must be at least 0 and below 1 (100%), got {bubble}")
    rows = run_bench(loaded, quick=quick, repeats=repeats or (3 if quick else 7),
                     bubble=bubble, progress=progress)
    console.print(_timing_table(rows))
    console.print(_accuracy_table(rows))
    for line in _summary(rows):
        console.print(line)
    if json_path is not None:
        with atomic_text_output(json_path, encoding="utf-8") as out:
            json.dump([row.as_json() for row in rows], out, indent=1)
            out.write("\n")
    if plot_path is not None:
        write_plot(rows, plot_path)
