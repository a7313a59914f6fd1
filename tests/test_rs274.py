"""Real-client tests: LinuxCNC's own interpreter (``rs274``) reads every G-code sample and its
conversion, and the two canonical command streams must agree.

For each sample, at ``--tolerance 0.01mm --period 1ms`` and at the defaults:

* the output reads with no error;
* the sequence of non-motion canonical commands (spindle, tool, coolant, dwell, offsets,
  planes, units, program end, ...) and the rapid end points are identical, and so is the path
  control mode in force at each rapid (subtraj sets its own mode for its runs and puts the
  program's back before the program moves on its own);
* the two feed paths (STRAIGHT_FEED / ARC_FEED, lines and arcs sampled densely) are within
  the tolerance of each other both ways, allowing for rs274's 4-decimal print.

rs274 runs through ``rs274_client`` (a private HOME for each call: it keeps its tool table in
``$HOME/.tool.mmap``).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from rs274_client import CANON, PLANES, RS274, arc_points, line_points, unavailable
from rs274_client import run as run_rs274
from scipy.spatial import cKDTree

from subtraj.cli.main import cli

ROOT = Path(__file__).resolve().parent.parent
SAMPLES = ROOT / "samples"
_GCODE_SUFFIXES = (".nc", ".ngc", ".tap", ".gcode")
#: The shipped samples, and every program in the folders that SUBTRAJ_EXTRA_GCODE names
#: (os.pathsep-separated): check your own CAM output with
#: ``SUBTRAJ_EXTRA_GCODE=~/jobs pytest tests/test_rs274.py``.
GCODE_SAMPLES = sorted(
    p
    for folder in [SAMPLES, *(Path(d) for d in os.environ.get("SUBTRAJ_EXTRA_GCODE", "").split(
        os.pathsep) if d)]
    for p in folder.iterdir()
    if p.suffix.lower() in _GCODE_SUFFIXES
)
needs_rs274 = pytest.mark.skipif(RS274 is None, reason=str(unavailable()))

#: Commands whose sequence is not compared: motion (compared as paths), comments (the header,
#: and rs274's notes on G90/G91), feed rate words (the converted program repeats F per run),
#: and the path control mode (a state: compared where the program's own commands run).
_MOTION = {"STRAIGHT_FEED", "ARC_FEED", "STRAIGHT_TRAVERSE"}
_IGNORED = {"COMMENT", "SET_FEED_RATE"}
_MODES = {"SET_MOTION_CONTROL_MODE", "SET_NAIVECAM_TOLERANCE"}


@dataclass
class Canon:
    """What rs274 printed, in mm: commands, rapid end points and densely sampled feed paths."""

    commands: list[str] = field(default_factory=list)
    rapids: list[tuple[object, ...]] = field(default_factory=list)  # with the mode in force
    feeds: list[np.ndarray] = field(default_factory=list)  # one (K, 3) polyline per move
    inch: bool = False


def parse_canon(text: str, step_mm: float) -> Canon:
    canon = Canon()
    position = np.zeros(3)
    scale = 1.0
    axes = PLANES["CANON_PLANE_XY"]
    # rs274ngc starts in G64 without a tolerance: what a plain G64 line sets
    mode = {"SET_MOTION_CONTROL_MODE": "CANON_CONTINUOUS, 0.000000",
            "SET_NAIVECAM_TOLERANCE": "0.0000"}
    for raw in text.splitlines():
        match = CANON.match(raw)
        if match is None:
            continue
        _, name, args_text = match.groups()
        if name in _MODES:
            mode[name] = args_text
            continue
        in_force = tuple(sorted(mode.items()))
        if name == "USE_LENGTH_UNITS":
            scale = 25.4 if "INCHES" in args_text else 1.0
            canon.inch = canon.inch or scale != 1.0
        if name == "SELECT_PLANE":
            axes = PLANES[args_text.strip()]
        if name == "NURBS_FEED":  # rs274 prints no end point: the next move starts anew
            position = np.full(3, np.nan)
        if name in _MOTION:
            args = [float(a) for a in args_text.replace(",", " ").split()]
            if name == "ARC_FEED":
                pts = arc_points(position / scale, args, axes, step_mm / scale) * scale
            else:
                end = np.array(args[:3]) * scale
                if name == "STRAIGHT_TRAVERSE":
                    canon.rapids.append((*args[:3], in_force))
                    position = end
                    continue
                pts = line_points(position, end, step_mm)
            canon.feeds.append(pts)
            position = pts[-1].copy()
        elif name not in _IGNORED:
            canon.commands.append(f"{name}({args_text})")
    return canon


def _one_way(a: np.ndarray, b: np.ndarray) -> float:
    """Largest distance from a point of ``a`` to the nearest point of ``b`` (both sampled)."""
    distance, _ = cKDTree(b).query(a, k=1)
    return float(distance.max())


def _convert(sample: Path, out: Path, *args: str) -> None:
    result = CliRunner().invoke(cli, ["convert", str(sample), "-o", str(out), *args])
    assert result.exit_code == 0, f"{result.output}\n{result.exception!r}"


@needs_rs274
@pytest.mark.parametrize("sample", GCODE_SAMPLES, ids=[p.name for p in GCODE_SAMPLES])
@pytest.mark.parametrize("tolerance_mm", [0.01, None], ids=["10um", "default"])
def test_rs274_agrees(sample: Path, tolerance_mm: float | None, tmp_path: Path) -> None:
    tolerance = 0.005 if tolerance_mm is None else tolerance_mm
    out = tmp_path / f"out{sample.suffix}"
    extra = [] if tolerance_mm is None else ["--tolerance", f"{tolerance_mm}mm"]
    _convert(sample, out, "--period", "1ms", *extra)
    step = tolerance / 10.0
    before = parse_canon(run_rs274(sample, tmp_path / "home"), step)
    after = parse_canon(run_rs274(out, tmp_path / "home"), step)
    assert after.commands == before.commands
    assert after.rapids == before.rapids
    assert before.feeds and after.feeds
    # rs274 prints 4 decimals: the output's canon is off by up to half a unit per axis
    printed = math.sqrt(3) * 0.5e-4 * (25.4 if before.inch else 1.0)
    allowed = tolerance + step / 2 + printed
    path_in, path_out = np.vstack(before.feeds), np.vstack(after.feeds)
    assert _one_way(path_out, path_in) <= allowed
    assert _one_way(path_in, path_out) <= allowed


@needs_rs274
def test_rs274_checker_catches_a_stray_path(tmp_path: Path) -> None:
    """The comparison itself can fail: a program moved by 20 µm is out of a 10 µm band."""
    program = tmp_path / "a.ngc"
    program.write_text("G21 G90\nG0 X0 Y0\nG1 X10 F600\nG2 X20 Y0 I5 J0\nM2\n")
    moved = tmp_path / "b.ngc"
    moved.write_text("G21 G90\nG0 X0 Y0\nG1 X10 Y0.02 F600\nG2 X20 Y0 I5 J0\nM2\n")
    a = parse_canon(run_rs274(program, tmp_path / "home"), 0.001)
    b = parse_canon(run_rs274(moved, tmp_path / "home"), 0.001)
    assert a.commands == b.commands
    assert _one_way(np.vstack(b.feeds), np.vstack(a.feeds)) > 0.01
