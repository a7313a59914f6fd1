"""What the servo tables share: rows as the pieces bring them, and the events between them.

A table has one row per servo period: the first is the start (at rest), each further one
where the tool is at the end of one period, with the step that took it there, its feed and
the input line of the move it is on.  A program's other lines (spindle, coolant, tool
change, M0, the end, comments; a move's own M words) are events: each sits on the row where
it takes effect, with the machine at rest there, in the program's order (several on one
row are joined by ``" | "``).  So the last row of every piece is held back until the next
piece or the end says which events it carries.  :class:`TableWriter` does that and hands
its subclass the rows to write (:meth:`TableWriter.write`).
"""

from __future__ import annotations

import numpy as np

from subtraj.core.stream import Piece
from subtraj.core.toolpath import FloatArray, Run, Verbatim
from subtraj.gcode.output_format import Format

__all__ = ["TableWriter", "TableFormat", "event_text", "ROW_COLUMNS"]

#: The numbers of a row, in order: t, x, y, z, dx, dy, dz, feed, line.
ROW_COLUMNS = 9


class TableFormat(Format):
    """A servo table's format: one row per servo period of every motion."""

    streams_motion = True
    cheaper = ("a longer --period writes fewer rows; G-code output (-o FILE.ngc) writes "
               "blocks as long as the band allows, which the controller's planner samples")


def event_text(block: Verbatim) -> str | None:
    """The event a verbatim block is on a table (its text, stripped; None: none): every line
    but the blank ones, the moves (whose rows are the table's; a move's own M words excepted:
    they take effect before it moves) and the lines that do not act on the machine (O-word
    lines, parameter assignments, lines that do not run)."""
    text = block.text.strip()
    if not text or not block.acts:
        return None
    if block.moves and not any(code.startswith("M") for code in block.codes or ()):
        return None
    return text


class TableWriter:
    """A servo table's rows and events (a :class:`~subtraj.core.pipeline.Sink`); period_s :
    the servo period (the time column).  Subclasses write: :meth:`write`."""

    def __init__(self, *, period_s: float) -> None:
        self.period_s = period_s
        self._tick = 0
        self._last: FloatArray | None = None  # the position of the last row (held or not)
        self._held: tuple[FloatArray, int] | None = None  # the last row, its decimals
        self._events: list[tuple[int, str]] = []  # events waiting for their row

    def write(self, rows: FloatArray, decimals: int, events: str | None) -> None:
        """Write ``rows`` ((R, 9): t, x, y, z, dx, dy, dz, feed, line); ``events`` (the
        events' text) belongs to the last of them."""
        raise NotImplementedError

    # ------------------------------------------------------------------ the sink
    def verbatim(self, block: Verbatim) -> None:
        text = event_text(block)
        if text is not None:
            self._events.append((block.line, text))

    def run_start(self, run: Run) -> None:
        """Nothing to write."""

    def run_end(self, run: Run) -> None:
        """Nothing to write."""

    def piece(self, piece: Piece) -> None:
        pts = piece.points_mm
        xyz = np.zeros((len(pts), 3))
        xyz[:, : pts.shape[1]] = pts
        lines = (np.zeros(len(xyz), dtype=np.int64) if piece.lines is None
                 else np.asarray(piece.lines, dtype=np.int64))
        feeds = np.concatenate([[0.0], piece.feed_mm_min])
        start = 1 if self._last is not None and np.array_equal(self._last, xyz[0]) else 0
        delta = np.zeros_like(xyz)
        delta[1:] = np.diff(xyz, axis=0)
        if start == 0 and self._last is not None:
            delta[0] = xyz[0] - self._last
        count = len(xyz) - start
        rows = np.empty((count, ROW_COLUMNS))
        rows[:, 0] = np.arange(self._tick, self._tick + count, dtype=np.float64) * self.period_s
        rows[:, 1:4] = xyz[start:]
        rows[:, 4:7] = delta[start:]
        rows[:, 7] = feeds[start:]
        rows[:, 8] = lines[start:]
        self._tick += count
        self._last = xyz[-1]
        self._release()
        if count == 0:
            return
        if self._events:  # the program's first rows: the events before them take effect here
            self.write(rows[:1], piece.decimals, self._take_events())
            rows = rows[1:]
        if len(rows) > 1:
            self.write(rows[:-1], piece.decimals, None)
        if len(rows):
            self._held = (rows[-1:], piece.decimals)

    def close(self) -> None:
        """The last row, with the events at the end of the program."""
        self._release()

    def _release(self) -> None:
        """Write the held row with the events that came since it."""
        if self._held is not None:
            row, decimals = self._held
            self._held = None
            self.write(row, decimals, self._take_events())

    def _take_events(self) -> str | None:
        if not self._events:
            return None
        text = " | ".join(text for _, text in self._events)
        self._events = []
        return text
