"""Figure files (``metrics --plot``, ``bench --plot``): the formats they are drawn in, by
suffix, and matplotlib, the optional extra ``subtraj[plot]`` that draws them.  Both are checked
before a run, the suffix first: a name that no format fits is refused whether or not
matplotlib is installed."""

from __future__ import annotations

import os
from typing import Any

from subtraj.cli.output import atomic_bytes_output
from subtraj.core.errors import UsageError

__all__ = ["PLOT_SUFFIXES", "DPI", "plot_format", "axes_plot_path", "require_matplotlib",
           "save_figure"]

#: The suffixes a figure may have, each matplotlib's format of the same name.
PLOT_SUFFIXES = (".png", ".svg", ".pdf")
#: Dots per inch of the figures (a PNG's pixels are its inches times this).
DPI = 110


def plot_format(path: str) -> str:
    """The format of the figure ``path`` by its suffix ('png', 'svg', 'pdf'); a UsageError
    for any other suffix."""
    suffix = os.path.splitext(path)[1].lower()
    if suffix not in PLOT_SUFFIXES:
        raise UsageError(f"--plot {path}: the file must end in {', '.join(PLOT_SUFFIXES)} "
                         f"(the format is the suffix's), not {suffix or 'no suffix'}")
    return suffix[1:]


def axes_plot_path(path: str) -> str:
    """Where the figure of a servo table's axes goes beside the figure ``path``:
    ``FILE.png`` -> ``FILE-axes.png`` (same folder, same format)."""
    root, suffix = os.path.splitext(path)
    return f"{root}-axes{suffix}"


def require_matplotlib() -> Any:
    """matplotlib.pyplot (Agg backend), or a UsageError that says how to install it."""
    try:
        import matplotlib
    except ImportError:
        raise UsageError(
            "plots need matplotlib: pip install 'subtraj[plot]' (or pip install matplotlib)"
        ) from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig: Any, path: str, plt: Any) -> None:
    """``fig`` written atomically to ``path`` in its suffix's format (at :data:`DPI`), then
    closed."""
    try:
        with atomic_bytes_output(path) as out:
            fig.savefig(out, format=plot_format(path), dpi=DPI)
    finally:
        plt.close(fig)
