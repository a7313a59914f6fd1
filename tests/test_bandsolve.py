"""The banded solver: it agrees with LAPACK, pivoting included, and its compiled and row-by-row
forms give the same numbers."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st

from subtraj.core.curves.banded_solve import solve_banded


@pytest.mark.parametrize(
    "n,lower,upper", [(1, 0, 0), (2, 1, 1), (7, 1, 1), (60, 2, 3), (120, 4, 1), (400, 3, 3),
                      (5000, 1, 1), (3000, 3, 3)],
)
def test_matches_lapack(n: int, lower: int, upper: int) -> None:
    rng = np.random.default_rng(n + lower)
    ab = rng.normal(size=(lower + upper + 1, n))
    ab[upper] += 2.0  # well conditioned, yet not diagonally dominant: pivoting happens
    rhs = rng.normal(size=(n, 3))
    if lower == upper == 0:  # diagonal: older scipy's solve_banded fails on a 2-D rhs here
        expected = rhs / ab[0][:, None]
    else:
        expected = scipy.linalg.solve_banded((lower, upper), ab, rhs)
    scale = np.abs(expected).max()
    assert np.abs(solve_banded(lower, upper, ab, rhs) - expected).max() < 1e-10 * scale
    single = solve_banded(lower, upper, ab, rhs[:, 0])
    assert np.abs(single - expected[:, 0]).max() < 1e-10 * scale


def test_a_zero_on_the_diagonal_needs_a_row_swap() -> None:
    # A = [[0, 1, 0], [1, 0, 1], [0, 1, 1]]: the first pivot must come from row 1
    ab = np.array([[0.0, 1.0, 1.0], [0.0, 0.0, 1.0], [1.0, 1.0, 0.0]])
    x = solve_banded(1, 1, ab, np.array([1.0, 2.0, 3.0]))
    assert np.allclose(x, [0.0, 1.0, 2.0])


def test_zero_pivot_is_singular() -> None:
    ab = np.zeros((3, 4))
    ab[1] = [1.0, 0.0, 1.0, 1.0]
    with pytest.raises(np.linalg.LinAlgError):
        solve_banded(1, 1, ab, np.ones(4))


@settings(max_examples=60, deadline=None)
@given(st.integers(min_value=1, max_value=50), st.integers(min_value=0, max_value=3),
       st.integers(min_value=0, max_value=3), st.integers(min_value=1, max_value=3),
       st.integers(min_value=0, max_value=2**32 - 1))
def test_the_compiled_kernel_and_the_row_elimination_agree_bit_for_bit(
        n: int, lower: int, upper: int, columns: int, seed: int) -> None:
    """Systems are solved by the compiled kernel where it is at hand and row by row with numpy
    otherwise: the output must not depend on which (ties, singular ones included)."""
    from subtraj.core.curves.banded_solve import band_eliminate, eliminate_rows
    from subtraj.core.jit import compiled

    kernel = compiled(band_eliminate)
    assert kernel is not None
    rng = np.random.default_rng(seed)
    ab = np.round(rng.normal(size=(lower + upper + 1, n)), 1)  # ties and zeros happen
    rhs = rng.normal(size=(n, columns))
    results = []
    for solve in (kernel, band_eliminate, eliminate_rows):
        x = rhs.copy()
        results.append((solve(lower, upper, ab, x), x))
    (ok, x), *others = results
    for other_ok, other_x in others:
        assert other_ok == ok
        if ok:
            assert np.array_equal(other_x, x)
