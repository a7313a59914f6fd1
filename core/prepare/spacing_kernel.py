"""The graded spacing of :func:`subtraj.core.prepare.spacing.graded_points` in one call: plain
Python that numba compiles unchanged, with the numpy form's arithmetic in its order (the same
numbers).  It imports nothing of subtraj, so that the build compiles it from the source tree
(:mod:`subtraj.core.jit`)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["graded_loop", "breaks_along"]


def breaks_along(length: float, left: float, right: float, growth: float,
            out: np.ndarray, start: int, write: bool) -> int:
    """The interior break positions along one segment of ``length`` between pieces of
    ``left`` and ``right`` (:func:`subtraj.core.prepare.spacing.graded_breaks`), written to
    ``out[start:]`` if ``write``; returns how many."""
    if not length > growth * min(left, right):
        return 0
    heads = 0
    tails = 0
    next_left, next_right = left * growth, right * growth
    remaining = length
    # the pieces from the left end grow as left * growth ** k, those from the right likewise
    while True:
        step = min(next_left, next_right)
        if remaining <= growth * step:
            break
        if next_left <= next_right:
            heads += 1
            next_left *= growth
        else:
            tails += 1
            next_right *= growth
        remaining -= step
    count = max(1, math.ceil(remaining / min(next_left, next_right) - 1e-9))
    breaks = heads + count + tails - 1
    if not write or breaks == 0:
        return breaks
    middle = remaining / count
    total = 0.0
    k = 0
    piece = left
    for _ in range(heads):  # the same products as the loop above
        piece *= growth
        total = piece if k == 0 else total + piece
        out[start + k] = total
        k += 1
    for _ in range(count):
        if k == breaks:
            break
        total = middle if k == 0 else total + middle
        out[start + k] = total
        k += 1
    if k < breaks:
        pieces = np.empty(tails)
        piece = right
        for t in range(tails):
            piece *= growth
            pieces[t] = piece
        for t in range(tails - 1, -1, -1):
            if k == breaks:
                break
            total = pieces[t] if k == 0 else total + pieces[t]
            out[start + k] = total
            k += 1
    return breaks


def graded_loop(points: np.ndarray, lines: np.ndarray, growth: float, out_points: np.ndarray,
                out_lines: np.ndarray, index: np.ndarray) -> int:
    """Points inserted along every segment much longer than a neighbour: ``points`` (N, D),
    N >= 3, and ``lines`` (N,) into ``out_points`` (C, D) and ``out_lines`` (C,), the new
    position of every old point into ``index`` (N,).  Returns M, the number of points after,
    or -M (nothing written) where M > C."""
    n = points.shape[0]
    dim = points.shape[1]
    seg = np.empty(n - 1)
    for i in range(n - 1):
        total = 0.0
        for d in range(dim):
            step = points[i + 1, d] - points[i, d]
            total = step * step if d == 0 else total + step * step
        seg[i] = math.sqrt(total)
    scratch = np.empty(0)
    size = n
    for i in range(n - 1):
        left = seg[i - 1] if i > 0 else np.inf
        right = seg[i + 1] if i + 1 < n - 1 else np.inf
        if seg[i] > growth * min(left, right):
            size += breaks_along(seg[i], left, right, growth, scratch, 0, False)
    if size > out_points.shape[0]:
        return -size
    breaks = np.empty(size - n + 1)
    k = 0
    for i in range(n - 1):
        index[i] = k
        for d in range(dim):
            out_points[k, d] = points[i, d]
        out_lines[k] = lines[i]
        k += 1
        left = seg[i - 1] if i > 0 else np.inf
        right = seg[i + 1] if i + 1 < n - 1 else np.inf
        if not seg[i] > growth * min(left, right):
            continue
        got = breaks_along(seg[i], left, right, growth, breaks, 0, True)
        for b in range(got):
            frac = breaks[b] / seg[i]
            for d in range(dim):
                out_points[k, d] = points[i, d] + frac * (points[i + 1, d] - points[i, d])
            out_lines[k] = lines[i + 1]
            k += 1
    index[n - 1] = k
    for d in range(dim):
        out_points[k, d] = points[n - 1, d]
    out_lines[k] = lines[n - 1]
    return size
