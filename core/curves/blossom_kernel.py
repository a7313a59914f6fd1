"""The blossom rows of :func:`subtraj.core.curves.spline.blossom_rows`, row by row: plain
Python that numba compiles unchanged, with the vectorised form's arithmetic in its order (the
same numbers).  It imports nothing of subtraj but other kernels, so that the build compiles it
from the source tree (:mod:`subtraj.core.jit`)."""

from __future__ import annotations

import numpy as np

__all__ = ["blossom_loop", "blossom_row", "blossom_weights", "knot_after", "knot_after_from",
           "ordered"]


def knot_after(knots: np.ndarray, x: float) -> int:
    """``searchsorted(knots, x, 'right')``: the first knot greater than ``x`` (the end for
    NaN), by bisection."""
    lo, hi = 0, knots.shape[0]
    while lo < hi:
        mid = (lo + hi) // 2
        if knots[mid] <= x or x != x:
            lo = mid + 1
        else:
            hi = mid
    return lo


def ordered(knots: np.ndarray) -> bool:
    """Whether ``knots`` never decrease (False where one is NaN): then :func:`knot_after`
    has one answer, which :func:`knot_after_from` finds from any start."""
    for k in range(1, knots.shape[0]):
        if not knots[k - 1] <= knots[k]:
            return False
    return True


def knot_after_from(knots: np.ndarray, x: float, start: int) -> int:
    """:func:`knot_after` of :func:`ordered` ``knots``, walked from ``start`` (0 ..
    len(knots)): short where ``x`` is near the last answer (rows in order)."""
    lo = start
    while lo > 0 and not (knots[lo - 1] <= x or x != x):
        lo -= 1
    while lo < knots.shape[0] and (knots[lo] <= x or x != x):
        lo += 1
    return lo


def blossom_weights(knots: np.ndarray, mu: int, x1: float, x2: float, x3: float,
                    w: np.ndarray) -> None:
    """The cubic blossom b(x1, x2, x3) on ``knots`` (T,) in piece ``mu`` as weights of the
    controls mu - 3 .. mu, into ``w`` (4,): the triangle of :func:`blossom_row`'s rule row by
    row (x1, x2, x3), each weight summed from zero in the same order (no arrays between the
    rows: the compiled form keeps them in registers)."""
    d10 = knots[mu + 1] - knots[mu]
    w0 = 0.0 + 1.0 * (knots[mu + 1] - x1) / d10
    w1 = 0.0 + 1.0 * (x1 - knots[mu]) / d10
    d20 = knots[mu + 1] - knots[mu - 1]
    d21 = knots[mu + 2] - knots[mu]
    v0 = 0.0 + w0 * (knots[mu + 1] - x2) / d20
    v1 = (0.0 + w0 * (x2 - knots[mu - 1]) / d20) + w1 * (knots[mu + 2] - x2) / d21
    v2 = 0.0 + w1 * (x2 - knots[mu]) / d21
    d30 = knots[mu + 1] - knots[mu - 2]
    d31 = knots[mu + 2] - knots[mu - 1]
    d32 = knots[mu + 3] - knots[mu]
    w[0] = 0.0 + v0 * (knots[mu + 1] - x3) / d30
    w[1] = (0.0 + v0 * (x3 - knots[mu - 2]) / d30) + v1 * (knots[mu + 2] - x3) / d31
    w[2] = (0.0 + v1 * (x3 - knots[mu - 1]) / d31) + v2 * (knots[mu + 3] - x3) / d32
    w[3] = 0.0 + v2 * (x3 - knots[mu]) / d32


def blossom_row(knots: np.ndarray, x1: float, x2: float, x3: float, first: int, last: int,
                w: np.ndarray) -> int:
    """The cubic blossom b(x1, x2, x3) on ``knots`` (T,) as weights of four controls: into
    ``w`` (4,) (:func:`blossom_weights`); returns mu, the controls being mu - 3 .. mu.  The
    piece is the interval of x2 (``searchsorted(knots, x2, 'right') - 1``, NaN after every
    knot), clipped to ``first .. last``."""
    mu = min(max(knot_after(knots, x2) - 1, first), last)
    blossom_weights(knots, mu, x1, x2, x3, w)
    return mu


def blossom_loop(knots: np.ndarray, args: np.ndarray, first: int, last: int,
                 cols: np.ndarray, weights: np.ndarray) -> None:
    """Cubic blossom weights of the rows of ``args`` (J, 3) on ``knots`` (T,): into ``cols``
    (J, 4) int64 and ``weights`` (J, 4) float64 (:func:`blossom_row`, row by row)."""
    w = np.empty(4)
    for j in range(args.shape[0]):
        mu = blossom_row(knots, args[j, 0], args[j, 1], args[j, 2], first, last, w)
        for i in range(4):
            cols[j, i] = mu - 3 + i
            weights[j, i] = w[i]
