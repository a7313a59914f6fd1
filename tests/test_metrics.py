"""The metrics eps1..eps5, the chord error, the simulated machine, warnings and the report."""

from __future__ import annotations

import json
import sys

import numpy as np
import pytest
from click.testing import CliRunner

import subtraj.core.paper.metrics as paper_metrics
from subtraj.cli.main import cli
from subtraj.core.curves import build_curve
from subtraj.core.geometry import unit_ball
from subtraj.core.paper.machine import simulate
from subtraj.core.paper.metrics import reference_curve, rms, run_metrics, summary
from subtraj.core.toolpath import Run
from subtraj.gcode.points import read_point_run

from curves import curve_options, stream_and_job


def circle_run(radius: float, count: int = 300) -> Run:
    t = np.linspace(0, 2 * np.pi, count, endpoint=False)
    return Run.from_points(np.column_stack([radius * np.cos(t), radius * np.sin(t)]), closed=True)


def helix_run() -> Run:
    t = np.linspace(0, 1, 400)
    a = 6 * np.pi * t
    return Run.from_points(np.column_stack([np.cos(a), np.sin(a), 0.5 * t]))


def test_without_a_machine_only_the_geometry_errs() -> None:
    m = run_metrics(*stream_and_job(circle_run(2.0), period_s=0.001, feed_mm_min=600.0))
    e = m.errors
    assert rms(e.eps1) == 0.0 and rms(e.eps5) == 0.0
    assert rms(e.eps3[e.full]) < 1e-12 * e.l_step_mm[0]
    assert np.array_equal(e.eps2, e.eps3)


def test_chord_error_and_eps4_on_a_circle() -> None:
    radius = 0.5
    m = run_metrics(*stream_and_job(circle_run(radius), period_s=0.001, feed_mm_min=6000.0,
                                    tolerance_mm=1e-5))
    c = 0.1
    sagitta = radius - np.sqrt(radius**2 - c**2 / 4)
    assert summary([m])["chord_error_max_mm"] == pytest.approx(sagitta, rel=0.01)
    arc_minus_chord = 2 * radius * np.arcsin(c / (2 * radius)) - c
    full = m.errors.full
    assert np.allclose(m.errors.eps4[full], arc_minus_chord, rtol=0.01)


@pytest.mark.parametrize("dim", [2, 3])
def test_unit_ball_is_uniform(dim: int) -> None:
    u = unit_ball(np.random.default_rng(1), 200_000, dim)
    r2 = (u * u).sum(axis=1)
    assert r2.max() <= 1.0
    assert r2.mean() == pytest.approx(dim / (dim + 2), rel=0.01)  # E|u|^2 in the unit ball
    assert np.abs(u.mean(axis=0)).max() < 0.01


def test_simulation_is_seeded_and_compensated() -> None:
    curve = build_curve(circle_run(3.0).points_mm[:, :2], True, curve_options(),
                        min_chord_mm=0.01, tolerance_mm=1e-4)
    a = simulate(curve, 0.01, bubble=0.1, seed=5)
    b = simulate(curve, 0.01, bubble=0.1, seed=5)
    c = simulate(curve, 0.01, bubble=0.1, seed=6)
    assert np.array_equal(a.actual_mm, b.actual_mm)
    assert not np.array_equal(a.actual_mm[1:10], c.actual_mm[1:10])
    commanded = np.linalg.norm(a.targets_mm[1:] - a.actual_mm[:-1], axis=1)
    assert np.abs(commanded[:-1] / 0.01 - 1).max() < 1e-9  # |p_{i+1} - s_i| = L
    miss = np.linalg.norm(a.actual_mm[1:-1] - a.targets_mm[1:-1], axis=1)
    assert miss.max() <= 0.1 * 0.01 * (1 + 1e-12)
    assert np.abs(np.linalg.norm(a.targets_mm, axis=1) - 3.0).max() < 1e-4  # on the curve
    assert np.all(np.diff(a.arc_mm) > 0)  # the compensated walk still moves forward


@pytest.mark.parametrize(
    ("run", "eps1_pct", "eps5_pct"),
    [
        # 2-D: a disc of radius b; the error along the step has RMS b/2, its length b/sqrt(2)
        (circle_run(5.0), 5.0, 100 * 0.1 / np.sqrt(2)),
        # 3-D: a ball; RMS along the step b/sqrt(5), length b sqrt(3/5)
        (helix_run(), 100 * 0.1 / np.sqrt(5), 100 * 0.1 * np.sqrt(0.6)),
    ],
)
def test_bubble_statistics(run: Run, eps1_pct: float, eps5_pct: float) -> None:
    stream, job = stream_and_job(run, period_s=0.001, feed_mm_min=600.0)
    sim = simulate(stream.curve, stream.samples.chord_mm[0], bubble=0.1, seed=3)
    s = summary([run_metrics(stream, job, simulation=sim)])
    assert s["steps"] > 1500
    assert s["eps1"]["rms_pct_of_step"] == pytest.approx(eps1_pct, rel=0.06)
    assert s["eps2"]["rms_pct_of_step"] == pytest.approx(eps1_pct, rel=0.06)
    assert s["eps3"]["rms_pct_of_step"] < 1e-6
    assert s["eps5"]["rms_pct_of_step"] == pytest.approx(eps5_pct, rel=0.04)


def bump_file(tmp_path) -> tuple[str, list[int]]:  # type: ignore[no-untyped-def]
    """An open line with one sharp bump; returns the file and the bump's input lines."""
    x = np.linspace(0.0, 4.0, 41)
    y = 0.05 * np.exp(-(((x - 2.0) / 0.08) ** 2))
    path = tmp_path / "bump.csv"
    path.write_text("# a bump\nx,y\n" + "".join(f"{a:.6f},{b:.6f}\n" for a, b in zip(x, y,
                                                                                    strict=True)))
    lines = [3 + i for i in range(len(x)) if abs(x[i] - 2.0) <= 0.25]
    return str(path), lines


def test_eps4_warnings_point_at_the_bump(tmp_path) -> None:  # type: ignore[no-untyped-def]
    path, bump_lines = bump_file(tmp_path)
    run = read_point_run(open(path).read().splitlines(), name=path)
    m = run_metrics(*stream_and_job(run, period_s=0.001, feed_mm_min=3000.0))
    chord = [w for w in m.warnings if w.kind == "chord"]
    assert chord, "a 50 um bump at 3000 mm/min and 1 ms must be flagged"
    assert all(w.line in bump_lines for w in chord)
    worst = max(w.value_mm for w in chord)
    # the eps4 estimate agrees with the measured chord error to within a factor of two
    measured = float(m.errors.chord_error_mm.max())
    assert 0.5 * measured < worst < 2.0 * measured
    quiet = run_metrics(*stream_and_job(run, period_s=0.001, feed_mm_min=3000.0,
                                        chord_error_mm=0.001))
    assert not quiet.warnings
    assert float(quiet.errors.chord_error_mm.max()) <= 0.001


REQUIRED = {"eps1", "eps2", "eps3", "eps4", "eps5", "chord_error_max_mm", "steps",
            "feed_limited_steps", "subdivision_level"}


def test_metrics_json_on_stdout(tmp_path) -> None:  # type: ignore[no-untyped-def]
    path, _ = bump_file(tmp_path)
    result = CliRunner().invoke(cli, ["metrics", path, "--feed", "3000", "--chord-error", "1um",
                                      "--simulate-error", "10%", "--seed", "2", "--json"])
    assert result.exit_code == 0, result.output
    text = result.stdout
    report = json.loads(text)
    m = report["metrics"]
    assert REQUIRED <= set(m)
    for key in ("eps1", "eps2", "eps3", "eps4", "eps5"):
        assert set(m[key]) >= {"rms_mm", "rms_pct_of_step"}
    assert 0 < m["feed_limited_steps"] <= m["steps"]
    assert m["chord_error_max_mm"] <= 0.001
    assert report["settings"]["simulate_ball"].startswith("disc")
    assert any("RMS" in note for note in report["notes"])


def test_metrics_table_goes_to_stderr(tmp_path) -> None:  # type: ignore[no-untyped-def]
    path, _ = bump_file(tmp_path)
    result = CliRunner().invoke(cli, ["metrics", path, "--feed", "3000"])
    assert result.exit_code == 0, result.output
    assert result.stdout == ""
    assert "eps1" in result.stderr and "possible gouge" in result.stderr
    assert "line " in result.stderr


def test_convert_metrics_file_leaves_the_program_unchanged(tmp_path) -> None:  # type: ignore[no-untyped-def]
    path, _ = bump_file(tmp_path)
    plain, with_metrics = tmp_path / "a.ngc", tmp_path / "b.ngc"
    report = tmp_path / "m.json"
    base = ["convert", path, "--feed", "3000", "--chord-error", "1um"]
    assert CliRunner().invoke(cli, [*base, "-o", str(plain)]).exit_code == 0
    result = CliRunner().invoke(cli, [*base, "--simulate-error", "10%", "--metrics", str(report),
                                      "-o", str(with_metrics)])
    assert result.exit_code == 0, result.output
    assert plain.read_bytes() == with_metrics.read_bytes()
    m = json.loads(report.read_text())["metrics"]
    assert REQUIRED <= set(m)
    assert m["eps1"]["rms_pct_of_step"] > 1.0  # the simulated machine was seen by the metrics


def test_plot_needs_matplotlib(tmp_path, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    path, _ = bump_file(tmp_path)
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    result = CliRunner().invoke(cli, ["metrics", path, "--feed", "600", "--plot",
                                      str(tmp_path / "p.png")])
    assert result.exit_code == 2
    assert "subtraj[plot]" in result.output
    assert not (tmp_path / "p.png").exists()


def test_plot_suffix_is_checked(tmp_path) -> None:  # type: ignore[no-untyped-def]
    path, _ = bump_file(tmp_path)
    result = CliRunner().invoke(cli, ["metrics", path, "--feed", "600", "--plot",
                                      str(tmp_path / "p.txt")])
    assert result.exit_code == 2 and ".png" in result.output


def test_plot_is_written(tmp_path) -> None:  # type: ignore[no-untyped-def]
    pytest.importorskip("matplotlib")
    path, _ = bump_file(tmp_path)
    target = tmp_path / "p.png"
    result = CliRunner().invoke(cli, ["metrics", path, "--feed", "1200", "--period", "2ms",
                                      "--chord-error", "2um", "--plot", str(target)])
    assert result.exit_code == 0, result.output
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_gcode_input_gets_the_report_too(tmp_path) -> None:  # type: ignore[no-untyped-def]
    program = tmp_path / "p.ngc"
    program.write_text("G21 G90\nG0 X0 Y0 Z1\nG1 Z0 F300\n"
                       + "".join(f"G1 X{0.1 * i:.3f} Y{0.3 * np.sin(0.1 * i):.4f} F600\n"
                                 for i in range(1, 80))
                       + "G0 Z5\nM2\n")
    result = CliRunner().invoke(cli, ["metrics", str(program), "--json", "--chord-error", "1um"])
    assert result.exit_code == 0, result.output
    report = json.loads(result.stdout)
    metrics = report["metrics"]
    assert metrics["steps"] > 0 and metrics["chord_error_max_mm"] <= 1e-3 * (1 + 1e-6)
    assert {f"eps{i}" for i in range(1, 6)} <= set(metrics)
    out = tmp_path / "o.ngc"
    target = tmp_path / "m.json"
    result = CliRunner().invoke(cli, ["convert", str(program), "--metrics", str(target),
                                      "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert out.exists() and json.loads(target.read_text())["metrics"]["steps"] > 0
    several = CliRunner().invoke(cli, ["metrics", str(program), str(program)])
    assert several.exit_code == 2 and "unexpected extra argument" in several.output
    both = CliRunner().invoke(cli, ["convert", str(program), str(program), "--metrics",
                                    str(target), "-o", str(tmp_path / "d") + "/"])
    assert both.exit_code == 2 and "one INPUT" in both.output



def test_the_reference_curve_stays_within_its_size(monkeypatch: pytest.MonkeyPatch) -> None:
    """The reference is finer than the walked curve where it fits, coarser where it would not
    (bounded memory whatever the period)."""
    angles = np.linspace(0.0, 2.0 * np.pi, 41)[:-1]
    points = np.c_[np.cos(angles), np.sin(angles)] * 10.0
    assert reference_curve(points, True, 6).level == 9  # three levels finer
    monkeypatch.setattr(paper_metrics, "REFERENCE_MAX_VERTICES", 40 * 2**5 + 1)
    small = reference_curve(points, True, 6)
    assert small.level == 5 and len(small.vertices_mm) <= 40 * 2**5 + 1


def test_chord_errors_in_groups_are_the_errors_at_once(monkeypatch: pytest.MonkeyPatch) -> None:
    stream, job = stream_and_job(circle_run(2.0), period_s=0.0001, feed_mm_min=600.0)
    whole = run_metrics(stream, job).errors.chord_error_mm
    monkeypatch.setattr(paper_metrics, "CHORD_VERTICES", 7)
    grouped = run_metrics(stream, job).errors.chord_error_mm
    assert np.array_equal(whole, grouped)
