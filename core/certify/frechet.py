"""A certified bound on the distance between two polylines that follow each other.

The output of a run (a polyline of servo points) must stay within a band around the
programmed path (a reference polyline), and the reference within the band around the output.
:func:`band_bound` bounds both directions at once, in O(M + N):

* every output vertex p_j is matched to its nearest point on the reference (searched near a
  hint segment), every reference vertex q_i to its nearest point on the output;
* sorted along the output, the matched pairs must also run forwards along the reference.
  Between two consecutive pairs ``(a, b)``, ``(a', b')`` both polylines are then straight
  (every vertex is in a pair), and ``|x(t) - y(t)|`` of the two linear parametrisations is
  convex in t, so it stays below ``max(|a - b|, |a' - b'|)``.  The largest pair distance is
  therefore a bound on the Fréchet distance, hence on the Hausdorff distance both ways.
* Where the pairs run backwards the matching proves nothing: those reference intervals get an
  infinite bound (the caller refines them).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from subtraj.core.certify.pairs_kernel import BACKTRACK, pair_bound
from subtraj.core.geometry import nearest_on_polyline
from subtraj.core.jit import compiled, use_compiled
from subtraj.core.toolpath import FloatArray, IntArray

__all__ = ["BandCheck", "band_bound"]


@dataclass(frozen=True)
class BandCheck:
    """distance_mm : bound on the two-sided distance (inf where the matching failed).
    interval_mm : (N - 1,) the bound attributed to each reference interval."""

    distance_mm: float
    interval_mm: FloatArray


def band_bound(
    output: FloatArray,
    reference: FloatArray,
    output_hint: IntArray,
    reference_hint: IntArray,
    *,
    window: int = 2,
) -> BandCheck:
    """Bound the two-sided distance between ``output`` and ``reference``.

    output : (M, D), reference : (N, D) float64 polylines with the same end points
    (M, N >= 2).  output_hint : (M,) reference segment near each output vertex;
    reference_hint : (N,) output segment near each reference vertex.  The nearest point is
    searched within ``window`` segments of the hint; a poor hint only makes the bound larger.
    The pairing is compiled where the kernels are at hand (:func:`pair_bound`, the same
    numbers).
    """
    m, n = len(output), len(reference)
    hint_out = np.minimum(np.maximum(np.asarray(output_hint, dtype=np.int64), 0), n - 2)
    hint_ref = np.minimum(np.maximum(np.asarray(reference_hint, dtype=np.int64), 0), m - 2)
    d_out, u_out = nearest_on_polyline(output, reference, hint_out, window)
    d_ref, v_ref = nearest_on_polyline(reference, output, hint_ref, window)
    # the end points are matched to each other
    d_out[0] = d_ref[0] = float(np.linalg.norm(output[0] - reference[0]))
    d_out[-1] = d_ref[-1] = float(np.linalg.norm(output[-1] - reference[-1]))
    u_out[0], u_out[-1] = 0.0, float(n - 1)
    v_ref[0], v_ref[-1] = 0.0, float(m - 1)
    kernel = compiled(pair_bound, check=False) if use_compiled(m + n) else None
    if kernel is not None:
        per_interval = np.empty(n - 1)
        distance = kernel(d_out, u_out, d_ref, v_ref, per_interval)
        return BandCheck(distance_mm=float(distance), interval_mm=per_interval)
    along_out = np.concatenate([np.arange(m, dtype=np.float64), v_ref])
    along_ref = np.concatenate([u_out, np.arange(n, dtype=np.float64)])
    dist = np.concatenate([d_out, d_ref])
    order = np.lexsort((along_ref, along_out))
    along_ref = along_ref[order]
    dist = dist[order]
    interval = np.clip(np.floor(along_ref).astype(np.int64), 0, n - 2)
    per_interval = np.zeros(n - 1)
    np.maximum.at(per_interval, interval, dist)
    backwards = np.flatnonzero(np.diff(along_ref) < -BACKTRACK)
    if len(backwards):
        lo = np.minimum(interval[backwards], interval[backwards + 1])
        hi = np.maximum(interval[backwards], interval[backwards + 1])
        for a, b in zip(lo.tolist(), hi.tolist(), strict=True):
            per_interval[a : b + 1] = np.inf
        return BandCheck(distance_mm=float("inf"), interval_mm=per_interval)
    return BandCheck(distance_mm=float(dist.max()), interval_mm=per_interval)
