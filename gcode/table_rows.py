"""A servo table as its consumer reads it, for the metrics: :class:`TableRows`.

A sink of the pipeline that makes the rows and events a CSV or HAL table has
(:class:`~subtraj.gcode.table_writer.TableWriter`), writes each row's coordinates as the
tables do (fixed decimals) and reads them back, so the numbers it traces are the written ones,
not the stream's before rounding; nothing else is written.  The axes' velocities and
accelerations go into an :class:`~subtraj.core.motion.axis_trace.AxisTrace` (worst ratios to
the limits, min/max bins for a figure), the program's events into its marks by kind
(:func:`event_kinds`).  It passes everything on to a sink after it, if given (``tee``).
"""

from __future__ import annotations

import re
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from subtraj.core.motion.axis_trace import AxisTrace
from subtraj.core.motion.limits import axis_limits
from subtraj.core.pipeline import Passing, Sink
from subtraj.core.stream import Piece
from subtraj.core.toolpath import FloatArray, Verbatim
from subtraj.gcode.codes import normal_code
from subtraj.gcode.formatting import FIXED, Layout, format_table
from subtraj.gcode.table_writer import TableWriter, event_text

if TYPE_CHECKING:
    from subtraj.gcode.settings import Settings

__all__ = ["TableRows", "event_kinds", "EVENT_KINDS", "written_values"]

#: The codes whose events a figure marks, by kind (other events: comments, modal settings,
#: offsets, S and F words, are counted, not marked).
EVENT_KINDS = {
    "M6": "tool change", "M61": "tool change",
    "M3": "spindle", "M4": "spindle", "M5": "spindle", "M19": "spindle",
    "M7": "coolant", "M8": "coolant", "M9": "coolant",
    "G4": "dwell",
    "M0": "pause", "M1": "pause", "M60": "pause",
    "M2": "end", "M30": "end",
}
_CODE = re.compile(r"[GgMm]\s*[0-9]+(?:\.[0-9]+)?")
_COMMENT = re.compile(r"\([^)]*\)|;.*")


def event_kinds(block: Verbatim) -> tuple[str, ...]:
    """The kinds (:data:`EVENT_KINDS`) of a block's event, in the table's order, each once;
    () for an event that is none of them.  The codes the reader read, else the text's."""
    codes = block.codes
    if codes is None:
        text = _COMMENT.sub(" ", block.text)
        codes = tuple(c for c in (normal_code(m.replace(" ", "")) for m in _CODE.findall(text))
                      if c is not None)
    found = {EVENT_KINDS[code] for code in codes if code in EVENT_KINDS}
    return tuple(kind for kind in dict.fromkeys(EVENT_KINDS.values()) if kind in found)


def written_values(values: FloatArray, decimals: int) -> FloatArray:
    """``values`` (R, C) as a reader reads them back from a table that writes them with
    ``decimals`` fixed decimals (CSV and HAL coordinates): (R, C) float64."""
    values = np.ascontiguousarray(values, dtype=np.float64)
    rows, columns = values.shape
    if rows == 0:
        return values.copy()
    layout = Layout("", ("",) + (" ",) * (columns - 1), (decimals,) * columns,
                    (FIXED,) * columns, "\n")
    text = format_table(values, layout)
    return np.array(text.split(), dtype=np.float64).reshape(rows, columns)


class _Rows(TableWriter):
    """The rows and events of a table, handed to ``write`` instead of a file."""

    def __init__(self, period_s: float,
                 write: Callable[[FloatArray, int, str | None], None]) -> None:
        super().__init__(period_s=period_s)
        self._to = write

    def write(self, rows: FloatArray, decimals: int, events: str | None) -> None:
        self._to(rows, decimals, events)


class TableRows(Passing):
    """The rows of a servo table for ``settings`` (its period and the controller's limits),
    read as written (see the module docstring).  After :meth:`close`: ``trace`` (None where
    no row was made), ``decimals`` (of the coordinates), ``events`` (how many), ``kinds``
    (kind -> how many events of it)."""

    def __init__(self, settings: Settings, inner: Sink | None = None) -> None:
        super().__init__(inner)
        self.settings = settings
        self.period_s = settings.job.period_s
        self.trace: AxisTrace | None = None
        self.decimals: int | None = None
        self.events = 0
        self.kinds: dict[str, int] = {}
        self._rows = _Rows(self.period_s, self._write)
        self._pending: list[tuple[str, ...]] = []  # the kinds of the events waiting for a row
        self._row = 0  # rows written

    # ------------------------------------------------------------------ the sink
    def verbatim(self, block: Verbatim) -> None:
        if event_text(block) is not None:
            kinds = event_kinds(block)
            self._pending.append(kinds)
            self.events += 1
            for kind in kinds:
                self.kinds[kind] = self.kinds.get(kind, 0) + 1
        self._rows.verbatim(block)
        super().verbatim(block)

    def piece(self, piece: Piece) -> None:
        if self.trace is None:
            controller = self.settings.job.output.controller
            axes = piece.points_mm.shape[1]
            assert controller.max_velocity_mm_s is not None
            assert controller.axis_accel_mm_s2 is not None
            limits = axis_limits(np.array(controller.max_velocity_mm_s[:axes]),
                                 np.array(controller.axis_accel_mm_s2[:axes]), axes=axes)
            self.trace = AxisTrace(limits, self.period_s)
        self._rows.piece(piece)
        super().piece(piece)

    def close(self) -> None:
        """The last row (and its events); the table ends at rest."""
        self._rows.close()
        if self.trace is not None:
            self.trace.finish()

    def _write(self, rows: FloatArray, decimals: int, events: str | None) -> None:
        """Rows of the table ((R, 9), :meth:`TableWriter.write`) read as written, and the
        events waiting marked on the last of them."""
        assert self.trace is not None
        if self.decimals is None:
            self.decimals = decimals
        axes = self.trace.limits.axes
        self.trace.add(written_values(rows[:, 1:1 + axes], decimals))
        self._row += len(rows)
        if events is not None:
            for kinds in self._pending:
                for kind in kinds:
                    self.trace.mark(self._row - 1, kind)
            self._pending = []
