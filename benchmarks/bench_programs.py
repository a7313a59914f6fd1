"""Benchmark: ``subtraj convert`` on G-code programs you give it, against LinuxCNC's ``rs274``
reading each one.

For every program: subtraj's exit status and summary line, and for a program it converts the
wall time of subtraj as it runs by default (window workers on every CPU where the job is
big), of subtraj in one process (``SUBTRAJ_WORKERS=0``) and of ``rs274 -t samples/tools.tbl
-g`` reading it, each the best of ``--repeat`` runs taken in turn after one warm-up, and
subtraj's peak RSS.  Real CAM programs
(many short runs, arcs, tool changes) are the hard case: each run is fitted and proven on its
own, whatever its size.

Usage: ``python benchmarks/bench_programs.py FILE... [--repeat N] [--json OUT]``.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import tempfile
from pathlib import Path

from bench_cam import executables, figures, interleaved, report, three_ways


def first_run(command: list[str], home: str) -> tuple[int, str]:
    """(exit status, last stderr line) of a run of ``command`` (it warms the page cache)."""
    done = subprocess.run(command, capture_output=True, text=True, check=False,
                          env={**os.environ, "HOME": home}, stdin=subprocess.DEVNULL)
    lines = done.stderr.strip().splitlines()
    return done.returncode, lines[-1] if lines else ""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("programs", nargs="+", type=Path)
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    subtraj, rs274 = executables()
    rows = []
    with tempfile.TemporaryDirectory() as home:
        out = str(Path(home) / "out.ngc")
        for program in (path.resolve() for path in args.programs):
            command = [subtraj, "convert", str(program), "-o", out]
            status, said = first_run(command, home)
            row: dict[str, object] = {"program": program.name, "bytes": program.stat().st_size,
                                      "status": status, "summary": said[-160:]}
            if status == 0:  # a refused program is reported, not timed
                row.update(figures(interleaved(three_ways(command, rs274, program), home,
                                               args.repeat)))
            rows.append(row)
            print(json.dumps(row), flush=True)
    report(rows, args.json)


if __name__ == "__main__":
    main()
