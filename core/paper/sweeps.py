"""The paper's figures as sweeps over one stream: eps against feed and bubble (Figs. 7-9)
and eps4 against the subdivision level (Fig. 10)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from subtraj.core.errors import UsageError
from subtraj.core.job import Job
from subtraj.core.paper.machine import simulate
from subtraj.core.paper.metrics import reference_curve, rms, run_metrics
from subtraj.core.pipeline import curve_of
from subtraj.core.stream import Stream
from subtraj.core.toolpath import FloatArray, IntArray

__all__ = ["FeedSweep", "feed_sweep", "LevelSweep", "level_sweep"]


def _rewalk(stream: Stream, job: Job, feed_mm_min: float) -> Stream:
    """The stream's points walked again with ``job`` at ``feed_mm_min``."""
    return curve_of(stream.data_mm, stream.closed, job, feed_mm_min=feed_mm_min,
                    fit_mm=job.curve.tolerance_mm, lines=stream.lines, run=stream.run)


@dataclass(frozen=True)
class FeedSweep:
    """eps1 / eps2 / eps3 / eps5 RMS against feed for several bubbles (the paper's Figs. 7-9).

    feeds_mm_min : (F,); bubbles : (B,) fractions; each array (B, F): ``*_pct`` in % of the
    step, ``*_mm`` in mm.
    """

    feeds_mm_min: FloatArray
    bubbles: FloatArray
    eps1_pct: FloatArray
    eps2_pct: FloatArray
    eps3_pct: FloatArray
    eps5_pct: FloatArray
    eps1_mm: FloatArray
    eps5_mm: FloatArray


def feed_sweep(
    stream: Stream,
    job: Job,
    feeds_mm_min: Sequence[float],
    bubbles: Sequence[float],
    *,
    seed: int = 0,
) -> FeedSweep:
    """Simulate the stream's curve at each feed and bubble (same seed everywhere), RMS."""
    shape = (len(bubbles), len(feeds_mm_min))
    out = {name: np.zeros(shape) for name in ("e1p", "e2p", "e3p", "e5p", "e1m", "e5m")}
    for j, feed in enumerate(feeds_mm_min):
        walked = _rewalk(stream, job, float(feed))
        profile = walked.profile
        chord = profile.chord_mm if profile is not None else walked.chord_mm
        for i, bubble in enumerate(bubbles):
            sim = simulate(walked.curve, chord, bubble=float(bubble), seed=seed,
                           interp=job.curve.interp)
            t, a, l_step = sim.targets_mm, sim.actual_mm, sim.chord_mm
            commanded = np.linalg.norm(t[1:] - a[:-1], axis=1)[:-1]
            travelled = np.linalg.norm(np.diff(a, axis=0), axis=1)[:-1]
            miss = np.linalg.norm(a[1:] - t[1:], axis=1)[:-1]
            l_full = l_step[:-1]
            out["e1p"][i, j] = 100.0 * rms((travelled - commanded) / l_full)
            out["e2p"][i, j] = 100.0 * rms((travelled - l_full) / l_full)
            out["e3p"][i, j] = 100.0 * rms((commanded - l_full) / l_full)
            out["e5p"][i, j] = 100.0 * rms(miss / l_full)
            out["e1m"][i, j] = rms(travelled - commanded)
            out["e5m"][i, j] = rms(miss)
    return FeedSweep(
        feeds_mm_min=np.asarray(feeds_mm_min, dtype=np.float64),
        bubbles=np.asarray(bubbles, dtype=np.float64),
        eps1_pct=out["e1p"],
        eps2_pct=out["e2p"],
        eps3_pct=out["e3p"],
        eps5_pct=out["e5p"],
        eps1_mm=out["e1m"],
        eps5_mm=out["e5m"],
    )


@dataclass(frozen=True)
class LevelSweep:
    """eps4 and the chord error against the subdivision level (the paper's Fig. 10).

    levels : (K,); eps4_rms_mm, eps4_pct, chord_error_max_mm : (K,); reference_level : the
    one reference curve all levels are measured against.
    """

    levels: IntArray
    eps4_rms_mm: FloatArray
    eps4_pct: FloatArray
    chord_error_max_mm: FloatArray
    reference_level: int


def level_sweep(stream: Stream, job: Job, levels: Sequence[int]) -> LevelSweep:
    """The stream's curve at each forced level (the programmed feed, no feed limit: Fig. 10
    holds everything else fixed), all measured against one reference curve."""
    fixed = Job(source=job.source, period_s=job.period_s, curve=job.curve, feed_mm_min=None,
                output=job.output, simulation=job.simulation)
    feed = float(stream.feed_mm_min.max()) if stream.steps else 1.0
    if job.feed.chord_error_mm is not None and stream.profile is not None:
        feed = stream.profile.programmed_mm_min
    streams = [_rewalk(stream, fixed.with_curve(level=int(k), adaptive=False), feed)
               for k in levels]
    if not streams:
        raise UsageError("no level to sweep")
    finest = max(streams, key=lambda st: len(st.curve.vertices_mm))
    reference = reference_curve(stream.data_mm, stream.closed, finest.curve.level,
                                scheme=job.curve.scheme)
    eps4 = np.zeros(len(streams))
    pct = np.zeros(len(streams))
    chord = np.zeros(len(streams))
    for index, walked in enumerate(streams):
        m = run_metrics(walked, fixed, reference=reference)
        eps4[index] = rms(m.errors.eps4)
        pct[index] = 100.0 * rms(m.errors.eps4 / m.errors.l_step_mm)
        chord[index] = float(m.errors.chord_error_mm.max())
    return LevelSweep(
        levels=np.asarray([st.curve.level for st in streams], dtype=np.int64),
        eps4_rms_mm=eps4,
        eps4_pct=pct,
        chord_error_max_mm=chord,
        reference_level=reference.level,
    )
