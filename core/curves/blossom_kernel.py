"""The blossom rows of :func:`subtraj.core.curves.spline.blossom_rows`, row by row: plain
Python that numba compiles unchanged, with the vectorised form's arithmetic in its order (the
same numbers).  It imports nothing of subtraj but other kernels, so that the build compiles it
from the source tree (:mod:`subtraj.core.jit`)."""

from __future__ import annotations

import numpy as np

__all__ = ["blossom_loop", "blossom_row"]


def blossom_row(knots: np.ndarray, x1: float, x2: float, x3: float, first: int, last: int,
                w: np.ndarray, new: np.ndarray) -> int:
    """The cubic blossom b(x1, x2, x3) on ``knots`` (T,) as weights of four controls: into
    ``w`` (4,) (``new``, (4,), is scratch); returns mu, the controls being mu - 3 .. mu.  The
    piece is the interval of x2 (``searchsorted(knots, x2, 'right') - 1``, NaN after every
    knot), clipped to ``first .. last``."""
    size = knots.shape[0]
    lo, hi = 0, size
    while lo < hi:  # the first knot greater than x2
        mid = (lo + hi) // 2
        if knots[mid] <= x2 or x2 != x2:
            lo = mid + 1
        else:
            hi = mid
    mu = min(max(lo - 1, first), last)
    w[0] = 1.0
    for r in range(1, 4):
        xr = x1 if r == 1 else (x2 if r == 2 else x3)
        for i in range(r + 1):
            new[i] = 0.0
        for i in range(1, r + 1):
            right = knots[mu + i]
            left = knots[mu + i - r]
            denom = right - left
            new[i - 1] += w[i - 1] * (right - xr) / denom
            new[i] += w[i - 1] * (xr - left) / denom
        for i in range(r + 1):
            w[i] = new[i]
    return mu


def blossom_loop(knots: np.ndarray, args: np.ndarray, first: int, last: int,
                 cols: np.ndarray, weights: np.ndarray) -> None:
    """Cubic blossom weights of the rows of ``args`` (J, 3) on ``knots`` (T,): into ``cols``
    (J, 4) int64 and ``weights`` (J, 4) float64 (:func:`blossom_row`, row by row)."""
    w = np.empty(4)
    new = np.empty(4)
    for j in range(args.shape[0]):
        mu = blossom_row(knots, args[j, 0], args[j, 1], args[j, 2], first, last, w, new)
        for i in range(4):
            cols[j, i] = mu - 3 + i
            weights[j, i] = w[i]
