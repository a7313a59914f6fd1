"""Benchmark: the G-code lexer + modal interpreter alone, lines per second, in one run.

Generated programs of N lines each (default 200,000): short ``G1 X.. Y..`` segments (the
batch path), ``N.. G3 X.. Y.. I.. J.. (comment)`` arcs (the single-move fast path), lines
that need the general path (a G word and an M or S word on every line), moves written with
parameters and expressions (the language stage, every line compiled), and a while loop whose
4-line body runs N/4 times (lines counted as run).  Each is read
as the CLI reads it, from bytes (``interpret_chunks`` over ``lexed_chunks``: the lexer kernel
by the input's size, compiled for these; numba is loaded before the timing), best of three,
wall and CPU time, and, where installed, by ``rs274 -g`` for the ratio.
Usage: ``python benchmarks/bench_interpreter.py [--lines N] [--json FILE] [--only A,B]``.
"""

from __future__ import annotations

import argparse
import json
import math
import shutil
import subprocess
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from subtraj.gcode import lexer
from subtraj.gcode.events import FeedLines
from subtraj.gcode.interpreter import interpret_chunks
from subtraj.gcode.source import lexed_chunks


def _g1(index: int) -> str:
    theta = index * 1e-3
    radius = 20.0 + 5.0 * math.sin(7.0 * theta)
    return f"G1 X{radius * math.cos(theta):.4f} Y{radius * math.sin(theta):.4f}"


def _arc(index: int) -> str:
    a0, a1 = math.radians(index % 36 * 10), math.radians(index % 36 * 10 + 10)
    x1, y1 = 10 * math.cos(a1), 10 * math.sin(a1)
    return (f"N{index + 10} G3 X{x1:.4f} Y{y1:.4f} I{-10 * math.cos(a0):.4f} "
            f"J{-10 * math.sin(a0):.4f} (arc)")


def _general(index: int) -> str:
    return f"G1 G17 X{index % 100 * 0.01:.4f} Y{index % 37 * 0.02:.4f} S{1000 + index % 9}"


def _expressions(index: int) -> str:
    """A move of the language outside any block (every line another text: each compiled)."""
    return f"G1 X[#1 + {index % 1000 * 0.01:.2f}] Y[#2 * SIN[{index % 360}]]"


def _loop(count: int) -> str:
    """A while loop running ``count`` times a body of a move and a counter (4 lines)."""
    return (f"#1 = 0\no100 while [#1 LT {count}]\n  G1 X[#1 * 0.001] Y[SIN[#1]]\n"
            "  #1 = [#1 + 1]\no100 endwhile")


PROGRAMS: dict[str, tuple[str, Callable[[int], str]]] = {
    "g1_lines": ("G21 G90 G17\nG0 X20 Y0 Z1\nG1 Z-1 F600", _g1),
    "arcs_with_comments": ("G21 G90 G17\nG0 X10 Y0 Z1\nG1 Z-1 F600", _arc),
    "general_path": ("G21 G90 G17\nG0 X0 Y0 Z1\nG1 Z-1 F600\nM3 S1000", _general),
    "expressions": ("G21 G90 G17\n#1 = 10\n#2 = 5\nG0 X0 Y0 Z1\nG1 Z-1 F600", _expressions),
}
#: Programs of one loop: (head, the loop for N / 4 runs of its body); lines counted as run.
LOOPS: dict[str, tuple[str, Callable[[int], str]]] = {
    "while_loop": ("G21 G90 G17\nG0 X0 Y0 Z1\nG1 Z-1 F600", _loop),
}


def write(path: Path, head: str, line: Callable[[int], str], count: int) -> None:
    with path.open("w", encoding="latin-1") as out:
        out.write(head + "\n")
        for index in range(count):
            out.write(line(index) + "\n")
        out.write("M30\n")


def write_loop(path: Path, head: str, loop: Callable[[int], str], count: int) -> None:
    path.write_text(f"{head}\n{loop(count // 4)}\nM30\n", encoding="latin-1")


def time_interpret(path: Path) -> tuple[float, float, int]:
    """Best of three: (wall s, cpu s, lines)."""
    best_wall = best_cpu = math.inf
    lines = 0
    lexer.warm_up()  # numba's import and cache load are not what is measured
    for _ in range(3):
        wall, cpu = time.perf_counter(), time.process_time()
        with path.open("rb") as binary:
            chunks = lexed_chunks(binary, size=path.stat().st_size)
            lines = sum(len(event.texts) if isinstance(event, FeedLines) else 1
                        for event in interpret_chunks(chunks, name=path.name))
        best_wall = min(best_wall, time.perf_counter() - wall)
        best_cpu = min(best_cpu, time.process_time() - cpu)
    return best_wall, best_cpu, lines


def time_rs274(path: Path) -> float | None:
    rs274 = shutil.which("rs274")
    if rs274 is None:
        return None
    start = time.perf_counter()
    subprocess.run([rs274, "-g", str(path)], stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL, stdin=subprocess.DEVNULL, check=False)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lines", type=int, default=200_000)
    parser.add_argument("--json", type=Path)
    parser.add_argument("--only", help="the programs to run, by name, comma-separated")
    args = parser.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        cases = [(name, head, line, write) for name, (head, line) in PROGRAMS.items()]
        cases += [(name, head, loop, write_loop) for name, (head, loop) in LOOPS.items()]
        for name, head, line, writer in cases:
            if args.only and name not in args.only.split(","):
                continue
            path = Path(tmp) / f"{name}.ngc"
            writer(path, head, line, args.lines)
            wall, cpu, count = time_interpret(path)
            if writer is write_loop:
                count = args.lines // 4 * 4 + count  # the lines run, not read
            rs274_s = time_rs274(path)
            row = {"program": name, "lines": count, "wall_s": wall, "cpu_s": cpu,
                   "lines_per_s": count / wall, "rs274_s": rs274_s,
                   "ratio_to_rs274": None if rs274_s is None else wall / rs274_s}
            rows.append(row)
            ratio = ("" if rs274_s is None
                     else f"  rs274 {rs274_s:.3f} s  ratio {wall / rs274_s:.2f}")
            print(f"{name:20s} {count:8d} lines  {wall:.3f} s wall  {cpu:.3f} s cpu  "
                  f"{count / wall:10.0f} lines/s{ratio}")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2) + "\n")


if __name__ == "__main__":
    main()
