"""Sharp corners are pinned: the pieces meet exactly there, nothing is rounded off."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from subtraj.cli.main import cli
from subtraj.core.errors import UsageError
from subtraj.core.job import POLYGON_CORNER_ANGLE_DEG, make_job
from subtraj.core.prepare.corners import corner_mask
from subtraj.core.toolpath import Run

from curves import windows_of

SAMPLES = Path(__file__).resolve().parent.parent / "samples"


def test_corner_mask_finds_turns_sharper_than_the_angle() -> None:
    pts = np.array([[0, 0], [1, 0], [2, 0.5], [2, 1.5], [1.0, 1.5]])
    ones = np.ones(len(pts), dtype=np.int64)
    assert corner_mask(pts, ones, 30.0).tolist() == [2, 3]
    assert corner_mask(pts, ones, 20.0).tolist() == [1, 2, 3]
    assert corner_mask(pts, ones, 100.0).tolist() == []
    assert corner_mask(pts, ones, 180.0).tolist() == []
    assert corner_mask(pts, np.zeros(len(pts), dtype=np.int64), 20.0).tolist() == []


def test_closed_square_becomes_four_windows_meeting_at_the_corners() -> None:
    square = Run.from_points([[0.5, 0], [1, 0], [1, 1], [0, 1], [0, 0], [0.5, 0]], closed=True,
                             lines=[1, 2, 3, 4, 5, 6])
    windows = windows_of(square, corner_angle_deg=POLYGON_CORNER_ANGLE_DEG)
    whole = windows_of(square)
    assert len(whole) == 1 and whole[0].closed
    assert [w.points_mm.tolist() for w in windows] == [
        [[1, 0], [1, 1]], [[1, 1], [0, 1]], [[0, 1], [0, 0]], [[0, 0], [0.5, 0], [1, 0]]]
    assert [w.lines.tolist() for w in windows] == [[2, 3], [3, 4], [4, 5], [5, 1, 2]]
    assert all(not w.closed and w.own == (0, len(w.points_mm) - 1) for w in windows)


def test_smooth_runs_are_not_cut() -> None:
    t = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    ring = Run.from_points(np.column_stack([np.cos(t), np.sin(t)]), closed=True)
    windows = windows_of(ring, corner_angle_deg=POLYGON_CORNER_ANGLE_DEG)
    assert len(windows) == 1 and windows[0].closed
    with pytest.raises(UsageError, match="corner angle"):
        make_job("points", corner_angle_deg=0.0)


@pytest.mark.parametrize("name", ["gears", "flower", "figure8", "spiral"])
def test_the_sample_curves_have_no_polygon_corners(name: str) -> None:
    q = np.loadtxt(SAMPLES / f"{name}.csv", delimiter=",", skiprows=3)
    run = Run.from_points(q, closed=bool(np.array_equal(q[0], q[-1])))
    assert len(windows_of(run, corner_angle_deg=POLYGON_CORNER_ANGLE_DEG)) == 1


def test_a_square_point_list_stays_square(tmp_path: Path) -> None:
    source = tmp_path / "square.csv"
    source.write_text("x,y\n0,0\n2,0\n2,1\n0,1\n0,0\n")
    out = tmp_path / "out.csv"
    result = CliRunner().invoke(cli, ["convert", str(source), "--feed", "600", "--period",
                                      "10ms", "-o", str(out), "--decimals", "9",
                                      "--corner-angle", "55"])
    assert result.exit_code == 0, result.output
    xy = np.loadtxt(io.StringIO(out.read_text()), delimiter=",", skiprows=1,
                    usecols=(1, 2))
    on_edge = np.minimum.reduce([np.abs(xy[:, 1]), np.abs(xy[:, 1] - 1), np.abs(xy[:, 0]),
                                 np.abs(xy[:, 0] - 2)])
    # no point leaves the square's edges by more than the band; the corners are reached
    # (stops: within a point list's band a right angle's arc is shorter than a row at the
    # speed it allows, so it is no faster), the path's ends exactly
    assert on_edge.max() <= 0.005
    for corner in ([2, 1], [0, 1], [2, 0]):
        assert np.linalg.norm(xy - corner, axis=1).min() <= 0.005
    assert np.array_equal(xy[0], [0, 0]) and np.array_equal(xy[-1], [0, 0])
    steps = np.linalg.norm(np.diff(xy, axis=0), axis=1)
    assert steps.max() <= 0.1 + 1e-9


def test_point_lists_are_one_smooth_run_by_default(tmp_path: Path) -> None:
    source = tmp_path / "square.csv"
    source.write_text("0 0\n2 0\n2 1\n0 1\n0 0\n")
    for extra in ([], ["--corner-angle", "180"]):
        result = CliRunner().invoke(cli, ["convert", str(source), "--feed", "600", *extra])
        assert result.exit_code == 0, result.output
        assert "1 run (1 piece)" in result.stderr
