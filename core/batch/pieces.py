"""What the batch stage gives a writer: the certified pieces of consecutive runs, and the
verbatim blocks between them, as one table.

A :class:`PieceTable` stands for the calls a :class:`~subtraj.core.pipeline.Sink` would get
one by one (``verbatim``, ``run_start``, ``piece`` ..., ``run_end``) for a stretch of the
program; a writer that takes tables (:class:`TableSink`) writes it in one call.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

from subtraj.core.toolpath import FloatArray, IntArray, Run, Verbatim

__all__ = ["PieceTable", "TableSink"]


@dataclass(frozen=True)
class PieceTable:
    """Certified pieces of consecutive runs, laid out flat (every array read-only).

    runs : the R runs, in order; begins, ends : (R,) bool, the table holds the run's start
    (``run_start`` before its first piece) and its end (``run_end`` after its last);
    feed_mm_min : (R,) float64 the feed each run is cut at.
    points_mm : (Q, D) float64 the pieces' points back to back, piece i's at
    ``starts[i] .. starts[i + 1] - 1`` (starts (N + 1,) int64; each piece has two points or
    more, the first where the tool is).  run : (N,) int64 each piece's run (index into
    ``runs``, non-decreasing).  decimals : (N,) int64 the digits each is written with (output
    units); blend_mm : (N,) float64 how far the planner may round its joins (NaN: no path
    mode is set for it); end_blend_mm : (N, 2) float64 how far it may round the joins at the
    piece's first and last block (``Piece.end_blend_mm``; NaN: as the others).  verbatims :
    the V verbatim blocks, in order; verbatim_at : (V,) int64 the run each comes before (R:
    after the last run), non-decreasing.
    """

    runs: tuple[Run, ...]
    begins: np.ndarray
    ends: np.ndarray
    feed_mm_min: FloatArray
    points_mm: FloatArray
    starts: IntArray
    run: IntArray
    decimals: IntArray
    blend_mm: FloatArray
    end_blend_mm: FloatArray
    verbatims: tuple[Verbatim, ...] = ()
    verbatim_at: IntArray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))

    @property
    def pieces(self) -> int:
        return len(self.run)


@runtime_checkable
class TableSink(Protocol):
    """A sink that writes a :class:`PieceTable` as the calls it stands for."""

    def piece_table(self, table: PieceTable) -> None:
        """The verbatim blocks and, for every run, ``run_start`` (where ``begins``), the
        pieces and ``run_end`` (where ``ends``) of ``table``, in order."""
