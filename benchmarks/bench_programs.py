"""Benchmark: ``subtraj convert`` on G-code programs you give it, against LinuxCNC's ``rs274``
reading each one.

For every program: subtraj's exit status and summary line, and for a program it converts the
wall time of subtraj as it runs by default (window workers on every CPU where the job is
big), of subtraj in one process (``SUBTRAJ_WORKERS=0``) and of ``rs274 -t samples/tools.tbl
-g`` reading it, each the best of ``--repeat`` runs taken in turn after one warm-up, and
subtraj's peak RSS.  Real CAM programs
(many short runs, arcs, tool changes) are the hard case: each run is fitted and proven on its
own, whatever its size.

``--tolerance 0.01mm`` is passed to subtraj; ``--zigzag MOVES`` adds a generated zig-zag
(:func:`programs.zigzag_program`); ``--against EXE`` converts each program once more with
another subtraj (another install: the per-window path of a build without the batch stage, say)
and reports whether its output has the same bytes.

Usage: ``python benchmarks/bench_programs.py FILE... [--repeat N] [--tolerance T]
[--zigzag MOVES] [--against EXE] [--json OUT]``.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import tempfile
from pathlib import Path

from bench_cam import executables, figures, interleaved, report, three_ways
from programs import zigzag_program


def first_run(command: list[str], home: str) -> tuple[int, str]:
    """(exit status, last stderr line) of a run of ``command`` (it warms the page cache)."""
    done = subprocess.run(command, capture_output=True, text=True, check=False,
                          env={**os.environ, "HOME": home}, stdin=subprocess.DEVNULL)
    lines = done.stderr.strip().splitlines()
    return done.returncode, lines[-1] if lines else ""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("programs", nargs="*", type=Path)
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--tolerance", help="subtraj's --tolerance (default: its own)")
    parser.add_argument("--zigzag", type=int, default=0, help="add a zig-zag of MOVES moves")
    parser.add_argument("--against", help="another subtraj whose output must be the same")
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    subtraj, rs274 = executables()
    options = [] if args.tolerance is None else ["--tolerance", args.tolerance]
    rows = []
    with tempfile.TemporaryDirectory() as home:
        out, other = str(Path(home) / "out.ngc"), str(Path(home) / "other.ngc")
        programs = [path.resolve() for path in args.programs]
        if args.zigzag:
            programs.append(Path(home) / f"zigzag_{args.zigzag}.ngc")
            zigzag_program(programs[-1], args.zigzag)
        for program in programs:
            command = [subtraj, "convert", str(program), *options, "-o", out]
            status, said = first_run(command, home)
            row: dict[str, object] = {"program": program.name, "bytes": program.stat().st_size,
                                      "status": status, "summary": said[-160:]}
            if status == 0:  # a refused program is reported, not timed
                if args.against:
                    done, said = first_run([args.against, "convert", str(program), *options,
                                            "-o", other], home)
                    row["same_bytes"] = (Path(out).read_bytes() == Path(other).read_bytes()
                                         if done == 0 else f"the other failed: {said[-100:]}")
                row.update(figures(interleaved(three_ways(command, rs274, program), home,
                                               args.repeat)))
            rows.append(row)
            print(json.dumps(row), flush=True)
    report(rows, args.json)


if __name__ == "__main__":
    main()
