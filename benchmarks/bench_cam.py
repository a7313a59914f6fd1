"""Benchmark: whole `subtraj convert` processes of CAM programs, for one or more installs.

Writes :func:`programs.cam_program` files of 19,000, 200,000 and 1,000,000 lines, then times
(wall, CPU and peak RSS of the child, ``/usr/bin/time -f "%e %U %S %M"``) the convert of
``samples/fusion_flower.nc`` and ``samples/gears.csv`` and of each program, by every
``--subtraj`` executable in turn (interleaved, so that the load of a shared machine falls on
all alike; their outputs must be identical), and ``rs274 -t samples/tools.tbl -g`` reading
each program, with a private HOME.  Each figure is the best (and the median) of ``--repeat``
runs, after one run that fills numba's cache.

Usage: ``python benchmarks/bench_cam.py [--subtraj PATH ...] [--repeat N] [--json FILE]``.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from programs import cam_program

SAMPLES = Path(__file__).resolve().parent.parent / "samples"


#: What rs274 says, with exit status 1, after reading all of a program without M2 or '%' (a
#: laser raster's, say): the read is complete, and timed.
RS274_NO_END = b"File ended with no percent sign or program end"


def timed(command: list[str], home: str, out: str,
          env: dict[str, str] | None = None) -> tuple[float, float, float]:
    """(wall s, CPU s, peak RSS MiB) of one run of ``command`` (stdout to ``out``; ``env``
    added to the environment)."""
    with open(out, "wb") as sink:
        done = subprocess.run(["/usr/bin/time", "-f", "%e %U %S %M", *command], stdout=sink,
                              stderr=subprocess.PIPE, env={**os.environ, "HOME": home,
                                                           **(env or {})}, cwd=home)
    if done.returncode and RS274_NO_END not in done.stderr:
        sys.exit(done.stderr.decode()[-2000:])
    wall, user, system, kib = done.stderr.decode().strip().splitlines()[-1].split()
    return float(wall), float(user) + float(system), float(kib) / 1024.0


Form = tuple[list[str], dict[str, str]]  # a command and what it adds to the environment


def three_ways(command: list[str], rs274: str | None, program: Path) -> dict[str, Form]:
    """subtraj's ``command`` as it runs by default and in one process (``SUBTRAJ_WORKERS=0``),
    and ``rs274`` (if given) reading ``program``: the forms a case is timed in."""
    forms: dict[str, Form] = {"default": (command, {}),
                              "one process": (command, {"SUBTRAJ_WORKERS": "0"})}
    if rs274 is not None:
        forms["rs274"] = ([rs274, "-t", str(SAMPLES / "tools.tbl"), "-g", str(program)], {})
    return forms


def interleaved(forms: dict[str, Form], home: str,
                repeat: int) -> dict[str, list[tuple[float, float, float]]]:
    """:func:`timed` runs of every form, one warm-up run of each first, then ``repeat``
    rounds taking the forms in turn (so that the machine's load hits them alike)."""
    for command, env in forms.values():
        timed(command, home, os.devnull, env)
    runs: dict[str, list[tuple[float, float, float]]] = {form: [] for form in forms}
    for _ in range(repeat):
        for form, (command, env) in forms.items():
            runs[form].append(timed(command, home, os.devnull, env))
    return runs


def executables() -> tuple[str, str | None]:
    """The ``subtraj`` of the venv this runs in (else the one on PATH) and ``rs274`` (None if
    missing)."""
    beside = Path(sys.executable).with_name("subtraj")
    subtraj = str(beside) if beside.exists() else shutil.which("subtraj") or "subtraj"
    return subtraj, shutil.which("rs274")


def figures(runs: dict[str, list[tuple[float, float, float]]]) -> dict[str, float | None]:
    """The row of a case timed by :func:`interleaved` over :func:`three_ways`: subtraj's best
    wall and CPU time and peak RSS by default, its best in one process, rs274's best (None if
    not run) and the ratio of the defaults' best to rs274's."""
    default = runs["default"]
    wall = min(r[0] for r in default)
    read = min(r[0] for r in runs["rs274"]) if runs.get("rs274") else None
    return {"subtraj_s": wall, "cpu_s": round(min(r[1] for r in default), 2),
            "rss_mib": round(max(r[2] for r in default), 1),
            "one_process_s": min(r[0] for r in runs["one process"]), "rs274_s": read,
            "ratio": round(wall / read, 2) if read else None}


def report(rows: list[dict[str, object]], path: Path | None) -> None:
    """Write ``rows`` to ``path`` as JSON (nothing without a path)."""
    if path is not None:
        with open(path, "w", encoding="utf-8") as sink:
            json.dump(rows, sink, indent=1)


def summary(runs: list[tuple[float, float, float]]) -> dict[str, float]:
    return {"best_s": min(r[0] for r in runs), "median_s": statistics.median(r[0] for r in runs),
            "cpu_s": min(r[1] for r in runs), "rss_mib": max(r[2] for r in runs)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--subtraj", action="append", help="an executable (repeatable)")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    builds = args.subtraj or [shutil.which("subtraj") or "subtraj"]
    rows = []
    with tempfile.TemporaryDirectory() as home:
        cases = [("fusion_flower.nc", [str(SAMPLES / "fusion_flower.nc")]),
                 ("gears.csv", [str(SAMPLES / "gears.csv"), "--feed", "600mm/min",
                                "--period", "1ms"])]
        for lines in (19_000, 200_000, 1_000_000):
            path = Path(home) / f"cam_{lines}.ngc"
            cam_program(path, lines)
            cases.append((f"cam {lines:,} lines", [str(path)]))
        for name, arguments in cases:
            outputs = []
            for index, executable in enumerate(builds):
                out = str(Path(home) / f"out{index}.ngc")
                command = [executable, "convert", *arguments, "-o", out]
                subprocess.run(command, capture_output=True, env=dict(os.environ, HOME=home))
                row = {"case": name, "subtraj": executable, **summary(
                    [timed(command, home, os.devnull) for _ in range(args.repeat)])}
                rows.append(row)
                outputs.append(Path(out).read_bytes())
                print(json.dumps(row), flush=True)
            if len(set(outputs)) > 1:
                sys.exit(f"{name}: the outputs differ")
            if name.startswith("cam") and shutil.which("rs274"):
                command = ["rs274", "-t", str(SAMPLES / "tools.tbl"), "-g", arguments[0]]
                row = {"case": name, "subtraj": "rs274", **summary(
                    [timed(command, home, os.devnull) for _ in range(args.repeat)])}
                rows.append(row)
                print(json.dumps(row), flush=True)
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2) + "\n")


if __name__ == "__main__":
    main()
