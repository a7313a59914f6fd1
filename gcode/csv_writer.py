"""The CSV servo table: one row per servo period, a sink of the pipeline.

``t_s,x_mm,y_mm,z_mm,dx_mm,dy_mm,dz_mm,feed_mm_min``: the first row is the start (t = 0, no
motion); each further row is where the tool is at the end of one period, with the step that
took it there.  Runs that start where the previous one ended do not repeat the row.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from subtraj.core.errors import UsageError
from subtraj.core.stream import Piece
from subtraj.core.toolpath import FloatArray, Run, Verbatim
from subtraj.gcode.formatting import FIXED, PLAIN, Layout, format_table
from subtraj.gcode.output_format import Format, TextOut

__all__ = ["CsvWriter", "CsvFormat", "CSV", "CSV_COLUMNS"]

if TYPE_CHECKING:  # the settings name their format: imported for the annotations only
    from subtraj.gcode.settings import Settings

CSV_COLUMNS = ("t_s", "x_mm", "y_mm", "z_mm", "dx_mm", "dy_mm", "dz_mm", "feed_mm_min")


class CsvFormat(Format):
    """The CSV servo table: one row per servo period."""

    name = "csv"
    suffixes = (".csv",)
    help = "a CSV servo table, one row per servo period"
    takes = frozenset({"points"})
    step_chars = 40
    cheaper = ("G-code output (-o FILE.ngc) writes blocks as long as the band allows, which "
               "the controller's planner samples itself")

    def writer(self, out: TextOut, settings: Settings, *, source_name: str,
               newline: str = "\n") -> CsvWriter:
        return CsvWriter(out, period_s=settings.job.period_s)

    def refuse_input(self, kind: str) -> UsageError:
        return UsageError("G-code input converts to G-code (--to csv takes point lists)")


CSV = CsvFormat()


class CsvWriter:
    """A CSV servo table (a :class:`~subtraj.core.pipeline.Sink`); out : text stream,
    period_s : the servo period (the time column)."""

    def __init__(self, out: TextOut, *, period_s: float) -> None:
        self.out = out
        self.period_s = period_s
        self.time_decimals = max(3, int(np.ceil(-np.log10(period_s))) + 3)
        self._tick = 0
        self._last: FloatArray | None = None
        out.write(",".join(CSV_COLUMNS) + "\n")

    def verbatim(self, block: Verbatim) -> None:
        """A table has no place for blocks: its format takes point lists, which have none."""
        raise ValueError(f"a CSV table cannot hold the block of line {block.line}")

    def run_start(self, run: Run) -> None:
        """Nothing to write."""

    def run_end(self, run: Run) -> None:
        """Nothing to write."""

    def piece(self, piece: Piece) -> None:
        pts = piece.points_mm
        xyz = np.zeros((len(pts), 3))
        xyz[:, : pts.shape[1]] = pts
        feeds = np.concatenate([[0.0], piece.feed_mm_min])
        start = 0
        if self._last is not None and np.array_equal(self._last, xyz[0]):
            start = 1  # the piece starts where the previous one ended: no repeated row
        delta = np.zeros_like(xyz)
        delta[1:] = np.diff(xyz, axis=0)
        if start == 0 and self._last is not None:
            delta[0] = xyz[0] - self._last
        rows = len(xyz) - start
        table = np.empty((rows, 8))
        table[:, 0] = np.arange(self._tick, self._tick + rows, dtype=np.float64) * self.period_s
        table[:, 1:4] = xyz[start:]
        table[:, 4:7] = delta[start:]
        table[:, 7] = feeds[start:]
        layout = Layout("", ("", *[","] * 7), (self.time_decimals, *[piece.decimals] * 6, 3),
                        (PLAIN, *[FIXED] * 6, PLAIN), "\n")
        self.out.write(format_table(table, layout))
        self._tick += rows
        self._last = xyz[-1]

    def close(self) -> None:
        """Nothing to write."""
