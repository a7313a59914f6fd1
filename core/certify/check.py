"""Certify: every piece written is proven to stay inside the band, or its window is refined.

G-code (the band is around the programmed moves).  The output is a walk along the curve's
polyline P, or chords of it (the longest blocks that keep P within what the band leaves, at
one feed: :mod:`subtraj.core.walk.blocks`), so its distance from the programmed polyline R is
at most

    Fréchet(P, R)  +  max over steps of the distance of P from the step's chord,

the first by :func:`~subtraj.core.certify.frechet.band_bound` on the vertices (P is cut to the
data points the window owns, where both meet exactly), the second step by step as the walk
goes, in bounded chunks (a chord and the piece of P it spans share their ends; if the
vertices of that piece project onto the chord in order, their largest distance bounds the
Fréchet distance of the two).  Where the bound exceeds the band, :func:`refine` first
inserts points along the offending intervals (twice; the spline then hugs them), then splits
the window at their ends (a two-point piece is walked exactly along its segment).

A point list (the band is the walked polyline's distance from the curve): the level rules
guarantee it; certifying checks that the levels they asked for were reached.

Memory: the owned output of a window is kept up to :data:`KEEP_STEPS` steps and written once
certified; a longer one is walked twice (certified, then walked again and written).
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, replace

import numpy as np

from subtraj.core.budget import Budget
from subtraj.core.certify.frechet import BandCheck, band_bound
from subtraj.core.certify.pairs_kernel import BACKTRACK
from subtraj.core.errors import GeometryError
from subtraj.core.feed.limit import block_chords
from subtraj.core.geometry import cumulative_length, point_segment_distance
from subtraj.core.jit import compiled, use_compiled
from subtraj.core.nearest_kernel import chord_deviation_loop
from subtraj.core.prepare.windows import Window
from subtraj.core.stream import Piece, Stream
from subtraj.core.toolpath import FloatArray, IntArray
from subtraj.core.units import plain
from subtraj.core.walk import blocks
from subtraj.core.walk.blocks_kernel import end_segment
from subtraj.core.walk.junctions import QUANTIZATION, junction_rule
from subtraj.core.walk.sampler import chord_per_vertex, walk_until

__all__ = ["Verdict", "certify", "curve_check", "refine", "straight", "DENSIFY_ROUNDS",
           "KEEP_STEPS", "BLOCK_SAFETY", "DENSE_MM"]

#: Rounds of point insertion tried on a window before it is split.
DENSIFY_ROUNDS = 2
#: A window's owned output up to this many steps is kept and written once certified.
KEEP_STEPS = 1 << 17
#: G-code blocks keep the polyline within this share of what the band leaves them (rounding
#: in the distance test must not make the band proof fail).
BLOCK_SAFETY = 0.999
#: Intervals at least this long get points inserted by :func:`refine` (never closer than the
#: repeat limit of 1e-9 mm).
DENSE_MM = 1e-6


@dataclass(frozen=True)
class Verdict:
    """The outcome of certifying one window's stream.

    pieces : the certified output in bounded chunks (None: not certified).  bound_mm : the
    proven bound.  interval_mm : (N - 1,) the bound attributed to each owned reference
    interval (G-code), for :func:`refine`.
    """

    pieces: Iterable[Piece] | None
    bound_mm: float
    interval_mm: FloatArray | None = None


@dataclass
class _Output:
    """A chunk of a window's owned output: points (K, D), the polyline segment each lies on,
    its arc length along the polyline, and the feed of each of its K - 1 steps."""

    points: FloatArray
    segment: IntArray
    arc: FloatArray
    feeds: FloatArray


def certify(window: Window, stream: Stream, budget: Budget) -> Verdict:
    """The output ``window`` owns, if it is proven inside ``budget`` (else a refusal with the
    bound per reference interval).  For G-code blocks (``budget.merge_short``) the blocks are
    planned to follow the curve, and a piece's too-short first and last step are folded into
    their neighbours (a servo table keeps one row per period)."""
    merge_short = budget.merge_short
    curve = stream.curve
    if stream.nurbs is None and curve.choice.capped:
        raise GeometryError(
            f"the curve cannot reach the tolerance {plain(budget.fit_mm * 1000)} um "
            f"within the size limit (level {curve.level}): loosen --tolerance"
        )
    polyline = 0.0
    intervals: FloatArray | None = None
    if merge_short and stream.nurbs is None and straight(window):
        # one block from data point to data point: the programmed segment itself
        chunk = next(_owned(window, stream, merge_short))
        return Verdict(_pieces([chunk], stream, budget, 0.0, window.reference_error_mm), 0.0,
                       None)
    if budget.against == "moves" and not window.closed:
        check = curve_check(window, stream)
        if not check.distance_mm <= budget.band_mm:
            return Verdict(None, check.distance_mm, check.interval_mm)
        polyline, intervals = check.distance_mm, check.interval_mm
    elif stream.nurbs is None:
        polyline = curve.choice.bound_mm
    blocks_mm = None
    rule = None
    local = None
    if merge_short and stream.nurbs is None:
        if stream.profile is None:  # one feed: the longest blocks that follow the curve
            blocks_mm = (budget.band_mm - polyline) * BLOCK_SAFETY
            limit = None
            if budget.controller.junction_deviation_mm is not None and intervals is not None:
                # blocks held to a junction rule are short where the curve is tight: each
                # gets what the band leaves where it is, not what it leaves anywhere
                local = _local_polyline(window, stream, intervals)
                limit = (budget.band_mm - local) * BLOCK_SAFETY
            junctions = _junction_rule(window, stream, budget,
                                       blocks_mm if limit is None else limit)
            rule = None if junctions is None else (*junctions, limit)
        else:  # a feed profile: blocks of the profile's period at the feed wanted there
            controller = budget.controller
            chords = block_chords(curve, stream.chord_mm, stream.feed_mm_min_v,
                                  delta_mm=budget.band_mm - polyline,
                                  accel_mm_s2=controller.accel_mm_s2,
                                  block_rate=controller.block_rate)
            stream = replace(stream, chord_mm=chords)

    cuts = _end_cuts(window, stream, budget) if (
        blocks_mm is not None and rule is None and budget.blends and stream.profile is None) \
        else None

    def output() -> Iterator[_Output]:
        return _owned(window, stream, merge_short, blocks_mm, rule, cuts)

    kept, worst, per_interval = _chord_check(window, stream, output(), budget, polyline,
                                             intervals, local)
    bound = worst if local is not None else polyline + worst
    if not bound <= budget.band_mm:
        return Verdict(None, bound, per_interval)
    source: Iterable[_Output] = kept if kept is not None else output()
    ends = None
    if blocks_mm is not None and intervals is not None and kept is not None and \
            len(kept) == 1 and budget.blends:
        ends = _end_bounds(window, stream, kept[0], intervals, local, cuts)
    return Verdict(_pieces(source, stream, budget, bound, window.reference_error_mm, ends),
                   bound, per_interval)


def _end_bounds(window: Window, stream: Stream, chunk: _Output, intervals: FloatArray,
                local: FloatArray | None, cuts: tuple[int, int] | None = None
                ) -> tuple[float, float]:
    """The proven distance of the first and of the last block of a piece from the programmed
    moves: its chord's distance from the polyline plus the polyline's bound near it (see
    :func:`_local_polyline`); nothing for a block that is the run's first or last programmed
    segment itself (``cuts``, :func:`_end_cuts`)."""
    near = local if local is not None else _local_polyline(window, stream, intervals)
    dev = _chord_deviation(stream.curve.vertices_mm, chunk)
    step = dev + _span_max(near, chunk.segment[:-1], chunk.segment[1:] + 1)
    first, last = float(step[0]), float(step[-1])
    if cuts is not None and len(chunk.points) > 2:
        a, b = window.own
        if cuts[0] >= 0 and np.array_equal(chunk.points[1], window.points_mm[a + 1]):
            first = 0.0
        if cuts[1] >= 0 and np.array_equal(chunk.points[-2], window.points_mm[b - 1]):
            last = 0.0
    return first, last


def _end_cuts(window: Window, stream: Stream, budget: Budget) -> tuple[int, int]:
    """The curve's vertices on which a run's first and last block end, for a planner that
    blends joins: its first (last) programmed segment is a block of its own where the
    window starts (ends) the run and the segment is long enough
    (:meth:`~subtraj.core.budget.Budget.end_block_mm`), so that the run's corners may be
    rounded by all the band leaves; -1: none."""
    a, b = window.own
    points = window.points_mm
    if window.closed or b - a < 3:
        return -1, -1
    index = stream.curve.data_index
    least = budget.end_block_mm(float(stream.feed_mm_min_v[0]))
    first = int(index[a + 1]) if (a == 0 and end_segment(points, a, a + 1, least)) else -1
    last = int(index[b - 1]) if (b == len(points) - 1
                                 and end_segment(points, b, b - 1, least)) else -1
    return first, last


def _pieces(chunks: Iterable[_Output], stream: Stream, budget: Budget, bound: float,
            reference_error_mm: float,
            ends: tuple[float, float] | None = None) -> Iterator[Piece]:
    """The certified chunks as pieces, each with the path tolerance left for the planner's
    blending: what the band leaves after the proven bound, the arc sampling and the rounding
    (its worst case, or what rounding really moves a piece that comes in one chunk: a corner
    the program gives in the output's digits is not moved at all).  ``ends``: the proven
    distance of a one-chunk piece's first and last block (:func:`_end_bounds`); the joins
    at its two ends (where it meets the neighbouring piece, often at a corner) may then be
    rounded by what the band leaves after those (``Piece.end_blend_mm``)."""
    blend = None
    if budget.blends:
        blend = budget.total_mm - reference_error_mm - budget.rounding_mm - bound
    source = iter(chunks)
    first = next(source, None)
    if first is None:
        return
    second = next(source, None)
    if blend is not None and second is None:
        blend += budget.rounding_mm - _rounding_mm(first.points, budget)
    rest = itertools.chain((first, second), source) if second is not None else (first,)
    end_blend = None
    if blend is not None and ends is not None and second is None:
        end_blend = (blend + bound - ends[0], blend + bound - ends[1])
    for chunk in rest:  # one chunk at a time: the second walk of a long window is not kept
        if len(chunk.points) > 1:
            yield Piece(points_mm=chunk.points, feed_mm_min=chunk.feeds, bound_mm=bound,
                        decimals=budget.decimals, run=stream.run, stream=stream,
                        blend_mm=blend, end_blend_mm=end_blend)


def _rounding_mm(points_mm: FloatArray, budget: Budget) -> float:
    """How far writing ``points_mm`` (K, D) with the budget's decimals moves any of them."""
    step = 10.0 ** (-budget.decimals)
    scaled = points_mm / budget.unit_mm
    moved = (np.round(scaled / step) * step - scaled) * budget.unit_mm
    return float(np.sqrt((moved**2).sum(axis=1)).max())


def curve_check(window: Window, stream: Stream) -> BandCheck:
    """Fréchet bound between the curve's polyline cut to the owned data points and the
    programmed polyline (or, for the NURBS baseline, its whole walk)."""
    a, b = window.own
    reference = window.points_mm[a : b + 1]
    if stream.nurbs is not None:
        points = np.array(stream.samples.points_mm)
        points[0], points[-1] = reference[0], reference[-1]
        arc, data_arc = cumulative_length(points), cumulative_length(reference)
        data_arc = data_arc * (arc[-1] / max(data_arc[-1], 1e-300))
        return band_bound(points, reference, np.searchsorted(data_arc, arc, "right") - 1,
                          np.searchsorted(arc, data_arc, "right") - 1, window=8)
    index = stream.curve.data_index[a : b + 1]
    poly = stream.curve.vertices_mm[index[0] : index[-1] + 1]
    vertex = np.arange(len(poly))
    out_hint = np.searchsorted(index - index[0], vertex, side="right") - 1
    ref_hint = index - index[0]
    return band_bound(poly, reference, out_hint, ref_hint, window=1)


def _owned(window: Window, stream: Stream, merge_short: bool,
           blocks_mm: float | None = None,
           rule: tuple[FloatArray, float, FloatArray | None] | None = None,
           cuts: tuple[int, int] | None = None) -> Iterator[_Output]:
    """The window's owned output, chunk by chunk, from data point ``own[0]`` exactly to data
    point ``own[1]`` exactly (a closed window: around the whole curve), the walk's points in
    between; each chunk starts with the point the previous one ended on.

    merge_short : a first or last step shorter than the chord is folded into its neighbour
    (the walk meets a data point wherever it is, so the steps next to it are short).
    blocks_mm : instead of the walk, the longest blocks whose chords keep the polyline within
    this distance (:func:`~subtraj.core.walk.blocks.plan`), in one chunk; ``rule`` their
    junction rule and noise (:func:`_junction_rule`) and the distance per vertex (None: the
    same everywhere), or None; ``cuts`` the vertices a block must end on too
    (:func:`_end_cuts`; None: none)."""
    curve = stream.curve
    if stream.nurbs is not None:  # the baseline's walk, whole
        samples = stream.samples
        yield _Output(np.asarray(samples.points_mm), np.asarray(samples.segment),
                      np.asarray(samples.arc_mm), stream.feeds_of(samples))
        return
    x, s = curve.vertices_mm, curve.arc_mm
    last_seg = len(x) - 2
    if window.closed:
        v0, v1 = 0, len(x) - 1
        first_point = last_point = stream.data_mm[0]
    else:
        v0, v1 = int(curve.data_index[window.own[0]]), int(curve.data_index[window.own[1]])
        first_point, last_point = stream.data_mm[window.own[0]], stream.data_mm[window.own[1]]
    lo, hi = float(s[v0]), float(s[v1])
    if merge_short and straight(window):  # one block along a straight stretch
        yield _with_feeds(np.array([first_point, last_point]),
                          np.array([min(v0, last_seg), min(v1, last_seg)], dtype=np.int64),
                          np.array([lo, hi]), stream)
        return
    if blocks_mm is not None:
        least_cos, noise, limit = rule if rule is not None else (None, 0.0, None)
        if cuts is not None and cuts != (-1, -1):
            points, segment, arc, at = blocks.plan_cut(curve, v0, v1, blocks_mm, *cuts)
            a, b = window.own
            if at[0] >= 0:
                points[at[0]] = stream.data_mm[a + 1]
            if at[1] >= 0:
                points[at[1]] = stream.data_mm[b - 1]
        else:
            points, segment, arc = blocks.plan(curve, v0, v1, blocks_mm, least_cos=least_cos,
                                               noise_mm=noise, limit_mm=limit)
        points[0], points[-1] = first_point, last_point  # the data points, exactly
        yield _with_feeds(points, np.minimum(segment, last_seg), arc, stream)
        return
    min_step = float(stream.chord_mm.min())
    eps = 1e-9 * min_step
    held_p = np.array([first_point], dtype=np.float64)
    held_s = np.array([min(v0, last_seg)], dtype=np.int64)
    held_a = np.array([lo])
    first = True
    for samples in stream.chunks():
        arc = samples.arc_mm
        inner = np.flatnonzero((arc > lo + eps) & (arc < hi - eps))
        if len(inner) == 0:
            continue
        pts, seg, arcs = samples.points_mm[inner], samples.segment[inner], arc[inner]
        if first and np.linalg.norm(pts[0] - held_p[0]) > float(
                np.interp(lo, s, stream.chord_mm)) * (1.0 + 1e-9):
            # the walk went round a tight turn at the data point: its first point after it
            # is more than a chord away; walk from the data point to there instead
            bridge = walk_until(curve, chord_per_vertex(curve, stream.chord_mm),
                                interp=stream.interp,
                                segment=int(held_s[0]), arc_mm=lo, point_mm=held_p[0],
                                stop_arc_mm=float(arcs[0]))
            pts, seg, arcs = (np.vstack([bridge[0], pts]), np.concatenate([bridge[1], seg]),
                              np.concatenate([bridge[2], arcs]))
        if merge_short and first and len(pts) > 1 and \
                np.linalg.norm(pts[0] - held_p[0]) < min_step * (1 - 1e-6):
            pts, seg, arcs = pts[1:], seg[1:], arcs[1:]  # the data point starts a whole step
        first = False
        held_p = np.vstack([held_p, pts])
        held_s = np.concatenate([held_s, seg])
        held_a = np.concatenate([held_a, arcs])
        if len(held_p) > 3:  # keep two points back for the end
            yield _with_feeds(held_p[:-2], held_s[:-2], held_a[:-2], stream)
            held_p, held_s, held_a = held_p[-3:], held_s[-3:], held_a[-3:]
    held_p = np.vstack([held_p, last_point[None, :]])
    held_s = np.concatenate([held_s, [min(v1, last_seg)]])
    held_a = np.concatenate([held_a, [hi]])
    if merge_short and len(held_p) > 2 and \
            np.linalg.norm(held_p[-1] - held_p[-2]) < min_step * (1 - 1e-6):
        keep = np.r_[0 : len(held_p) - 2, len(held_p) - 1]  # the step before ends on the point
        held_p, held_s, held_a = held_p[keep], held_s[keep], held_a[keep]
    yield _with_feeds(held_p, held_s, held_a, stream)


def _junction_rule(window: Window, stream: Stream, budget: Budget,
                   band_mm: float | FloatArray) -> tuple[FloatArray, float] | None:
    """The junction rule of the profile's planner for this window's blocks and its rounding
    noise (see :func:`~subtraj.core.walk.blocks.plan`; None: the planner has no junction
    deviation), the blocks staying within ``band_mm`` (or (P,) per vertex) of the polyline:
    the planner's parameters, and one block's time from the line's bytes over the serial
    line and the controller's parse rate."""
    model = budget.controller
    if model.junction_deviation_mm is None or not model.accel_mm_s2:
        return None
    curve = stream.curve
    digits = len(str(int(float(np.abs(window.points_mm).max()) / budget.unit_mm)))
    line_bytes = 3 + curve.vertices_mm.shape[1] * (3 + digits + budget.decimals)
    block_s = max(10.0 * line_bytes / model.baud if model.baud else 0.0,
                  1.0 / model.block_rate if model.block_rate else 0.0)
    step_mm = 1.0 / model.steps_per_mm if model.steps_per_mm else 0.0
    rule = junction_rule(curve.vertices_mm, curve.arc_mm, curve.closed,
                         stream.feed_mm_min_v / 60.0, accel_mm_s2=model.accel_mm_s2,
                         deviation_mm=model.junction_deviation_mm,
                         buffer_blocks=model.lookahead, block_s=block_s, band_mm=band_mm,
                         step_mm=step_mm)
    return rule, QUANTIZATION * step_mm


def _local_polyline(window: Window, stream: Stream, intervals: FloatArray) -> FloatArray:
    """(P,) per vertex of the curve's polyline: the largest Fréchet pair distance near it (the
    bound of the reference intervals its segments are paired with, and their neighbours:
    the pairing searches one segment either side of the hint), so that a step over vertices
    v..w is within that distance of the reference wherever the polyline is; vertices
    outside the owned part get the largest of all."""
    a, b = window.own
    curve = stream.curve
    index = curve.data_index[a : b + 1]
    count = len(curve.vertices_mm)
    segment = np.arange(index[0], index[-1])
    hint = np.searchsorted(index - index[0], segment - index[0], side="right") - 1
    hint = np.minimum(np.maximum(hint, 0), len(intervals) - 1)
    padded = np.concatenate([intervals[:1], intervals, intervals[-1:]])
    near = np.maximum(np.maximum(padded[hint], padded[hint + 1]), padded[hint + 2])
    out = np.full(count, float(intervals.max()))
    if len(near):
        out[index[0] : index[-1]] = near
        out[index[0] + 1 : index[-1] + 1] = np.maximum(out[index[0] + 1 : index[-1] + 1], near)
    return out


def straight(window: Window) -> bool:
    """The owned points lie on one straight segment, in order (a plunge, a straight line):
    :attr:`Window.straight`, worked out once per window."""
    return window.straight


def _with_feeds(points: FloatArray, segment: IntArray, arc: FloatArray,
                stream: Stream) -> _Output:
    """An output chunk with the feed of each step: the feed wanted where the step starts."""
    return _Output(points, segment, arc, stream.feed_at(arc[:-1]))


def _chord_check(
    window: Window, stream: Stream, chunks: Iterable[_Output], budget: Budget, polyline: float,
    intervals: FloatArray | None, local: FloatArray | None = None,
) -> tuple[list[_Output] | None, float, FloatArray | None]:
    """One pass over the owned output: (the chunks if they fit in :data:`KEEP_STEPS`, else
    None; the largest distance of the polyline from any step's chord, or, with ``local``
    (P,), the largest of a step's chord distance plus the polyline bound near it (see
    :func:`_local_polyline`); the bound per owned interval)."""
    measure = budget.against == "moves" and stream.nurbs is None
    x = stream.curve.vertices_mm
    per_interval = None if intervals is None else intervals.copy()
    data_arc = None
    if per_interval is not None:
        curve = stream.curve
        data_arc = curve.arc_mm[curve.data_index[window.own[0] : window.own[1] + 1]]
    kept: list[_Output] | None = []
    steps = 0
    worst = 0.0
    base = 0.0 if local is not None else polyline
    for chunk in chunks:
        if measure and len(chunk.points) > 1:
            dev = _chord_deviation(x, chunk)
            if local is not None:  # the polyline bound over each step's vertices
                dev = dev + _span_max(local, chunk.segment[:-1], chunk.segment[1:] + 1)
            worst = max(worst, float(dev.max()))
            if per_interval is not None and data_arc is not None:
                mid = 0.5 * (chunk.arc[:-1] + chunk.arc[1:])
                which = np.minimum(np.maximum(np.searchsorted(data_arc, mid, side="right") - 1,
                                              0), len(per_interval) - 1)
                np.maximum.at(per_interval, which, base + dev)
            if not base + worst <= budget.band_mm:
                return [], worst, per_interval  # out of the band already: stop walking
        steps += len(chunk.points) - 1
        if kept is not None:
            kept.append(chunk)
            if steps > KEEP_STEPS:
                kept = None  # too many to keep: a second pass writes them
    return kept, worst, per_interval


def _span_max(values: FloatArray, first: IntArray, last: IntArray) -> FloatArray:
    """(K,) the largest of ``values`` (P,) from index first[k] to last[k] (inclusive, both
    non-decreasing in k)."""
    padded = np.append(values, values[-1])  # reduceat needs an index past the last one
    bounds = np.empty(2 * len(first), dtype=np.int64)
    bounds[0::2] = first
    bounds[1::2] = np.minimum(last + 1, len(values))
    return np.maximum.reduceat(padded, bounds)[0::2]


def _chord_deviation(x: FloatArray, chunk: _Output) -> FloatArray:
    """(K - 1,) the largest distance of the polyline's vertices inside each step from its
    chord; inf for a step whose vertices do not project onto it in order.  Compiled where the
    kernels are at hand (:func:`chord_deviation_loop`, the same numbers)."""
    points, segment = chunk.points, chunk.segment
    steps = len(points) - 1
    kernel = compiled(chord_deviation_loop, check=False) if use_compiled(steps) else None
    if kernel is not None:
        out = np.empty(steps)
        kernel(np.ascontiguousarray(x, dtype=np.float64),
               np.ascontiguousarray(points, dtype=np.float64),
               np.ascontiguousarray(segment, dtype=np.int64), BACKTRACK, out)
        return out
    out = np.zeros(steps)
    counts = np.maximum(segment[1:] - segment[:-1], 0)
    total = int(counts.sum())
    if total == 0:
        return out
    step_of = np.repeat(np.arange(steps), counts)
    offset = np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts)
    vertex = np.repeat(segment[:-1] + 1, counts) + offset
    a, b = points[step_of], points[step_of + 1]
    dist, t = point_segment_distance(x[vertex], a, b)
    np.maximum.at(out, step_of, dist)
    along = step_of + t  # must not decrease within a step
    back = (step_of[1:] == step_of[:-1]) & (np.diff(along) < -BACKTRACK)
    out[step_of[1:][back]] = np.inf  # the Fréchet argument fails there: refine it
    return out


def refine(window: Window, verdict: Verdict, budget: Budget, rounds: int) -> list[Window]:
    """Windows that replace one whose stream strayed out of the band, in order: the window
    with points inserted along the offending intervals, or, after DENSIFY_ROUNDS of that, its
    pieces split at their ends."""
    intervals = verdict.interval_mm
    assert intervals is not None
    a, b = window.own
    bad = np.flatnonzero(~(intervals <= budget.band_mm)) + a  # in the window's indices
    if b - a <= 1 or len(bad) == 0:
        raise GeometryError(
            f"cannot keep a straight move within {plain(budget.band_mm * 1000)} um "
            f"(bound {plain(verdict.bound_mm * 1000)} um)"
        )
    if rounds < DENSIFY_ROUNDS:
        near = np.unique(np.minimum(np.maximum(np.concatenate([bad - 1, bad, bad + 1]), a), b - 1))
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
    extra[bad[length > DENSE_MM]] = 3
    counts = extra + 1
    seg = np.repeat(np.arange(len(points) - 1), counts)
    first = np.cumsum(counts) - counts
    frac = (np.arange(len(seg)) - first[seg]) / counts[seg]
    new = points[seg] + frac[:, None] * (points[seg + 1] - points[seg])
    new = np.vstack([new, points[-1:]])
    new_lines = np.concatenate([lines[seg], lines[-1:]])
    index = np.concatenate([first, [len(new) - 1]])
    return new, new_lines, index


