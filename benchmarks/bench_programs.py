"""Benchmark: ``subtraj convert`` on G-code programs you give it, against LinuxCNC's ``rs274``
reading each one.

For every program: the wall time of subtraj as it runs by default (window workers on every
CPU where the job is big), of subtraj in one process (``SUBTRAJ_WORKERS=0``) and of
``rs274 -t samples/tools.tbl -g`` reading it, each the best of ``--repeat`` runs taken in
turn, after one warm-up; subtraj's peak RSS, exit status and summary line.  Real CAM programs
(many short runs, arcs, tool changes) are the hard case: each run is fitted and proven on its
own, whatever its size.

Usage: ``python benchmarks/bench_programs.py FILE... [--repeat N] [--json OUT]``.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

SAMPLES = Path(__file__).resolve().parent.parent / "samples"


def run(command: list[str], env: dict[str, str]) -> tuple[float, float, int, str]:
    """(wall s, peak RSS MiB, exit status, last stderr line) of one run."""
    done = subprocess.run(["/usr/bin/time", "-f", "%e %M", *command], capture_output=True,
                          text=True, env={**os.environ, **env}, stdin=subprocess.DEVNULL,
                          check=False)
    lines = done.stderr.strip().splitlines()
    wall, kib = lines[-1].split()
    return float(wall), float(kib) / 1024.0, done.returncode, lines[-2] if len(lines) > 1 else ""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("programs", nargs="+", type=Path)
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    beside = Path(sys.executable).with_name("subtraj")  # the venv this runs in
    subtraj = str(beside) if beside.exists() else shutil.which("subtraj") or "subtraj"
    rs274 = shutil.which("rs274")
    rows = []
    with tempfile.TemporaryDirectory() as home:
        out = str(Path(home) / "out.ngc")
        for program in args.programs:
            forms: dict[str, tuple[list[str], dict[str, str]]] = {
                "default": ([subtraj, "convert", str(program), "-o", out], {"HOME": home}),
                "one process": ([subtraj, "convert", str(program), "-o", out],
                                {"HOME": home, "SUBTRAJ_WORKERS": "0"}),
            }
            if rs274:
                forms["rs274"] = ([rs274, "-t", str(SAMPLES / "tools.tbl"), "-g", str(program)],
                                  {"HOME": home})
            for command, env in forms.values():  # warm-up (page cache)
                run(command, env)
            runs: dict[str, list[tuple[float, float, int, str]]] = {f: [] for f in forms}
            for _ in range(args.repeat):
                for form, (command, env) in forms.items():
                    runs[form].append(run(command, env))
            best = {form: min(r[0] for r in got) for form, got in runs.items()}
            _, _, status, said = runs["default"][0]
            row = {"program": program.name, "bytes": program.stat().st_size,
                   "subtraj_s": best["default"], "one_process_s": best["one process"],
                   "rss_mib": round(max(r[1] for r in runs["default"]), 1),
                   "rs274_s": best.get("rs274"),
                   "ratio": round(best["default"] / best["rs274"], 2) if "rs274" in best
                   and best["rs274"] > 0 else None,
                   "status": status, "summary": said[-160:]}
            rows.append(row)
            print(json.dumps(row), flush=True)
    if args.json is not None:
        with open(args.json, "w", encoding="utf-8") as sink:
            json.dump(rows, sink, indent=1)


if __name__ == "__main__":
    main()
