"""The scan before the work: refusals found first (and counted), the program end, checksums
and line lengths as the profile's controller reads them, moves left verbatim reported with
why, axes beyond XYZ, the output's size, and the up-front limit on the work."""

from __future__ import annotations

import io
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from subtraj.cli.main import cli
from subtraj.cli.sizes import size_warning
from subtraj.core.errors import InputError
from subtraj.core.job import make_job
from subtraj.core.units import plain
from subtraj.gcode.scan import COUNT_LINES, LineRules, scan_gcode
from subtraj.gcode.settings import make_settings

SUBTRAJ = shutil.which("subtraj") or os.path.join(os.path.dirname(sys.executable), "subtraj")
RS274 = shutil.which("rs274")
needs_rs274 = pytest.mark.skipif(RS274 is None, reason="LinuxCNC's rs274 is not installed")


def _run(tmp_path: Path, text: str, *args: str, name: str = "p.ngc") -> tuple[int, str, Path]:
    """Convert ``text`` through the installed command: (exit status, stderr, output path)."""
    program = tmp_path / name
    program.write_text(text, encoding="latin-1")
    out = tmp_path / "out.ngc"
    done = subprocess.run([SUBTRAJ, "convert", name, "-o", out.name, *args], cwd=tmp_path,
                          capture_output=True, text=True, timeout=120)
    return done.returncode, done.stderr, out


def _invoke(tmp_path: Path, text: str, *args: str) -> tuple[int, str, Path]:
    """The same through click's runner (in this process, in ``tmp_path``)."""
    (tmp_path / "p.ngc").write_text(text, encoding="latin-1")
    with pytest.MonkeyPatch.context() as patch:
        patch.chdir(tmp_path)
        result = CliRunner().invoke(cli, ["convert", "p.ngc", "-o", "out.ngc", *args])
    return result.exit_code, result.output, tmp_path / "out.ngc"


def _circle(count: int, words: str = "", radius: float = 5.0) -> list[str]:
    t = np.linspace(0.0, 2.0 * np.pi, count, endpoint=False)
    return [f"G1 X{radius * np.cos(a):.4f} Y{radius * np.sin(a):.4f}{words}" for a in t]


HEAD = ["G21 G90 G17", "G0 X5 Y0 Z1", "G1 Z0 F600"]


# ------------------------------------------------------------------------- fail fast
def test_a_refused_line_is_found_before_any_curve_is_fitted(tmp_path: Path,
                                                            monkeypatch: pytest.MonkeyPatch
                                                            ) -> None:
    import subtraj.gcode.program as program

    def no_work(*args: object, **kwargs: object) -> None:
        raise AssertionError("a curve was fitted before the refusal")

    monkeypatch.setattr(program, "run_pipeline", no_work)
    text = "\n".join([*HEAD, *_circle(3000), "G41 X1", "M2"]) + "\n"
    status, output, out = _invoke(tmp_path, text)
    assert status == 2
    assert output.startswith("p.ngc:3004:1: 'G41': G41 cutter radius compensation")
    assert not out.exists()


def test_the_first_refusal_says_how_many_more_follow(tmp_path: Path) -> None:
    text = "\n".join([*HEAD, "G1 X1", "G41 X2", "G1 X3", "M123", "G0 X1..2", "M2"]) + "\n"
    status, stderr, out = _run(tmp_path, text)
    assert status == 2
    assert stderr.splitlines() == [
        "p.ngc:5:1: 'G41': G41 cutter radius compensation is not supported (the path must "
        "be the tool centre) (and 2 more refused lines)"]
    assert not out.exists()


def test_the_count_stops_as_far_after_the_first_as_the_first_is_from_the_start() -> None:
    lines = [*HEAD, "G41 X2", *(["G1 X1", "G4 P0"] * COUNT_LINES), "M123", "M2"]
    scan = scan_gcode(io.BytesIO("\n".join(lines).encode()), name="p.ngc",
                      keep=lambda item: None)
    assert scan.first is not None and scan.first.line == 4
    assert (scan.refusals, scan.complete) == (1, False)
    assert scan.scanned_to == 4 + COUNT_LINES  # line by line here: it stops right there
    near = [*HEAD, "G41 X2", *(["G1 X1"] * 100), "M123", "M2"]
    scan = scan_gcode(io.BytesIO("\n".join(near).encode()), name="p.ngc",
                      keep=lambda item: None)
    assert (scan.refusals, scan.complete, scan.scanned_to) == (2, True, 106)
    assert [err.line for err in scan.refused or []] == [4, 105]


def test_items_are_kept_up_to_the_first_refusal_only() -> None:
    kept: list[object] = []
    scan = scan_gcode(io.BytesIO(b"G21\nG0 X1\nM123\nG0 X2\n"), name="p.ngc", keep=kept.append)
    assert [getattr(item, "text", None) for item in kept] == ["G21", "G0 X1"]
    assert scan.first is not None and (scan.first.line, scan.first.col) == (3, 1)


# ---------------------------------------------------------------- dialect to the letter
def _checksummed(text: str) -> str:
    xor = 0
    for byte in text.encode():
        xor ^= byte
    return f"{text}*{xor}"


def test_checksums_are_refused_for_linuxcnc_and_grbl_and_read_by_generic(tmp_path: Path
                                                                         ) -> None:
    text = "\n".join([*HEAD, _checksummed("G1 X1 Y1"), "G1 X2", "M2"]) + "\n"
    for profile in ("linuxcnc", "grbl"):
        status, stderr, _ = _run(tmp_path, text, "--profile", profile)
        assert status == 2
        assert stderr.startswith("p.ngc:4:9: bad character '*' used: a '*NN' checksum"), stderr
    status, stderr, out = _run(tmp_path, text, "--profile", "generic")
    assert status == 0, stderr
    assert "*" not in out.read_text()


def test_a_line_longer_than_the_controller_reads_is_refused_as_it_is_read(tmp_path: Path
                                                                          ) -> None:
    long = "G1 X1 (" + "a" * 245 + ")"  # 253 characters: rs274 says 'Command too long'
    status, stderr, _ = _run(tmp_path, "\n".join([*HEAD, long, "M2"]) + "\n")
    assert (status, stderr.splitlines()[0]) == (
        2, "p.ngc:4:253: line too long: more than 252 characters")
    status, _, _ = _run(tmp_path, "\n".join([*HEAD, long[:-2] + ")", "M2"]) + "\n")
    assert status == 0


def test_input_without_line_ends_is_refused_within_the_line_limit(tmp_path: Path) -> None:
    """Bounded by the limit, not by the input: a 64 MiB run of one byte, under 400 MiB of
    address space."""
    program = tmp_path / "zero.ngc"
    with open(program, "wb") as handle:
        handle.truncate(64 << 20)  # sparse: 64 MiB of NUL
    code = ("import resource, sys; resource.setrlimit(resource.RLIMIT_AS, (400 << 20, 400 << 20));"
            "from subtraj.cli.main import main; sys.argv = ['subtraj'] + sys.argv[1:]; main()")
    done = subprocess.run([sys.executable, "-c", code, "convert", str(program), "-o",
                           str(tmp_path / "o.ngc")], capture_output=True, text=True,
                          timeout=120, env={**os.environ, "SUBTRAJ_JIT": "0",
                                            "OPENBLAS_NUM_THREADS": "1"})
    assert done.returncode == 2, done.stderr
    assert done.stderr.strip() == f"{program}:1:253: line too long: more than 252 characters"


def test_a_quoted_line_is_cut(tmp_path: Path) -> None:
    profile = tmp_path / "wide.yaml"
    profile.write_text("name: wide\nmax_line_length: null\n")
    status, stderr, _ = _run(tmp_path, "G21\nG1 F1 X1 M" + "9" * 5000 + "\nM2\n",
                             "--profile", str(profile))
    assert status == 2
    assert len(stderr) < 300, stderr
    assert "... (5001 characters)" in stderr


def test_a_missing_program_end_is_a_warning_where_the_controller_wants_one(tmp_path: Path
                                                                           ) -> None:
    text = "\n".join([*HEAD, *_circle(50)]) + "\n"
    status, stderr, out = _run(tmp_path, text)
    assert status == 0 and out.exists()
    assert "p.ngc:53: warning: the program has no end (M2, M30 or a closing '%')" in stderr
    status, stderr, _ = _run(tmp_path, text, "--profile", "grbl")
    assert status == 0 and "no end" not in stderr
    for ending in ("M2", "M30"):
        status, stderr, _ = _run(tmp_path, text + ending + "\n")
        assert status == 0 and "no end" not in stderr
    status, stderr, _ = _run(tmp_path, "%\n" + text + "%\n")
    assert status == 0 and "no end" not in stderr


# ------------------------------------------------------------ axes beyond XYZ, verbatim
def test_constant_rotary_words_are_smoothed_and_changing_ones_left_alone(tmp_path: Path
                                                                         ) -> None:
    body = _circle(400, " A0.0")
    text = "\n".join(["G21 G90", "G0 X5 Y0 Z1 A0.0", "G1 Z0 F600", *body, "G1 X0 Y0 A10",
                      "G1 X1 Y0 A10", "G1 X2 B1", "M2"]) + "\n"
    status, stderr, out = _run(tmp_path, text)
    assert status == 0, stderr
    lines = stderr.splitlines()
    assert lines[:3] == [
        "p.ngc: 2 feed moves left verbatim:",
        "p.ngc:404: 2 moves: it moves an axis beyond X Y Z (A B C U V W)",
        lines[2]] and lines[2].startswith("subtraj: p.ngc: 407 lines, 5 verbatim, 2 runs")
    written = out.read_text().splitlines()
    assert "G1 X0 Y0 A10" in written and "G1 X2 B1" in written
    assert len(written) < 200  # 400 moves in A0.0 became blocks


def test_a_program_that_nothing_smooths_says_so(tmp_path: Path) -> None:
    body = [f"G1 X{i * 0.1:.1f} A{i}" for i in range(1, 30)]
    status, stderr, _ = _run(tmp_path, "\n".join(["G21 G90", "G0 X0 Y0 Z0 A0", "G1 F100",
                                                  *body, "M2"]) + "\n")
    assert status == 0
    assert stderr.splitlines()[:2] == [
        "p.ngc: nothing was smoothed: every feed move left verbatim:",
        "p.ngc:4: 29 moves: it moves an axis beyond X Y Z (A B C U V W)"]


def test_every_reason_a_feed_move_is_left_alone_is_counted(tmp_path: Path) -> None:
    text = "\n".join(["G21 G90", "G1 X1 F100", "G0 X0 Y0 Z0", "G1 X1 M8", "G1 X2 G4 P1",
                      "/G1 X3", "G1 X4 A1", "G53 G1 X5", "G0 X0 Y0 Z0", "G1 X6 Y1",
                      "M2"]) + "\n"
    status, stderr, _ = _run(tmp_path, text)
    assert status == 0, stderr
    assert stderr.splitlines()[:8] == [
        "p.ngc: 6 feed moves left verbatim:",
        "p.ngc:2: 1 move: the start is not known (program start, tool change, G28, G92, ...)",
        "p.ngc:4: 1 move: M codes or an active comment on the line",
        "p.ngc:5: 1 move: other G codes on the line",
        "p.ngc:6: 1 move: a '/' block-delete line",
        "p.ngc:7: 1 move: it moves an axis beyond X Y Z (A B C U V W)",
        "p.ngc:8: 1 move: a move in machine coordinates (G53)",
        stderr.splitlines()[7]]


def test_rotary_positions_are_forgotten_where_the_controller_decides_them() -> None:
    from subtraj.gcode.interpreter import interpret

    lines = ["G21 G90 G1 F100", "G0 X0 Y0 Z0 A5", "G1 X1 A5", "M6 T1", "G0 X0 Y0 Z0",
             "G1 X1 A5", "G1 X2 A5", "G92 A0", "G1 X3 A0", "G91", "G1 X1 A0", "G90 G55",
             "G0 X0 Y0 Z0", "G1 X1 A0"]
    kinds = [type(event).__name__[0] for event in interpret(lines, name="p.ngc")]
    # M6 and G55 make A unknown: its next word moves it; G92 A0 too, and only A
    assert "".join(kinds) == "PPFPPPFPPPFPPP"


# ------------------------------------------------------------------ size and the limit
def test_the_summary_states_the_output_size_and_ratio(tmp_path: Path) -> None:
    text = "\n".join([*HEAD, *_circle(200), "M2"]) + "\n"
    status, stderr, out = _run(tmp_path, text)
    size, source = out.stat().st_size, (tmp_path / "p.ngc").stat().st_size
    assert status == 0
    ratio = f"{size / source:.3g}x the input"
    assert stderr.rstrip().endswith(f", output {size / 1000:.1f} kB ({ratio})"), stderr


def test_an_output_far_bigger_than_its_input_is_warned_about(tmp_path: Path) -> None:
    points = tmp_path / "p.csv"
    points.write_text("x,y\n0,0\n10,0\n10,10\n")
    out = tmp_path / "o.ngc"
    done = subprocess.run([SUBTRAJ, "convert", str(points), "--feed", "60mm/min",
                           "--chord-error", "1um", "-o", str(out)],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0
    ratio = out.stat().st_size / points.stat().st_size
    assert ratio > 50
    warning = [line for line in done.stderr.splitlines() if "warning: the output is" in line]
    assert warning == [f"{points}: warning: the output is {out.stat().st_size / 1e3:.1f} kB, "
                       f"{plain(ratio)}x its input: without --chord-error the moves at one "
                       "feed are written as blocks as long as the band allows; or a longer "
                       "--period"]


def test_a_servo_table_is_warned_about_by_its_size_alone(tmp_path: Path) -> None:
    """A table is as long as its motion lasts: many times its input is what was asked for."""
    points = tmp_path / "p.csv"
    points.write_text("x,y\n0,0\n10,0\n10,10\n")
    out = tmp_path / "o.csv"
    done = subprocess.run([SUBTRAJ, "convert", str(points), "--feed", "60mm/min", "-o",
                           str(out)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0 and out.stat().st_size > 50 * points.stat().st_size
    assert "warning" not in done.stderr
    settings = make_settings("points", to="csv")
    assert size_warning("p.csv", settings, 20, 10**6, warn_bytes=10**7) is None
    assert size_warning("p.csv", settings, 20, 2 * 10**7, warn_bytes=10**7) == (
        "p.csv: warning: the output is 20.0 MB, one row per servo period: a longer --period "
        "writes fewer rows; G-code output (-o FILE.ngc) writes blocks as long as the band "
        "allows, which the controller's planner samples")


def test_work_beyond_the_limit_is_refused_before_it_starts(tmp_path: Path) -> None:
    helix = "G21 G90\nG0 X0 Y0\nG1 X1 F100\nG2 X1 Y0 I1 J0 P100000\nM2\n"
    status, stderr, out = _run(tmp_path, helix)
    assert status == 2 and not out.exists()
    assert stderr.strip() == (
        "p.ngc: its feed moves (628320 mm) take 376,991,718 servo periods of 1 ms at their "
        "feed (4.4 days): that many servo points to compute; the limit is 100,000,000 "
        "(--max-steps N raises it)")
    small = "G21 G90\nG0 X0 Y0\nG1 X1 F600\nG1 X101\nM2\n"  # 101 mm at 10 mm/s
    assert _run(tmp_path, small, "--max-steps", "10101")[0] == 0
    status, stderr, _ = _run(tmp_path, small, "--max-steps", "10099")
    assert status == 2
    assert "take 10,100 servo periods of 1 ms at their feed (10.1 s)" in stderr


def test_the_scan_sums_arc_lengths_and_periods() -> None:
    program = b"G21 G90\nG0 X0 Y0 Z0\nG1 X10 F600\nG3 X10 Y0 Z3 I0 J2 P2\nM2\n"
    job = make_job("gcode", period_s=0.01, feed_mm_min=60.0)  # 1 mm/s: a period is 0.01 mm
    scan = scan_gcode(io.BytesIO(program), name="p.ngc", keep=lambda item: None, job=job)
    helix = np.hypot(2 * 2 * np.pi * 2.0, 3.0)
    assert scan.feed_mm == pytest.approx(10.0 + helix, rel=1e-12)
    assert scan.feed_periods == pytest.approx((10.0 + helix) / 0.01, rel=1e-12)
    assert scan.ended and scan.first is None


def test_a_dialect_marks_long_lines_over_any_other_error() -> None:
    scan = scan_gcode(io.BytesIO(b"G21\nG0 X1 " + b"Q" * 20 + b"\n"), name="p.ngc",
                      rules=LineRules(max_line=10), keep=lambda item: None)
    assert scan.first is not None
    assert (scan.first.line, scan.first.col) == (2, 11)
    assert isinstance(scan.first, InputError)


# ------------------------------------------------------------------------ with rs274
def _rs274(program: Path, home: Path) -> tuple[str, str]:
    assert RS274 is not None
    home.mkdir(exist_ok=True)
    done = subprocess.run([RS274, "-g", str(program)], capture_output=True, text=True,
                          encoding="latin-1", timeout=60, stdin=subprocess.DEVNULL,
                          env={**os.environ, "HOME": str(home)})
    return done.stdout, done.stderr


REFUSED = [
    "G1 X1 F100\nG0 G1 X2", "G1 F100 X1\nG1 X2 Y2 (a", "G1 F100 X1\nG1 X2*44",
    "G1 F100 X1\nG2 X5 R1", "G1 F100 X1\nM123", "G1 F100 X1\nG1 X1..2",
    "G1 F100 X1\nG1 X3 (" + "a" * 250 + ")", "G1 X1 F100\nG1 X2 Y2 I1",
]


@needs_rs274
@pytest.mark.parametrize("body", REFUSED)
def test_refusals_agree_with_rs274_on_the_line(tmp_path: Path, body: str) -> None:
    lines = ["G21 G90", "G0 X5 Y0 Z0", "G1 F100", *_circle(40), *body.split("\n"), "M2"]
    program = tmp_path / "p.ngc"
    program.write_text("\n".join(lines) + "\n")
    _, report = _rs274(program, tmp_path / "home")
    status, stderr, _ = _run(tmp_path, "\n".join(lines) + "\n")
    assert status == 2
    ours = re.search(r"p\.ngc:(\d+):", stderr)
    assert ours is not None, stderr
    rows = [row for row in report.splitlines() if row.strip() and row.strip() != "executing"]
    assert len(rows) >= 2, report
    # rs274 quotes the line it stopped at (cut where it stopped reading a long one)
    assert lines[int(ours.group(1)) - 1].startswith(rows[1].strip()), (report, stderr)


@needs_rs274
@pytest.mark.parametrize("ending", ["M2\n", "M30\n", "", "%\n"])
def test_program_end_and_feeds_agree_with_rs274(tmp_path: Path, ending: str) -> None:
    start = "%\n" if ending == "%\n" else ""
    text = start + "\n".join([*HEAD, *_circle(60), "G1 X0 Y0 F333.33", "G1 X1 Y1 F250.342326",
                              *_circle(30), ""]) + ending
    program = tmp_path / "p.ngc"
    program.write_text(text)
    canon_in, report_in = _rs274(program, tmp_path / "home")
    status, stderr, out = _run(tmp_path, text)
    assert status == 0, stderr
    canon_out, report_out = _rs274(out, tmp_path / "home")
    rs274_no_end = "File ended with no percent sign or program end" in report_in
    assert rs274_no_end == ("warning: the program has no end" in stderr)
    assert rs274_no_end == ("File ended with no percent sign" in report_out)
    feeds = re.compile(r"SET_FEED_RATE\(([-0-9.]+)\)")
    assert set(feeds.findall(canon_out)) == set(feeds.findall(canon_in))


def test_the_metrics_report_lists_the_moves_left_alone(tmp_path: Path) -> None:
    import json

    text = "\n".join(["G21 G90", "G0 X5 Y0 Z1 A0", "G1 Z0 F600", *_circle(100, " A0"),
                      "G1 X0 Y0 A10", "G1 X3 M8", "M2"]) + "\n"
    status, stderr, _ = _run(tmp_path, text, "--metrics", "m.json")
    assert status == 0, stderr
    report = json.loads((tmp_path / "m.json").read_text())
    assert report["left_alone"] == [
        {"reason": "it moves an axis beyond X Y Z (A B C U V W)", "moves": 1,
         "first_line": 104},
        {"reason": "M codes or an active comment on the line", "moves": 1, "first_line": 105}]
