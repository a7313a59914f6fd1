"""The open fit of :func:`subtraj.core.curves.nonuniform.fit` in one call: the interpolation
rows (blossoms at the breakpoints), the two end conditions (derivative rows), the band and its
elimination.  Plain Python that numba compiles unchanged, with the numpy form's arithmetic in
its order (the same numbers).  It imports nothing of subtraj but other kernels, so that the
build compiles it from the source tree (:mod:`subtraj.core.jit`)."""

from __future__ import annotations

import numpy as np

from .band_kernel import eliminate_within
from .blossom_kernel import blossom_weights, knot_after, knot_after_from, ordered

__all__ = ["fit_open", "FIT_SOLVED", "FIT_SINGULAR", "FIT_WIDE"]

#: fit_open's results: solved; a singular system; an entry outside the band (solve it the
#: general way).
FIT_SOLVED, FIT_SINGULAR, FIT_WIDE = 0, 1, 2

# the band's reach either side of the diagonal (nonuniform._solve's rule)
_NEAR = 6


def fit_open(u: np.ndarray, q: np.ndarray, control: np.ndarray) -> int:
    """The clamped cubic through q (n, D) at parameters u (n,), n >= 2, not-a-knot ends (n = 2
    a segment, n = 3 a parabola): its control points into ``control`` (n + 2, D).  Returns
    FIT_SOLVED, FIT_SINGULAR or FIT_WIDE (nothing written)."""
    n = u.shape[0]
    dim = q.shape[1]
    m = n + 2
    t = np.empty(n + 6)
    for k in range(3):
        t[k] = u[0]
        t[n + 3 + k] = u[n - 1]
    for k in range(n):
        t[3 + k] = u[k]
    last = t.shape[0] - 5
    capacity = 4 * n + 12
    e_rows = np.empty(capacity, dtype=np.int64)
    e_cols = np.empty(capacity, dtype=np.int64)
    e_vals = np.empty(capacity)
    count = 0
    w = np.empty(4)
    in_order = ordered(t)
    after = 0
    for i in range(n):  # row i: the curve at u_i, b(u_i, u_i, u_i)
        x = u[i]
        after = knot_after_from(t, x, after) if in_order else knot_after(t, x)
        mu = min(max(after - 1, 3), last)  # blossom_row's piece
        blossom_weights(t, mu, x, x, x, w)
        place = 0 if i == 0 else (m - 1 if i == n - 1 else i + 1)
        for k in range(4):
            e_rows[count] = place
            e_cols[count] = mu - 3 + k
            e_vals[count] = w[k]
            count += 1
    # the two end conditions, rows of a derivative map (nonuniform._derivative_row, whose
    # dictionaries keep every column k - r .. k of row (r, k)): rows[r, slot, c - (k - r)]
    # holds row (r, k), slot = k - first + order
    rows = np.zeros((4, 5, 4))
    for which in range(2):
        if n == 2:  # straight: C'' = 0 at both ends
            order, j, minus = 2, 2 + which, -1
        elif n == 3:  # parabola: third derivative zero on both pieces
            order, j, minus = 3, 3 + which, -1
        elif which == 0:  # not-a-knot at u_1 and u_{n-2}
            order, j, minus = 3, 4, 3
        else:
            order, j, minus = 3, m - 1, m - 2
        first = minus if minus >= 0 else j
        for r in range(order + 1):
            for k in range(max(r, first - order + r), j + 1):
                slot = k - first + order
                for c in range(4):
                    rows[r, slot, c] = 0.0
                if r == 0:
                    rows[0, slot, 0] = 1.0
                    continue
                denom = t[k + 4 - r] - t[k]
                scale = (4 - r) / denom if denom > 0 else 0.0
                for c in range(k - r, k + 1):
                    here = rows[r - 1, slot, c - (k - r + 1)] if c >= k - r + 1 else 0.0
                    before = rows[r - 1, slot - 1, c - (k - r)] if c <= k - 1 else 0.0
                    rows[r, slot, c - (k - r)] = scale * (here - before)
        equation = 1 if which == 0 else m - 2
        start = j - order
        low = min(start, minus - order) if minus >= 0 else start
        for c in range(low, j + 1):
            mine = rows[order, j - first + order, c - start] if c >= start else 0.0
            if minus >= 0:
                other = (rows[order, minus - first + order, c - (minus - order)]
                         if c <= minus else 0.0)
                mine = mine - other
            e_rows[count] = equation
            e_cols[count] = c
            e_vals[count] = mine
            count += 1
    lower = 0
    upper = 0
    for k in range(count):
        offset = e_cols[k] - e_rows[k]
        if abs(offset) <= _NEAR:
            lower = max(lower, -offset)
            upper = max(upper, offset)
        elif e_vals[k] != 0.0:
            return FIT_WIDE
    # the band, entries summed into zeros as np.bincount sums them
    width = 2 * lower + upper + 1
    band = np.zeros((m, width))  # row i holds A[i, i - lower + c]
    for k in range(count):
        offset = e_cols[k] - e_rows[k]
        if abs(offset) <= _NEAR:
            band[e_rows[k], offset + lower] += e_vals[k]
    b = np.zeros((m, dim))
    for i in range(n):
        place = 0 if i == 0 else (m - 1 if i == n - 1 else i + 1)
        for j in range(dim):
            b[place, j] = q[i, j]
    if not eliminate_within(lower, upper, band, b):
        return FIT_SINGULAR
    for i in range(m):
        for j in range(dim):
            control[i, j] = b[i, j]
    for j in range(dim):  # the clamped ends are the end points exactly
        control[0, j] = q[0, j]
        control[m - 1, j] = q[n - 1, j]
    return FIT_SOLVED
