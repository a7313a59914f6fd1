"""The metrics figures (matplotlib, the optional extra ``subtraj[plot]``, imported lazily).

A G-code program (:func:`plot_program`): the whole program in plan, the programmed path and
the output coloured by its distance from it, the moves written back verbatim marked, and
that distance along the output against the band.  For a servo table of a program the plan is
in machine coordinates, the output its rows and the verbatim moves the rows streamed for them
(rapids, arcs and moves left alone); the axes over time are :mod:`subtraj.cli.axes_plot`'s.

A point list, the paper's figures (:func:`plot_report`): six panels for the first run:
(a) the path coloured by the commanded feed; (b) arc - chord per step (the paper's Fig. 11);
(c) eps1 and (d) eps5 against feed for several bubble sizes (Figs. 7, 8); (e) eps1, eps2,
eps3 against feed for the chosen bubble (Fig. 9); (f) eps4 and the chord error against the
subdivision level (Fig. 10).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

import numpy as np

from subtraj.cli.figures import require_matplotlib, save_figure
from subtraj.core.errors import UsageError
from subtraj.core.job import Job
from subtraj.core.paper.metrics import RunMetrics
from subtraj.core.paper.sweeps import feed_sweep, level_sweep
from subtraj.core.stream import Stream
from subtraj.core.trace import Trace
from subtraj.core.units import plain, plural

__all__ = ["plot_report", "plot_program", "SWEEP_BUBBLES", "SWEEP_FEED_SHARES"]

#: Bubble sizes of panels (c) and (d), as fractions of the step.
SWEEP_BUBBLES = (0.02, 0.05, 0.10, 0.20)
#: Feeds of panels (c) to (e), as shares of the run's feed.
SWEEP_FEED_SHARES = (0.1, 0.2, 0.4, 0.6, 0.8, 1.0)
#: Levels of panel (f): from the paper's minimum level up this many.
SWEEP_LEVELS = 5
_LEVEL_SWEEP_MAX_VERTICES = 1_000_000


def _path_panel(ax: Any, fig: Any, stream: Stream, metrics: RunMetrics) -> None:
    from matplotlib.collections import LineCollection

    p = stream.points_mm[:, :2]
    segments = np.stack([p[:-1], p[1:]], axis=1)
    lines = LineCollection(list(segments), cmap="viridis", linewidths=2.0)
    lines.set_array(metrics.errors.feed_mm_min)
    ax.add_collection(lines)
    ax.autoscale()
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    feed = metrics.errors.feed_mm_min
    constant = float(feed.max() - feed.min()) <= 1e-9 * float(feed.max())
    ax.set_title(
        f"(a) path, constant feed {feed.max():.0f} mm/min" if constant
        else "(a) path, coloured by commanded feed"
    )
    fig.colorbar(lines, ax=ax, label="feed [mm/min]")


def _arc_chord_panel(ax: Any, metrics: RunMetrics) -> None:
    e = metrics.errors
    ax.plot(np.arange(e.steps), e.eps4 * 1e6, lw=0.8)
    ax.set_xlabel("step")
    ax.set_ylabel("arc - chord [nm]")
    ax.set_title(f"(b) arc - chord per step, level {metrics.level} (Fig. 11)")


def plot_program(path: str, trace: Trace, job: Job, name: str) -> None:
    """The whole program (see the module docstring), saved to ``path`` (.png, .svg, .pdf)."""
    plt = require_matplotlib()
    from matplotlib.collections import LineCollection

    distances = trace.distances_mm()
    worst_um = max((float(d.max()) for d in distances), default=0.0) * 1000.0
    band_um = job.curve.tolerance_mm * 1000.0
    fig, (plan, along) = plt.subplots(1, 2, figsize=(17, 7.5),
                                      gridspec_kw={"width_ratios": [1.25, 1.0]})
    for part in trace.programmed:
        plan.plot(part[:, 0], part[:, 1], color="0.6", lw=0.6, zorder=1)
    plan.plot([], [], color="0.6", lw=0.6, label="programmed feed moves")
    if trace.verbatim_moves:
        label = ("streamed verbatim (rapids, arcs and moves left alone): their rows"
                 if trace.machine else "written back verbatim (rapids, moves left alone)")
        moves = LineCollection([m[:, :2] for m in trace.verbatim_moves], colors="tab:orange",
                               linestyles="dashed", linewidths=0.8, zorder=2, label=label)
        plan.add_collection(moves)
    what, whose = ("rows stay", "rows'") if trace.machine else ("output stays", "output's")
    segments = [np.stack([p[:-1, :2], p[1:, :2]], axis=1) for p in trace.output if len(p) > 1]
    if segments:
        colour = [np.maximum(d[:-1], d[1:]) * 1000.0
                  for d, p in zip(distances, trace.output, strict=True) if len(p) > 1]
        output = LineCollection(list(np.concatenate(segments)), cmap="viridis", linewidths=1.6,
                                zorder=3)
        output.set_array(np.concatenate(colour))
        output.set_clim(0.0, max(worst_um, 1e-3))
        output.set_label(f"the {'rows' if trace.machine else 'output'} (colour: distance)")
        plan.add_collection(output)
        fig.colorbar(output, ax=plan, label=f"the {whose} distance to the programmed path [um]")
        plan.set_title(f"(a) {plural(trace.runs, 'run')} smoothed; the {what} within "
                       f"{worst_um:.2f} um of the programmed path")
    else:
        plan.set_title("(a) no feed move smoothed" if trace.verbatim_moves else
                       "(a) the program makes no move between known positions")
    plan.autoscale()
    plan.set_aspect("equal")
    where = " (machine coordinates)" if trace.machine else ""
    plan.set_xlabel(f"x [mm]{where}")
    plan.set_ylabel(f"y [mm]{where}")
    fig.legend(*plan.get_legend_handles_labels(), loc="lower left", bbox_to_anchor=(0.01, 0.0),
               ncol=3, fontsize="small", frameon=False)  # under the plan: a path may fill it
    start = 0.0
    for part, dist in zip(trace.output, distances, strict=True):
        s_mm = start + np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(part, axis=0),
                                                                       axis=1))])
        along.plot(s_mm, dist * 1000.0, lw=0.7, color="tab:blue")
        start = float(s_mm[-1])
    along.axhline(band_um, color="tab:red", ls="--", label=f"band {plain(band_um)} um")
    along.set_xlabel("length along the output's runs [mm]")
    along.set_ylabel("distance to the programmed path [um]")
    along.set_ylim(0.0, 1.1 * max(band_um, worst_um))
    along.legend(loc="upper right")
    along.set_title("(b) the distance along the output, against the band")
    fig.suptitle(f"subtraj metrics: {os.path.basename(name)}")
    fig.tight_layout(rect=(0.0, 0.04, 1.0, 1.0))  # the legend below
    save_figure(fig, path, plt)


def plot_report(
    path: str,
    streams: Sequence[Stream],
    runs: Sequence[RunMetrics],
    job: Job,
) -> None:
    """Draw the six panels for the first run and save them to ``path`` (.png, .svg, .pdf)."""
    plt = require_matplotlib()
    from matplotlib.ticker import MaxNLocator

    if not runs:
        raise UsageError("nothing to plot: the input has no run")
    stream, metrics = streams[0], runs[0]
    feed = float(metrics.programmed_feed_mm_min)
    feeds = [feed * share for share in SWEEP_FEED_SHARES]
    seed = job.simulation.seed
    sweep = feed_sweep(stream, job, feeds, SWEEP_BUBBLES, seed=seed)
    bubble = job.simulation.bubble if job.simulation.bubble is not None else 0.10
    chosen = feed_sweep(stream, job, feeds, [bubble], seed=seed)
    first = stream.curve.choice.paper_level
    levels = [first]
    vertices = len(stream.curve.vertices_mm) * 2.0 ** (first - stream.curve.level)
    while len(levels) <= SWEEP_LEVELS and levels[-1] < 16:
        vertices *= 2
        if vertices > _LEVEL_SWEEP_MAX_VERTICES:
            break
        levels.append(levels[-1] + 1)
    # Fig. 10 holds everything else fixed: the feed limiter would change the feed per level
    by_level = level_sweep(stream, job, levels)
    feed_label = (
        "programmed feed [mm/min]" if job.feed.chord_error_mm is not None else "feed [mm/min]"
    )

    fig, axes = plt.subplots(2, 3, figsize=(16, 9.5))
    _path_panel(axes[0, 0], fig, stream, metrics)
    _arc_chord_panel(axes[0, 1], metrics)
    ax = axes[0, 2]
    for i, b in enumerate(sweep.bubbles):
        ax.plot(sweep.feeds_mm_min, sweep.eps1_pct[i], "o-", label=f"bubble {100 * b:.0f} %")
    ax.set_xlabel(feed_label)
    ax.set_ylabel("eps1 RMS [% of step]")
    ax.set_ylim(bottom=0)
    ax.set_title(f"(c) eps1 against feed, Ts = {plain(1000 * job.period_s)} ms (Fig. 7)")
    ax.legend(loc="center right")
    ax = axes[1, 0]
    for i, b in enumerate(sweep.bubbles):
        ax.plot(sweep.feeds_mm_min, sweep.eps5_mm[i] * 1000, "o-", label=f"bubble {100 * b:.0f} %")
    ax.set_xlabel(feed_label)
    ax.set_ylabel("eps5 RMS [um]")
    ax.set_title("(d) eps5 against feed (Fig. 8)")
    ax.legend()
    ax = axes[1, 1]
    ax.plot(chosen.feeds_mm_min, chosen.eps1_pct[0], "o-", label="eps1")
    ax.plot(chosen.feeds_mm_min, chosen.eps2_pct[0], "x--", label="eps2")
    ax.plot(chosen.feeds_mm_min, chosen.eps3_pct[0], "s-", label="eps3")
    ax.set_xlabel(feed_label)
    ax.set_ylabel("RMS [% of step]")
    ax.set_ylim(bottom=0)
    ax.set_title(f"(e) eps1, eps2, eps3, bubble {100 * bubble:.0f} % (Fig. 9)")
    ax.legend()
    ax = axes[1, 2]
    ax.semilogy(by_level.levels, by_level.eps4_rms_mm * 1e6, "o-", label="eps4 RMS [nm]")
    ax.semilogy(by_level.levels, by_level.chord_error_max_mm * 1e6, "s--",
                label="max chord error [nm]")
    ax.set_xlabel("subdivision level")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_title(f"(f) eps4 against level, fixed feed {feed:.0f} mm/min (Fig. 10)")
    ax.legend()
    fig.suptitle(f"subtraj metrics: {stream.run.label or 'run 1'}")
    fig.tight_layout()
    save_figure(fig, path, plt)
