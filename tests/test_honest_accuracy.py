"""Honest accuracy: output rounding counts against the tolerance, digits that cannot meet it
and tolerances finer than float64 are refused, a forced level is kept (through the
installed command)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

SAMPLES = Path(__file__).resolve().parent.parent / "samples"
SUBTRAJ = Path(sys.executable).with_name("subtraj")


def convert(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(SUBTRAJ), "convert", *args], capture_output=True, text=True,
                          timeout=300)


def within_um(stderr: str) -> float:
    found = re.search(r"within ([0-9.e+-]+) um", stderr)
    assert found is not None, stderr
    return float(found.group(1))


@pytest.mark.parametrize("suffix", [".ngc", ".csv"])
def test_decimals_that_cannot_meet_the_tolerance_are_refused(suffix: str,
                                                              tmp_path: Path) -> None:
    out = tmp_path / ("o" + suffix)
    done = convert(str(SAMPLES / "gears.csv"), "--feed", "600mm/min", "--decimals", "0",
                   "-o", str(out))
    assert done.returncode == 2
    assert "0 output decimals move a point by up to 707.1 um" in done.stderr
    assert "give --decimals 5 or more" in done.stderr and not out.exists()


def test_rounding_counts_against_the_tolerance(tmp_path: Path) -> None:
    """Four decimals round by up to 0.071 um: the curve gets the rest of the 0.25 um, and
    the points written are within the tolerance of the curve."""
    out = tmp_path / "o.csv"
    done = convert(str(SAMPLES / "gears.csv"), "--feed", "600mm/min", "--decimals", "4",
                   "-o", str(out))
    assert done.returncode == 0, done.stderr
    assert within_um(done.stderr) <= 0.25
    rows = np.loadtxt(out, delimiter=",", skiprows=1, usecols=(1, 2))
    assert np.all(np.round(rows, 4) == rows)  # four decimals, as asked


def test_automatic_decimals_stay_within_the_tolerance(tmp_path: Path) -> None:
    done = convert(str(SAMPLES / "gears.csv"), "--feed", "600mm/min", "--tolerance", "0.01um",
                   "-o", str(tmp_path / "o.csv"))
    assert done.returncode == 0, done.stderr
    assert within_um(done.stderr) <= 0.01


@pytest.mark.parametrize("source", ["gears.csv", "fusion_flower.nc"])
def test_a_tolerance_finer_than_float64_is_refused(source: str, tmp_path: Path) -> None:
    done = convert(str(SAMPLES / source), "--feed", "600mm/min", "--tolerance", "1e-30mm",
                   "-o", str(tmp_path / "o.ngc"))
    assert done.returncode == 2
    assert "below what float64 arithmetic resolves" in done.stderr
    assert "Traceback" not in done.stderr


def test_a_forced_level_is_kept_or_refused(tmp_path: Path) -> None:
    done = convert(str(SAMPLES / "spiral.csv"), "--feed", "600mm/min", "--level", "9",
                   "-o", str(tmp_path / "o.csv"))
    assert done.returncode == 0, done.stderr
    assert ", level 9," in done.stderr  # never quietly lowered


def test_a_level_beyond_the_size_limit_is_refused_up_front(tmp_path: Path) -> None:
    done = convert(str(SAMPLES / "fusion_flower.nc"), "--level", "16",
                   "-o", str(tmp_path / "o.ngc"))
    assert done.returncode == 2
    assert "--level 16 needs 162,529,281 polyline vertices" in done.stderr
    assert "choose --level 14 or less" in done.stderr
