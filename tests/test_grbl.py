"""Real-controller test: Grbl 1.1h's own parser, planner and stepper (tests/grbl/, built by
:func:`grbl_client.build_driver`) run programs and their conversions, deterministically.

* the driver itself: a long move takes the trapezoid's time, replies follow the lines, runs
  repeat exactly, the serial line and the AVR's time per block pace short blocks;
* the ``grbl`` profile: every code it lists is accepted by Grbl, every one it refuses (and
  every other G and M code) refused; tool changes and ``G43 Hn`` are refused with the line
  named; arcs that Grbl refuses (error:33) run once converted;
* three programs of ``samples/`` (made acceptable to Grbl by :func:`grbl_client.grbl_valid`)
  at their own feeds and with their cutting feeds scaled to 2400 and 4000 mm/min, and their
  conversions ``--profile grbl --tolerance 0.01mm``: every output line accepted, the planned
  path within the band of the original's (plus Grbl's own 2 µm arc chords), the cycle time no
  more than the original's; the program of short segments at least 20 % faster at 4000.

Cycle times are Grbl's simulated time (16 MHz clock, 115200 baud), the same on every run and
machine.  Skips (with the reason) where make or a C compiler is missing.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from grbl_client import (
    ARC_TOLERANCE_MM,
    GrblRun,
    GrblUnavailable,
    build_driver,
    grbl_valid,
    path_deviation,
    run,
    scale_feeds,
)
from lcnc_analysis import program_path
from lcnc_client import convert

from subtraj.cli.main import cli
from subtraj.core.errors import UsageError
from subtraj.gcode.profiles import load_profile

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parent.parent
BAND_MM = 0.01
#: the paths are compared at samples this far apart (the true largest distance is at most
#: half of it more)
SPACING_MM = 0.00025
#: How much later than the original the output may end: 1 ms, the time 11 bytes take on the
#: serial line.  Where the output repeats the original's blocks (a pad whose tessellation is
#: already the fastest), the two still differ in their other lines' bytes, which moves when
#: each line arrives against Grbl's step ticks by microseconds (measured: +19 us on 5.8 s).
SLOWER_S = 0.001


@pytest.fixture(scope="session")
def driver(request: pytest.FixtureRequest) -> Path:
    try:
        return build_driver(Path(request.config.cache.mkdir("grbl-driver")))
    except GrblUnavailable as why:
        pytest.skip(str(why))


# ------------------------------------------------------------------------- the driver itself
def test_a_long_move_takes_the_trapezoid_time(driver: Path) -> None:
    """100 mm at 3000 mm/min (50 mm/s) and 500 mm/s^2: 100/50 + 50/500 = 2.1 s, plus the
    one line crossing the serial line before it starts."""
    done = run(driver, "G21 G90\nG1 X100 F3000\n")
    assert done.errors == []
    line_s = len("G1X100F3000\n") * 10 / 115200
    assert done.cycle_time_s == pytest.approx(2.1 + line_s, rel=2e-3)
    assert done.trace[-1, 1:].tolist() == [100.0, 0.0, 0.0]
    assert done.blocks[:, 2:5].tolist() == [[100.0, 0.0, 0.0]]


def test_replies_follow_the_source_lines(driver: Path) -> None:
    program = "(a comment)\nG21 G90\n\nG64 P0.01\nG1 X1 F600 ; cut\n%\nM7\nG1 X2\n"
    done = run(driver, program)
    assert done.replies == [(2, "ok"), (4, "error:20"), (5, "ok"), (6, "error:1"),
                            (7, "error:20"), (8, "ok")]
    assert done.summary["lines_sent"] == 6 and done.summary["errors"] == 3
    assert done.blocks[:, 1].tolist() == [5.0, 8.0]  # the source line of each block


def test_runs_repeat_exactly(driver: Path) -> None:
    program = "G21 G90\n" + "".join(f"G1 X{0.05 * k:.2f} Y{0.01 * (k % 7):.2f} F2400\n"
                                    for k in range(1, 400))
    first, second = run(driver, program), run(driver, program)
    assert {**first.summary, "program": ""} == {**second.summary, "program": ""}
    np.testing.assert_array_equal(first.blocks, second.blocks)
    np.testing.assert_array_equal(first.trace, second.trace)


def test_the_serial_line_and_the_avr_pace_short_blocks(driver: Path) -> None:
    """800 blocks of 0.012 mm (3 steps): the line carries 11520 bytes a second; waiting for
    each reply adds the reply's 4 bytes and the turn-around to every line; 2.5 ms of AVR
    time per block allows 400 blocks a second."""
    program = "G21 G90 F3000\n" + "".join(f"G1X{0.012 * k:.3f}\n" for k in range(1, 801))
    counting = run(driver, program, trace=False)
    waiting = run(driver, program, window=0, trace=False)
    avr = run(driver, program, cpu_ms=2.5, trace=False)
    wire_s = float(counting.summary["bytes_sent"]) * 10 / 115200  # type: ignore[arg-type]
    assert counting.cycle_time_s > wire_s
    assert waiting.cycle_time_s > wire_s + 800 * 4 * 10 / 115200
    assert waiting.cycle_time_s > 1.1 * counting.cycle_time_s
    assert avr.cycle_time_s > 800 * 0.0025
    assert len(counting.blocks) == len(waiting.blocks) == len(avr.blocks) == 800


# ------------------------------------------------------------------------- the grbl profile
#: a line for each code Grbl 1.1h accepts (each runs alone, after the machine's settings)
ACCEPTED = {
    "G0": "G0 X1", "G1": "G1 X1 F100", "G2": "G2 X2 Y0 I1 J0 F100",
    "G3": "G3 X2 Y0 I1 J0 F100", "G4": "G4 P0.01", "G10": "G10 L2 P1 X0",
    "G17": "G17", "G18": "G18", "G19": "G19", "G20": "G20", "G21": "G21", "G28": "G28",
    "G28.1": "G28.1", "G30": "G30", "G30.1": "G30.1", "G38.2": "G38.2 Z-1 F100",
    "G38.3": "G38.3 Z-1 F100", "G38.4": "G38.4 Z-1 F100", "G38.5": "G38.5 Z-1 F100",
    "G40": "G40", "G43.1": "G43.1 Z1", "G49": "G49", "G53": "G53 G0 X1", "G54": "G54",
    "G55": "G55", "G56": "G56", "G57": "G57", "G58": "G58", "G59": "G59", "G61": "G61",
    "G80": "G80", "G90": "G90", "G91": "G91", "G91.1": "G91.1", "G92": "G92 X0",
    "G92.1": "G92.1", "G93": "G93 G1 X1 F60", "G94": "G94", "M0": "M0", "M1": "M1",
    "M2": "M2", "M3": "M3 S1000", "M4": "M4 S1000", "M5": "M5", "M8": "M8", "M9": "M9",
    "M30": "M30",
}


def test_the_profile_lists_what_grbl_accepts(driver: Path) -> None:
    profile = load_profile("grbl").writing
    assert profile.codes == frozenset(ACCEPTED)
    for code, line in ACCEPTED.items():
        assert run(driver, line + "\n", trace=False).replies == [(1, "ok")], code


def test_the_profile_carries_the_planner_model(tmp_path: Path) -> None:
    """The model's parameters, as a user sets them from `$$` in a profile of their own."""
    profile = load_profile("grbl").controller
    assert (profile.junction_deviation_mm, profile.accel_mm_s2, profile.lookahead,
            profile.baud, profile.block_rate, profile.steps_per_mm) == (0.01, 500.0, 16,
                                                                        115200, 400, 250.0)
    text = (ROOT / "gcode" / "builtin_profiles" / "grbl.yaml").read_text()
    mine = tmp_path / "mine.yaml"
    mine.write_text(text.replace("junction_deviation: 0.01mm", "junction_deviation: 0.02mm")
                    .replace("steps_per_mm: 250 ", "steps_per_mm: 80 "))
    own = load_profile(str(mine)).controller
    assert own.junction_deviation_mm == 0.02 and own.steps_per_mm == 80.0
    mine.write_text(text.replace("steps_per_mm: 250 ", "steps_per_mm: -3 "))
    with pytest.raises(UsageError, match="steps_per_mm.*from 0.001 to 10000000 steps/mm"):
        load_profile(str(mine))


def test_the_profile_refuses_what_grbl_refuses(driver: Path) -> None:
    """The profile's refuse list, and every other G and M code 0-99 (and the decimal forms of
    the codes Grbl has decimals of), are refused by Grbl and by the profile."""
    profile = load_profile("grbl").writing
    others = {f"{letter}{n}" for letter in "GM" for n in range(100)}
    others |= {f"G{n}.{k}" for n in (28, 30, 38, 43, 61, 64, 90, 91, 92) for k in range(1, 10)}
    refused = sorted((others | profile.refuse) - profile.codes)
    assert profile.refuse and profile.refuse <= set(refused)
    done = run(driver, "".join(code + "\n" for code in refused), trace=False)
    replies = dict(zip(refused, (reply for _, reply in done.replies), strict=True))
    assert all(reply.startswith("error:") for reply in replies.values()), replies
    assert {replies[code] for code in profile.refuse} == {"error:20"}
    assert not any(profile.accepts(code) for code in refused)


@pytest.mark.parametrize(("line", "code"), [("T1 M6", "M6"), ("G43 H1", "G43"),
                                            ("G43 Z15. H1", "G43")])
def test_tool_changes_are_refused_naming_the_line(tmp_path: Path, line: str,
                                                  code: str) -> None:
    program = tmp_path / "tool.nc"
    program.write_text(f"G21 G90\nG0 X0 Y0\n{line}\nG1 X1 F600\nG1 X2 Y0.1\nM2\n")
    result = CliRunner().invoke(cli, ["convert", str(program), "--profile", "grbl",
                                      "-o", str(tmp_path / "out.nc")])
    assert result.exit_code == 2
    col = line.index(code[0]) + 1
    assert f"tool.nc:3:{col}: '{code}': profile 'grbl' does not accept {code}" in result.output
    assert not (tmp_path / "out.nc").exists()


def test_a_tool_number_alone_passes(driver: Path, tmp_path: Path) -> None:
    program = tmp_path / "tool.nc"
    program.write_text("G21 G90\nT1\nG1 X1 F600\nG1 X2 Y0.1\nG1 X3 Y0.3\nM2\n")
    output = tmp_path / "out.nc"
    done = convert(program, output, BAND_MM, ["--profile", "grbl"])
    assert done.returncode == 0, done.stderr
    assert "\nT1\n" in output.read_text()
    assert run(driver, output, trace=False).errors == []


def spiral_arcs(quarters: int = 8) -> str:
    """Quarter arcs whose end radius is 0.02 mm off their start radius (r 5 mm): LinuxCNC
    takes them (its spiral tolerance), Grbl refuses them (error:33: more than 0.005 mm and
    0.1 %).  A G1 to each arc's start keeps Grbl where LinuxCNC is when it refuses one."""
    lines = ["G21 G90 G17", "G0 X5 Y0", "G1 Z-0.5 F300", "F1200"]
    for quarter in range(quarters):
        start, end = quarter * np.pi / 2, (quarter + 1) * np.pi / 2
        r0, r1 = 5.0 + 0.02 * quarter, 5.0 + 0.02 * (quarter + 1)
        lines.append(f"G1 X{r0 * np.cos(start):.4f} Y{r0 * np.sin(start):.4f}")
        lines.append(f"G3 X{r1 * np.cos(end):.4f} Y{r1 * np.sin(end):.4f} "
                     f"I{-r0 * np.cos(start):.4f} J{-r0 * np.sin(start):.4f}")
    return "\n".join([*lines, "G0 Z1", "M2"]) + "\n"


def test_arcs_grbl_refuses_run_once_converted(driver: Path, tmp_path: Path) -> None:
    original = tmp_path / "spiral.ngc"
    original.write_text(spiral_arcs())
    output = tmp_path / "spiral.grbl.ngc"
    done = convert(original, output, BAND_MM, ["--profile", "grbl"])
    assert done.returncode == 0, done.stderr
    refused = run(driver, original, trace=False).errors
    assert [reply for _, reply in refused] == ["error:33"] * 8
    converted = run(driver, output, trace=False)
    assert converted.errors == []
    reference = program_path(original)
    assert path_deviation(converted.planned_path, (reference.a, reference.b), SPACING_MM,
                          converted.feed_segments) <= BAND_MM + reference.arc_error_mm


# ------------------------------------------------------------------------- the samples
PROGRAMS = {
    "fusion_flower": ROOT / "samples" / "fusion_flower.nc",
    "pcb2gcode_iso": ROOT / "samples" / "pcb2gcode_iso.ngc",
    "sheetcam_laser": ROOT / "samples" / "sheetcam_laser.ngc",
}
FEEDS = {"own": None, "2400": 2400.0, "4000": 4000.0}


@dataclass(frozen=True)
class Case:
    original: GrblRun
    output: GrblRun
    original_text: str
    output_text: str


@pytest.fixture(scope="module")
def cases(driver: Path, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Case]:
    work = tmp_path_factory.mktemp("grbl")
    out = {}
    for name, source in PROGRAMS.items():
        text = grbl_valid(source.read_text(encoding="latin-1"))
        for label, feed in FEEDS.items():
            original = work / f"{name}-{label}.nc"
            original.write_text(text if feed is None else scale_feeds(text, feed),
                                encoding="latin-1")
            output = work / f"{name}-{label}.grbl.nc"
            done = convert(original, output, BAND_MM, ["--profile", "grbl"])
            assert done.returncode == 0, f"subtraj convert {original.name}: {done.stderr}"
            out[f"{name}-{label}"] = Case(run(driver, original), run(driver, output),
                                          original.read_text(encoding="latin-1"),
                                          output.read_text(encoding="latin-1"))
    return out


CASE_IDS = [f"{name}-{label}" for name in PROGRAMS for label in FEEDS]


def table(cases: dict[str, Case]) -> str:
    rows = ["case | original s | output s | ratio | blocks orig / out"]
    for key, case in cases.items():
        rows.append(f"{key} | {case.original.cycle_time_s:.3f} | {case.output.cycle_time_s:.3f}"
                    f" | {case.output.cycle_time_s / case.original.cycle_time_s:.4f} | "
                    f"{len(case.original.blocks)} / {len(case.output.blocks)}")
    return "\n".join(rows)


@pytest.mark.parametrize("key", CASE_IDS)
def test_every_line_is_accepted(cases: dict[str, Case], key: str) -> None:
    case = cases[key]
    assert case.original.errors == [], "the original, made Grbl-valid"
    assert case.output.errors == []
    assert case.output.summary["alarms"] == 0 and case.output.summary["rx_overflows"] == 0


@pytest.mark.parametrize("key", CASE_IDS)
def test_the_planned_path_stays_in_the_band(cases: dict[str, Case], key: str) -> None:
    """Both ways, cutting moves only: the band, plus Grbl's own chords of the original's
    arcs."""
    case = cases[key]
    original, output = case.original, case.output
    limit = BAND_MM + ARC_TOLERANCE_MM
    assert path_deviation(output.planned_path, original.planned_path, SPACING_MM,
                          output.feed_segments) <= limit
    assert path_deviation(original.planned_path, output.planned_path, SPACING_MM,
                          original.feed_segments) <= limit


@pytest.mark.parametrize("key", CASE_IDS)
def test_the_output_is_never_slower(cases: dict[str, Case], key: str) -> None:
    case = cases[key]
    assert case.output.cycle_time_s <= case.original.cycle_time_s + SLOWER_S, table(cases)


def test_short_segments_run_at_least_a_fifth_faster_at_4000(cases: dict[str, Case]) -> None:
    case = cases["fusion_flower-4000"]
    assert re.search(r"G1 X[-\d.]+ Y[-\d.]+ F4000\.0", case.output_text)
    assert case.output.cycle_time_s <= 0.8 * case.original.cycle_time_s, table(cases)
