"""``subtraj bench``: its JSON rows, its plot, and the measurement core (no timing limits)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from subtraj.cli.bench import default_curves
from subtraj.cli.main import cli
from subtraj.core.baseline.bench import (
    METHODS,
    CurveBench,
    bubble_offsets,
    polyline_distance,
    sweep_points,
)

ROW_KEYS = {"curve", "sweep", "period_s", "feed_mm_s", "level", "ns_per_step", "ratio_vs",
            "chord_err_max"}


def test_quick_json_has_every_key_and_positive_times(tmp_path: Path) -> None:
    out = tmp_path / "out.json"
    result = CliRunner().invoke(cli, ["bench", "--quick", "--repeats", "1", "--json", str(out)])
    assert result.exit_code == 0, result.output
    rows = json.loads(out.read_text())
    names = {f.stem for f in default_curves()}
    assert {row["curve"] for row in rows} == names
    assert len(rows) == len(names) * len(sweep_points(quick=True))
    for row in rows:
        assert ROW_KEYS <= set(row)
        assert row["sweep"] in ("period", "feed")
        assert row["period_s"] > 0 and row["feed_mm_s"] > 0
        assert isinstance(row["level"], int) and row["level"] >= 0
        for key in ("ns_per_step", "ratio_vs", "chord_err_max"):
            assert set(row[key]) == set(METHODS)
        assert all(v > 0 for v in row["ns_per_step"].values())
        assert row["ratio_vs"]["subdivision"] == 1.0
        base = row["ns_per_step"]["subdivision"]
        for method in METHODS:
            assert row["ratio_vs"][method] == pytest.approx(row["ns_per_step"][method] / base)
        chord = row["period_s"] * row["feed_mm_s"]
        assert row["chord_err_max"]["subdivision"] <= 1e-9 * chord
        assert row["chord_err_max"]["nurbs_newton"] <= 1.000001e-9 * chord
    period = [r for r in rows if r["sweep"] == "period"]
    assert {r["feed_mm_s"] for r in period} == {1.0}
    assert {r["period_s"] for r in rows if r["sweep"] == "feed"} == {0.0025}


def test_plot_writes_a_png_and_needs_matplotlib(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    pytest.importorskip("matplotlib")
    curve = Path(__file__).resolve().parents[1] / "samples" / "figure8.csv"
    png = tmp_path / "bench.png"
    runner = CliRunner()
    result = runner.invoke(cli, ["bench", "--quick", "--repeats", "1", "--plot", str(png),
                                 str(curve)])
    assert result.exit_code == 0, result.output
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib now fails
    result = runner.invoke(cli, ["bench", "--quick", "--plot", str(tmp_path / "x.png"),
                                 str(curve)])
    assert result.exit_code == 2
    assert "subtraj[plot]" in result.output
    assert not (tmp_path / "x.png").exists()


def test_curve_bench_row_on_a_small_circle() -> None:
    th = np.linspace(0.0, 2.0 * np.pi, 41)
    pts = np.column_stack([np.cos(th), np.sin(th)])
    bench = CurveBench("circle", pts, closed=True)
    row = bench.row("feed", 0.001, 5.0, repeats=1)
    assert row.chord_mm == pytest.approx(0.005)
    assert row.level == bench.subdivided(0.005).choice.paper_level
    for method in METHODS:
        fig = row.figures[method]
        assert fig.steps > 0 and fig.ns_per_step > 0
        # every method's points are on (or within the polyline bound of) its own curve
        assert fig.dev_own_max_mm <= max(bench.subdivided(0.005).choice.bound_mm, 0.0) + 1e-8
        # both curves interpolate the same circle: they stay within a few um of each other
        assert fig.dev_other_max_mm < 1e-3


def test_polyline_distance() -> None:
    from scipy.spatial import cKDTree

    poly = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [2.0, 1.0]])
    pts = np.array([[0.5, 0.25], [2.5, 0.5], [-1.0, 0.0], [1.0, 0.0]])
    got = polyline_distance(poly, cKDTree(poly), pts)
    np.testing.assert_allclose(got, [0.25, 0.5, 1.0, 0.0])


def test_bubble_rows_are_compensated_by_the_walk_and_newton() -> None:
    th = np.linspace(0.0, 2.0 * np.pi, 41)
    bench = CurveBench("circle", np.column_stack([np.cos(th), np.sin(th)]), closed=True)
    row = bench.row("period", 0.002, 1.0, repeats=1, bubble=0.1)
    chord = row.chord_mm
    # the chord from the measured position (the centre) is L: compensation
    assert row.figures["subdivision"].chord_err_max_mm <= 1e-9 * chord
    assert row.figures["nurbs_newton"].chord_err_max_mm <= 1.000001e-9 * chord
    # the Taylor steps are open-loop: their chord error does not depend on the bubble
    plain = bench.row("period", 0.002, 1.0, repeats=1)
    for method in ("nurbs_taylor1", "nurbs_taylor2"):
        assert row.figures[method].chord_err_max_mm == plain.figures[method].chord_err_max_mm
    assert row.as_json()["bubble"] == 0.1
    offsets = bubble_offsets(500, 2, 0.3)
    assert np.linalg.norm(offsets, axis=1).max() <= 0.3


def test_the_packaged_sample_curves_are_the_samples() -> None:
    from pathlib import Path

    from subtraj.cli.bench import SAMPLE_NAMES, default_curves

    samples = Path(__file__).resolve().parent.parent / "samples"
    packaged = default_curves()
    assert [p.stem for p in packaged] == list(SAMPLE_NAMES)
    for path in packaged:
        assert path.read_bytes() == (samples / path.name).read_bytes()
