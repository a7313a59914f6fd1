"""Real-machine test: LinuxCNC 2.9's own trajectory planner runs short programs and their
conversions, headless (``benchmarks/machine/lcnc_runner.py``, one session for all).

Programs: a circle of 300 G1 chords and a square (written here) and the first 700 contour
lines of ``samples/fusion_flower.nc``.  Each original runs under ``G64 P0.01`` (mm; inserted
after its units line) and its conversion ``subtraj convert PROG --tolerance 0.01mm`` runs as
subtraj wrote it.  Asserted, each in its own test so that the failing part is named:

* ``test_cycle_time``: the conversion's cycle time is no more than the original's under
  the same band (+ CYCLE_BUDGET, 0.25 %: see there), and its output sets the planner's path
  tolerance (``G64 P.. Q0``) for its runs;
* ``test_path_within_band``: every cutting sample of both runs is within band + 1 µm of the
  original's programmed path;
* ``test_queue_never_starves``: the planner queue never ran empty mid-program.

The runs are reproducible as long as task keeps more than the stopping distance queued
(docs/machine.md); the blocks subtraj writes at one feed are as long as the band allows,
far from that limit.

Skips (with the reason) where LinuxCNC, /usr/bin/python3 with its ``linuxcnc`` module, or
numpy are missing, or another LinuxCNC session holds /tmp/linuxcnc.lock.  About 40 s.
"""

from __future__ import annotations

import math
import re
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks" / "machine"))

import lcnc_analysis  # noqa: E402
import lcnc_client  # noqa: E402
from lcnc_client import number  # noqa: E402

pytestmark = pytest.mark.slow

BAND_MM = 0.01
#: the band, plus 1 µm for the planner: under ``G64 P`` (Q = P) its naive-CAM merging and
#: its blends each keep within P, but not always together (the flower: 10.34 µm; 4.1 µm with
#: ``G64 P0.01 Q0``)
DEV_LIMIT_MM = BAND_MM + 0.001
#: Cycle-time budget: 0.25 % of the original's cycle time.  Recordings are deterministic (the
#: planner advances one period per call), so this is not noise: it is the room for a
#: different polyline within the same band (the planner blends or passes each join of the
#: output by its own kink test, while it blends the original's corners within P).  Measured:
#: circle -0.41 %, square +0.04 %, flower -0.32 %.
CYCLE_BUDGET = 0.0025
#: the path mode subtraj's output sets for its runs: ``G64 P.. Q0``
TARGET_HEADER = re.compile(r"^\s*G64\s*P[0-9.]+\s*Q0*(\.0*)?\s*(\(.*\))?$",
                           re.IGNORECASE | re.MULTILINE)
FLOWER_LINES = 700


def circle_program(radius: float = 8.0, chords: int = 300, feed: float = 1200.0) -> str:
    body = [f"G1 X{radius * math.cos(2 * math.pi * k / chords):.4f} "
            f"Y{radius * math.sin(2 * math.pi * k / chords):.4f}" for k in range(1, chords + 1)]
    return "\n".join([
        f"(subtraj machine test: circle R{radius:g}, {chords} G1 chords, F{feed:g})",
        "G21 G90 G17 G94", "G0 Z1", f"G0 X{radius:g} Y0", "G1 Z-0.5 F300", f"F{feed:g}",
        *body, "G0 Z1", "M2"]) + "\n"


def square_program(side: float = 10.0, feed: float = 1200.0) -> str:
    return "\n".join([
        f"(subtraj machine test: square {side:g} mm, F{feed:g})",
        "G21 G90 G17 G94", "G0 Z1", "G0 X0 Y0", "G1 Z-0.5 F300", f"G1 X{side:g} F{feed:g}",
        f"G1 Y{side:g}", "G1 X0", "G1 Y0", "G0 Z1", "M2"]) + "\n"


def flower_program(contour_lines: int = FLOWER_LINES) -> str:
    """samples/fusion_flower.nc up to its lead-in arc and ``contour_lines`` G1 lines after
    it, then a retract and the program end."""
    lines = (ROOT / "samples" / "fusion_flower.nc").read_text().splitlines()
    lead_in = next(i for i, text in enumerate(lines) if text.startswith("G2 "))
    return "\n".join([*lines[:lead_in + 1 + contour_lines], "G0 Z15.", "M9", "M5", "M30",
                      "%"]) + "\n"


@dataclass
class Case:
    name: str
    original: Path  # as written (the reference path)
    banded: Path  # the original under G64 P<band>
    output: Path  # subtraj's conversion of the original
    banded_run: dict[str, object]
    output_run: dict[str, object]
    banded_dev: dict[str, object]
    output_dev: dict[str, object]
    target_format: bool  # the output carries the G64 P.. Q0 header


@pytest.fixture(scope="module")
def cases(tmp_path_factory: pytest.TempPathFactory) -> list[Case]:
    reason = lcnc_client.unavailable()
    if reason is not None:
        pytest.skip(reason)
    work = tmp_path_factory.mktemp("machine")
    sources = {"circle": circle_program(), "square": square_program(),
               "flower": flower_program()}
    files = []
    for name, text in sources.items():
        original = work / f"{name}.ngc"
        original.write_text(text)
        banded = work / f"{name}.p01.ngc"
        inch = lcnc_client.program_units_inch(text)
        banded.write_text(lcnc_client.with_path_mode(
            text, f"G64 P{lcnc_client.band_word(BAND_MM, inch)}"))
        output = work / f"{name}.subtraj.ngc"
        done = lcnc_client.convert(original, output, BAND_MM)
        assert done.returncode == 0, f"subtraj convert {name}: {done.stderr}"
        files.append((name, original, banded, output))
    programs = [p for _, _, banded, output in files for p in (banded, output)]
    try:
        runs = lcnc_client.run_programs(programs, work / "runs", timeout_s=60.0)
    except lcnc_client.MachineBusy as busy:
        pytest.skip(str(busy))
    out = []
    for index, (name, original, banded, output) in enumerate(files):
        banded_run, output_run = runs[2 * index], runs[2 * index + 1]
        for run in (banded_run, output_run):
            assert run["status"] == "ok", f"{run['name']}: {run['status']} {run.get('errors')}"
            assert run["sample_gaps"] == 0 and run["sampler_overruns"] == 0, run
        path = lcnc_analysis.program_path(original)
        assert not path.unmodelled, f"{name}: path not modelled at lines {path.unmodelled}"
        devs = [lcnc_analysis.deviation(
            lcnc_analysis.Recording.load(work / "runs" / str(run["recording"])), path)
            for run in (banded_run, output_run)]
        out.append(Case(name, original, banded, output, banded_run, output_run, *devs,
                        target_format=TARGET_HEADER.search(output.read_text()) is not None))
    return out


def table(cases: list[Case]) -> str:
    rows = ["program | orig P0.01 cycle s | subtraj cycle s | change | dev orig / subtraj µm "
            "| q_min orig / subtraj | empty polls | below95 orig / subtraj"]
    for c in cases:
        b, o = c.banded_run, c.output_run
        change = number(o, "cycle_time_s") / number(b, "cycle_time_s") - 1.0
        rows.append(
            f"{c.name} | {number(b, 'cycle_time_s'):.3f} | {number(o, 'cycle_time_s'):.3f} | "
            f"{change:+.2%} | {number(c.banded_dev, 'dev_max_mm') * 1e3:.2f} / "
            f"{number(c.output_dev, 'dev_max_mm') * 1e3:.2f} | {b['queue_min']} / {o['queue_min']}"
            f" | {b['queue_empty_polls']} / {o['queue_empty_polls']} | "
            f"{number(b, 'below95_share'):.1%} / {number(o, 'below95_share'):.1%}")
    return "\n".join(rows)


def test_cycle_time(cases: list[Case]) -> None:
    """(a) subtraj's output is no slower than the original under the same band (+0.25 %)."""
    assert all(c.target_format for c in cases), "the output sets no G64 P.. Q0 path mode"
    slower = [c for c in cases if not number(c.output_run, "cycle_time_s")
              <= number(c.banded_run, "cycle_time_s") * (1.0 + CYCLE_BUDGET)]
    assert not slower, (f"CYCLE TIME: subtraj's output is more than {CYCLE_BUDGET:.2%} slower "
                        f"than the original under G64 P{BAND_MM:g}: "
                        f"{[c.name for c in slower]}\n" + table(cases))


def test_path_within_band(cases: list[Case]) -> None:
    """(b) both runs stay within band + 1 µm of the original's programmed path."""
    wide = [(c.name, which) for c in cases
            for which, dev in (("original", c.banded_dev), ("subtraj", c.output_dev))
            if not number(dev, "dev_max_mm") <= DEV_LIMIT_MM]
    assert not wide, (f"PATH: outside {DEV_LIMIT_MM * 1e3:g} µm of the programmed path: "
                      f"{wide}\n" + table(cases))


def test_queue_never_starves(cases: list[Case]) -> None:
    """(c) the planner queue never ran empty mid-program (the host kept milltask fed)."""
    starved = [run["name"] for c in cases for run in (c.banded_run, c.output_run)
               if run["queue_empty_polls"]]
    assert not starved, ("QUEUE: the planner starved in " + ", ".join(map(str, starved))
                         + "\n" + table(cases))
