"""The budgets of a batch of windows, one :func:`~subtraj.core.budget.budget_for` per kind.

A G-code window's budget (:func:`subtraj.core.pipeline._budget`) depends on its run (feed,
units, dims), its reference error, and its largest coordinate only through two things: the
digits of the whole part of ``(max_abs + tolerance) / unit`` (what the output's syntax lets
a number hold, :meth:`~subtraj.core.job.Digits.fit`), and whether float64 resolves the
tolerance there.  Windows alike in those share one budget, worked out once.
"""

from __future__ import annotations

import math

import numpy as np

from subtraj.core.batch.certify_kernel import (
    P_BAND,
    P_BLENDS,
    P_CHORD,
    P_END_BLOCK,
    P_FIT,
    P_REFERENCE,
    P_ROUNDING,
    P_RULE_CHORD,
    P_STEP,
    P_TOTAL,
    P_UNIT,
    PARAMS,
)
from subtraj.core.budget import RESOLUTION, budget_for
from subtraj.core.errors import SubtrajError
from subtraj.core.job import Job
from subtraj.core.toolpath import FloatArray, IntArray, Run

__all__ = ["window_budgets", "whole_digits", "WHOLE_LIMIT"]

#: Whole parts from this size on are left to the per-window path (their digits are counted
#: exactly only below 2^53).
WHOLE_LIMIT = 1e15


def whole_digits(values: FloatArray) -> IntArray:
    """``max(1, len(str(int(abs(v)))))`` of each of ``values`` (N,), each below
    :data:`WHOLE_LIMIT`: the digits of its whole part."""
    whole = np.trunc(np.abs(values))
    digits = np.ones(len(values), dtype=np.int64)
    for power in range(1, 16):
        digits += whole >= 10.0**power
    return digits


def window_budgets(job: Job, runs: list[Run], feeds: list[float | None], window_run: IntArray,
                   reference_mm: FloatArray, max_abs_mm: FloatArray
                   ) -> tuple[FloatArray, IntArray, np.ndarray]:
    """(params (K, PARAMS) of :func:`~subtraj.core.batch.certify_kernel.certify_windows`,
    decimals (K,), fallback (K,) bool) of K windows: window k of run ``runs[window_run[k]]``
    cut at ``feeds[...]`` (None: the run's feed is refused), with reference error
    ``reference_mm[k]`` and largest |coordinate| ``max_abs_mm[k]``.  A window whose budget
    cannot be made (the per-window path raises there) is a fallback."""
    count = len(window_run)
    params = np.zeros((count, PARAMS))
    decimals = np.zeros(count, dtype=np.int64)
    fallback = np.zeros(count, dtype=bool)
    if count == 0:
        return params, decimals, fallback
    tolerance = job.curve.tolerance_mm
    units = np.array([run.unit_mm for run in runs])[window_run]
    has_feed = np.array([feed is not None for feed in feeds])[window_run]
    scaled = (max_abs_mm + tolerance) / units
    resolved = tolerance > 100.0 * (RESOLUTION * np.maximum(max_abs_mm, 1.0))
    usable = has_feed & resolved & (scaled < WHOLE_LIMIT)
    fallback[~usable] = True
    digits = np.zeros(count, dtype=np.int64)
    digits[usable] = whole_digits(scaled[usable])
    # one budget per (run kind, reference error, digits)
    kinds: dict[tuple[float, float, int], int] = {}
    run_kind = np.array([kinds.setdefault((feed if feed is not None else math.nan,
                                           run.unit_mm, run.dims), len(kinds))
                         for run, feed in zip(runs, feeds, strict=True)], dtype=np.int64)
    keys = np.stack([run_kind[window_run], digits], axis=1)
    chosen = np.flatnonzero(usable)
    if len(chosen) == 0:
        return params, decimals, fallback
    _, first, inverse = np.unique(np.column_stack([keys[chosen], reference_mm[chosen]]),
                                  axis=0, return_index=True, return_inverse=True)
    paper = job.curve.paper_rule
    rows = np.empty((len(first), PARAMS))
    row_decimals = np.empty(len(first), dtype=np.int64)
    row_ok = np.ones(len(first), dtype=bool)
    for row, at in enumerate(first.tolist()):
        window = int(chosen[at])
        run = runs[int(window_run[window])]
        feed = feeds[int(window_run[window])]
        assert feed is not None
        try:
            chord = job.chord_mm(feed)
            budget = budget_for(job, chord_mm=chord, step_s=job.step_s(feed),
                                max_abs_mm=float(max_abs_mm[window]), dims=run.dims,
                                unit_mm=run.unit_mm,
                                reference_error_mm=float(reference_mm[window]),
                                feed=feed / run.unit_mm)
        except SubtrajError:
            row_ok[row] = False
            continue
        line = rows[row]
        line[P_CHORD] = chord
        line[P_RULE_CHORD] = chord if paper else math.inf
        line[P_FIT] = budget.fit_mm
        line[P_BAND] = budget.band_mm
        line[P_TOTAL] = budget.total_mm
        line[P_REFERENCE] = float(reference_mm[window])
        line[P_ROUNDING] = budget.rounding_mm
        line[P_UNIT] = budget.unit_mm
        line[P_STEP] = 10.0 ** (-budget.decimals)
        line[P_BLENDS] = 1.0 if budget.blends else 0.0
        line[P_END_BLOCK] = budget.end_block_mm(feed)
        row_decimals[row] = budget.decimals
    inverse = inverse.ravel()
    params[chosen] = rows[inverse]
    decimals[chosen] = row_decimals[inverse]
    fallback[chosen[~row_ok[inverse]]] = True
    return params, decimals, fallback
