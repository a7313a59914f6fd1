"""A servo table as its consumer reads it, and how far it is from a programmed path.

* :func:`read_table` -- the CSV of ``subtraj convert --to csv`` (``t_s, x_mm, y_mm, z_mm,
  dx_mm, dy_mm, dz_mm, feed_mm_min, line, event``): the rows as written, their lines and
  their events.
* :func:`event_lines` -- each event's program line (the events are the program's lines'
  text, or their first words, in order).
* :func:`moving_span_s` -- first to last period in which the tool moves (what
  ``lcnc_analysis.timing_metrics`` calls a LinuxCNC run's cycle time).
* :func:`deviations` -- the largest distance of a row from the path, and of the path from
  the rows (the polyline through them), on chords (``lcnc_analysis``'s nearest-segment
  search).

Shared by ``test_table_rs274.py`` and ``benchmarks/bench_table.py``.
"""

from __future__ import annotations

import csv
import io
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks" / "machine"))

import lcnc_analysis  # noqa: E402

__all__ = ["Table", "read_table", "event_lines", "moving_span_s", "deviations",
           "EVENT_JOIN", "MOVE_EPS_MM"]

#: Several events on one row are joined by this.
EVENT_JOIN = " | "
#: A period in which a row moves by more than this (mm) is moving (as lcnc_analysis counts).
MOVE_EPS_MM = lcnc_analysis.MOVE_EPS_MM


@dataclass(frozen=True)
class Table:
    """A table's rows: ``t_s`` (N,), ``rows_mm`` (N, 3) as written, ``feed_mm_min`` (N,),
    ``lines`` (N,) the program line of each row's move, ``events`` [(row, text)] in order,
    ``decimals`` of the coordinates."""

    t_s: np.ndarray
    rows_mm: np.ndarray
    feed_mm_min: np.ndarray
    lines: np.ndarray
    events: list[tuple[int, str]]
    decimals: int

    @property
    def period_s(self) -> float:
        return float(self.t_s[1] - self.t_s[0]) if len(self.t_s) > 1 else 0.0

    @property
    def rounding_mm(self) -> float:
        """How far the written digits may put a row (mm, the three axes)."""
        return float(np.sqrt(3.0) * 0.5 * 10.0 ** -self.decimals)

    def steps_mm(self) -> np.ndarray:
        """(N - 1,) the length of each period's step."""
        return np.linalg.norm(np.diff(self.rows_mm, axis=0), axis=1)


def read_table(text: str) -> Table:
    """The table of a CSV servo table's text (its header first)."""
    reader = csv.reader(io.StringIO(text))
    header = next(reader)
    assert header[:10] == ["t_s", "x_mm", "y_mm", "z_mm", "dx_mm", "dy_mm", "dz_mm",
                           "feed_mm_min", "line", "event"], header
    numbers, events = [], []
    decimals = 0
    for index, cells in enumerate(reader):
        numbers.append([float(c) for c in cells[:9]])
        if index == 0:
            decimals = len(cells[1].split(".")[1]) if "." in cells[1] else 0
        if len(cells) > 9 and cells[9]:
            events.append((index, cells[9]))
    data = np.array(numbers, dtype=np.float64).reshape(-1, 9)
    return Table(t_s=data[:, 0], rows_mm=data[:, 1:4], feed_mm_min=data[:, 7],
                 lines=data[:, 8].astype(np.int64), events=events, decimals=decimals)


def event_lines(table: Table, program_text: str) -> list[tuple[int, int, str]]:
    """(row, program line, text) of every event, the line found by reading the program
    forward for the event's text: the line, or its first words (what a line that also moves
    does besides); from the top again where a line comes again (a subroutine's, a loop's).
    AssertionError for an event that is no line of the program."""
    lines = [line.strip() for line in program_text.splitlines()]
    out = []
    at = 0

    def find(text: str, start: int) -> int | None:
        for index in range(start, len(lines)):
            if lines[index] == text or lines[index].startswith(text + " "):
                return index
        return None

    for row, joined in table.events:
        for text in joined.split(EVENT_JOIN):
            found = find(text, at)
            found = find(text, 0) if found is None else found
            assert found is not None, f"event {text!r} (row {row}) is not a line of the program"
            out.append((row, found + 1, text))
            at = found + 1
    return out


def moving_span_s(rows_mm: np.ndarray, period_s: float) -> float:
    """First to last period in which the tool moves (s; 0 for a table at rest)."""
    moving = np.flatnonzero(np.abs(np.diff(rows_mm, axis=0)).max(axis=1) > MOVE_EPS_MM) \
        if len(rows_mm) > 1 else np.zeros(0, dtype=np.int64)
    if not len(moving):
        return 0.0
    return float((moving[-1] - moving[0] + 1) * period_s)


#: The path is looked at in pieces this long first, then each piece that may hold a point
#: more than SLACK_MM farther from the rows than the farthest found is cut in REFINE.
COARSE_MM = 0.128
REFINE = 4
SLACK_MM = 0.001
#: The nearest-chord search's grid (mm): a point within half of it of the nearest chord (all
#: of them, in a table within a 10 um band) is found in the first look.
CELL_MM = 0.025


def deviations(rows_mm: np.ndarray, path_a: np.ndarray, path_b: np.ndarray,
               measured: np.ndarray | None = None
               ) -> tuple[float, np.ndarray, float, np.ndarray]:
    """How far the rows are from the path (the chords a[i] -> b[i], exact; only the rows
    ``measured`` (N,) bool, where given) and the path from the rows (the chords between
    consecutive rows): (largest, where (3,)) each way, mm.

    The second is found on the path's chords cut into pieces: a point's distance from the
    rows changes no faster than the point moves, so a piece from p to q (distances d_p,
    d_q) holds no point farther than (d_p + d_q + |q - p|) / 2, and only the pieces that
    may beat the farthest point found by SLACK_MM are cut further: the farthest point of
    the path is at most SLACK_MM farther than the one returned."""
    on_path = rows_mm if measured is None else rows_mm[measured]
    to_path = lcnc_analysis.nearest_distances(on_path, path_a, path_b, CELL_MM) \
        if len(on_path) else np.zeros(1)
    worst_row = int(np.argmax(to_path))
    moved = np.concatenate([[True], np.abs(np.diff(rows_mm, axis=0)).max(axis=1) > 0.0])
    kept = rows_mm[moved]
    if len(kept) == 1:
        kept = np.vstack([kept, kept])
    row_a, row_b = kept[:-1], kept[1:]

    def distance(points: np.ndarray) -> np.ndarray:
        return lcnc_analysis.nearest_distances(points, row_a, row_b, CELL_MM)

    count = np.maximum(1, np.ceil(np.linalg.norm(path_b - path_a, axis=1) / COARSE_MM))
    owner = np.repeat(np.arange(len(path_a)), count.astype(np.int64))
    k = np.arange(len(owner)) - np.repeat(np.cumsum(count) - count, count.astype(np.int64))
    step = (path_b - path_a)[owner] / count[owner, None]
    p, q = path_a[owner] + step * k[:, None], path_a[owner] + step * (k[:, None] + 1.0)
    dp, dq = distance(p), distance(q)
    both = np.concatenate([dp, dq])
    worst, where = float(both.max()), np.vstack([p, q])[int(np.argmax(both))]
    cuts = np.arange(1, REFINE)[None, :, None] / REFINE  # (1, REFINE - 1, 1)
    while True:
        span = np.linalg.norm(q - p, axis=1)
        open_ = (dp + dq + span) / 2.0 > worst + SLACK_MM
        if not open_.any():
            break
        p, q, dp, dq = p[open_], q[open_], dp[open_], dq[open_]
        inner = p[:, None, :] + (q - p)[:, None, :] * cuts  # (K, REFINE - 1, 3)
        d_inner = distance(inner.reshape(-1, 3)).reshape(len(p), REFINE - 1)
        if d_inner.max() > worst:
            at = np.unravel_index(int(np.argmax(d_inner)), d_inner.shape)
            worst, where = float(d_inner[at]), inner[at]
        ends = np.concatenate([p[:, None, :], inner, q[:, None, :]], axis=1)
        d_ends = np.concatenate([dp[:, None], d_inner, dq[:, None]], axis=1)
        p, q = ends[:, :-1].reshape(-1, 3), ends[:, 1:].reshape(-1, 3)
        dp, dq = d_ends[:, :-1].ravel(), d_ends[:, 1:].ravel()
    return (float(to_path[worst_row]), on_path[worst_row] if len(on_path) else rows_mm[0],
            worst, where)
