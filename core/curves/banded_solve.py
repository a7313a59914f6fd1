"""Banded linear solves: LAPACK for big systems, a numpy loop for small ones.

Every spline fit in subtraj is a banded system.  Big ones go to ``scipy.linalg.solve_banded``
(LAPACK gbsv); small ones are eliminated here, within the band, with partial pivoting, which
spares a small conversion the 0.2 s that importing ``scipy.linalg`` costs.  Either way the
work is O(n b^2) for bandwidth b: nothing is solved as a full dense matrix.
"""

from __future__ import annotations

import numpy as np

from subtraj.core.toolpath import FloatArray

__all__ = ["solve_banded", "SMALL_MAX"]

#: Up to this many unknowns the numpy elimination is used, above it LAPACK.
SMALL_MAX = 400


def solve_banded(lower: int, upper: int, ab: FloatArray, rhs: FloatArray) -> FloatArray:
    """Solve A x = rhs with A in LAPACK band form (``scipy.linalg.solve_banded``'s layout).

    ab : (lower + upper + 1, n) float64, ``ab[upper + i - j, j] = A[i, j]``.
    rhs : (n,) or (n, k) float64.  Returns x with rhs's shape.
    """
    n = ab.shape[1]
    if n > SMALL_MAX:
        from scipy.linalg import solve_banded as lapack_solve_banded

        return np.asarray(lapack_solve_banded((lower, upper), ab, rhs, check_finite=False))
    a = np.zeros((n, n))
    for d in range(-lower, upper + 1):  # d = j - i
        diagonal = np.arange(max(0, -d), min(n, n - d))
        a[diagonal, diagonal + d] = ab[upper - d, diagonal + d]
    b = np.array(rhs, dtype=np.float64, copy=True)
    reach = lower + upper + 1  # row operations (with pivoting) stay inside this many columns
    for i in range(n):
        rows_end = min(n, i + lower + 1)
        cols_end = min(n, i + reach)
        pivot = i + int(np.argmax(np.abs(a[i:rows_end, i])))
        if a[pivot, i] == 0.0:
            raise np.linalg.LinAlgError("singular banded matrix")
        if pivot != i:
            a[[i, pivot], i:cols_end] = a[[pivot, i], i:cols_end]
            b[[i, pivot]] = b[[pivot, i]]
        factors = a[i + 1 : rows_end, i] / a[i, i]
        if len(factors):
            a[i + 1 : rows_end, i:cols_end] -= np.outer(factors, a[i, i:cols_end])
            b[i + 1 : rows_end] -= np.multiply.outer(factors, b[i])
    for i in range(n - 1, -1, -1):
        cols_end = min(n, i + reach)
        b[i] = (b[i] - a[i, i + 1 : cols_end] @ b[i + 1 : cols_end]) / a[i, i]
    return b
