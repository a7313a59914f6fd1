"""Where the tool would gouge: its radius exceeds the contour's radius on the concave side.

The feed limiter finds the vertices (:attr:`~subtraj.core.feed.limit.FeedProfile.gouge_vertices`);
:func:`gouges` groups them, one per group of consecutive vertices at its sharpest, named by the
nearest data point and its input line.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from subtraj.core.curves.polyline import SubdividedCurve
from subtraj.core.feed.curvature import vertex_curvature
from subtraj.core.feed.limit import FeedProfile
from subtraj.core.toolpath import FloatArray, IntArray

__all__ = ["Gouge", "gouges", "nearest_data_point"]


@dataclass(frozen=True)
class Gouge:
    """line : the input line of the nearest data point (0 = unknown); point : that data
    point's index among the fitted points; radius_mm : the contour's radius there."""

    line: int
    point: int
    radius_mm: float


def nearest_data_point(curve: SubdividedCurve, arc_mm: FloatArray) -> IntArray:
    """Index (into the fitted points) of the data point nearest each polyline arc length."""
    data = curve.arc_mm[curve.data_index]
    if len(data) < 2:
        return np.zeros(len(arc_mm), dtype=np.int64)
    pos = np.clip(np.searchsorted(data, arc_mm), 1, len(data) - 1)
    pick = np.where(arc_mm - data[pos - 1] <= data[pos] - arc_mm, pos - 1, pos)
    return np.asarray(curve.kept[pick], dtype=np.int64)


def gouges(curve: SubdividedCurve, profile: FeedProfile, lines: IntArray) -> list[Gouge]:
    """One :class:`Gouge` per group of consecutive gouging vertices (none without)."""
    vertices = profile.gouge_vertices
    if len(vertices) == 0:
        return []
    breaks = np.flatnonzero(np.diff(vertices) > 1)
    starts = np.concatenate([[0], breaks + 1])
    ends = np.concatenate([breaks, [len(vertices) - 1]])
    with np.errstate(divide="ignore"):
        radius = 1.0 / vertex_curvature(curve.vertices_mm, curve.closed)
    out: list[Gouge] = []
    seen: set[int] = set()
    for a, b in zip(starts, ends, strict=True):
        group = vertices[a : b + 1]
        worst = int(group[np.argmin(radius[group])])
        point = int(nearest_data_point(curve, curve.arc_mm[worst : worst + 1])[0])
        if point in seen:  # a closed run's group across the seam, or two near one point
            continue
        seen.add(point)
        line = int(lines[point]) if 0 <= point < len(lines) else 0
        out.append(Gouge(line=line, point=point, radius_mm=float(radius[worst])))
    return out
