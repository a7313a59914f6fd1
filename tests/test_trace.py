"""The trace of a whole program (core/trace.py): the programmed path, the output and the
verbatim moves, thinned to a bound, and the output's distance to the programmed path; and
the figure that `subtraj metrics --plot` draws of a G-code program."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from subtraj.cli.main import cli
from subtraj.core.pipeline import Recorder
from subtraj.core.trace import Trace, _distance_to_segments, _Thinned
from subtraj.gcode.program import Source, read_program, write_program
from subtraj.gcode.settings import make_settings

SAMPLES = Path(__file__).resolve().parent.parent / "samples"

PROGRAM = """G21 G90 G17
G0 X0 Y0 Z1
G1 Z0 F600
G1 X10
G3 X20 Y0 I5 J0
G1 X30
G0 Z5
G0 X40 Y10
G1 Z0
G1 X50 Y10
M2
"""


def _trace(text: str, **options: object) -> Trace:
    settings = make_settings("gcode", **options)  # type: ignore[arg-type]
    program = read_program(Source("p.ngc", "gcode", binary=io.BytesIO(text.encode())), settings)
    trace = Trace()
    write_program(program, settings, io.StringIO(), recorder=Recorder().tee(trace))
    return trace


def test_a_trace_holds_the_program_its_output_and_its_verbatim_moves() -> None:
    trace = _trace(PROGRAM, tolerance_mm=0.01)
    assert trace.runs == len(trace.programmed) == len(trace.output) == 2
    # the second run's start: the arc's end goes on to X30, the rapids are verbatim
    moves = [m.tolist() for m in trace.verbatim_moves]
    assert [[30.0, 0.0, 0.0], [30.0, 0.0, 5.0]] in moves
    assert [[30.0, 0.0, 5.0], [40.0, 10.0, 5.0]] in moves
    for part in trace.output:  # each run's output starts and ends on the programmed path
        assert any(np.allclose(part[0], p[0]) for p in trace.programmed)
    distances = trace.distances_mm()
    assert all(float(d.max()) <= 0.01 for d in distances)  # within the band
    assert float(distances[1].max()) == 0.0  # straight moves between corners are themselves


def test_thinning_keeps_the_ends_and_the_bound() -> None:
    kept = _Thinned(most=1000)
    for _ in range(50):
        kept.add(np.column_stack([np.arange(101.0), np.zeros(101), np.zeros(101)]))
    assert kept.held <= 1000 and kept.stride == 8
    assert all(part[0, 0] == 0.0 and part[-1, 0] == 100.0 for part in kept.parts)


def test_distance_to_segments_is_exact() -> None:
    rng = np.random.default_rng(4)
    a = rng.normal(size=(40, 3)) * 5.0
    b = a + rng.normal(size=(40, 3)) * 3.0
    points = rng.normal(size=(500, 3)) * 6.0
    ab = b - a
    t = np.clip(((points[:, None, :] - a) * ab).sum(-1) / (ab * ab).sum(-1), 0.0, 1.0)
    brute = np.linalg.norm(points[:, None, :] - (a + t[..., None] * ab), axis=-1).min(axis=1)
    assert np.allclose(_distance_to_segments(points, a, b), brute, rtol=0, atol=1e-12)


def test_the_plot_of_a_program_is_the_whole_program(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    target = tmp_path / "flower.png"
    result = CliRunner().invoke(cli, ["metrics", str(SAMPLES / "fusion_flower.nc"),
                                      "--tolerance", "0.01mm", "--plot", str(target)])
    assert result.exit_code == 0, result.output
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
