"""Real-client test: LinuxCNC's own real-time limiter, ``limit3``, as the judge of a servo
table.

``halstreamer`` plays the table through ``streamer`` into one ``limit3`` per axis (maxv
100 mm/s, maxa 1000 mm/s^2, a 1 ms thread) and ``sampler`` records what goes in and what
comes out (``hal_client``).  limit3 passes a row unchanged exactly when the row's finite
differences are within its limits, so:

* a fixed-chord table (the paper's stream: full feed from the first step, v^2 / rho
  unlimited on the gear's teeth; the pipeline without the machine's limits) is moved by
  hundreds of micrometres;
* the tables of ``subtraj convert --to csv`` (the linuxcnc profile: 100 mm/s, 1000 mm/s^2)
  are not moved at all (at most 0.1 um), and the streamer never runs dry.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from subtraj.cli.main import cli
from subtraj.core.job import make_job
from subtraj.core.motion import axis_limits, limit_ratios
from subtraj.core.pipeline import convert
from subtraj.gcode.csv_writer import CsvWriter
from subtraj.gcode.points import read_point_run

import hal_client

ROOT = Path(__file__).resolve().parent.parent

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


def read_table(text: str) -> np.ndarray:
    """(N, 3) the positions of a CSV servo table, as a consumer reads them."""
    return np.loadtxt(io.StringIO(text), delimiter=",", skiprows=1, usecols=(1, 2, 3),
                      ndmin=2)


def test_a_fixed_chord_table_is_moved_by_limit3() -> None:
    path = ROOT / "samples" / "gears.csv"
    run = read_point_run(path.read_text().splitlines(), name=str(path))
    job = make_job("points", feed_mm_min=6000.0, chord_error_mm=0.001,
                   blocks=False)  # no machine limits: the paper's walk, Eq. (1) only
    out = io.StringIO()
    writer = CsvWriter(out, period_s=PERIOD)
    convert([run], job, writer)
    rows = read_table(out.getvalue())
    ratios = limit_ratios(rows, PERIOD, LIMITS)
    assert ratios.accel.max() > 10.0  # the jump from rest: 32,560 mm/s^2
    playback = play(rows)
    assert playback.complete
    assert playback.moved_mm > 0.1  # 767 um when measured


@pytest.mark.parametrize(("sample", "options"), [
    ("gears", ["--chord-error", "1um"]), ("flower", ["--chord-error", "1um"]),
    ("spiral", []), ("square", ["--corner-angle", "45"]),
])
def test_servo_tables_pass_limit3_unchanged(sample: str, options: list[str],
                                            tmp_path: Path) -> None:
    source = ROOT / "samples" / f"{sample}.csv"
    if sample == "square":
        source = tmp_path / "square.csv"
        source.write_text("x,y\n0,0\n10,0\n10,10\n0,10\n0,0\n")
    result = CliRunner().invoke(cli, ["convert", str(source), "--feed", "6000mm/min",
                                      "--to", "csv", *options])
    assert result.exit_code == 0, result.output
    rows = read_table(result.stdout)
    ratios = limit_ratios(rows, PERIOD, LIMITS)
    assert ratios.within  # as the written rows count it, from rest to rest
    assert ratios.accel.max() > 0.9  # and it uses the acceleration it has
    playback = play(rows)
    assert playback.complete  # every row once, in order; no underrun
    assert np.abs(playback.commanded - rows).max() < 1e-6  # halsampler prints 6 decimals
    assert playback.moved_mm <= 1e-4


def test_a_hal_stream_plays_as_it_is_written(tmp_path: Path) -> None:
    """``--to hal``: comment lines, then rows of numbers separated by spaces (halstreamer's
    input); the rows are the CSV table's, and limit3 moves none of them."""
    source = ROOT / "samples" / "flower.csv"
    stream = CliRunner().invoke(cli, ["convert", str(source), "--feed", "6000mm/min",
                                      "--to", "hal"])
    table = CliRunner().invoke(cli, ["convert", str(source), "--feed", "6000mm/min",
                                     "--to", "csv"])
    assert stream.exit_code == 0 and table.exit_code == 0, stream.output
    lines = stream.stdout.splitlines()
    header = [line for line in lines if line.startswith("#")]
    assert lines[: len(header)] == header and "cfg=ff" in header[-1]
    rows = np.loadtxt(io.StringIO(stream.stdout), comments="#", ndmin=2)
    assert np.array_equal(rows, read_table(table.stdout)[:, :2])
    playback = play(np.column_stack([rows, np.zeros(len(rows))]))
    assert playback.complete and playback.moved_mm <= 1e-4
