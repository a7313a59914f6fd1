"""The figure of a servo table's axes (``metrics --to csv|hal --plot``): :func:`plot_axes`.

One panel per axis for its velocity, then one per axis for its acceleration, over the table's
time, as the consumer computes them from the written rows
(:class:`~subtraj.gcode.table_rows.TableRows`), the limits drawn as dashed lines and the
program's events (spindle, tool change, coolant, dwell, pause, end) as vertical lines.  A long
table is drawn from min/max bins, merged to at most one bin per pixel column of a panel, each
drawn as a vertical line from its minimum to its maximum: the peak of every bin is drawn,
and a bin beyond a limit is drawn red.  The title says how many rows each column holds.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from subtraj.cli.figures import DPI, require_matplotlib, save_figure
from subtraj.core.errors import UsageError
from subtraj.core.motion.bins import coarsen
from subtraj.core.motion.limits import AXIS_NAMES
from subtraj.core.toolpath import FloatArray
from subtraj.core.units import plain, plural
from subtraj.gcode.table_rows import EVENT_KINDS, TableRows

__all__ = ["plot_axes", "columns_for"]

#: The events' colours, by kind (in :data:`EVENT_KINDS`' order).
_EVENT_COLOURS = dict(zip(dict.fromkeys(EVENT_KINDS.values()),
                          ("tab:purple", "tab:green", "tab:cyan", "tab:orange", "tab:brown",
                           "black"), strict=True))


def columns_for(lo: FloatArray, hi: FloatArray, width: int, pixels: int
                ) -> tuple[FloatArray, FloatArray, int]:
    """Bins ``lo``, ``hi`` ((B, C), ``width`` samples each) merged to at most ``pixels``
    columns: (lo, hi, samples per column), every column's exact minimum and maximum."""
    factor = max(1, -(-len(lo) // max(pixels, 1)))
    lo, hi = coarsen(lo, hi, factor)
    return lo, hi, width * factor


def plot_axes(path: str, rows: TableRows, name: str) -> None:
    """The figure (see the module docstring) of the table ``rows`` read, saved to ``path``
    (.png, .svg, .pdf)."""
    plt = require_matplotlib()
    trace = rows.trace
    if trace is None or trace.rows == 0:
        raise UsageError("nothing to plot: the table has no row")
    axes = trace.limits.axes
    period = trace.period_s
    ratios = trace.ratios()
    signals = [(trace.velocity, trace.limits.velocity_mm_s, ratios.velocity,
                ratios.velocity_row, "v [mm/s]"),
               (trace.accel, trace.limits.accel_mm_s2, ratios.accel, ratios.accel_row,
                "a [mm/s^2]")]
    height_in = 1.75 * 2 * axes + 1.3
    fig, panels = plt.subplots(2 * axes, 1, sharex=True, figsize=(15.0, height_in), dpi=DPI)
    end_s = trace.rows * period
    names = [AXIS_NAMES[a] if a < len(AXIS_NAMES) else str(a) for a in range(axes)]
    binned = []
    for k, (bins, limit, worst, where, unit) in enumerate(signals):
        lo, hi = bins.bins()
        binned.append((lo, hi))
        for a in range(axes):  # all text before the layout: its size counts
            ax = panels[k * axes + a]
            reach = 1.12 * max(float(limit[a]), float(np.abs(lo[:, a]).max()),
                               float(np.abs(hi[:, a]).max()))
            ax.set_ylim(-reach, reach)
            ax.set_ylabel(f"{names[a]} {unit}")
            ax.set_title(f"{names[a]} limit {plain(float(limit[a]))} {unit.split()[1][1:-1]}; "
                         f"the worst {worst[a]:.4f} of it at {plain(where[a] * period, 6)} s",
                         loc="right", fontsize="small",
                         color="tab:red" if worst[a] > 1.0 else "0.2")
    panels[-1].set_xlabel("time [s]")
    margin = 0.005 * end_s  # events on the first and the last row stay in sight
    panels[0].set_xlim(-margin, end_s + margin)
    fig.suptitle(f"subtraj metrics: {os.path.basename(name)}: {plural(trace.rows, 'row')} "
                 f"({plain(end_s - period, 6)} s at {plain(period * 1000)} ms)\n"
                 f"each axis's velocity v and acceleration a as the consumer reads them "
                 f"(finite differences of the written rows), against the limits",
                 fontsize="medium")
    _legend(fig, rows, top=1.0 - 0.5 / height_in)
    density = panels[0].set_title("every row drawn", loc="left", fontsize="small",
                                  color="0.3")
    fig.tight_layout(rect=(0.0, 0.0, 1.0, 1.0 - 0.45 / height_in))  # the title, the legend
    pixels = int(panels[0].get_window_extent().width)  # columns of a panel, at DPI
    per_column = 1
    for k, ((bins, limit, _, _, _), (lo, hi)) in enumerate(zip(signals, binned, strict=True)):
        lo, hi, columns = columns_for(lo, hi, bins.width, pixels)
        per_column = max(per_column, columns)
        for a in range(axes):
            _panel(panels[k * axes + a], lo[:, a], hi[:, a], columns, period, float(limit[a]))
    _events(panels, rows, period)
    if per_column > 1:
        density.set_text(f"each pixel column drawn from the min to the max of its "
                         f"{per_column:,} rows")
    save_figure(fig, path, plt)


def _panel(ax: Any, lo: FloatArray, hi: FloatArray, per_column: int, period_s: float,
           limit: float) -> None:
    """One axis's velocity or acceleration: columns from min to max (red beyond the limit),
    the limits."""
    start = np.arange(len(lo)) * per_column
    t = (start + 0.5 * (per_column - 1)) * period_s
    beyond = (np.maximum(np.abs(lo), np.abs(hi)) > limit)
    colours = np.where(beyond, "tab:red", "tab:blue")
    ax.vlines(t, lo, hi, colors=list(colours), linewidths=72.0 / DPI, antialiased=False,
              zorder=2)
    ax.plot(t, hi, color="tab:blue", lw=0.6, zorder=2)
    ax.plot(t, lo, color="tab:blue", lw=0.6, zorder=2)
    for sign in (1.0, -1.0):
        ax.axhline(sign * limit, color="tab:red", ls="--", lw=0.8, zorder=1)
    ax.grid(True, alpha=0.3)


def _events(panels: Any, rows: TableRows, period_s: float) -> None:
    """The events marked as vertical lines through every panel."""
    assert rows.trace is not None
    marks = rows.trace.marks()
    for kind, colour in _EVENT_COLOURS.items():
        if kind in marks:
            for ax in panels:
                ax.vlines(marks[kind] * period_s, 0.0, 1.0, transform=ax.get_xaxis_transform(),
                          colors=colour, linewidths=0.9, linestyles="dotted", zorder=3)


def _legend(fig: Any, rows: TableRows, top: float) -> None:
    """One legend for every panel, under the title (``top``: its top, a fraction of the
    figure's height): the signal, the limits, the events' kinds
    (how many of each)."""
    from matplotlib.lines import Line2D

    assert rows.trace is not None
    marks = rows.trace.marks()
    handles = [Line2D([], [], color="tab:blue", lw=1.5),
               Line2D([], [], color="tab:red", lw=1.5),
               Line2D([], [], color="tab:red", ls="--", lw=0.8)]
    texts = ["v or a (min to max)", "beyond its limit", "limits"]
    for kind, colour in _EVENT_COLOURS.items():
        if kind in marks:
            handles.append(Line2D([], [], color=colour, ls="dotted", lw=1.2))
            texts.append(f"{kind} ({rows.kinds.get(kind, 0)})")
    fig.legend(handles, texts, loc="upper center", bbox_to_anchor=(0.5, top),
               ncol=len(handles), fontsize="small", frameon=False)
