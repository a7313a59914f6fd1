"""Benchmark: how time and peak memory of ``subtraj convert`` grow with the input, against
LinuxCNC's ``rs274`` reading the same program.

Cases (:func:`programs.cam_program`: a 20 mm lead-in line, then short ``G1`` segments on a
smooth contour): 200,000, 1,000,000 and 5,000,000 lines at the programmed F600; the
200,000-line program at ``--feed`` 60 and 6000 mm/min; and with a segment 200 times as long
every 1,000 (long lines among short ones); the same contours as point lists, to G-code and to
a CSV servo table at 6000 mm/min.  Each run is timed with ``/usr/bin/time`` (wall s, CPU s,
peak RSS MiB of the process), best of ``--repeat``, after one warm-up run; the runs of a case
alternate: subtraj as it runs by default (its window workers on every CPU where the job is
big), subtraj in one process (``SUBTRAJ_WORKERS=0``), and ``rs274 -g`` reading the same
program.  Memory is flat where the peak stays the same from 200k to 5M lines; the ratio is
subtraj's time over rs274's in this run.

Usage: ``python benchmarks/bench_scaling.py [--repeat N] [--largest LINES] [--json FILE]``.
"""

from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path

from bench_cam import executables, figures, interleaved, report, three_ways
from programs import cam_program


def points_of(program: Path, points: Path) -> None:
    """The contour of a :func:`programs.cam_program` as a point list (``x,y`` rows)."""
    with open(program, encoding="ascii") as source, open(points, "w", encoding="ascii") as out:
        out.write("x,y\n")
        for line in source:
            if line.startswith("X"):
                x, y = line.split()
                out.write(f"{x[1:]},{y[1:]}\n")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--largest", type=int, default=5_000_000)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    subtraj, rs274 = executables()
    rows = []
    with tempfile.TemporaryDirectory() as home:
        cases: list[tuple[str, Path, list[str]]] = []
        for lines in sorted({200_000, 1_000_000, args.largest}):
            path = Path(home) / f"cam_{lines}.ngc"
            cam_program(path, lines, lead_in_mm=20.0)
            cases.append((f"{lines:,} lines", path, []))
        base = Path(home) / "cam_200000.ngc"
        for feed in (60, 6000):
            cases.append((f"200,000 lines --feed {feed}mm/min", base, ["--feed", f"{feed}mm/min"]))
        mixed = Path(home) / "mixed_200000.ngc"
        cam_program(mixed, 200_000, lead_in_mm=20.0, long_every=1000)
        cases.append(("200,000 lines, a 10 mm segment every 1,000", mixed, []))
        for lines in sorted({200_000, 1_000_000, args.largest}):
            program = Path(home) / f"cam_{lines}.ngc"
            points = Path(home) / f"points_{lines}.csv"
            points_of(program, points)
            for suffix in (".ngc", ".csv"):
                cases.append((f"{lines:,} points -> {suffix[1:]}", points,
                              ["--feed", "6000mm/min", "-o", str(Path(home) / f"out{suffix}")]))
        for name, path, extra in cases:
            out = str(Path(home) / "out.ngc")
            command = [subtraj, "convert", str(path), *(["-o", out] if "-o" not in extra else []),
                       *extra]
            reads = rs274 is not None and path.suffix == ".ngc"
            runs = interleaved(three_ways(command, rs274 if reads else None, path), home,
                              args.repeat)
            row = {"case": name, **figures(runs)}
            rows.append(row)
            print(json.dumps(row), flush=True)
    report(rows, args.json)


if __name__ == "__main__":
    main()
