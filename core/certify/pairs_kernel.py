"""The pairing step of :func:`subtraj.core.certify.frechet.band_bound`: the matched pairs sorted
along the output, the bound per reference interval, and the check that the pairs run forwards.
Plain Python that numba compiles unchanged, the numpy form's operations in its order (the same
numbers); it imports nothing of subtraj, so that the build compiles it from the source tree
(:mod:`subtraj.core.jit`)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["pair_bound", "BACKTRACK"]

#: Pairs may step back along the reference by this much (in segment units) for rounding.
BACKTRACK = 1e-9


def _before(a: float, b: float) -> bool:
    """Whether ``a`` sorts before ``b`` in numpy's order of floats (NaN after every number)."""
    return a < b or (b != b and a == a)


def _merged(values: np.ndarray, split: int) -> np.ndarray:
    """``np.argsort(values, kind="mergesort")``: where ``values[:split]`` and
    ``values[split:]`` are each in order (the pairs' usual case), their merge, taking the
    first run's on ties (the stable order, which is unique); else the sort itself."""
    total = values.shape[0]
    for k in range(1, total):
        if k != split and _before(values[k], values[k - 1]):
            return np.argsort(values, kind="mergesort")
    order = np.empty(total, dtype=np.int64)
    i = 0
    j = split
    for k in range(total):
        if j < total and (i >= split or _before(values[j], values[i])):
            order[k] = j
            j += 1
        else:
            order[k] = i
            i += 1
    return order


def _stable_order(values: np.ndarray, by: np.ndarray) -> np.ndarray:
    """``np.argsort(values[by], kind="mergesort")``: the identity where ``values[by]`` is
    already in order (the stable order of an ordered array), else the sort itself."""
    total = by.shape[0]
    for k in range(1, total):
        if _before(values[by[k]], values[by[k - 1]]):
            return np.argsort(values[by], kind="mergesort")
    return np.arange(total)


def pair_bound(d_out: np.ndarray, u_out: np.ndarray, d_ref: np.ndarray, v_ref: np.ndarray,
               per_interval: np.ndarray) -> float:
    """Output vertex j is paired with reference parameter u_out[j] at distance d_out[j],
    reference vertex i with output parameter v_ref[i] at d_ref[i] (M and N of them).  Into
    ``per_interval`` (N - 1,): the largest pair distance in each reference interval, inf over
    the intervals where the pairs, sorted along the output (ties by the reference parameter,
    then by input order, as ``np.lexsort``), step backwards.  Returns the largest distance, or
    inf where any pair steps backwards."""
    m = d_out.shape[0]
    n = d_ref.shape[0]
    total = m + n
    along_out = np.empty(total)
    along_ref = np.empty(total)
    dist = np.empty(total)
    for j in range(m):
        along_out[j] = float(j)
        along_ref[j] = u_out[j]
        dist[j] = d_out[j]
    for i in range(n):
        along_out[m + i] = v_ref[i]
        along_ref[m + i] = float(i)
        dist[m + i] = d_ref[i]
    by_ref = _merged(along_ref, m)
    by_out = _stable_order(along_out, by_ref)
    for i in range(n - 1):
        per_interval[i] = 0.0
    largest = -np.inf
    previous = 0.0
    backwards = False
    for k in range(total):
        index = by_ref[by_out[k]]
        here = along_ref[index]
        interval = min(max(int(math.floor(here)), 0), n - 2)
        value = dist[index]
        if value > per_interval[interval] or value != value:
            per_interval[interval] = value
        if value > largest or value != value:
            largest = value
        if k > 0 and here - previous < -BACKTRACK:
            backwards = True
        previous = here
    if not backwards:
        return largest
    previous = 0.0
    interval_before = 0
    for k in range(total):
        index = by_ref[by_out[k]]
        here = along_ref[index]
        interval = min(max(int(math.floor(here)), 0), n - 2)
        if k > 0 and here - previous < -BACKTRACK:
            lo = min(interval_before, interval)
            hi = max(interval_before, interval)
            for i in range(lo, hi + 1):
                per_interval[i] = np.inf
        previous = here
        interval_before = interval
    return np.inf
