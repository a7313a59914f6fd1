"""The paper's Figs. 5-6 for docs/paper.md: run the full ``subtraj bench`` and summarise it.

Usage: ``python benchmarks/bench_paper.py [--repeats N] [--json docs/bench.json]
[--plot docs/bench.png] [--bubble 10%]``; or ``--from FILE.json`` to summarise an earlier
run.  Prints a Markdown table (per curve and sweep: ranges of ns per step, of the ratios to
subdivision, and the worst chord error of the Taylor steps) and the overall ranges.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys

METHODS = ("subdivision", "nurbs_newton", "nurbs_taylor1", "nurbs_taylor2")
SHORT = {"subdivision": "subdiv", "nurbs_newton": "Newton", "nurbs_taylor1": "Taylor-1",
         "nurbs_taylor2": "Taylor-2"}

SWEEPS = (("period", "Ts 0.5–10 ms @ 1 mm/s"), ("feed", "f 0.5–10 mm/s @ 2.5 ms"))


def _range(values: list[float], digits: int) -> str:
    lo, hi = min(values), max(values)
    return f"{lo:.{digits}f}" if f"{lo:.{digits}f}" == f"{hi:.{digits}f}" else (
        f"{lo:.{digits}f}–{hi:.{digits}f}")


def summary(rows: list[dict]) -> str:
    head = ["curve", "sweep", "levels", "subdiv ns/step", "Newton ns/step"]
    head += [f"{SHORT[m]} / subdiv" for m in METHODS[1:]]
    head += [f"{SHORT[m]} max chord err (% of L)" for m in METHODS[2:]]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    curves = list(dict.fromkeys(r["curve"] for r in rows))
    for curve in curves:
        for sweep, label in SWEEPS:
            picked = [r for r in rows if r["curve"] == curve and r["sweep"] == sweep]
            if not picked:
                continue
            levels = sorted({r["level"] for r in picked})
            cells = [curve, label, f"{levels[0]}–{levels[-1]}"]
            cells += [_range([r["ns_per_step"][m] for r in picked], 0) for m in METHODS[:2]]
            cells += [_range([r["ratio_vs"][m] for r in picked], 2) for m in METHODS[1:]]
            for m in METHODS[2:]:
                worst = max(r["chord_err_max"][m] / r["chord_mm"] for r in picked)
                cells.append(f"{worst * 100:.2g}")
            lines.append("| " + " | ".join(cells) + " |")
    out = ["\n".join(lines), ""]
    for m in METHODS[1:]:
        ratios = sorted(r["ratio_vs"][m] for r in rows)
        out.append(f"{m}: {ratios[0]:.2f}x to {ratios[-1]:.2f}x, median "
                   f"{ratios[len(ratios) // 2]:.2f}x the subdivision time per step")
    for m in METHODS[:2]:
        worst = max(r["chord_err_max"][m] / r["chord_mm"] for r in rows)
        out.append(f"{m}: max chord error {worst * 100:.1e} % of L")
    sub = [r["ns_per_step"]["subdivision"] for r in rows]
    out.append(f"subdivision: {min(sub):.1f} to {max(sub):.1f} ns per step")
    return "\n".join(out)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=21)
    parser.add_argument("--json", default="docs/bench.json")
    parser.add_argument("--plot", default="docs/bench.png")
    parser.add_argument("--bubble", default="0", help="simulated following error, e.g. 10%%")
    parser.add_argument("--from", dest="from_json", help="summarise this JSON, do not run")
    opts = parser.parse_args()
    path = opts.from_json
    if path is None:
        subprocess.run(
            [sys.executable, "-m", "subtraj.cli.main", "bench", "--repeats", str(opts.repeats),
             "--json", opts.json, "--plot", opts.plot, "--bubble", opts.bubble],
            check=True,
        )
        path = opts.json
    with open(path, encoding="utf-8") as handle:
        print(summary(json.load(handle)))


if __name__ == "__main__":
    main()
