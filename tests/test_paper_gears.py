"""Section 5.3 of the paper on the gears sample at Ts = 5 ms, as properties.

The paper's curve is the uniform Catmull-Clark (cubic B-spline) one, so these use
``scheme='uniform'``; the 2-D run's error bubble is a disc.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from subtraj.core.paper.metrics import run_metrics
from subtraj.core.paper.sweeps import feed_sweep, level_sweep
from subtraj.core.toolpath import Run
from subtraj.gcode.points import read_point_run

from curves import stream_and_job

GEARS = Path(__file__).resolve().parent.parent / "samples" / "gears.csv"
PERIOD_S = 0.005
FEEDS = (60.0, 150.0, 300.0, 600.0)  # 1 to 10 mm/s
BUBBLES = (0.05, 0.10, 0.20)


@pytest.fixture(scope="module")
def gears() -> Run:
    return read_point_run(GEARS.read_text().splitlines(), name=str(GEARS))


@pytest.fixture(scope="module")
def sweep(gears: Run):  # type: ignore[no-untyped-def]
    stream, job = stream_and_job(gears, period_s=PERIOD_S, feed_mm_min=FEEDS[0], scheme="uniform")
    return feed_sweep(stream, job, FEEDS, BUBBLES, seed=11)


def test_eps1_is_half_the_bubble_at_every_feed(sweep) -> None:  # type: ignore[no-untyped-def]
    ten = list(sweep.bubbles).index(0.10)
    eps1 = sweep.eps1_pct[ten]
    # about 5 % (the RMS of the error along the step of a uniform disc is half its radius);
    # the tolerance covers the sampling noise of a few hundred steps at 10 mm/s
    assert np.all(np.abs(eps1 - 5.0) < 0.5), eps1
    assert eps1.max() - eps1.min() < 0.6  # nearly independent of feed
    for i, b in enumerate(sweep.bubbles):
        assert np.all(np.abs(sweep.eps1_pct[i] / (50.0 * b) - 1.0) < 0.12)


def test_eps3_is_negligible_and_eps1_equals_eps2(sweep) -> None:  # type: ignore[no-untyped-def]
    assert sweep.eps3_pct.max() < 1e-6
    assert np.allclose(sweep.eps1_pct, sweep.eps2_pct, rtol=0.02)


def test_eps5_grows_with_bubble_and_feed(sweep) -> None:  # type: ignore[no-untyped-def]
    assert np.all(np.diff(sweep.eps5_mm, axis=1) > 0)  # with feed, each bubble
    assert np.all(np.diff(sweep.eps5_mm, axis=0) > 0)  # with bubble, each feed
    # in mm it scales with the step: the share of the step stays near b / sqrt(2)
    expected = 100.0 * np.asarray(BUBBLES)[:, None] / np.sqrt(2.0)
    assert np.all(np.abs(sweep.eps5_pct / expected - 1.0) < 0.1)


def test_eps4_falls_as_the_level_rises(gears: Run) -> None:
    stream, job = stream_and_job(gears, period_s=PERIOD_S, feed_mm_min=60.0, scheme="uniform")
    first = stream.curve.choice.paper_level
    result = level_sweep(stream, job, list(range(first, first + 5)))
    assert np.all(np.diff(result.eps4_rms_mm) < 0), result.eps4_rms_mm
    assert np.all(np.diff(result.chord_error_max_mm) <= 0)
    # it levels off at the curve's own arc - chord (no discretisation left)
    assert result.eps4_rms_mm[-1] > 0.5 * result.eps4_rms_mm[-2]


def test_arc_minus_chord_spikes_at_the_tooth_corners(gears: Run) -> None:
    """Fig. 11: each of the six teeth has sharp corners where arc - chord spikes; this
    outline has four per tooth period (two at the tip, two at the root): 24 spikes."""
    e = run_metrics(*stream_and_job(gears, period_s=PERIOD_S, feed_mm_min=60.0,
                                    scheme="uniform", level=5)).errors.eps4
    for share in (0.2, 0.3, 0.4):
        high = np.flatnonzero(e > share * e.max())
        spikes = 1 + np.count_nonzero(np.diff(high) > len(e) // 100)
        assert spikes == 24
    assert np.median(e) < 0.05 * e.max()  # spikes, on a floor near zero
