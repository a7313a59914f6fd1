"""Banded linear solves, by elimination within the band with partial pivoting.

Every spline fit in subtraj is a banded system, eliminated here whatever its size
(:func:`band_eliminate`, compiled where the kernels are at hand; :func:`eliminate_rows`, the
same operations in the same order a row at a time with numpy, otherwise): one set of numbers
whichever runs, and no ``scipy.linalg`` import (0.2 s) on the way.  The work is O(n b^2) for
bandwidth b: nothing is solved densely.
"""

from __future__ import annotations

import numpy as np

from subtraj.core.curves.band_kernel import band_eliminate
from subtraj.core.jit import compiled, use_compiled
from subtraj.core.toolpath import FloatArray

__all__ = ["solve_banded", "band_eliminate", "eliminate_rows"]

#: Multiply-adds of the elimination per servo step of the compiled-kernel rule.
_OPS_PER_STEP = 8


def solve_banded(lower: int, upper: int, ab: FloatArray, rhs: FloatArray) -> FloatArray:
    """Solve A x = rhs with A in LAPACK band form (``scipy.linalg.solve_banded``'s layout).

    ab : (lower + upper + 1, n) float64, ``ab[upper + i - j, j] = A[i, j]``.
    rhs : (n,) or (n, k) float64.  Returns x with rhs's shape.
    """
    n = ab.shape[1]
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
    """Load the compiled elimination (:func:`subtraj.core.jit.preload`)."""
    kernel = compiled(band_eliminate)
    if kernel is not None:
        kernel(1, 1, np.ones((3, 2)), np.ones((2, 1)))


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
