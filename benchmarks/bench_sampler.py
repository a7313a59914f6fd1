"""Benchmark of the fixed-chord walk alone, and of a whole `convert`, in one run.

* The sampler on a polyline of 10^6 vertices with L about 10 segment lengths, compiled (numba)
  and pure-Python kernels: steps per second on one core.
* `subtraj convert` (the whole process, through the installed command) on a long point list:
  seconds and steps per second; and the first `convert` of a small sample (start-up cost).

Usage: ``python benchmarks/bench_sampler.py [--vertices N] [--json FILE]``.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

from subtraj.core.curves.polyline import polyline_from_vertices
from subtraj.core.walk import jit
from subtraj.core.walk.kernel import empty_offsets, walk


def wavy_polyline(count: int) -> np.ndarray:
    """(count, 2) points on a gently curving path, segments about 1 µm long."""
    t = np.linspace(0.0, 1.0, count)
    return np.column_stack([t * count * 1e-3, 0.05 * np.sin(40.0 * t)])


def time_walk(
    kernel, x: np.ndarray, s: np.ndarray, chord: float, repeats: int
) -> tuple[float, int]:
    chord_v = np.full(len(x), chord)
    max_steps = int(np.ceil(s[-1] / chord)) + 2
    out_p = np.empty((max_steps, x.shape[1]))
    out_seg = np.empty(max_steps, dtype=np.int64)
    out_sig = np.empty(max_steps)
    best = float("inf")
    steps = 0
    for _ in range(repeats):
        start = time.perf_counter()
        steps, _done = kernel(x, s, chord_v, True, 0, 0.0, x[0].copy(), empty_offsets(2), False,
                              max_steps, out_p, out_seg, out_sig)
        best = min(best, time.perf_counter() - start)
    return best, steps


def time_command(args: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vertices", type=int, default=1_000_000)
    parser.add_argument("--json", help="write the figures to this file")
    opts = parser.parse_args()

    x, s = polyline_from_vertices(wavy_polyline(opts.vertices), closed=False)
    chord = 10.0 * float(np.mean(np.diff(s)))
    results: dict[str, float] = {}
    compiled = jit.compiled(walk)
    if compiled is not None:
        time_walk(compiled, x[:1000], s[:1000], chord, 1)  # compile / load from cache
        seconds, steps = time_walk(compiled, x, s, chord, 5)
        results["walk_compiled_steps_per_s"] = steps / seconds
        results["walk_compiled_ns_per_step"] = seconds / steps * 1e9
    small = 50_000
    xs, ss = x[:small], s[:small]
    seconds, steps = time_walk(walk, xs, ss, chord, 1)
    results["walk_python_steps_per_s"] = steps / seconds
    if compiled is not None:
        results["compiled_vs_python"] = (
            results["walk_compiled_steps_per_s"] / results["walk_python_steps_per_s"]
        )

    exe = shutil.which("subtraj") or os.path.join(os.path.dirname(sys.executable), "subtraj")
    here = os.path.dirname(os.path.abspath(__file__))
    gears = os.path.join(here, "..", "samples", "gears.csv")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "out.ngc")
        results["convert_small_first_s"] = time_command(
            [exe, "convert", gears, "--feed", "600mm/min", "--period", "1ms", "-o", out])
        long_path = os.path.join(tmp, "long.csv")
        t = np.linspace(0.0, 200.0 * np.pi, 200_001)
        pts = np.column_stack([(2.0 + 0.001 * t) * np.cos(t), (2.0 + 0.001 * t) * np.sin(t)])
        np.savetxt(long_path, pts, fmt="%.6f", delimiter=",")
        results["convert_long_s"] = time_command(
            [exe, "convert", long_path, "--feed", "600mm/min", "--period", "1ms", "-o", out])
        with open(out) as handle:
            blocks = sum(1 for line in handle if line.startswith("G1"))
        results["convert_long_steps"] = blocks
        results["convert_long_steps_per_s"] = blocks / results["convert_long_s"]

    for key, value in results.items():
        print(f"{key:32s} {value:14.6g}")
    if opts.json:
        with open(opts.json, "w") as handle:
            json.dump(results, handle, indent=2)


if __name__ == "__main__":
    main()
