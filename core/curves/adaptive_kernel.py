"""The adaptive refinement loop of :func:`subtraj.core.curves.adaptive.refine_adaptive` in one
call: limit points, polyline arc lengths, interval bounds, the two rules and the masked midpoint
refinement (Oslo rows), level after level.  Plain Python that numba compiles unchanged, with the
vectorised form's arithmetic in its order (the same numbers).  It imports nothing of subtraj
but other kernels, so that the build compiles it from the source tree
(:mod:`subtraj.core.jit`)."""

from __future__ import annotations

import math

import numpy as np

from .blossom_kernel import blossom_weights, knot_after, knot_after_from, ordered

__all__ = ["adaptive_loop", "capacity"]


def capacity(intervals: int) -> int:
    """The output capacity (intervals) to try first for a spline of ``intervals`` intervals:
    every interval three levels down."""
    return 8 * intervals + 64


def adaptive_loop(knots: np.ndarray, control: np.ndarray, closed: bool, min_chord_mm: float,
                  tolerance_mm: float, max_level: int, max_vertices: int,
                  knots_out: np.ndarray, control_out: np.ndarray, level_out: np.ndarray,
                  paper_out: np.ndarray, tol_out: np.ndarray, data_out: np.ndarray,
                  segment_out: np.ndarray, bound_out: np.ndarray, walked_out: np.ndarray,
                  arc_out: np.ndarray) -> tuple[int, int]:
    """Refine the spline (``knots`` open (m + 4,) clamped / closed (m + 1,) breakpoints,
    ``control`` (m, D)) until no interval breaks a rule; returns (I, capped), I its final
    number of intervals.

    The outputs hold room for C intervals, C = len(level_out): knots_out (C + 7,), control_out
    (C + 3, D), level_out / paper_out / tol_out (C,) int64, data_out (C + 1,) uint8 (1: the
    breakpoint is a data point), segment_out / bound_out (C,) float64, walked_out (C + 1, D),
    arc_out (C + 1,).  Where I > C nothing is written and (-I, capped) is returned: call again
    with room for I.
    """
    dim = control.shape[1]
    t = knots.copy()
    c = control.copy()
    count = t.shape[0] - 1 if closed else t.shape[0] - 7
    off = 0 if closed else 3
    level = np.zeros(count, dtype=np.int64)
    paper = np.zeros(count, dtype=np.int64)
    tol = np.zeros(count, dtype=np.int64)
    data = np.ones(count + 1, dtype=np.uint8)
    capped = 0
    ahead_before = np.empty(dim)
    while True:
        points = count + 1
        centres = count if closed else count + 1
        walked = np.empty((points, dim))
        curvature = np.empty(points)
        for i in range(centres):
            if closed:
                ip = i - 1 if i > 0 else count - 1
                inx = i + 1 if i + 1 < count else 0
                ic = i
                j2 = (i - 2) % count
                j1 = ip
                a2 = t[j2 + 1] - t[j2]
                a = t[j1 + 1] - t[j1]
                b = t[i + 1] - t[i]
                b2 = t[inx + 1] - t[inx]
            else:
                ip, ic, inx = i, i + 1, i + 2
                # the breakpoint intervals padded with two zeros at either end
                a2 = t[off + i - 1] - t[off + i - 2] if i >= 2 else 0.0
                a = t[off + i] - t[off + i - 1] if i >= 1 else 0.0
                b = t[off + i + 1] - t[off + i] if i < count else 0.0
                b2 = t[off + i + 2] - t[off + i + 1] if i + 1 < count else 0.0
            if not closed and (i == 0 or i == count):
                end = 0 if i == 0 else count + 2
                for j in range(dim):
                    walked[i, j] = c[end, j]
            else:
                left = a2 + a + b
                right = a + b + b2
                ab = a + b
                wp = b * b / (left * ab)
                wn = a * a / (right * ab)
                wc = (b * (a2 + a) / left + a * (b + b2) / right) / ab
                for j in range(dim):
                    walked[i, j] = wp * c[ip, j] + wc * c[ic, j] + wn * c[inx, j]
            scale = 6.0 / (a + b)
            ahead_den = a + b + b2
            behind_den = a2 + a + b
            total = 0.0
            for j in range(dim):
                ahead = (c[inx, j] - c[ic, j]) / ahead_den
                # the centre before's ahead: the same difference over the same sum
                behind = ahead_before[j] if i > 0 else (c[ic, j] - c[ip, j]) / behind_den
                ahead_before[j] = ahead
                value = scale * (ahead - behind)
                total = value * value if j == 0 else total + value * value
            curvature[i] = math.sqrt(total)
        if closed:  # the walk ends where it began
            for j in range(dim):
                walked[count, j] = walked[0, j]
            curvature[count] = curvature[0]
        arc = np.empty(points)
        arc[0] = 0.0
        for i in range(1, points):
            total = 0.0
            for j in range(dim):
                step = walked[i, j] - walked[i - 1, j]
                total = step * step if j == 0 else total + step * step
            arc[i] = arc[i - 1] + math.sqrt(total)
        segment = np.empty(count)
        bound = np.empty(count)
        need = np.zeros(count, dtype=np.uint8)
        wanted = 0
        loose_capped = False
        for i in range(count):
            segment[i] = arc[i + 1] - arc[i]
            h = t[off + i + 1] - t[off + i]
            r0 = curvature[i]
            r1 = curvature[i + 1]
            bound[i] = h * h / 8.0 * (r0 if (r0 > r1 or r0 != r0) else r1)
            long_ = segment[i] >= min_chord_mm
            loose = bound[i] > tolerance_mm
            if (long_ or loose) and level[i] < max_level:
                need[i] = 1
                wanted += 1
            if loose and level[i] >= max_level:
                loose_capped = True
        if wanted == 0:
            capped = 1 if loose_capped else 0
            break
        if points + wanted > max_vertices:
            capped = 1
            break
        for i in range(count):
            if segment[i] >= min_chord_mm:
                paper[i] = level[i] + 1
            if bound[i] > tolerance_mm:
                tol[i] = level[i] + 1
        # the new breakpoints: a midpoint in every interval that needs one
        grown = count + wanted
        merged = np.empty(grown + 1)
        position = 0
        for i in range(count):
            merged[position] = t[off + i]
            position += 1
            if need[i]:
                merged[position] = 0.5 * (t[off + i] + t[off + i + 1])
                position += 1
        merged[position] = t[off + count]
        if closed:
            new = merged
            m_new = grown
        else:
            new = np.empty(grown + 7)
            for k in range(3):
                new[k] = merged[0]
                new[grown + 4 + k] = merged[grown]
            for k in range(grown + 1):
                new[3 + k] = merged[k]
            m_new = grown + 3
        # the old spline's knot vector in scipy's convention (closed: periodic extension)
        if closed:
            period = t[count] - t[0]
            ext = np.empty(count + 7)
            for k in range(count + 7):
                idx = k - 3
                wraps = idx // count
                ext[k] = t[idx - wraps * count] + period * float(wraps)
            new_period = new[m_new] - new[0]
        else:
            ext = t
            new_period = 0.0
        last = ext.shape[0] - 5
        out = np.empty((m_new, dim))
        w = np.empty(4)
        in_order = ordered(ext)
        after = 0
        for r in range(m_new):
            if closed:
                x1 = new[r - 1] if r > 0 else new[m_new - 1] - new_period
                x2 = new[r]
                x3 = new[r + 1]
            else:
                x1 = new[r + 1]
                x2 = new[r + 2]
                x3 = new[r + 3]
            # blossom_row, its piece found from the last row's where the knots are in order
            after = knot_after_from(ext, x2, after) if in_order else knot_after(ext, x2)
            mu = min(max(after - 1, 3), last)
            blossom_weights(ext, mu, x1, x2, x3, w)
            for i in range(4):
                col = mu - 3 + i
                if closed:
                    col -= 1
                    if col < 0:
                        col += count
                    elif col >= count:
                        col -= count
                for j in range(dim):
                    if i == 0:
                        out[r, j] = w[0] * c[col, j]
                    else:
                        out[r, j] += w[i] * c[col, j]
        grown_level = np.empty(grown, dtype=np.int64)
        grown_paper = np.empty(grown, dtype=np.int64)
        grown_tol = np.empty(grown, dtype=np.int64)
        grown_data = np.empty(grown + 1, dtype=np.uint8)
        position = 0
        for i in range(count):
            grown_data[position] = data[i]
            for k in range(2 if need[i] else 1):
                grown_level[position + k] = level[i] + need[i]
                grown_paper[position + k] = paper[i]
                grown_tol[position + k] = tol[i]
            if need[i]:
                grown_data[position + 1] = 0
            position += 2 if need[i] else 1
        grown_data[grown] = data[count]
        t, c, count = new, out, grown
        level, paper, tol, data = grown_level, grown_paper, grown_tol, grown_data
    if count > level_out.shape[0]:
        return -count, capped
    for k in range(t.shape[0]):
        knots_out[k] = t[k]
    for k in range(c.shape[0]):
        for j in range(dim):
            control_out[k, j] = c[k, j]
    for i in range(count):
        level_out[i] = level[i]
        paper_out[i] = paper[i]
        tol_out[i] = tol[i]
        segment_out[i] = segment[i]
        bound_out[i] = bound[i]
    for i in range(count + 1):
        data_out[i] = data[i]
        arc_out[i] = arc[i]
        for j in range(dim):
            walked_out[i, j] = walked[i, j]
    return count, capped
