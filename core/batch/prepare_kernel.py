"""The windows of many runs in one call: :func:`prepare_windows`.

:class:`~subtraj.core.prepare.windows.Preparer` cuts a run into windows in a few numpy calls
and a dataclass per window.  For runs of straight moves that come whole (no arc, open, not in
parts: most runs of a CAM program) this kernel does the same for a batch of them, with
:class:`~subtraj.core.prepare.windows.Preparer`'s operations in their order: repeated points
dropped (their joins kept), the run cut at its corners
(:func:`~subtraj.core.prepare.corners.corner_mask`), each stretch between corners cut into
windows of about ``window_points`` with ``overlap`` points of context, each window's spacing
graded (:func:`~subtraj.core.prepare.spacing_kernel.graded_loop`).  Windows the Preparer
made itself (runs with arcs, long runs in parts) come through as they are, in their place.

Plain Python that numba compiles unchanged; it imports nothing of subtraj but other kernels,
so that the build compiles it from the source tree (:mod:`subtraj.core.jit`).
"""

from __future__ import annotations

import math

import numpy as np

from ..prepare.spacing_kernel import graded_loop

__all__ = ["prepare_windows", "RUN", "RANGE", "WINDOW", "S_KIND", "S_START", "S_STOP", "S_OWN_A",
           "S_OWN_B", "SOURCE", "W_START", "W_OWN_A", "W_OWN_B", "W_SOURCE", "WINDOW_FIELDS"]

#: A source's kind: a run of straight moves to cut into windows, a window to grade, or a
#: window made already (copied as it is).
RUN, RANGE, WINDOW = 0, 1, 2
# the columns of ``sources``: kind, its first point, one past its last, (a window) the first
# and last point it owns
S_KIND, S_START, S_STOP, S_OWN_A, S_OWN_B = range(5)
SOURCE = 5
# the columns of ``out_windows``: its first point, the first and last point it owns (its own
# indices), its source
W_START, W_OWN_A, W_OWN_B, W_SOURCE = range(4)
WINDOW_FIELDS = 4


def _corners(points: np.ndarray, joins: np.ndarray, count: int, limit: float) -> np.ndarray:
    """:func:`~subtraj.core.prepare.corners.corner_mask`: the interior vertices of
    ``points[:count]`` where the direction turns by more than the angle whose cosine is
    ``limit`` and ``joins`` is non-zero, (C,) int64 increasing."""
    found = np.empty(max(count - 2, 0), dtype=np.int64)
    corners = 0
    if count < 3:
        return found[:0]
    dim = points.shape[1]
    before = np.empty(dim)
    here = np.empty(dim)
    for i in range(count - 1):
        total = 0.0
        for d in range(dim):
            e = points[i + 1, d] - points[i, d]
            total = e * e if d == 0 else total + e * e
        norm = math.sqrt(total)
        for d in range(dim):
            here[d] = (points[i + 1, d] - points[i, d]) / norm
        if i > 0:
            cos = 0.0
            for d in range(dim):
                cos = before[d] * here[d] if d == 0 else cos + before[d] * here[d]
            if cos < limit and joins[i] != 0:
                found[corners] = i
                corners += 1
        for d in range(dim):
            before[d] = here[d]
    return found[:corners]


def _window(points: np.ndarray, lines: np.ndarray, lo: int, hi: int, a: int, b: int,
            growth: float, source: int, out_points: np.ndarray, out_lines: np.ndarray,
            out_windows: np.ndarray, used: np.ndarray) -> bool:
    """Window ``points[lo : hi + 1]`` owning its points a..b, graded
    (:func:`~subtraj.core.prepare.windows._window`), written at ``used``; False (nothing
    written) where an output is full."""
    count = hi - lo + 1
    dim = points.shape[1]
    at = used[0]
    if used[1] >= out_windows.shape[0] or at + count > out_points.shape[0]:
        return False
    if count >= 3:  # graded_points: fewer than three points are left as they are
        room = out_points.shape[0] - at
        index = np.empty(count, dtype=np.int64)
        size = graded_loop(points[lo : hi + 1], lines[lo : hi + 1], growth,
                           out_points[at:], out_lines[at:], index)
        if size < 0 or size > room:
            return False
        a = index[a]
        b = index[b]
    else:
        size = count
        for k in range(count):
            for d in range(dim):
                out_points[at + k, d] = points[lo + k, d]
            out_lines[at + k] = lines[lo + k]
    window = used[1]
    out_windows[window, W_START] = at
    out_windows[window, W_OWN_A] = a
    out_windows[window, W_OWN_B] = b
    out_windows[window, W_SOURCE] = source
    used[0] = at + size
    used[1] = window + 1
    return True


def _run(points: np.ndarray, lines: np.ndarray, start: int, stop: int, limit: float,
         corners_on: bool, repeat: float, growth: float, window_points: int, overlap: int,
         source: int, out_points: np.ndarray, out_lines: np.ndarray, out_windows: np.ndarray,
         used: np.ndarray) -> bool:
    """The windows of one whole open run of straight moves, ``points[start:stop]``
    (:meth:`~subtraj.core.prepare.windows.Preparer.run`); False (nothing written) where an
    output is full."""
    dim = points.shape[1]
    n = stop - start
    kept = np.empty((n, dim))
    kept_lines = np.empty(n, dtype=np.int64)
    joins = np.empty(n, dtype=np.int64)
    count = 0
    for i in range(n):  # _without_repeats: a dropped point's join goes to the one it repeats
        join = 0 if i == 0 or i == n - 1 else 1
        if i > 0:
            total = 0.0
            for d in range(dim):
                e = points[start + i, d] - points[start + i - 1, d]
                total = e * e if d == 0 else total + e * e
            if not math.sqrt(total) > repeat:
                joins[count - 1] = max(joins[count - 1], join)
                continue
        for d in range(dim):
            kept[count, d] = points[start + i, d]
        kept_lines[count] = lines[start + i]
        joins[count] = join
        count += 1
    last = count - 1
    if last < 1:
        return True  # nothing to walk: no window
    if corners_on:
        corners = _corners(kept, joins, count, limit)
    else:
        corners = np.empty(0, dtype=np.int64)
    marks_points = used[0]
    marks_windows = used[1]
    cuts = np.empty(corners.shape[0] + 2, dtype=np.int64)
    cuts[0] = 0
    spans = 1
    for c in range(corners.shape[0]):
        if 0 < corners[c] < last:
            cuts[spans] = corners[c]
            spans += 1
    cuts[spans] = last
    for s in range(spans):
        a = cuts[s]
        b = cuts[s + 1]
        pieces = max(1, int(np.rint((b - a) / window_points)))
        step = float(b - a) / pieces  # np.linspace(a, b, pieces + 1), rounded
        lo = a
        for k in range(1, pieces + 1):
            hi = b if k == pieces else int(np.rint(float(k) * step + float(a)))
            fit_lo = max(a, lo - overlap)
            fit_hi = min(b, hi + overlap)
            if not _window(kept, kept_lines, fit_lo, fit_hi, lo - fit_lo, hi - fit_lo, growth,
                           source, out_points, out_lines, out_windows, used):
                used[0] = marks_points
                used[1] = marks_windows
                return False
            lo = hi
    return True


def prepare_windows(points: np.ndarray, lines: np.ndarray, sources: np.ndarray, limit: float,
                    corners_on: bool, repeat: float, growth: float, window_points: int,
                    overlap: int, first: int, out_points: np.ndarray, out_lines: np.ndarray,
                    out_windows: np.ndarray, used: np.ndarray) -> int:
    """The windows of sources ``first`` .. M - 1; returns the first source not done (M: all;
    less where an output is full: call again from there with more room).

    points : (S, D) float64 and lines (S,) int64 of every source, back to back; sources :
    (M, SOURCE) int64, each a RUN (its points ``S_START .. S_STOP - 1``: a whole open run of
    straight moves, cut at its corners, turns whose cosine is below ``limit`` where
    ``corners_on``, into windows of about ``window_points`` with ``overlap`` points of
    context, graded by ``growth``), a RANGE (one window owning ``S_OWN_A .. S_OWN_B``,
    graded) or a WINDOW (one window, copied as it is).  Each window goes to
    ``out_windows[used[1]]`` (the ``W_*`` columns), its points and lines from
    ``out_points[used[0]]``, ``out_lines[used[0]]``; used (2,) int64 is read and advanced."""
    dim = points.shape[1]
    for s in range(first, sources.shape[0]):
        start = sources[s, S_START]
        stop = sources[s, S_STOP]
        if sources[s, S_KIND] == WINDOW:
            at = used[0]
            window = used[1]
            if window >= out_windows.shape[0] or at + stop - start > out_points.shape[0]:
                return s
            for k in range(stop - start):
                for d in range(dim):
                    out_points[at + k, d] = points[start + k, d]
                out_lines[at + k] = lines[start + k]
            out_windows[window, W_START] = at
            out_windows[window, W_OWN_A] = sources[s, S_OWN_A]
            out_windows[window, W_OWN_B] = sources[s, S_OWN_B]
            out_windows[window, W_SOURCE] = s
            used[0] = at + stop - start
            used[1] = window + 1
        elif sources[s, S_KIND] == RANGE:
            if not _window(points, lines, start, stop - 1, sources[s, S_OWN_A],
                           sources[s, S_OWN_B], growth, s, out_points, out_lines, out_windows,
                           used):
                return s
        elif not _run(points, lines, start, stop, limit, corners_on, repeat, growth,
                      window_points, overlap, s, out_points, out_lines, out_windows, used):
            return s
    return sources.shape[0]
