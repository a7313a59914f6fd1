"""The subdivided curve that the walk follows: a polyline of points on the curve.

Every scheme (uniform, non-uniform, adaptive) ends in a :class:`SubdividedCurve`: its vertices
lie on the run's spline (limit points), its arc lengths are the polyline's, and its
:class:`~subtraj.core.curves.levels.LevelChoice` says which level was used and what bound the
polyline keeps from the curve.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from subtraj.core.curves.levels import LevelChoice
from subtraj.core.geometry import cumulative_length
from subtraj.core.toolpath import FloatArray, IntArray

__all__ = ["SubdividedCurve", "polyline_from_vertices"]


@dataclass(frozen=True)
class SubdividedCurve:
    """A run's curve, discretised.

    vertices_mm : (P, D) float64 polyline walked by the sampler (closed runs repeat vertex 0
        at the end, so the walk ends where it began).
    arc_mm : (P,) float64 cumulative polyline length, arc_mm[0] = 0.
    control_mm : (m, D) float64 control points of the level reached (closed: not repeated).
    data_index : (Q,) int64 polyline vertex of each kept data point; kept : (Q,) the indices
        of the data points that were kept (consecutive repeats removed).
    closed, choice : the run's topology and the level chosen.
    """

    vertices_mm: FloatArray
    arc_mm: FloatArray
    control_mm: FloatArray
    data_index: IntArray
    kept: IntArray
    closed: bool
    choice: LevelChoice

    @property
    def level(self) -> int:
        return self.choice.level

    @property
    def length_mm(self) -> float:
        return float(self.arc_mm[-1])


def polyline_from_vertices(vertices: FloatArray, closed: bool) -> tuple[FloatArray, FloatArray]:
    """(P, D) vertices -> (walked vertices, cumulative arc length); closed repeats vertex 0."""
    walked = np.vstack([vertices, vertices[:1]]) if closed else vertices
    walked = np.ascontiguousarray(walked, dtype=np.float64)
    return walked, cumulative_length(walked)
