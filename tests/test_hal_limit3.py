"""Real-client test: LinuxCNC's own real-time limiter, ``limit3``, as the judge of a servo
table.

``halstreamer`` plays the table through ``streamer`` into one ``limit3`` per axis (maxv
100 mm/s, maxa 1000 mm/s^2, a 1 ms thread) and ``sampler`` records what goes in and what
comes out (``hal_client``).  limit3 passes a row unchanged exactly when the row's finite
differences are within its limits, so:

* the fixed-chord table of ``subtraj convert --to csv`` (full feed from the first step,
  v^2 / rho unlimited on the gear's teeth) is moved by hundreds of micrometres;
* the tables of :func:`subtraj.core.motion.servo_stream` (``benchmarks/servo_table.py``)
  are not moved at all (at most 0.1 um), and the streamer never runs dry.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from subtraj.cli.main import cli
from subtraj.core.motion import axis_limits, limit_ratios

import hal_client

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))

from servo_table import read_table, servo_table  # noqa: E402

pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(hal_client.unavailable() is not None,
                                 reason=str(hal_client.unavailable()))]

PERIOD = 1e-3
VELOCITY = 100.0
ACCEL = 1000.0
LIMITS = axis_limits(VELOCITY, ACCEL, axes=3)


def play(rows: np.ndarray) -> hal_client.Playback:
    try:
        return hal_client.play(rows, period_s=PERIOD, max_velocity_mm_s=VELOCITY,
                               max_accel_mm_s2=ACCEL)
    except hal_client.HalUnavailable as why:
        pytest.skip(str(why))


def test_the_fixed_chord_table_is_moved_by_limit3() -> None:
    result = CliRunner().invoke(cli, ["convert", str(ROOT / "samples" / "gears.csv"),
                                      "--feed", "6000mm/min", "--chord-error", "1um",
                                      "--max-accel", "500mm/s^2", "--to", "csv"])
    assert result.exit_code == 0, result.output
    _, rows = read_table(result.stdout)
    ratios = limit_ratios(rows, PERIOD, LIMITS)
    assert ratios.accel.max() > 10.0  # the jump from rest: 32,560 mm/s^2
    playback = play(rows)
    assert playback.complete
    assert playback.moved_mm > 0.1  # 767 um when measured


@pytest.mark.parametrize(("sample", "corner_angle"), [("gears", 180.0), ("flower", 180.0),
                                                      ("spiral", 180.0), ("square", 45.0)])
def test_servo_tables_pass_limit3_unchanged(sample: str, corner_angle: float,
                                            tmp_path: Path) -> None:
    source = ROOT / "samples" / f"{sample}.csv"
    if sample == "square":
        source = tmp_path / "square.csv"
        source.write_text("x,y\n0,0\n10,0\n10,10\n0,10\n0,0\n")
    stream, text = servo_table(source, feed_mm_min=6000.0, period_s=PERIOD,
                               max_velocity_mm_s=VELOCITY, max_accel_mm_s2=ACCEL,
                               corner_angle_deg=corner_angle)
    _, rows = read_table(text)
    assert len(rows) == stream.steps + 1
    assert limit_ratios(rows, PERIOD, LIMITS).within  # as the written rows count it
    playback = play(rows)
    assert playback.complete  # every row once, in order; no underrun
    assert np.abs(playback.commanded - rows).max() < 1e-6  # halsampler prints 6 decimals
    assert playback.moved_mm <= 1e-4
