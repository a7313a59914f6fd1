"""CAM-style test programs for the benchmarks (not shipped in the package).

:func:`cam_program` writes what a CAM finishing pass looks like: a header, a plunge, an
optional long lead-in line, then thousands of short ``G1`` segments along a smooth, gently
wavy spiral, with the digits and feed of a real post.  Run as a script it writes one:
``python benchmarks/programs.py OUT.ngc --lines 200000 [--lead-in-mm 20] [--feed 600]``.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

__all__ = ["cam_program"]


def cam_program(
    path: Path,
    lines: int,
    *,
    feed_mm_min: float = 600.0,
    step_mm: float = 0.05,
    lead_in_mm: float = 0.0,
    long_every: int = 0,
    decimals: int = 3,
) -> int:
    """Write a program of about ``lines`` lines to ``path``; returns its size in bytes.

    lead_in_mm : a straight line of this length before the short segments (0: none).
    long_every : every that many segments, one straight segment 200 times as long (0: none),
    so that long lines sit between short ones throughout.
    """
    head = [
        "(subtraj benchmark: short G1 segments on a smooth contour)",
        "G21 G90 G94 G17",
        "S12000 M3",
        "G0 X0 Y0 Z1",
        f"G1 Z0 F{feed_mm_min:.1f}",
    ]
    theta, radius = 0.0, 5.0
    x, y = radius, 0.0
    if lead_in_mm > 0:  # a straight approach along the contour's tangent (no corner)
        head[3] = f"G0 X{x:.{decimals}f} Y{-lead_in_mm:.{decimals}f} Z1"
    head.append(f"G1 X{x:.{decimals}f} Y{y:.{decimals}f}")
    tail = ["G0 Z5", "M5", "M2"]
    count = max(1, lines - len(head) - len(tail))
    with open(path, "w", encoding="ascii") as out:
        out.write("\n".join(head) + "\n")
        chunk: list[str] = []
        for index in range(count):
            step = step_mm * (200.0 if long_every and index % long_every == long_every - 1
                              else 1.0)
            r = radius * (1.0 + 0.02 * math.sin(7.0 * theta))
            theta += step / r
            radius += 0.002 * step_mm
            chunk.append(f"X{r * math.cos(theta):.{decimals}f} Y{r * math.sin(theta):.{decimals}f}")
            if len(chunk) >= 65536:
                out.write("\n".join(chunk) + "\n")
                chunk.clear()
        if chunk:
            out.write("\n".join(chunk) + "\n")
        out.write("\n".join(tail) + "\n")
    return path.stat().st_size


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("output", type=Path)
    parser.add_argument("--lines", type=int, default=200_000)
    parser.add_argument("--feed", type=float, default=600.0)
    parser.add_argument("--lead-in-mm", type=float, default=0.0)
    parser.add_argument("--long-every", type=int, default=0)
    parser.add_argument("--decimals", type=int, default=3)
    args = parser.parse_args()
    size = cam_program(args.output, args.lines, feed_mm_min=args.feed,
                       lead_in_mm=args.lead_in_mm, long_every=args.long_every,
                       decimals=args.decimals)
    print(f"{args.output}: {size} bytes")


if __name__ == "__main__":
    main()
