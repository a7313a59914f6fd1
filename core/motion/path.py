"""The path as the speed planner sees it: a grid of arc lengths along a polyline with the
path's derivatives and the speed cap at each point.

The polyline's vertices lie on a smooth curve (the subdivision curve's limit points), so the
derivatives at a vertex are those of the curve, estimated from it and its two neighbours
(second order on uneven spacing): ``x'(s) = (h_a d_1 + h_b d_0) / (h_a + h_b)``, normalised,
and ``x''(s) = 2 (d_1 - d_0) / (h_a + h_b)`` less its tangential part, with d_0, d_1 the unit
directions of the segments before and after and h_a, h_b their lengths.  A stop (a sharp
corner the path must come to rest at) takes the direction it leaves by and no curvature.

Segments longer than the grid spacing get points inside them (the speed can change along a
long straight move: a cell must be short enough for its ramp), with the segment's direction
and the curvature and cap interpolated from its ends.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from subtraj.core.errors import GeometryError
from subtraj.core.toolpath import FloatArray, IntArray, frozen

__all__ = ["PathGrid", "path_grid", "sharp_vertices"]


@dataclass(frozen=True)
class PathGrid:
    """A polyline prepared for the speed planner.

    arc_mm : (G,) float64 increasing arc lengths of the grid points (every polyline vertex is
    one; ``vertex`` (P,) int64 says which).  tangent : (G, D) unit x'(s).  second : (G, D)
    x''(s) (1/mm, normal to the tangent).  direction : (G, D) the largest |component| of the
    unit directions of the segments at each point (what the rows move along: the per-axis
    velocity limit uses it).  cap_mm_s : (G,) the speed cap (0 at stops).  kink : (G, D)
    how much each axis's component of the polyline's direction jumps at each point
    (``|d_1 - d_0|``; 0 inside a segment, at an open end and at a stop).  segment_mm : (G,)
    the longest polyline segment at each point.
    """

    arc_mm: FloatArray
    tangent: FloatArray
    second: FloatArray
    direction: FloatArray
    cap_mm_s: FloatArray
    kink: FloatArray
    segment_mm: FloatArray
    vertex: IntArray


def sharp_vertices(vertices_mm: FloatArray, angle_deg: float) -> IntArray:
    """(K,) int64 interior vertices of a polyline (P, D) where its direction turns by more
    than ``angle_deg`` (consecutive vertices must differ)."""
    x = np.asarray(vertices_mm, dtype=np.float64)
    if len(x) < 3:
        return np.zeros(0, dtype=np.int64)
    d = np.diff(x, axis=0)
    d /= np.linalg.norm(d, axis=1)[:, None]
    cos = np.clip((d[:-1] * d[1:]).sum(axis=1), -1.0, 1.0)
    return (np.flatnonzero(cos < np.cos(np.radians(angle_deg))) + 1).astype(np.int64)


def _vertex_derivatives(x: FloatArray, s: FloatArray, closed: bool, stop: np.ndarray
                        ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """(P, D) tangent, second derivative, per-axis segment direction and kink at each
    vertex."""
    h = np.diff(s)
    d = np.diff(x, axis=0) / h[:, None]  # (P-1, D) unit directions
    if closed:  # the segment before vertex 0 is the last one (vertex P-1 is vertex 0)
        d0 = np.vstack([d[-1:], d])
        d1 = np.vstack([d, d[:1]])
        ha = np.concatenate([h[-1:], h])
        hb = np.concatenate([h, h[:1]])
    else:  # the ends use their one segment on both sides
        d0 = np.vstack([d[:1], d])
        d1 = np.vstack([d, d[-1:]])
        ha = np.concatenate([h[:1], h])
        hb = np.concatenate([h, h[-1:]])
    total = (ha + hb)[:, None]
    tangent = (ha[:, None] * d1 + hb[:, None] * d0) / total
    norm = np.linalg.norm(tangent, axis=1)
    flat = norm < 1e-9  # a reversal: no tangent between the two segments
    tangent[flat] = d1[flat]
    tangent /= np.linalg.norm(tangent, axis=1)[:, None]
    second = 2.0 * (d1 - d0) / total
    second -= (second * tangent).sum(axis=1)[:, None] * tangent
    direction = np.maximum(np.abs(d0), np.abs(d1))
    kink = np.abs(d1 - d0)
    kink[stop] = 0.0
    if not closed:
        kink[0] = kink[-1] = 0.0
    # a stop leaves along the segment after it (the last vertex arrives along the one before)
    leave = np.vstack([d, d[-1:]]) if not closed else d1
    tangent[stop] = leave[stop]
    second[stop] = 0.0
    if not closed and len(x) > 2:  # an open end has no curvature of its own: its neighbour's
        second[0], second[-1] = second[1], second[-2]
    return tangent, second, direction, kink


def path_grid(vertices_mm: FloatArray, arc_mm: FloatArray, cap_mm_s: float | FloatArray, *,
              spacing_mm: float, closed: bool = False,
              stops: IntArray | None = None) -> PathGrid:
    """The planner's grid of a polyline.

    vertices_mm : (P, D) float64; arc_mm : (P,) float64 its cumulative length (arc_mm[0] = 0;
    closed polylines repeat vertex 0 at the end).  cap_mm_s : the speed cap, one value or (P,)
    per vertex (the programmed feed and the chord-error limit of Eq. (1)).  spacing_mm : the
    longest cell.  stops : (K,) int64 vertices where the speed must be zero (sharp corners).
    """
    x = np.ascontiguousarray(vertices_mm, dtype=np.float64)
    s = np.ascontiguousarray(arc_mm, dtype=np.float64)
    count = len(x)
    if x.ndim != 2 or count < 2 or s.shape != (count,):
        raise GeometryError(f"a path needs (P, D) vertices and (P,) arc lengths with P >= 2, "
                            f"got {x.shape} and {s.shape}")
    h = np.diff(s)
    if not (np.isfinite(x).all() and np.isfinite(s).all()) or (h <= 0.0).any():
        raise GeometryError("the path's vertices must be finite and its arc lengths "
                            "strictly increasing (no repeated vertex)")
    if not spacing_mm > 0.0:
        raise GeometryError(f"the grid spacing must be greater than zero, got {spacing_mm}")
    cap = np.broadcast_to(np.asarray(cap_mm_s, dtype=np.float64), (count,)).copy()
    if not (np.isfinite(cap).all() and (cap > 0.0).all()):
        raise GeometryError("the speed cap must be finite and greater than zero at every "
                            "vertex")
    stop = np.zeros(count, dtype=bool)
    if stops is not None and len(stops):
        index = np.asarray(stops, dtype=np.int64)
        if index.min() < 0 or index.max() >= count:
            raise GeometryError(f"a stop must be a vertex (0 to {count - 1}), got "
                                f"{int(index.min() if index.min() < 0 else index.max())}")
        stop[index] = True
    tangent, second, direction, kink = _vertex_derivatives(x, s, closed, stop)
    feed = cap.copy()  # the points inside a segment take the caps of its ends, never a stop's 0
    cap[stop] = 0.0
    # points inside long segments, and at least one between two points that may be at rest
    # (stops, the ends): a cell needs speed at one of its ends
    inside = np.maximum(np.ceil(h / spacing_mm).astype(np.int64) - 1, 0)
    rest = stop.copy()
    rest[0] = rest[-1] = True
    inside[(inside == 0) & rest[:-1] & rest[1:]] = 1
    owner = np.repeat(np.arange(count - 1), inside)
    rank = np.arange(len(owner)) - np.repeat(np.cumsum(inside) - inside, inside) + 1
    frac = rank / (inside[owner] + 1.0)
    vertex = np.arange(count) + np.concatenate([[0], np.cumsum(inside)])
    total = count + len(owner)
    arc = np.empty(total)
    arc[vertex] = s
    new = np.ones(total, dtype=bool)
    new[vertex] = False
    arc[new] = s[owner] + frac * h[owner]
    seg_dir = np.diff(x, axis=0) / h[:, None]

    def spread(at_vertex: FloatArray, inner: FloatArray) -> FloatArray:
        out = np.empty((total, *at_vertex.shape[1:]))
        out[vertex] = at_vertex
        out[new] = inner
        return out

    lerp = frac[:, None]
    grid_tangent = spread(tangent, seg_dir[owner])
    grid_second = spread(second, (1.0 - lerp) * second[owner] + lerp * second[owner + 1])
    grid_direction = spread(direction, np.abs(seg_dir[owner]))
    grid_cap = spread(cap, (1.0 - frac) * feed[owner] + frac * feed[owner + 1])
    longest = np.maximum(np.concatenate([h[:1], h]), np.concatenate([h, h[-1:]]))
    grid_segment = spread(longest, h[owner])
    grid_kink = spread(kink, np.zeros((len(owner), x.shape[1])))
    return PathGrid(arc_mm=frozen(arc), tangent=frozen(np.ascontiguousarray(grid_tangent)),
                    second=frozen(np.ascontiguousarray(grid_second)),
                    direction=frozen(grid_direction), cap_mm_s=frozen(grid_cap),
                    kink=frozen(grid_kink), segment_mm=frozen(grid_segment),
                    vertex=frozen(vertex.astype(np.int64)))
