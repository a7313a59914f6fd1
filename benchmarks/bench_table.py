"""Benchmark: servo tables of whole programs against LinuxCNC's planner, rs274 and limit3.

For every program (the samples/*.nc, *.ngc, *.tap a table takes, and the generated ones of
``tests/table_programs.py``: a 720-segment circle, a square, small pads, a long smooth
contour, the offsets-and-dwells program), at 100 mm/s and 1000 mm/s^2 per axis, 1 ms:

* ``subtraj convert PROG --to csv --tolerance 0.01mm --max-velocity 100mm/s --max-accel
  1000mm/s^2 --tool-table samples/tools.tbl`` (every length 0, as the LinuxCNC machine's), and
  the same at ``--tolerance 0.002mm`` (5x the accuracy);
* the time to convert (the command, best of 3), its ratio to ``rs274`` reading the
  program (best of 3), and the command's peak resident memory (``ru_maxrss``);
* each table's duration (its rows) and moving span (first to last period that moves, what
  a LinuxCNC run's cycle time counts), and its time at rest inside that span;
* LinuxCNC 2.9's planner on the original under ``G64 P0.01`` (its own G61/G64 lines
  commented out, a G61 among other words removed; ``benchmarks/machine/lcnc_runner.py``:
  one headless session for every program, real time): cycle time and time at rest; the
  ratio table / planner;
* the worst axis velocity and acceleration of the written rows, as ratios to the limits;
* the largest distance of a row from rs274's programmed path (machine coordinates; arcs as
  arcs) and of the path from the rows;
* the largest move ``limit3`` makes to a row (``tests/hal_client.py``: one halrun session a
  table).

A Markdown table on stdout; ``--json FILE`` writes everything.  Only one LinuxCNC or HAL
session runs on a machine at a time: where another holds the lock the benchmark waits
(``--wait`` s) and tries again.

Usage: ``python benchmarks/bench_table.py [PROG ...] [--no-samples] [--no-hal] [--json FILE]
[--keep DIR] [--timeout S] [--wait S]`` (from the project venv).  See docs/servo.md.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TypeVar

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks" / "machine"))
sys.path.insert(0, str(ROOT / "tests"))

import lcnc_client  # noqa: E402
import rs274_client  # noqa: E402
import table_check  # noqa: E402
from table_programs import GENERATED  # noqa: E402

from subtraj.core.motion import axis_limits, limit_ratios  # noqa: E402

import hal_client  # noqa: E402

SUFFIXES = (".nc", ".ngc", ".tap")
PERIOD_S = 0.001
VELOCITY = 100.0
ACCEL = 1000.0
BAND_MM = 0.01
FINE_MM = 0.002
T = TypeVar("T")
#: G61 / G61.1 (exact stop, exact path), as a word of a line.
EXACT_STOP = re.compile(r"G0*61(?:\.1)?(?![0-9.])", re.IGNORECASE)
TABLE_OPTIONS = ["--to", "csv", "--max-velocity", f"{VELOCITY:g}mm/s", "--max-accel",
                 f"{ACCEL:g}mm/s^2", "--tool-table", str(rs274_client.TOOLS)]


#: Runs the command given, and writes its peak resident memory (KiB) and wall time (s) to
#: the file named first.  A child's ``ru_maxrss`` starts at its parent's (Linux counts the
#: memory it forked from): a small launcher keeps that floor low (about 10 MiB).
LAUNCHER = """import resource, subprocess, sys, time
started = time.perf_counter()
code = subprocess.call(sys.argv[2:])
seconds = time.perf_counter() - started
with open(sys.argv[1], "w") as out:
    out.write(f"{resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss} {seconds:.6f}")
sys.exit(code)
"""


@dataclass(frozen=True)
class Measured:
    """A command run ``count`` times: its least wall time (s), its largest peak resident
    memory (MiB, ``ru_maxrss``), and the last run's exit code and output."""

    seconds: float
    peak_mib: float
    returncode: int
    stdout: str
    stderr: str


def measured(command: list[str], count: int, env: dict[str, str] | None = None,
             cwd: Path | None = None) -> Measured:
    """Run ``command`` ``count`` times, each through :data:`LAUNCHER`."""
    seconds, peak = math.inf, 0.0
    with tempfile.TemporaryDirectory(prefix="bench-table-run-") as tmp:
        usage = Path(tmp) / "usage"
        for _ in range(count):
            done = subprocess.run([sys.executable, "-c", LAUNCHER, str(usage), *command],
                                  capture_output=True, text=True, encoding="latin-1", env=env,
                                  cwd=cwd, timeout=900)
            kib, took = usage.read_text().split()
            seconds, peak = min(seconds, float(took)), max(peak, int(kib) / 1024.0)
    return Measured(seconds, peak, done.returncode, done.stdout, done.stderr)


def waiting(what: str, wait_s: float, run: Callable[[], T]) -> T:
    """``run()``, tried again every 10 s while another LinuxCNC/HAL session holds the
    machine (for at most ``wait_s``)."""
    deadline = time.monotonic() + wait_s
    while True:
        busy = lcnc_client.LOCKFILE.exists()
        if not busy:
            try:
                return run()
            except (lcnc_client.MachineBusy, hal_client.HalUnavailable) as why:
                if time.monotonic() > deadline:
                    raise
                print(f"bench_table: {what}: {why}; waiting", file=sys.stderr)
        elif time.monotonic() > deadline:
            raise lcnc_client.MachineBusy(f"{lcnc_client.LOCKFILE} stayed for {wait_s:.0f} s")
        time.sleep(10.0)


def table_metrics(table: table_check.Table, path: rs274_client.MachinePath
                  ) -> dict[str, object]:
    rows = table.rows_mm
    ratios = limit_ratios(rows, PERIOD_S, axis_limits(VELOCITY, ACCEL, axes=3))
    moving = np.abs(np.diff(rows, axis=0)).max(axis=1) > table_check.MOVE_EPS_MM
    span = table_check.moving_span_s(rows, PERIOD_S)
    index = np.flatnonzero(moving)
    rest = int(np.count_nonzero(~moving[index[0]:index[-1] + 1])) if len(index) else 0
    a, b = path.segments()
    # rs274 prints no point of a NURBS curve: its rows, and the next move's, are not measured
    known = path.on_known_path(table.lines)
    to_path, _, to_rows, _ = table_check.deviations(rows, a, b, known)
    return {"rows": len(rows), "duration_s": len(rows) * PERIOD_S, "moving_s": span,
            "rest_s": rest * PERIOD_S, "velocity_ratio": float(ratios.velocity.max()),
            "accel_ratio": float(ratios.accel.max()), "within": bool(ratios.within),
            "dev_rows_to_path_mm": to_path, "dev_path_to_rows_mm": to_rows}


def under_path_mode(text: str, mode: str) -> str:
    """``text`` under the path mode ``mode`` throughout (``lcnc_client.with_path_mode``);
    where that refuses a G61/G61.1 sharing its line with other words (pycam's ``G40 G49 G54
    G61``), without those words."""
    try:
        return lcnc_client.with_path_mode(text, mode)
    except ValueError:
        return lcnc_client.with_path_mode(EXACT_STOP.sub("", text), mode)


def prepare(program: Path, work: Path, row: dict[str, object]) -> Path | None:
    """Convert ``program`` at both tolerances, time it and rs274; the G64 P0.01 program
    for LinuxCNC (None: no row, ``row['skipped']`` says why)."""
    home = work / "home"
    tables: dict[str, object] = {}
    script = Path(sys.executable).with_name("subtraj")
    for name, band in (("table", BAND_MM), ("fine", FINE_MM)):
        out = work / f"{name}.csv"
        done = measured([str(script), "convert", str(program), "-o", str(out), "--tolerance",
                         f"{band:g}mm", *TABLE_OPTIONS], 3 if name == "table" else 1)
        if done.returncode != 0:
            row["skipped"] = f"refused: {done.stderr.strip().splitlines()[-1][-160:]}"
            return None
        if name == "table":
            row["convert_s"], row["convert_peak_mib"] = done.seconds, done.peak_mib
        tables[name] = table_check.read_table(out.read_text(encoding="latin-1"))
    read = measured(rs274_client.command(program), 3, env=rs274_client.environment(home),
                    cwd=home)
    assert read.returncode == 0, f"rs274 rejected {program.name}:\n{read.stdout[-2000:]}"
    # the path from the program with its lines numbered (rs274 then names each call's line)
    numbered = work / f"numbered{program.suffix}"
    numbered.write_text(rs274_client.numbered(program.read_text(encoding="latin-1")),
                        encoding="latin-1")
    path = rs274_client.machine_path(rs274_client.run(numbered, home))
    row["rs274_s"] = read.seconds
    for name, table in tables.items():
        assert isinstance(table, table_check.Table)
        row[name] = table_metrics(table, path)
    text = program.read_text(encoding="latin-1")
    inch = lcnc_client.program_units_inch(text)
    planned = work / f"{program.stem}.p.ngc"
    try:
        planned.write_text(under_path_mode(
            text, f"G64 P{lcnc_client.band_word(BAND_MM, inch)}"), encoding="latin-1")
    except ValueError as exc:
        row["lcnc_skipped"] = f"path mode: {exc}"
        return None
    return planned


def play(table_csv: Path) -> float:
    table = table_check.read_table(table_csv.read_text(encoding="latin-1"))
    playback = hal_client.play(table.rows_mm, period_s=PERIOD_S, max_velocity_mm_s=VELOCITY,
                               max_accel_mm_s2=ACCEL)
    if not playback.complete:
        raise RuntimeError(f"{table_csv}: the streamer ran dry or skipped rows")
    return playback.moved_mm


def fmt(value: object, spec: str, scale: float = 1.0) -> str:
    if isinstance(value, (int, float)) and math.isfinite(value):
        return format(value * scale, spec)
    return "–"


def markdown(rows: list[dict[str, object]]) -> str:
    head = ["program", "rows", "convert s", "÷ rs274", "peak MiB", "table s", "LinuxCNC P0.01 s",
            "table ÷ LinuxCNC", "rest table / LinuxCNC s", "2 µm table s", "2 µm ÷ LinuxCNC",
            "worst v / a", "dev rows→path / path→rows µm", "limit3 µm (10 / 2 µm)"]
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row in rows:
        if "skipped" in row:
            out.append(f"| {row['program']} | {row['skipped']} |" + " |" * (len(head) - 2))
            continue
        table, fine = row["table"], row["fine"]
        assert isinstance(table, dict) and isinstance(fine, dict)
        cycle = row.get("lcnc_cycle_s", math.nan)
        assert isinstance(cycle, float)
        out.append("| " + " | ".join([
            str(row["program"]), str(table["rows"]), fmt(row["convert_s"], ".2f"),
            fmt(float(row["convert_s"]) / float(row["rs274_s"]), ".1f"),  # type: ignore[arg-type]
            fmt(row["convert_peak_mib"], ".0f"),
            fmt(table["moving_s"], ".3f"), fmt(cycle, ".3f"),
            fmt(table["moving_s"] / cycle - 1.0, "+.2%"),
            f"{fmt(table['rest_s'], '.3f')} / {fmt(row.get('lcnc_rest_s'), '.3f')}",
            fmt(fine["moving_s"], ".3f"), fmt(fine["moving_s"] / cycle - 1.0, "+.2%"),
            f"{fmt(table['velocity_ratio'], '.3f')} / {fmt(table['accel_ratio'], '.3f')}",
            f"{fmt(table['dev_rows_to_path_mm'], '.2f', 1e3)} / "
            f"{fmt(table['dev_path_to_rows_mm'], '.2f', 1e3)}",
            f"{fmt(row.get('limit3_mm'), '.2f', 1e3)} / "
            f"{fmt(row.get('limit3_fine_mm'), '.2f', 1e3)}",
        ]) + " |")
    return "\n".join(out)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("programs", nargs="*", type=Path, help="more G-code programs")
    parser.add_argument("--no-samples", action="store_true", help="only the programs given")
    parser.add_argument("--no-hal", action="store_true", help="no limit3 playback")
    parser.add_argument("--json", type=Path, help="write the rows (all metrics) here")
    parser.add_argument("--keep", type=Path, help="keep programs, tables and runs here")
    parser.add_argument("--timeout", type=float, default=900.0, help="s per LinuxCNC program")
    parser.add_argument("--wait", type=float, default=3600.0,
                        help="s to wait for another LinuxCNC/HAL session to end")
    args = parser.parse_args()
    for reason in (rs274_client.unavailable(), lcnc_client.unavailable()
                   if not lcnc_client.LOCKFILE.exists() else None):
        if reason is not None:
            print(f"bench_table: cannot run: {reason}", file=sys.stderr)
            return 2
    with tempfile.TemporaryDirectory(prefix="bench-table-") as tmp:
        work = args.keep.resolve() if args.keep else Path(tmp)
        work.mkdir(parents=True, exist_ok=True)
        programs: list[Path] = [] if args.no_samples else sorted(
            p for p in (ROOT / "samples").iterdir() if p.suffix.lower() in SUFFIXES)
        for name, make in () if args.no_samples else GENERATED.items():
            generated = work / f"{name}.ngc"
            generated.write_text(make().text)
            programs.append(generated)
        programs += [p.resolve() for p in args.programs]
        rows: list[dict[str, object]] = []
        queue: list[tuple[dict[str, object], Path]] = []
        for index, program in enumerate(programs):
            sub = work / f"{index:02d}-{program.stem}"
            sub.mkdir(exist_ok=True)
            row: dict[str, object] = {"program": program.name, "path": str(program),
                                      "work": str(sub)}
            planned = prepare(program, sub, row)
            if planned is not None:
                queue.append((row, planned))
            rows.append(row)
            print(f"bench_table: {program.name} prepared", file=sys.stderr)
        started = time.time()
        results = waiting("LinuxCNC", args.wait, lambda: lcnc_client.run_programs(
            [p for _, p in queue], work / "runs", timeout_s=args.timeout))
        session_s = time.time() - started
        for (row, _), run in zip(queue, results, strict=True):
            row["lcnc"] = run
            row["lcnc_cycle_s"] = lcnc_client.number(run, "cycle_time_s")
            row["lcnc_rest_s"] = lcnc_client.number(run, "standstill_time_s")
        if not args.no_hal and hal_client.unavailable() is None:
            for row, _ in queue:
                sub = Path(str(row["work"]))
                row["limit3_mm"] = waiting("limit3", args.wait, lambda sub=sub:
                                           play(sub / "table.csv"))
                row["limit3_fine_mm"] = waiting("limit3", args.wait, lambda sub=sub:
                                                play(sub / "fine.csv"))
    print(markdown(rows))
    machine = subprocess.run(["uname", "-srm"], capture_output=True, text=True).stdout.strip()
    print(f"\n({machine}; one LinuxCNC session of {session_s:.0f} s for {len(queue)} "
          f"program{'' if len(queue) == 1 else 's'}; "
          "table s = first to last period that moves, as LinuxCNC's cycle time; rest = "
          "periods at rest inside it)")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1, default=float) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
