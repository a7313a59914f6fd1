"""The subdivision tensor M of Eqs. (2)-(3): subdivided points as a sparse matrix times the
control points, for the uniform and the non-uniform scheme.

The walk never needs it (each level is a local stencil, :mod:`subtraj.core.curves`); it is
here for analysis and for the tests that check that M equals repeated subdivision.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import scipy.sparse as sp

from subtraj.core.curves.nonuniform import refined_knots, refinement_rows
from subtraj.core.curves.spline import DEGREE, NonUniformSpline, limit_rows
from subtraj.core.toolpath import FloatArray, IntArray

__all__ = [
    "subdivision_matrix",
    "uniform_tensor",
    "refinement_matrix",
    "limit_matrix",
    "nonuniform_tensor",
]


def subdivision_matrix(m: int, closed: bool) -> sp.csr_matrix:
    """The one-level matrix S with ``subdivide_once(c) == S @ c``; (2m or 2m-1, m), sparse."""

    rows: list[int] = []
    cols: list[int] = []
    vals: list[float] = []

    def put(r: int, cs: tuple[int, ...], ws: tuple[float, ...]) -> None:
        for col, w in zip(cs, ws, strict=True):
            rows.append(r)
            cols.append(col % m)
            vals.append(w)

    if closed:
        for i in range(m):
            put(2 * i, (i - 1, i, i + 1), (0.125, 0.75, 0.125))
            put(2 * i + 1, (i, i + 1), (0.5, 0.5))
        shape = (2 * m, m)
    else:
        put(0, (0,), (1.0,))
        for i in range(1, m - 1):
            put(2 * i, (i - 1, i, i + 1), (0.125, 0.75, 0.125))
        put(2 * (m - 1), (m - 1,), (1.0,))
        for i in range(m - 1):
            put(2 * i + 1, (i, i + 1), (0.5, 0.5))
        shape = (2 * m - 1, m)
    return sp.csr_matrix((vals, (rows, cols)), shape=shape)


@lru_cache(maxsize=32)
def uniform_tensor(m: int, level: int, closed: bool, limit: bool = False) -> sp.csr_matrix:
    """Subdivision tensor M (Eq. 2): ``x = M @ c`` for ``level`` levels, cached, read-only.

    With ``limit=True`` the limit stencil is folded in, so the rows of M give points on the
    limit curve.  Shape (refined_count(m, closed, level), m), banded.
    """
    total = sp.identity(m, format="csr")
    size = m
    for _ in range(level):
        step = subdivision_matrix(size, closed)
        total = step @ total
        size = step.shape[0]
    if limit:
        total = _limit_matrix(size, closed) @ total
    result = sp.csr_matrix(total)
    result.data.setflags(write=False)
    return result


def _limit_matrix(m: int, closed: bool) -> sp.csr_matrix:
    main = np.full(m, 4.0 / 6.0)
    off = np.full(m - 1, 1.0 / 6.0)
    matrix = sp.diags([off, main, off], [-1, 0, 1], format="lil")
    if closed:
        matrix[0, m - 1] = matrix[m - 1, 0] = 1.0 / 6.0
    else:
        matrix[0, :] = 0.0
        matrix[m - 1, :] = 0.0
        matrix[0, 0] = matrix[m - 1, m - 1] = 1.0
    return sp.csr_matrix(matrix)


def _matrix(cols: IntArray, weights: FloatArray, m: int) -> sp.csr_matrix:
    """Rows of blossom weights (J, 4) over control indices (J, 4) as a sparse (J, m) matrix."""
    rows = np.repeat(np.arange(len(cols)), DEGREE + 1)
    matrix = sp.csr_matrix(
        (weights.ravel(), (rows, cols.ravel())), shape=(len(cols), m)
    )
    matrix.eliminate_zeros()
    return matrix


def refinement_matrix(spline: NonUniformSpline, mask: np.ndarray | None = None) -> sp.csr_matrix:
    """The sparse level matrix S with ``refine(s).control_mm == S @ s.control_mm``."""
    _, cols, weights = refinement_rows(spline, mask)
    return _matrix(cols, weights, len(spline.control_mm))


def nonuniform_tensor(
    spline: NonUniformSpline, level: int, *, limit: bool = False
) -> sp.csr_matrix:
    """Subdivision tensor M: level-k control points (or, with ``limit``, the limit points)
    are ``M @ spline.control_mm``.  Depends only on the knots; sparse, banded."""
    total = sp.identity(len(spline.control_mm), format="csr")
    current = NonUniformSpline(spline.knots, np.zeros((len(spline.control_mm), 1)), spline.closed)
    for _ in range(level):
        step = refinement_matrix(current)
        total = step @ total
        current = NonUniformSpline(
            refined_knots(current, None), np.zeros((step.shape[0], 1)), spline.closed
        )
    if limit:
        total = limit_matrix(current) @ total
    return sp.csr_matrix(total)


def limit_matrix(spline: NonUniformSpline) -> sp.csr_matrix:
    """The sparse limit stencil L with ``limit_points(s) == L @ s.control_mm``."""
    cols, weights = limit_rows(spline)
    return _matrix(cols, weights, len(spline.control_mm))
