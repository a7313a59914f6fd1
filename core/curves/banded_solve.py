"""Banded linear solves: LAPACK for big systems, a loop kernel for small ones.

Every spline fit in subtraj is a banded system.  Big ones go to ``scipy.linalg.solve_banded``
(LAPACK gbsv); small ones are eliminated here, within the band, with partial pivoting
(:func:`band_eliminate`: plain Python for a small job, which spares it the 0.2 s that
importing ``scipy.linalg`` costs, compiled once the kernels are loaded, with the same
numbers).  Either way the work is O(n b^2) for bandwidth b: nothing is solved densely.
"""

from __future__ import annotations

import numpy as np

from subtraj.core.jit import compiled, use_compiled
from subtraj.core.toolpath import FloatArray

__all__ = ["solve_banded", "band_eliminate", "eliminate_rows", "SMALL_MAX"]

#: Up to this many unknowns the elimination here is used, above it LAPACK.
SMALL_MAX = 400
#: Multiply-adds of the elimination per servo step of the compiled-kernel rule.
_OPS_PER_STEP = 8


def solve_banded(lower: int, upper: int, ab: FloatArray, rhs: FloatArray) -> FloatArray:
    """Solve A x = rhs with A in LAPACK band form (``scipy.linalg.solve_banded``'s layout).

    ab : (lower + upper + 1, n) float64, ``ab[upper + i - j, j] = A[i, j]``.
    rhs : (n,) or (n, k) float64.  Returns x with rhs's shape.
    """
    n = ab.shape[1]
    if n > SMALL_MAX:
        from scipy.linalg import solve_banded as lapack_solve_banded

        return np.asarray(lapack_solve_banded((lower, upper), ab, rhs, check_finite=False))
    b = np.array(rhs, dtype=np.float64, copy=True)
    work = b.reshape(n, -1)
    solved = False
    if use_compiled(n * (lower + upper + 1) * (lower + 1) // _OPS_PER_STEP):
        kernel = compiled(band_eliminate)
        if kernel is not None:
            solved = kernel(lower, upper, np.ascontiguousarray(ab, dtype=np.float64), work)
        else:  # pragma: no cover - without numba
            solved = eliminate_rows(lower, upper, ab, work)
    else:
        solved = eliminate_rows(lower, upper, ab, work)
    if not solved:
        raise np.linalg.LinAlgError("singular banded matrix")
    return b


def warm_up() -> None:
    """Import LAPACK's banded solver now (a big job's loader thread does, while the compiled
    lexer, which releases the GIL, reads the input)."""
    import scipy.linalg  # noqa: F401


def eliminate_rows(lower: int, upper: int, ab: FloatArray, b: FloatArray) -> bool:
    """:func:`band_eliminate` a row at a time with numpy (faster in plain Python), the same
    operations in the same order: the same numbers."""
    n = ab.shape[1]
    a = np.zeros((n, n))
    for d in range(-lower, upper + 1):  # d = j - i
        diagonal = np.arange(max(0, -d), min(n, n - d))
        a[diagonal, diagonal + d] = ab[upper - d, diagonal + d]
    reach = lower + upper + 1  # row operations (with pivoting) stay inside this many columns
    for i in range(n):
        rows_end = min(n, i + lower + 1)
        cols_end = min(n, i + reach)
        pivot = i + int(np.argmax(np.abs(a[i:rows_end, i])))
        if a[pivot, i] == 0.0:
            return False
        if pivot != i:
            a[[i, pivot], i:cols_end] = a[[pivot, i], i:cols_end]
            b[[i, pivot]] = b[[pivot, i]]
        factors = a[i + 1 : rows_end, i] / a[i, i]
        if len(factors):
            a[i + 1 : rows_end, i:cols_end] -= np.outer(factors, a[i, i:cols_end])
            b[i + 1 : rows_end] -= np.multiply.outer(factors, b[i])
    for i in range(n - 1, -1, -1):
        total = b[i].copy()
        for c in range(i + 1, min(n, i + reach)):  # in order, as the kernel sums
            total -= a[i, c] * b[c]
        b[i] = total / a[i, i]
    return True


def band_eliminate(lower: int, upper: int, ab: FloatArray, b: FloatArray) -> bool:
    """Gaussian elimination with partial pivoting inside the band, then back substitution:
    ``b`` (n, k) becomes the solution in place; False for a singular matrix.  Plain loops
    that numba compiles unchanged (:mod:`subtraj.core.jit`): the same numbers either way.

    Row i is held in ``w[i, c]`` = A[i, i - lower + c], c = 0 .. 2 lower + upper (pivoting
    fills up to ``lower`` columns beyond the upper band)."""
    n = ab.shape[1]
    width = 2 * lower + upper + 1
    w = np.zeros((n, width))
    for i in range(n):
        for j in range(max(0, i - lower), min(n, i + upper + 1)):
            w[i, j - i + lower] = ab[upper + i - j, j]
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
