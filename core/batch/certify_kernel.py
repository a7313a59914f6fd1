"""Many small windows fitted, planned and proven in one call: :func:`certify_windows`.

The per-window path (:func:`subtraj.core.pipeline.certify_window`) runs each G-code window
through a few compiled kernels with numpy and dataclasses between them: about 0.2 ms of
Python a window, which a CAM program of thousands of short runs pays thousands of times.
This kernel does that whole path for a batch of windows laid out flat (CSR), calling the same
kernels (:func:`~subtraj.core.curves.fit_kernel.fit_open`,
:func:`~subtraj.core.curves.adaptive_kernel.adaptive_loop`,
:func:`~subtraj.core.nearest_kernel.nearest_loop`,
:func:`~subtraj.core.certify.pairs_kernel.pair_bound`,
:func:`~subtraj.core.walk.blocks_kernel.plan_blocks`,
:func:`~subtraj.core.nearest_kernel.chord_deviation_loop`) with the numpy glue between them
done in the same operations in the same order, so the pieces are bit for bit the per-window
path's.  What it does not take on (a repeated point, a fit that is not banded or singular, a
curve capped by the size limit, a window that cannot be refined into the band) it leaves to
that path: the window's status says so, and nothing of it is written.

For each window, as :func:`subtraj.core.pipeline._certified` does for G-code blocks at one
feed: a window whose owned points lie on one segment is that segment; any other is fitted
(chord-length knots, adaptive levels), its polyline cut to the owned data points and proven
within the band of the programmed polyline (:func:`~subtraj.core.certify.frechet.band_bound`),
its blocks planned as long as the band leaves and each block's chord checked; a window out of
the band has points inserted along its bad intervals (twice), then is split at their ends
(:func:`subtraj.core.certify.check.refine`), the new windows done in order.

Plain Python that numba compiles unchanged; it imports nothing of subtraj but other kernels,
so that the build compiles it from the source tree (:mod:`subtraj.core.jit`).
"""

from __future__ import annotations

import math

import numpy as np

from ..certify.pairs_kernel import pair_bound
from ..curves.adaptive_kernel import adaptive_loop, capacity
from ..curves.fit_kernel import FIT_SOLVED, fit_open
from ..nearest_kernel import chord_deviation_loop, nearest_loop
from ..walk.blocks_kernel import NO_RULE, end_segment, plan_parts

__all__ = ["certify_windows", "PARAMS", "LIMITS", "RECORD", "VALUES", "DONE", "FALLBACK",
           "P_CHORD", "P_RULE_CHORD", "P_FIT", "P_BAND", "P_TOTAL", "P_REFERENCE",
           "P_ROUNDING", "P_UNIT", "P_STEP", "P_BLENDS", "P_END_BLOCK", "L_MAX_LEVEL",
           "L_MAX_VERTICES",
           "L_BLOCK_SAFETY", "L_BACKTRACK", "L_DENSIFY_ROUNDS", "L_REPEAT", "L_STRAIGHT",
           "L_DENSE", "L_KEEP_STEPS", "R_START", "R_WINDOW", "R_LOW", "R_HIGH", "V_BOUND",
           "V_BLEND", "V_END_FIRST", "V_END_LAST"]

# the columns of ``params``, one row a window: the chord build_curve checks, the chord of the
# paper's level rule (inf: none), the budget's fit, band, total tolerance, the window's
# reference error, the rounding of its decimals, its unit (mm), one output step (10^-d
# units), whether the planner blends (1.0: a blend is worked out for every piece) and how
# long a run's first or last programmed segment must be to be a block of its own (inf: never;
# ``Budget.end_block_mm``)
P_CHORD, P_RULE_CHORD, P_FIT, P_BAND, P_TOTAL, P_REFERENCE, P_ROUNDING, P_UNIT, P_STEP, \
    P_BLENDS, P_END_BLOCK = range(11)
PARAMS = 11
# the entries of ``limits``: MAX_LEVEL, MAX_VERTICES, BLOCK_SAFETY, BACKTRACK,
# DENSIFY_ROUNDS, REPEAT_MM, the straightness tolerance, the shortest interval densified,
# KEEP_STEPS (a longer piece's ends get no blend of their own)
L_MAX_LEVEL, L_MAX_VERTICES, L_BLOCK_SAFETY, L_BACKTRACK, L_DENSIFY_ROUNDS, L_REPEAT, \
    L_STRAIGHT, L_DENSE, L_KEEP_STEPS = range(9)
LIMITS = 9
# a record (one certified window or part of one, :meth:`Summary.add`'s unit): its first
# point in ``out_points``, its window, its lowest and highest level; its values: the proven
# bound, the blend, and the blends of the joins at its first and last block (NaN: none)
R_START, R_WINDOW, R_LOW, R_HIGH = range(4)
RECORD = 4
V_BOUND, V_BLEND, V_END_FIRST, V_END_LAST = range(4)
VALUES = 4
#: A window's status: certified here (its records written), or left to the per-window path.
DONE, FALLBACK = 0, 1


def _foot(pts: np.ndarray, k: int, a: int, b: int) -> tuple[float, float]:
    """(distance, t) from ``pts[k]`` to the segment ``pts[a] .. pts[b]`` and the clamped
    parameter of its foot (0 on a segment of zero length), in
    :func:`~subtraj.core.geometry.point_segment_distance`'s operations and order."""
    dim = pts.shape[1]
    denom = 0.0
    along = 0.0
    for d in range(dim):
        ab = pts[b, d] - pts[a, d]
        if d == 0:
            denom = ab * ab
            along = (pts[k, d] - pts[a, d]) * ab
        else:
            denom += ab * ab
            along += (pts[k, d] - pts[a, d]) * ab
    t = 0.0
    if denom > 0.0:
        t = min(max(along / denom, 0.0), 1.0)
    total = 0.0
    for d in range(dim):
        e = pts[k, d] - (pts[a, d] + t * (pts[b, d] - pts[a, d]))
        total = e * e if d == 0 else total + e * e
    return math.sqrt(total), t


def _distance(pts: np.ndarray, i: int, other: np.ndarray, j: int) -> float:
    """``np.linalg.norm(pts[i] - other[j])`` (the squares summed left to right)."""
    total = 0.0
    for d in range(pts.shape[1]):
        e = pts[i, d] - other[j, d]
        total = e * e if d == 0 else total + e * e
    return math.sqrt(total)


def _straight(pts: np.ndarray, lo: int, a: int, b: int, tol: float) -> bool:
    """:attr:`subtraj.core.prepare.windows.Window.straight` of the open window whose points
    start at ``pts[lo]`` and who owns its points a..b."""
    count = b - a + 1
    if count == 2:
        return True
    first = lo + a
    last = lo + b
    dist, _ = _foot(pts, first + count // 2, first, last)
    if not dist <= tol:
        return False
    before = 0.0
    for k in range(first, last + 1):
        dist, t = _foot(pts, k, first, last)
        if not dist <= tol:
            return False
        if k > first and not t - before >= 0.0:
            return False
        before = t
    return True


def _rounding(points: np.ndarray, first: int, last: int, unit: float, step: float) -> float:
    """:func:`subtraj.core.certify.check._rounding_mm` of ``points[first:last]``: how far
    writing them at one output ``step`` (units of ``unit`` mm) moves any of them."""
    worst = -np.inf
    nan = False
    for k in range(first, last):
        total = 0.0
        for d in range(points.shape[1]):
            scaled = points[k, d] / unit
            moved = (np.rint(scaled / step) * step - scaled) * unit
            total = moved * moved if d == 0 else total + moved * moved
        value = math.sqrt(total)
        if value != value:
            nan = True
        elif value > worst:
            worst = value
    return np.nan if nan else worst


def _grown(array: np.ndarray, need: int) -> np.ndarray:
    """``array`` (rows, D) float64 with room for at least ``need`` rows (its rows kept)."""
    if need <= array.shape[0]:
        return array
    bigger = np.empty((max(need, 2 * array.shape[0]), array.shape[1]))
    bigger[: array.shape[0]] = array
    return bigger


def _grown_stack(stack: np.ndarray, need: int) -> np.ndarray:
    """:func:`_grown` of the work stack ((rows, 5) int64)."""
    if need <= stack.shape[0]:
        return stack
    bigger = np.empty((max(need, 2 * stack.shape[0]), stack.shape[1]), dtype=np.int64)
    bigger[: stack.shape[0]] = stack
    return bigger


def _adaptive_room(room: int, dim: int) -> tuple[
        np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray,
        np.ndarray, np.ndarray, np.ndarray]:
    """The outputs of :func:`~subtraj.core.curves.adaptive_kernel.adaptive_loop` with room
    for ``room`` intervals of ``dim`` coordinates (reused from try to try)."""
    return (np.empty(room + 7), np.empty((room + 3, dim)), np.empty(room, dtype=np.int64),
            np.empty(room, dtype=np.int64), np.empty(room, dtype=np.int64),
            np.empty(room + 1, dtype=np.uint8), np.empty(room), np.empty(room),
            np.empty((room + 1, dim)), np.empty(room + 1))


def _fit(pts: np.ndarray, lo: int, count: int, rule_chord: float, fit_mm: float,
         max_level: int, max_vertices: int, repeat: float, knots_out: np.ndarray,
         control_out: np.ndarray, level: np.ndarray, paper: np.ndarray, tol: np.ndarray,
         data: np.ndarray, segment: np.ndarray, bound: np.ndarray, walked: np.ndarray,
         arc: np.ndarray) -> tuple[int, np.ndarray, np.ndarray, np.ndarray, int, int]:
    """The adaptive curve (:func:`subtraj.core.curves.build_curve`) through the ``count``
    points from ``pts[lo]``: (0, -1 where the per-window path must do it, or I > 0 where the
    outputs of the adaptive loop (:func:`_adaptive_room`) need room for I intervals (nothing
    done: call again with that room); vertices (V, D), arc lengths (V,), data_index (count,),
    lowest and highest level).  The vertices and arc lengths are views of ``walked`` and
    ``arc``."""
    dim = pts.shape[1]
    none2 = np.empty((0, dim))
    none1 = np.empty(0)
    none_i = np.empty(0, dtype=np.int64)
    q = pts[lo : lo + count]
    u = np.empty(count)
    u[0] = 0.0
    for i in range(1, count):  # parameters(): the chord lengths summed (cumsum)
        step = _distance(q, i, q, i - 1)
        if not step > repeat:
            return -1, none2, none1, none_i, 0, 0  # drop_repeats would drop it
        u[i] = step if i == 1 else u[i - 1] + step
    control = np.empty((count + 2, dim))
    if fit_open(u, np.ascontiguousarray(q), control) != FIT_SOLVED:
        return -1, none2, none1, none_i, 0, 0
    knots = np.empty(count + 6)
    for k in range(3):
        knots[k] = u[0]
        knots[count + 3 + k] = u[count - 1]
    for k in range(count):
        knots[3 + k] = u[k]
    # the loop's result does not depend on its room: too little only asks for more
    intervals, capped = adaptive_loop(knots, control, False, rule_chord, fit_mm, max_level,
                                      max_vertices, knots_out, control_out, level, paper,
                                      tol, data, segment, bound, walked, arc)
    if intervals < 0:
        return -intervals, none2, none1, none_i, 0, 0
    if capped:
        return -1, none2, none1, none_i, 0, 0  # the per-window path says why
    index = np.empty(count, dtype=np.int64)
    found = 0
    for k in range(intervals + 1):
        if data[k] and found < count:
            index[found] = k
            found += 1
    low = level[0]
    high = level[0]
    for i in range(1, intervals):
        low = min(low, level[i])
        high = max(high, level[i])
    return 0, walked[: intervals + 1], arc[: intervals + 1], index, low, high


def _band(vertices: np.ndarray, index: np.ndarray, pts: np.ndarray, lo: int, a: int,
          b: int) -> tuple[float, np.ndarray]:
    """:func:`subtraj.core.certify.check._curve_check`: the Fréchet bound between the
    polyline cut to the owned data points and the programmed polyline, and the bound per
    owned interval (:func:`~subtraj.core.certify.frechet.band_bound`, window 1)."""
    first = index[a]
    poly = np.ascontiguousarray(vertices[first : index[b] + 1])
    reference = np.ascontiguousarray(pts[lo + a : lo + b + 1])
    m = poly.shape[0]
    n = reference.shape[0]
    out_hint = np.empty(m, dtype=np.int64)
    i = 0
    for j in range(m):  # searchsorted(index - first, j, 'right') - 1, clipped to 0 .. n - 2
        while i + 1 < n and index[a + i + 1] - first <= j:
            i += 1
        out_hint[j] = min(max(i, 0), n - 2)
    ref_hint = np.empty(n, dtype=np.int64)
    for k in range(n):
        ref_hint[k] = min(max(index[a + k] - first, 0), m - 2)
    d_out = np.empty(m)
    u_out = np.empty(m)
    d_ref = np.empty(n)
    v_ref = np.empty(n)
    nearest_loop(poly, reference, out_hint, 1, d_out, u_out)
    nearest_loop(reference, poly, ref_hint, 1, d_ref, v_ref)
    start = _distance(poly, 0, reference, 0)
    end = _distance(poly, m - 1, reference, n - 1)
    d_out[0] = start
    d_ref[0] = start
    d_out[m - 1] = end
    d_ref[n - 1] = end
    u_out[0] = 0.0
    u_out[m - 1] = float(n - 1)
    v_ref[0] = 0.0
    v_ref[n - 1] = float(m - 1)
    per_interval = np.empty(n - 1)
    return pair_bound(d_out, u_out, d_ref, v_ref, per_interval), per_interval


def _after(values: np.ndarray, x: float) -> int:
    """``np.searchsorted(values, x, 'right')``: how many of ``values`` (increasing) are at
    most ``x``."""
    lo, hi = 0, values.shape[0]
    while lo < hi:
        mid = (lo + hi) // 2
        if values[mid] <= x or x != x:
            lo = mid + 1
        else:
            hi = mid
    return lo


def _chords(vertices: np.ndarray, arc: np.ndarray, index: np.ndarray, a: int, b: int,
            points: np.ndarray, segment: np.ndarray, block_arc: np.ndarray, polyline: float,
            per_interval: np.ndarray, backtrack: float, dev: np.ndarray) -> float:
    """:func:`subtraj.core.certify.check._chord_check` of one chunk of blocks: the largest
    distance of the polyline from a block's chord (each block's into ``dev`` (K - 1,), the
    bound per owned interval raised to ``polyline`` + each block's, into
    ``per_interval``)."""
    steps = points.shape[0] - 1
    if steps < 1:
        return 0.0
    chord_deviation_loop(vertices, points, segment, backtrack, dev)
    data_arc = np.empty(b - a + 1)
    for k in range(b - a + 1):
        data_arc[k] = arc[index[a + k]]
    largest = -np.inf
    nan = False
    last = per_interval.shape[0] - 1
    for s in range(steps):
        value = dev[s]
        if value != value:
            nan = True
        elif value > largest:
            largest = value
        mid = 0.5 * (block_arc[s] + block_arc[s + 1])
        which = min(max(_after(data_arc, mid) - 1, 0), last)
        here = polyline + value
        held = per_interval[which]
        if held == held and (here > held or here != here):  # np.maximum.at
            per_interval[which] = here
    worst = 0.0
    if not nan and largest > worst:  # max(0.0, dev.max()), Python's max
        worst = largest
    return worst


def _largest(a: float, b: float) -> float:
    """``np.maximum(a, b)``: NaN if either is."""
    if a != a:
        return a
    if b != b:
        return b
    return a if a >= b else b


def _near(index: np.ndarray, a: int, b: int, intervals: np.ndarray, count: int) -> np.ndarray:
    """:func:`subtraj.core.certify.check._local_polyline`: (count,) per polyline vertex the
    largest band bound of the owned intervals its segments pair with and their neighbours
    (``intervals`` (b - a,) the band proof's), the largest of all outside the owned part."""
    intervals_n = intervals.shape[0]
    most = intervals[0]
    for k in range(1, intervals_n):
        most = _largest(most, intervals[k])
    out = np.full(count, most)
    first = index[a]
    last = index[b]
    near = np.empty(last - first)
    h = 0
    for k in range(last - first):  # hint: searchsorted(index - first, k, 'right') - 1
        while h + 1 <= b - a and index[a + h + 1] - first <= k:
            h += 1
        hint = min(max(h, 0), intervals_n - 1)
        value = intervals[max(hint - 1, 0)]  # padded[hint], padded[hint + 1], ...
        value = _largest(value, intervals[hint])
        near[k] = _largest(value, intervals[min(hint + 1, intervals_n - 1)])
    for k in range(last - first):
        out[first + k] = near[k]
    for k in range(last - first):  # on the copy before: out[first + 1 : last + 1]
        v = first + k + 1
        held = near[k + 1] if k + 1 < last - first else most
        out[v] = _largest(held, near[k])
    return out


def _span(values: np.ndarray, first: int, last: int) -> float:
    """:func:`subtraj.core.certify.check._span_max` of one step: the largest of ``values``
    from ``first`` to ``last`` (inclusive, clipped to the end)."""
    stop = min(last + 1, values.shape[0])
    value = values[first]
    for k in range(first + 1, stop):
        value = _largest(value, values[k])
    return value


def _refined(pts: np.ndarray, lo: int, count: int, a: int, b: int, per_interval: np.ndarray,
             band: float, dense_mm: float, arena_end: int,
             arena: np.ndarray) -> tuple[np.ndarray, int, int, int]:
    """:func:`subtraj.core.certify.check._densify` of the window's intervals near the bad
    ones, appended to ``arena`` at ``arena_end``: (the arena, its new end, the new owned
    first and last point); a first point of -1: no bad interval."""
    dim = pts.shape[1]
    mark = np.zeros(count - 1, dtype=np.uint8)
    any_bad = False
    for i in range(b - a):
        if not per_interval[i] <= band:
            any_bad = True
            for near in range(a + i - 1, a + i + 2):
                mark[min(max(near, a), b - 1)] = 1
    if not any_bad:
        return arena, arena_end, -1, -1
    extra = 0
    for i in range(count - 1):
        if mark[i]:
            if _distance(pts, lo + i + 1, pts, lo + i) > dense_mm:
                extra += 3
            else:
                mark[i] = 0
    arena = _grown(arena, arena_end + count + extra)
    k = arena_end
    own_a = -1
    own_b = -1
    for i in range(count - 1):
        if i == a:
            own_a = k - arena_end
        if i == b:
            own_b = k - arena_end
        pieces = 4 if mark[i] else 1
        for j in range(pieces):
            frac = float(j) / float(pieces)
            for d in range(dim):
                p = pts[lo + i, d]
                arena[k, d] = p + frac * (pts[lo + i + 1, d] - p)
            k += 1
    if b == count - 1:
        own_b = k - arena_end
    for d in range(dim):
        arena[k, d] = pts[lo + count - 1, d]
    k += 1
    return arena, k, own_a, own_b


def certify_windows(points: np.ndarray, starts: np.ndarray, own: np.ndarray,
                    params: np.ndarray, limits: np.ndarray, first: int,
                    out_points: np.ndarray, out_records: np.ndarray, out_values: np.ndarray,
                    status: np.ndarray, used: np.ndarray) -> int:
    """Certify windows ``first`` .. K - 1 of a batch; returns the first window not done (K:
    all; less where an output is full: call again from there with room for more).

    points : (P, D) float64 the windows' points back to back, window w's at
        ``starts[w] .. starts[w + 1] - 1`` (starts (K + 1,) int64); own : (K, 2) int64 the
        first and last point each window owns (its own indices); params : (K, PARAMS) its
        budget (the ``P_*`` columns); limits : (LIMITS,) the constants (``L_*``).
    status (K,) int64: DONE, or FALLBACK (the per-window path does that window; nothing of
    it is written); a window marked FALLBACK on entry is skipped.  Each certified window (or
    part, in order) is a record: its points (the first where the tool is) at
    ``out_points[out_records[r, R_START] .. out_records[r + 1, R_START] - 1]`` (the record
    after the last is left open: its start is ``used[0]``), the window ``R_WINDOW``, its
    levels ``R_LOW``, ``R_HIGH``; its proven bound, blend and the blends of its first and
    last join (NaN: none) in ``out_values[r]``.  used (4,) int64: the points and records
    written so far, read and advanced (a call that stops early keeps what it finished), and
    the windows and parts of windows tried and refined (counted, redone ones included)."""
    dim = points.shape[1]
    max_level = int(limits[L_MAX_LEVEL])
    max_vertices = int(limits[L_MAX_VERTICES])
    safety = limits[L_BLOCK_SAFETY]
    backtrack = limits[L_BACKTRACK]
    rounds_limit = int(limits[L_DENSIFY_ROUNDS])
    repeat = limits[L_REPEAT]
    straight_mm = limits[L_STRAIGHT]
    dense_mm = limits[L_DENSE]
    keep_steps = int(limits[L_KEEP_STEPS])
    no_limit = np.zeros(0)
    windows = starts.shape[0] - 1
    stack = np.empty((16, 5), dtype=np.int64)  # (arena start, count, a, b, rounds)
    arena = np.empty((64, dim))
    knots_out, control_out, level_out, paper_out, tol_out, data_out, segment_out, \
        bound_out, walked_out, arc_out = _adaptive_room(capacity(64), dim)
    for w in range(first, windows):
        if status[w] == FALLBACK:  # left to the per-window path from the start
            continue
        point_mark = used[0]
        record_mark = used[1]
        tried_mark = used[2]
        refined_mark = used[3]
        lo = starts[w]
        count = starts[w + 1] - lo
        arena = _grown(arena, 4 * count + 16)
        for k in range(count):
            for d in range(dim):
                arena[k, d] = points[lo + k, d]
        arena_end = count
        stack[0, 0] = 0
        stack[0, 1] = count
        stack[0, 2] = own[w, 0]
        stack[0, 3] = own[w, 1]
        stack[0, 4] = 0
        depth = 1
        band = params[w, P_BAND]
        unit = params[w, P_UNIT]
        step = params[w, P_STEP]
        blends = params[w, P_BLENDS] > 0.0
        end_block = params[w, P_END_BLOCK]
        outcome = DONE
        full = False
        while depth > 0:
            depth -= 1
            at = stack[depth, 0]
            n = stack[depth, 1]
            a = stack[depth, 2]
            b = stack[depth, 3]
            rounds = stack[depth, 4]
            used[2] += 1
            low = 0
            high = 0
            bound = 0.0
            per_interval = np.empty(0)
            certified = False
            ends = False
            end_first = 0.0
            end_last = 0.0
            if _straight(arena, at, a, b, straight_mm):  # the segment itself, one block
                blocks = np.empty((2, dim))
                for d in range(dim):
                    blocks[0, d] = arena[at + a, d]
                    blocks[1, d] = arena[at + b, d]
                certified = True
            else:
                chord = params[w, P_CHORD]
                if not (chord > 0.0 and math.isfinite(chord)) or not params[w, P_FIT] > 0.0:
                    outcome = FALLBACK
                    break
                while True:
                    got, vertices, arc, index, low, high = _fit(
                        arena, at, n, params[w, P_RULE_CHORD], params[w, P_FIT], max_level,
                        max_vertices, repeat, knots_out, control_out, level_out, paper_out,
                        tol_out, data_out, segment_out, bound_out, walked_out, arc_out)
                    if got <= 0:
                        break
                    knots_out, control_out, level_out, paper_out, tol_out, data_out, \
                        segment_out, bound_out, walked_out, arc_out = _adaptive_room(got, dim)
                if got < 0:
                    outcome = FALLBACK
                    break
                polyline, per_interval = _band(vertices, index, arena, at, a, b)
                blocks = np.empty((0, dim))
                if polyline <= band:
                    delta = (band - polyline) * safety
                    if not (delta > 0.0 and math.isfinite(delta)):
                        outcome = FALLBACK
                        break
                    v0 = index[a]
                    v1 = index[b]
                    # check._end_cuts: a run's first and last programmed segment, blocks
                    cut0 = -1
                    cut1 = -1
                    if blends and b - a >= 3:
                        if a == 0 and end_segment(arena, at + a, at + a + 1, end_block):
                            cut0 = index[a + 1]
                        if b == n - 1 and end_segment(arena, at + b, at + b - 1, end_block):
                            cut1 = index[b - 1]
                    size = v1 - v0 + 4
                    rule = np.full(vertices.shape[0], NO_RULE)
                    cut_at = np.empty(2, dtype=np.int64)
                    while True:
                        plan = np.empty((size, dim))
                        segment = np.empty(size, dtype=np.int64)
                        block_arc = np.empty(size)
                        made = plan_parts(vertices, arc, v0, v1, cut0, cut1, delta, no_limit,
                                          rule, 0.0, plan, segment, block_arc, cut_at)
                        if made >= 0:
                            break
                        size *= 2
                    last_seg = vertices.shape[0] - 2
                    for d in range(dim):
                        plan[0, d] = arena[at + a, d]
                        plan[made - 1, d] = arena[at + b, d]
                        if cut_at[0] >= 0:
                            plan[cut_at[0], d] = arena[at + a + 1, d]
                        if cut_at[1] >= 0:
                            plan[cut_at[1], d] = arena[at + b - 1, d]
                    for k in range(made):
                        segment[k] = min(segment[k], last_seg)
                    blocks = plan[:made]
                    band_intervals = per_interval.copy()
                    dev = np.empty(max(made - 1, 0))
                    worst = _chords(vertices, arc, index, a, b, blocks, segment[:made],
                                    block_arc[:made], polyline, per_interval, backtrack, dev)
                    if polyline + worst <= band:
                        bound = polyline + worst
                        certified = True
                        if blends and 0 < made - 1 <= keep_steps:  # check._end_bounds
                            near = _near(index, a, b, band_intervals, vertices.shape[0])
                            end_first = dev[0] + _span(near, segment[0], segment[1] + 1)
                            end_last = dev[made - 2] + _span(near, segment[made - 2],
                                                             segment[made - 1] + 1)
                            if made > 2 and cut_at[0] == 1:  # the programmed segment
                                end_first = 0.0
                            if made > 2 and cut_at[1] == made - 2:
                                end_last = 0.0
                            ends = True
            if certified:
                records = used[1]
                if records >= out_records.shape[0] or \
                        used[0] + blocks.shape[0] > out_points.shape[0]:
                    full = True
                    break
                blend = np.nan
                first_blend = np.nan
                last_blend = np.nan
                if blends:
                    blend = params[w, P_TOTAL] - params[w, P_REFERENCE] \
                        - params[w, P_ROUNDING] - bound
                    blend += params[w, P_ROUNDING] - _rounding(blocks, 0, blocks.shape[0],
                                                               unit, step)
                    if ends:
                        first_blend = blend + bound - end_first
                        last_blend = blend + bound - end_last
                out_records[records, R_START] = used[0]
                out_records[records, R_WINDOW] = w
                out_records[records, R_LOW] = low
                out_records[records, R_HIGH] = high
                out_values[records, V_BOUND] = bound
                out_values[records, V_BLEND] = blend
                out_values[records, V_END_FIRST] = first_blend
                out_values[records, V_END_LAST] = last_blend
                for k in range(blocks.shape[0]):
                    for d in range(dim):
                        out_points[used[0] + k, d] = blocks[k, d]
                used[0] += blocks.shape[0]
                used[1] = records + 1
                continue
            # out of the band: refine (check.refine)
            used[3] += 1
            if b - a <= 1:
                outcome = FALLBACK
                break
            if rounds < rounds_limit:
                arena, end, own_a, own_b = _refined(arena, at, n, a, b, per_interval, band,
                                                    dense_mm, arena_end, arena)
                if own_a < 0:
                    outcome = FALLBACK
                    break
                stack = _grown_stack(stack, depth + 1)
                stack[depth, 0] = arena_end
                stack[depth, 1] = end - arena_end
                stack[depth, 2] = own_a
                stack[depth, 3] = own_b
                stack[depth, 4] = rounds + 1
                depth += 1
                arena_end = end
                continue
            cuts = np.empty(b - a + 1, dtype=np.int64)  # a, the bad intervals' ends, b
            cut_count = 0
            cuts[0] = a
            cut_count = 1
            for i in range(b - a):
                if not per_interval[i] <= band:
                    for end_point in (a + i, a + i + 1):
                        if a < end_point < b and cuts[cut_count - 1] < end_point:
                            cuts[cut_count] = end_point
                            cut_count += 1
            if cut_count == 1:
                outcome = FALLBACK  # nothing out of the band: the per-window path says why
                break
            cuts[cut_count] = b
            cut_count += 1
            stack = _grown_stack(stack, depth + cut_count - 1)
            for k in range(cut_count - 2, -1, -1):  # the first piece on top
                p = cuts[k]
                q = cuts[k + 1]
                stack[depth, 0] = at + p
                stack[depth, 1] = q - p + 1
                stack[depth, 2] = 0
                stack[depth, 3] = q - p
                stack[depth, 4] = rounds + 1
                depth += 1
        if full:  # this window again, in the next call
            used[0] = point_mark
            used[1] = record_mark
            used[2] = tried_mark
            used[3] = refined_mark
            return w
        if outcome == FALLBACK:
            used[0] = point_mark
            used[1] = record_mark
        status[w] = outcome
    return windows
