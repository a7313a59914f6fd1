"""The blossom rows of :func:`subtraj.core.curves.spline.blossom_rows`, row by row: plain
Python that numba compiles unchanged, with the vectorised form's arithmetic in its order (the
same numbers).  It imports nothing of subtraj, so that the build compiles it from the source
tree (:mod:`subtraj.core.jit`)."""

from __future__ import annotations

import numpy as np

__all__ = ["blossom_loop"]


def blossom_loop(knots: np.ndarray, args: np.ndarray, first: int, last: int,
                 cols: np.ndarray, weights: np.ndarray) -> None:
    """Cubic blossom weights of the rows of ``args`` (J, 3) on ``knots`` (T,): into ``cols``
    (J, 4) int64 and ``weights`` (J, 4) float64.  The piece of each row is the interval of
    its middle argument (``searchsorted(knots, x, 'right') - 1``, NaN after every knot),
    clipped to ``first .. last``."""
    size = knots.shape[0]
    w = np.empty(4)
    new = np.empty(4)
    for j in range(args.shape[0]):
        x = args[j, 1]
        lo, hi = 0, size
        while lo < hi:  # the first knot greater than x
            mid = (lo + hi) // 2
            if knots[mid] <= x or x != x:
                lo = mid + 1
            else:
                hi = mid
        mu = min(max(lo - 1, first), last)
        w[0] = 1.0
        for r in range(1, 4):
            xr = args[j, r - 1]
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
        for i in range(4):
            cols[j, i] = mu - 3 + i
            weights[j, i] = w[i]
