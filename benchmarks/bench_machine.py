"""Benchmark: subtraj's G-code output on LinuxCNC 2.9's real trajectory planner.

For every program (the project's samples/*.nc, *.ngc, *.tap that convert, and any given on
the command line), three runs in ONE headless LinuxCNC session
(``benchmarks/machine/lcnc_runner.py``; 1 ms servo, 100 mm/s, 1000 mm/s^2, the 2.9
ARC_BLEND defaults):

* ``G64``: the original under plain G64 (its own G61/G64 lines commented out; the startup
  code sets G64);
* ``G64 P``: the original under ``G64 P<band>`` (program units; inserted after its units
  line);
* ``subtraj``: ``subtraj convert PROG --tolerance <band>`` with the defaults, as written.

Per run: cycle time (first to last servo period in which the tool moved), the largest
distance of a cutting sample from the ORIGINAL's programmed feed path, the share of cutting
time below 95 % of the programmed feed, and the planner queue's minimum depth / polls with
an empty queue (mid-program, outside deliberate waits).  A Markdown table on stdout;
``--json FILE`` writes everything.  Machine time is real time: the samples take about
six minutes.

Usage: ``python benchmarks/bench_machine.py [PROG ...] [--no-samples] [--band 0.01]
[--json FILE] [--keep DIR] [--timeout S]`` (from the project venv; the runner itself runs
under /usr/bin/python3).  See docs/machine.md.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks" / "machine"))

import lcnc_analysis  # noqa: E402
import lcnc_client  # noqa: E402

from subtraj.core.errors import SubtrajError  # noqa: E402

SUFFIXES = (".nc", ".ngc", ".tap")
VARIANTS = ("G64", "G64 P", "subtraj")


def prepare(program: Path, work: Path, band_mm: float) -> tuple[dict[str, Path], str | None]:
    """The three programs of one row, or the reason there is no row."""
    text = program.read_text(encoding="latin-1")
    stem = program.stem
    inch = lcnc_client.program_units_inch(text)
    files = {"G64": work / f"{stem}.g64.ngc", "G64 P": work / f"{stem}.p.ngc",
             "subtraj": work / f"{stem}.subtraj.ngc"}
    try:
        files["G64"].write_text(lcnc_client.with_path_mode(text, ""), encoding="latin-1")
        files["G64 P"].write_text(lcnc_client.with_path_mode(
            text, f"G64 P{lcnc_client.band_word(band_mm, inch)}"), encoding="latin-1")
    except ValueError as exc:
        return files, f"path mode: {exc}"
    done = lcnc_client.convert(program, files["subtraj"], band_mm)
    if done.returncode != 0:
        return files, f"subtraj convert failed: {done.stderr.strip()[-300:]}"
    return files, None


def fmt(value: object, spec: str, scale: float = 1.0) -> str:
    if isinstance(value, (int, float)) and math.isfinite(value):
        return format(value * scale, spec)
    return "–"


def markdown(rows: list[dict[str, object]], band_mm: float) -> str:
    head = ["program", "cycle G64 s", f"cycle G64 P{band_mm:g} s", "cycle subtraj s",
            "subtraj vs P", "dev G64 / P / subtraj µm", "below95 G64 / P / subtraj",
            "q_min/starved G64 · P · subtraj"]
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row in rows:
        if "skipped" in row:
            out.append(f"| {row['program']} | skipped: {row['skipped']} |" + " |" * 6)
            continue
        runs = row["runs"]
        assert isinstance(runs, dict)
        cyc = [lcnc_client.number(runs[v], "cycle_time_s") for v in VARIANTS]
        ratio = cyc[2] / cyc[1] - 1.0
        out.append("| " + " | ".join([
            str(row["program"]),
            *(fmt(c, ".3f") for c in cyc),
            fmt(ratio, "+.2%"),
            " / ".join(fmt(runs[v].get("dev_max_mm"), ".1f", 1e3) for v in VARIANTS),
            " / ".join(fmt(runs[v].get("below95_share"), ".1%") for v in VARIANTS),
            " · ".join(f"{runs[v].get('queue_min', '–')}/{runs[v].get('queue_empty_polls', '–')}"
                       for v in VARIANTS),
        ]) + " |")
        bad = [f"{v}: {runs[v].get('status')} {runs[v].get('errors') or ''}".strip()
               for v in VARIANTS if runs[v].get("status") != "ok"]
        if bad:
            out.append(f"| ↳ {row['program']} | " + "; ".join(bad) + " |" + " |" * 6)
    return "\n".join(out)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("programs", nargs="*", type=Path, help="more G-code programs")
    parser.add_argument("--no-samples", action="store_true", help="only the programs given")
    parser.add_argument("--band", type=float, default=0.01, help="mm (G64 P and --tolerance)")
    parser.add_argument("--json", type=Path, help="write the rows (all metrics) here")
    parser.add_argument("--keep", type=Path, help="keep programs and recordings in this folder")
    parser.add_argument("--timeout", type=float, default=900.0, help="s per program")
    args = parser.parse_args()
    reason = lcnc_client.unavailable()
    if reason is not None:
        print(f"bench_machine: cannot run: {reason}", file=sys.stderr)
        return 2
    programs = [] if args.no_samples else sorted(
        p for p in (ROOT / "samples").iterdir() if p.suffix.lower() in SUFFIXES)
    programs += [p.resolve() for p in args.programs]
    if not programs:
        parser.error("no programs")
    with tempfile.TemporaryDirectory(prefix="bench-machine-") as tmp:
        work = args.keep.resolve() if args.keep else Path(tmp)
        work.mkdir(parents=True, exist_ok=True)
        rows: list[dict[str, object]] = []
        queue: list[Path] = []
        paths: dict[str, lcnc_analysis.FeedPath] = {}
        for index, program in enumerate(programs):
            sub = work / f"{index:02d}-{program.stem}"
            sub.mkdir(exist_ok=True)
            files: dict[str, Path] = {}
            skipped: str | None
            try:  # before the session: a path the deviation cannot be measured from is said
                paths[program.name] = lcnc_analysis.program_path(program)
            except SubtrajError as err:
                skipped = f"its path is not modelled ({err})"
            else:
                files, skipped = prepare(program, sub, args.band)
            row: dict[str, object] = {"program": program.name, "path": str(program),
                                      "band_mm": args.band}
            if skipped:
                row["skipped"] = skipped
            else:
                row["files"] = {v: str(files[v]) for v in VARIANTS}
                queue += [files[v] for v in VARIANTS]
            rows.append(row)
        started = time.time()
        results = iter(lcnc_client.run_programs(queue, work / "runs", timeout_s=args.timeout))
        session_s = time.time() - started
        for row in rows:
            if "skipped" in row:
                continue
            path = paths[str(row["program"])]
            row["path_unmodelled_lines"] = path.unmodelled
            runs = {}
            for variant in VARIANTS:
                run = next(results)
                if run.get("recording"):
                    rec = lcnc_analysis.Recording.load(work / "runs" / str(run["recording"]))
                    run.update(lcnc_analysis.deviation(rec, path))
                runs[variant] = run
            row["runs"] = runs
    print(markdown(rows, args.band))
    print(f"\n(one LinuxCNC session: {session_s:.0f} s for {len(queue)} runs; deviation from "
          "the original's programmed feed path; below95 = share of cutting time below 95 % of "
          "the programmed feed; q_min/starved = the planner queue's smallest depth / polls "
          "with an empty queue)")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
