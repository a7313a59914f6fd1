"""Figure files (``metrics --plot``, ``bench --plot``): the formats they are drawn in, by
suffix, and matplotlib, the optional extra ``subtraj[plot]`` that draws them.  Both are checked
before a run, the suffix first: a name that no format fits is refused whether or not
matplotlib is installed."""

from __future__ import annotations

import os
from typing import Any

from subtraj.core.errors import UsageError

__all__ = ["PLOT_SUFFIXES", "plot_format", "require_matplotlib"]

#: The suffixes a figure may have, each matplotlib's format of the same name.
PLOT_SUFFIXES = (".png", ".svg", ".pdf")


def plot_format(path: str) -> str:
    """The format of the figure ``path`` by its suffix ('png', 'svg', 'pdf'); a UsageError
    for any other suffix."""
    suffix = os.path.splitext(path)[1].lower()
    if suffix not in PLOT_SUFFIXES:
        raise UsageError(f"--plot {path}: the file must end in {', '.join(PLOT_SUFFIXES)} "
                         f"(the format is the suffix's), not {suffix or 'no suffix'}")
    return suffix[1:]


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
