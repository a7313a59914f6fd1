"""The metrics of a servo table (``subtraj metrics --to csv|hal``): its rows read as written
(gcode/table_rows.py), the worst ratios to the limits in the report equal to limit_ratios of
the table that convert writes, the program in machine coordinates (core/trace.py), and the
figures ``--plot`` draws: the path (or the paper's figures) and FILE-axes.png."""

from __future__ import annotations

import io
import json
import struct
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from subtraj.cli.main import cli
from subtraj.core.motion.check import limit_ratios
from subtraj.core.motion.limits import axis_limits
from subtraj.core.pipeline import Recorder
from subtraj.core.toolpath import Verbatim
from subtraj.core.trace import Trace
from subtraj.gcode.formatting import FIXED, Layout, format_table
from subtraj.gcode.program import Source, read_program, write_program
from subtraj.gcode.settings import make_settings
from subtraj.gcode.table_rows import event_kinds, written_values

SAMPLES = Path(__file__).resolve().parent.parent / "samples"

#: A program with an offset (G10 L2), an arc, a dwell, rapids, spindle and coolant events.
PROGRAM = """G21 G90 G17
G10 L2 P1 X5 Y7
G54
T2 M6
S12000 M3
G0 X0 Y0 Z1
G1 Z0 F600
G1 X10
G3 X20 Y0 I5 J0
G1 X30
G4 P0.2
M8
G0 Z5
G0 X40 Y10
G1 Z0
G1 X50 Y10
M9
M5
M2
"""


def _png_size(path: Path) -> tuple[int, int]:
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    width, height = struct.unpack(">II", data[16:24])
    return int(width), int(height)


def _table(path: Path, fmt: str, dims: int) -> np.ndarray:
    """The positions of a written table, as a consumer parses them."""
    lines = path.read_text().splitlines()
    if fmt == "csv":
        return np.array([[float(v) for v in line.split(",")[1:1 + dims]] for line in lines[1:]])
    return np.array([[float(v) for v in line.split()] for line in lines
                     if not line.startswith("#")])


def test_event_kinds_come_from_the_codes_or_the_text() -> None:
    assert event_kinds(Verbatim("T1 M06", codes=("M6",))) == ("tool change",)
    assert event_kinds(Verbatim("S16000 M03 M08", codes=("M3", "M8"))) == ("spindle",
                                                                          "coolant")
    assert event_kinds(Verbatim("G4 P0.5", codes=("G4",))) == ("dwell",)
    assert event_kinds(Verbatim("(M3 in a comment)", codes=())) == ()
    assert event_kinds(Verbatim("g21 g90")) == ()
    assert event_kinds(Verbatim("m30 (end) ; M3")) == ("end",)  # read from the text
    assert event_kinds(Verbatim("M 5")) == ("spindle",)


def test_written_values_are_the_fixed_text_read_back() -> None:
    rng = np.random.default_rng(3)
    values = np.concatenate([rng.normal(scale=50.0, size=(500, 3)),
                             np.array([[0.615, -0.0000004, 1.0000005]])])
    layout = Layout("", ("", ",", ","), (6, 6, 6), (FIXED,) * 3, "\n")
    text = format_table(values, layout)
    parsed = np.array([[float(v) for v in line.split(",")] for line in text.splitlines()])
    assert np.array_equal(written_values(values, 6), parsed)


def _run_metrics(args: list[str]) -> dict[str, object]:
    result = CliRunner().invoke(cli, ["metrics", *args, "--json"])
    assert result.exit_code == 0, result.output
    report = json.loads(result.stdout)
    assert isinstance(report, dict)
    return report


@pytest.mark.parametrize(("args", "fmt", "dims"), [
    (["PROGRAM", "--tolerance", "0.01mm"], "csv", 3),
    (["PROGRAM", "--tolerance", "0.01mm", "--max-velocity", "30mm/s", "--max-accel",
      "400mm/s^2"], "hal", 3),
    ([str(SAMPLES / "gears.csv"), "--feed", "6000mm/min"], "csv", 2),
    ([str(SAMPLES / "spiral.csv"), "--feed", "3000mm/min", "--decimals", "5"], "hal", 2),
])
def test_the_reported_ratios_are_limit_ratios_of_the_written_table(
        tmp_path: Path, args: list[str], fmt: str, dims: int) -> None:
    if args[0] == "PROGRAM":
        program = tmp_path / "p.ngc"
        program.write_text(PROGRAM)
        args = [str(program), *args[1:]]
    table = tmp_path / f"t.{fmt}"
    result = CliRunner().invoke(cli, ["convert", *args, "--to", fmt, "-o", str(table)])
    assert result.exit_code == 0, result.output
    entry = _run_metrics([*args, "--to", fmt])["table"]
    assert isinstance(entry, dict)
    rows = _table(table, fmt, dims)
    limits = axis_limits(np.array(entry["velocity_limit_mm_s"]),
                         np.array(entry["accel_limit_mm_s2"]), axes=dims)
    want = limit_ratios(rows, entry["period_s"], limits)
    assert entry["format"] == fmt and entry["rows"] == len(rows)
    assert entry["axes"] == ["x", "y", "z"][:dims]
    assert entry["velocity_ratio"] == want.velocity.tolist()  # exactly
    assert entry["accel_ratio"] == want.accel.tolist()
    assert entry["velocity_ratio_row"] == want.velocity_row.tolist()
    assert entry["accel_ratio_row"] == want.accel_row.tolist()
    assert entry["within_limits"] is True and want.within
    if "--max-velocity" in args:
        assert entry["velocity_limit_mm_s"] == [30.0] * 3
    if "--decimals" in args:
        assert entry["decimals"] == 5


def test_a_program_table_reports_its_events_and_the_table_on_stderr(tmp_path: Path) -> None:
    program = tmp_path / "p.ngc"
    program.write_text(PROGRAM)
    report = _run_metrics([str(program), "--to", "csv"])
    entry = report["table"]
    assert isinstance(entry, dict)
    assert entry["event_kinds"] == {"tool change": 1, "spindle": 2, "dwell": 1, "coolant": 2,
                                    "end": 1}
    assert entry["events"] == 10  # every line that is not a move (settings, offsets too)
    assert _run_metrics([str(program)])["table"] is None  # G-code output: no table
    result = CliRunner().invoke(cli, ["metrics", str(program), "--to", "hal"])
    assert result.exit_code == 0, result.output
    assert "hal table:" in result.stderr and "|a| / limit" in result.stderr
    assert "within the limits" in result.stderr


def test_convert_metrics_of_a_table_has_its_entry_and_the_same_table(tmp_path: Path) -> None:
    points = str(SAMPLES / "figure8.csv")
    plain, measured = tmp_path / "a.csv", tmp_path / "b.csv"
    base = ["convert", points, "--feed", "4000mm/min"]
    assert CliRunner().invoke(cli, [*base, "-o", str(plain)]).exit_code == 0
    report = tmp_path / "m.json"
    result = CliRunner().invoke(cli, [*base, "-o", str(measured), "--metrics", str(report)])
    assert result.exit_code == 0, result.output
    assert plain.read_bytes() == measured.read_bytes()
    entry = json.loads(report.read_text())["table"]
    assert entry["rows"] == len(plain.read_text().splitlines()) - 1
    assert entry == _run_metrics([points, "--feed", "4000mm/min", "--to", "csv"])["table"]


def test_a_trace_in_machine_coordinates_places_the_program_and_its_verbatim_rows() -> None:
    settings = make_settings("gcode", to="csv", tolerance_mm=0.01)
    program = read_program(Source("p.ngc", "gcode", binary=io.BytesIO(PROGRAM.encode())),
                           settings)
    trace = Trace(machine=True)
    write_program(program, settings, io.StringIO(), recorder=Recorder().tee(trace))
    assert trace.runs == 2
    assert trace.programmed[0][0].tolist() == [5.0, 7.0, 1.0]  # G54 is X5 Y7 on the machine
    assert trace.programmed[1][-1].tolist() == [55.0, 17.0, 0.0]
    # a run's rows start and end near its programmed ends (a rapid goes on into it moving,
    # round the corner between them), within the band of the program, rapids included
    for part, programmed in zip(trace.output, trace.programmed, strict=True):
        assert np.abs(part[[0, -1]] - programmed[[0, -1]]).max() < 0.2
    assert all(float(d.max()) <= 0.01 for d in trace.distances_mm())
    moves = trace.verbatim_moves  # the rapids' rows (the dwell's rows stand still)
    assert moves[0][0].tolist() == [0.0, 0.0, 0.0]  # the machine's start
    assert np.abs(moves[-1][-1] - [45.0, 17.0, 5.0]).max() < 0.2  # the last rapid's end
    assert len(moves) == 3 and all(len(m) > 10 for m in moves)


def test_plots_of_a_program_table(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    target = tmp_path / "pocket.png"
    result = CliRunner().invoke(cli, ["metrics", str(SAMPLES / "vectric_pocket.tap"), "--to",
                                      "csv", "--plot", str(target)])
    assert result.exit_code == 0, result.output
    assert _png_size(target) == (1870, 825)  # 17 x 7.5 in at 110 dpi: the path, the distance
    assert _png_size(tmp_path / "pocket-axes.png") == (1650, 1298)  # 6 panels: v, a of X Y Z


def test_plots_of_a_point_list_table_and_of_a_point_list(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    gears = str(SAMPLES / "gears.csv")
    target = tmp_path / "gears.png"
    result = CliRunner().invoke(cli, ["metrics", gears, "--feed", "6000mm/min", "--to", "hal",
                                      "--plot", str(target)])
    assert result.exit_code == 0, result.output
    assert _png_size(target) == (1760, 1045)  # the paper's six panels, 16 x 9.5 in
    assert _png_size(tmp_path / "gears-axes.png") == (1650, 913)  # 4 panels: X, Y
    alone = tmp_path / "alone.png"
    result = CliRunner().invoke(cli, ["metrics", gears, "--feed", "6000mm/min", "--plot",
                                      str(alone)])
    assert result.exit_code == 0, result.output
    assert _png_size(alone) == (1760, 1045)
    assert not (tmp_path / "alone-axes.png").exists()  # G-code output: no table, no axes


def test_the_axes_plot_is_checked_before_the_run(tmp_path: Path) -> None:
    source = tmp_path / "p-axes.png"  # a program whose name the axes figure would take
    source.write_text(PROGRAM)
    result = CliRunner().invoke(cli, ["metrics", str(source), "--from", "gcode", "--to", "csv",
                                      "--plot", str(tmp_path / "p.png")])
    assert result.exit_code == 2 and "plot of the axes" in result.output
    assert source.read_text() == PROGRAM


@pytest.mark.parametrize(("program", "to"), [
    ("G21 G90\nG0 X10 Y5\nG0 Z2\nG0 X0 Y0\nM2\n", []),  # rapids alone: nothing smoothed
    ("G21 G90\nG0 X10 Y5\nG0 Z2\nG0 X0 Y0\nM2\n", ["--to", "csv"]),
    ("G21\nM3 S100\nM5\nM2\n", ["--to", "hal"]),  # no move at all: one row
])
def test_a_program_that_smooths_nothing_is_drawn_too(tmp_path: Path, program: str,
                                                     to: list[str]) -> None:
    pytest.importorskip("matplotlib")
    source = tmp_path / "p.ngc"
    source.write_text(program)
    target = tmp_path / "p.png"
    result = CliRunner().invoke(cli, ["metrics", str(source), *to, "--plot", str(target)])
    assert result.exit_code == 0, result.output
    assert _png_size(target) == (1870, 825)
    assert (tmp_path / "p-axes.png").exists() == bool(to)
