"""Certify: every piece written is proven to stay inside the band, or the window is refined.

For G-code the walked output of a window, cut to the points the window owns
(:func:`cut_stream`), is compared with the programmed polyline by a Fréchet bound
(:func:`~subtraj.core.certify.frechet.band_bound`).  Where the bound exceeds the band,
:func:`refine` first inserts points along the offending intervals (twice; the spline then
hugs them), then splits the window at their ends (a two-point piece is walked exactly along
its segment).  No path outside the band is ever written.

For a point list the band is the walked polyline's distance from the curve, which the level
rules guarantee; certifying checks that the level they asked for was reached.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from subtraj.core.budget import Budget
from subtraj.core.certify.frechet import BandCheck, band_bound
from subtraj.core.errors import GeometryError
from subtraj.core.geometry import cumulative_length
from subtraj.core.prepare.windows import Window
from subtraj.core.stream import Piece, Stream
from subtraj.core.toolpath import FloatArray, IntArray

__all__ = ["Verdict", "certify", "refine", "cut_stream", "DENSIFY_ROUNDS"]

#: Rounds of point insertion tried on a window before it is split.
DENSIFY_ROUNDS = 2


@dataclass(frozen=True)
class Verdict:
    """The outcome of certifying one window's stream.

    piece : the certified piece, or None.  check : the bound per reference interval (G-code).
    """

    piece: Piece | None
    check: BandCheck | None = None


def cut_stream(
    stream: Stream, first: int, last: int
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """The part of a stream between data points ``first`` and ``last`` of its window.

    Returns (points (K, D), arc (K,), feeds (K - 1,), data_arc (last - first + 1,)), the
    points starting and ending exactly on the two data points.  With the NURBS baseline the
    whole stream is returned and arcs are matched by length fraction.
    """
    samples = stream.samples
    reference = stream.data_mm[first : last + 1]
    if stream.nurbs is not None:
        points = np.array(samples.points_mm)
        points[0], points[-1] = reference[0], reference[-1]
        arc = cumulative_length(points)
        data_len = cumulative_length(reference)
        data_arc = data_len * (arc[-1] / max(data_len[-1], 1e-300))
        return points, arc, np.asarray(stream.feed_mm_min), data_arc
    curve = stream.curve
    data_arc = curve.arc_mm[curve.data_index[first : last + 1]]
    arc = samples.arc_mm
    eps = 1e-9 * max(float(samples.chord_mm.min()) if len(samples.chord_mm) else 1.0, 1e-12)
    inner = np.flatnonzero((arc > data_arc[0] + eps) & (arc < data_arc[-1] - eps))
    points = np.vstack([reference[:1], samples.points_mm[inner], reference[-1:]])
    out_arc = np.concatenate([[data_arc[0]], arc[inner], [data_arc[-1]]])
    feeds = np.asarray(stream.feed_mm_min)
    if len(feeds):
        step_index = np.clip(np.searchsorted(arc, out_arc[1:], side="left") - 1, 0, len(feeds) - 1)
        feeds = feeds[step_index]
    return points, out_arc, feeds, data_arc


def certify(window: Window, stream: Stream, budget: Budget) -> Verdict:
    """The piece of ``stream`` that ``window`` owns, if it is proven inside ``budget``."""
    curve = stream.curve
    if stream.nurbs is None and curve.choice.capped:
        raise GeometryError(
            f"the curve cannot reach the tolerance {budget.fit_mm * 1000:.3g} um "
            f"within the size limit (level {curve.level}): loosen --tolerance, "
            "or use --adaptive"
        )
    if window.closed:  # a whole closed point list: nothing to cut, the curve is the band
        piece = Piece(points_mm=stream.samples.points_mm, feed_mm_min=stream.feed_mm_min,
                      bound_mm=curve.choice.bound_mm, decimals=budget.decimals, run=stream.run,
                      stream=stream)
        return Verdict(piece)
    a, b = window.own
    out, arc, feeds, data_arc = cut_stream(stream, a, b)
    if budget.against == "curve":
        return Verdict(Piece(points_mm=out, feed_mm_min=feeds, bound_mm=curve.choice.bound_mm,
                             decimals=budget.decimals, run=stream.run, stream=stream))
    reference = window.points_mm[a : b + 1]
    out_hint = np.searchsorted(data_arc, arc, side="right") - 1
    ref_hint = np.searchsorted(arc, data_arc, side="right") - 1
    check = band_bound(out, reference, out_hint, ref_hint,
                       window=8 if stream.nurbs is not None else 2)
    if check.distance_mm <= budget.band_mm:
        return Verdict(Piece(points_mm=out, feed_mm_min=feeds, bound_mm=check.distance_mm,
                             decimals=budget.decimals, run=stream.run, stream=stream), check)
    return Verdict(None, check)


def refine(window: Window, verdict: Verdict, budget: Budget, rounds: int) -> list[Window]:
    """Windows that replace one whose stream strayed out of the band, in order: the window
    with points inserted along the offending intervals, or, after DENSIFY_ROUNDS of that, its
    pieces split at their ends."""
    check = verdict.check
    assert check is not None
    a, b = window.own
    bad = np.flatnonzero(~(check.interval_mm <= budget.band_mm)) + a  # in the window's indices
    if b - a <= 1 or len(bad) == 0:
        raise GeometryError(
            f"cannot keep a straight move within {budget.band_mm * 1000:.3g} um "
            f"(bound {check.distance_mm * 1000:.3g} um)"
        )
    if rounds < DENSIFY_ROUNDS:
        near = np.unique(np.clip(np.concatenate([bad - 1, bad, bad + 1]), a, b - 1))
        dense, dense_lines, index = _densify(window.points_mm, window.lines, near)
        return [replace(window, points_mm=dense, lines=dense_lines,
                        own=(int(index[a]), int(index[b])))]
    cuts = np.unique(np.concatenate([bad, bad + 1]))
    cuts = cuts[(cuts > a) & (cuts < b)]
    bounds = np.concatenate([[a], cuts, [b]]).tolist()
    return [
        replace(window, points_mm=window.points_mm[p : q + 1], lines=window.lines[p : q + 1],
                own=(0, q - p))
        for p, q in zip(bounds[:-1], bounds[1:], strict=True)
    ]


def _densify(
    points: FloatArray, lines: IntArray, bad: IntArray
) -> tuple[FloatArray, IntArray, IntArray]:
    """Insert 3 evenly spaced points into each interval listed in ``bad``.

    Returns (points, lines, new index of every old point).
    """
    extra = np.zeros(len(points) - 1, dtype=np.int64)
    length = np.sqrt(((points[bad + 1] - points[bad]) ** 2).sum(axis=1))
    extra[bad[length > 1e-6]] = 3  # never closer than the repeat limit of 1e-9 mm
    counts = extra + 1
    seg = np.repeat(np.arange(len(points) - 1), counts)
    first = np.cumsum(counts) - counts
    frac = (np.arange(len(seg)) - first[seg]) / counts[seg]
    new = points[seg] + frac[:, None] * (points[seg + 1] - points[seg])
    new = np.vstack([new, points[-1:]])
    new_lines = np.concatenate([lines[seg], lines[-1:]])
    index = np.concatenate([first, [len(new) - 1]])
    return new, new_lines, index
