"""The CSV servo table: one row per servo period, a sink of the pipeline.

``t_s,x_mm,y_mm,z_mm,dx_mm,dy_mm,dz_mm,feed_mm_min,line,event``: the first row is the start
(t = 0, at rest); each further row is where the tool is at the end of one period (machine
coordinates for a program), with the step that took it there, its feed and the input line
of the move it is on; ``event`` holds the program's other lines, quoted, on the row where
they take effect (:mod:`subtraj.gcode.table_writer`).  Pieces that start where the one
before ended do not repeat the row.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from subtraj.core.toolpath import FloatArray
from subtraj.gcode.formatting import FIXED, PLAIN, Layout, format_table
from subtraj.gcode.output_format import TextOut
from subtraj.gcode.table_writer import TableFormat, TableWriter

__all__ = ["CsvWriter", "CsvFormat", "CSV", "CSV_COLUMNS"]

if TYPE_CHECKING:  # the settings name their format: imported for the annotations only
    from subtraj.gcode.settings import Settings

CSV_COLUMNS = ("t_s", "x_mm", "y_mm", "z_mm", "dx_mm", "dy_mm", "dz_mm", "feed_mm_min", "line",
               "event")


class CsvFormat(TableFormat):
    """The CSV servo table: one row per servo period."""

    name = "csv"
    suffixes = (".csv",)
    help = "a CSV servo table, one row per servo period"
    step_chars = 40

    def writer(self, out: TextOut, settings: Settings, *, source_name: str,
               newline: str = "\n") -> CsvWriter:
        return CsvWriter(out, period_s=settings.job.period_s)


CSV = CsvFormat()


class CsvWriter(TableWriter):
    """A CSV servo table (a :class:`~subtraj.core.pipeline.Sink`; rows and events:
    :class:`~subtraj.gcode.table_writer.TableWriter`); out : text stream, period_s : the
    servo period (the time column)."""

    def __init__(self, out: TextOut, *, period_s: float) -> None:
        super().__init__(period_s=period_s)
        self.out = out
        self.time_decimals = max(3, int(np.ceil(-np.log10(period_s))) + 3)
        out.write(",".join(CSV_COLUMNS) + "\n")

    def write(self, rows: FloatArray, decimals: int, events: str | None) -> None:
        layout = Layout("", ("", *[","] * 8), (self.time_decimals, *[decimals] * 6, 3, 0),
                        (PLAIN, *[FIXED] * 6, PLAIN, PLAIN), ",\n")
        if events is None:
            self.out.write(format_table(rows, layout))
            return
        if len(rows) > 1:
            self.out.write(format_table(rows[:-1], layout))
        last = format_table(rows[-1:], layout)
        self.out.write(last[:-1] + '"' + events.replace('"', '""') + '"\n')

    def close(self) -> None:
        """The last row, with the events at the program's end."""
        super().close()
