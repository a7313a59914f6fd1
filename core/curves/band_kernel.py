"""The banded elimination of :mod:`subtraj.core.curves.banded_solve`: plain Python that
numba compiles unchanged; it imports nothing of subtraj, so that the build compiles it from
the source tree (:mod:`subtraj.core.jit`)."""

from __future__ import annotations

import numpy as np

__all__ = ["band_eliminate", "eliminate_within"]


def band_eliminate(lower: int, upper: int, ab: np.ndarray, b: np.ndarray) -> bool:
    """Gaussian elimination with partial pivoting inside the band, then back substitution:
    ``b`` (n, k) becomes the solution in place; False for a singular matrix.  Plain loops
    that numba compiles unchanged (:mod:`subtraj.core.jit`): the same numbers either way.

    ab : LAPACK band form, (lower + upper + 1, n); the rows go to :func:`eliminate_within`."""
    n = ab.shape[1]
    w = np.zeros((n, 2 * lower + upper + 1))
    for i in range(n):
        for j in range(max(0, i - lower), min(n, i + upper + 1)):
            w[i, j - i + lower] = ab[upper + i - j, j]
    return eliminate_within(lower, upper, w, b)


def eliminate_within(lower: int, upper: int, w: np.ndarray, b: np.ndarray) -> bool:
    """:func:`band_eliminate` on the matrix by rows: row i held in ``w[i, c]`` = A[i, i -
    lower + c], c = 0 .. 2 lower + upper (pivoting fills up to ``lower`` columns beyond the
    upper band; ``w`` is overwritten)."""
    n = w.shape[0]
    reach = lower + upper + 1
    k = b.shape[1]
    for i in range(n):
        rows_end = min(n, i + lower + 1)
        cols_end = min(n, i + reach)
        pivot = i
        biggest = abs(w[i, lower])
        for r in range(i + 1, rows_end):
            here = abs(w[r, i - r + lower])
            if here > biggest:
                pivot, biggest = r, here
        if biggest == 0.0:
            return False
        if pivot != i:
            for c in range(i, cols_end):
                t = w[i, c - i + lower]
                w[i, c - i + lower] = w[pivot, c - pivot + lower]
                w[pivot, c - pivot + lower] = t
            for q in range(k):
                t = b[i, q]
                b[i, q] = b[pivot, q]
                b[pivot, q] = t
        head = w[i, lower]
        for r in range(i + 1, rows_end):
            factor = w[r, i - r + lower] / head
            for c in range(i, cols_end):
                w[r, c - r + lower] -= factor * w[i, c - i + lower]
            for q in range(k):
                b[r, q] -= factor * b[i, q]
    for i in range(n - 1, -1, -1):
        cols_end = min(n, i + reach)
        for q in range(k):
            total = b[i, q]
            for c in range(i + 1, cols_end):
                total -= w[i, c - i + lower] * b[c, q]
            b[i, q] = total / w[i, lower]
    return True
