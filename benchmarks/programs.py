"""CAM-style test programs for the benchmarks (not shipped in the package).

:func:`cam_program` writes what a CAM finishing pass looks like: a header, a plunge, an
optional long lead-in line, then thousands of short ``G1`` segments along a smooth, gently
wavy spiral, with the digits and feed of a real post.  Run as a script it writes one:
``python benchmarks/programs.py OUT.ngc --lines 200000 [--lead-in-mm 20] [--feed 600]``.

:func:`zigzag_program` writes a zig-zag of short 3-D moves with a corner every third move (a
raster's worst case: thousands of runs of three moves): ``--zigzag 150000``.

:func:`spiral_points` writes a point list (``x,y`` rows): an Archimedean spiral with its points
evenly spaced along it, optionally with one long straight segment among the short ones, or a
closed ring (a wavy circle whose last row repeats the first).  A ``.csv``/``.xy`` OUTPUT
writes one: ``python benchmarks/programs.py spiral.csv --points 2000000 [--long-mm 50]``.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

__all__ = ["cam_program", "spiral_points", "zigzag_program"]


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


def zigzag_program(path: Path, moves: int, *, feed_mm_min: float = 1200.0) -> int:
    """Write a zig-zag of ``moves`` moves to ``path``; returns its size in bytes.

    Each leg is three moves 0.2 mm apart in x, 0.6 mm each in y (a turn of about 143 degrees
    between legs), slightly wavy in y and z so that no two legs are alike.
    """
    with open(path, "w", encoding="ascii") as out:
        out.write(f"G21 G90 G94 G17\nS12000 M3\nG0 X0 Y0 Z1\nG1 Z0 F{feed_mm_min:.1f}\n")
        chunk: list[str] = []
        for i in range(1, moves + 1):
            leg, k = divmod(i, 3)
            x = i * 0.2
            y = (k if leg % 2 == 0 else 3 - k) * 0.6 + 0.01 * math.sin(0.37 * i)
            z = -0.1 + 0.02 * math.sin(0.05 * x)
            chunk.append(f"X{x:.3f} Y{y:.3f} Z{z:.3f}")
            if len(chunk) >= 65536:
                out.write("\n".join(chunk) + "\n")
                chunk.clear()
        out.write("\n".join([*chunk, "G0 Z5", "M5", "M2"]) + "\n")
    return path.stat().st_size


def spiral_points(
    path: Path,
    count: int,
    *,
    step_mm: float = 0.01,
    pitch_mm: float = 0.5,
    long_mm: float = 0.0,
    closed: bool = False,
    decimals: int = 5,
    header: bool = True,
) -> int:
    """Write a point list of ``count`` rows to ``path``; returns its size in bytes.

    The points are ``step_mm`` apart along an Archimedean spiral (r = 5 mm + pitch/2pi per
    radian, so ``pitch_mm`` between turns).  long_mm : one straight segment of this length
    along the tangent halfway (no corner; the rest of the spiral moves with it; 0: none).
    closed : a ring instead (radius 1 mm per 6283 points, a wavy circle), its last row the
    first again.  Written in chunks of 65536 rows (memory stays small).
    """
    a, b = 5.0, pitch_mm / (2.0 * math.pi)
    middle = count // 2
    with open(path, "w", encoding="ascii") as out:
        if header:
            out.write("x,y\n")
        for lo in range(0, count, 65536):
            index = np.arange(lo, min(count, lo + 65536), dtype=np.float64)
            if closed:
                theta = 2.0 * np.pi * index / (count - 1)
                theta[index == count - 1] = 0.0  # the last row is the first, exactly
                r = count * step_mm / (2.0 * np.pi) * (1.0 + 0.01 * np.sin(9.0 * theta))
                xy = np.column_stack([r * np.cos(theta), r * np.sin(theta)])
            else:
                s = index * step_mm  # arc length, r dtheta (the dr term is negligible)
                theta = (np.sqrt(a * a + 2.0 * b * s) - a) / b
                r = a + b * theta
                xy = np.column_stack([r * np.cos(theta), r * np.sin(theta)])
                if long_mm > 0:  # beyond the middle, shifted along the middle's tangent
                    tm = (math.sqrt(a * a + 2.0 * b * middle * step_mm) - a) / b
                    tangent = np.array([-math.sin(tm), math.cos(tm)])
                    xy[index > middle] += long_mm * tangent
            out.write("\n".join(f"{x:.{decimals}f},{y:.{decimals}f}" for x, y in xy.tolist()))
            out.write("\n")
    return path.stat().st_size


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("output", type=Path)
    parser.add_argument("--lines", type=int, default=200_000)
    parser.add_argument("--feed", type=float, default=600.0)
    parser.add_argument("--lead-in-mm", type=float, default=0.0)
    parser.add_argument("--long-every", type=int, default=0)
    parser.add_argument("--decimals", type=int, default=3)
    parser.add_argument("--points", type=int, default=200_000, help="point lists: rows")
    parser.add_argument("--long-mm", type=float, default=0.0, help="point lists: long segment")
    parser.add_argument("--closed", action="store_true", help="point lists: a closed ring")
    parser.add_argument("--zigzag", type=int, default=0, help="a zig-zag of this many moves")
    args = parser.parse_args()
    if args.zigzag:
        print(f"{args.output}: {zigzag_program(args.output, args.zigzag)} bytes")
        return
    if args.output.suffix.lower() in (".csv", ".txt", ".xy", ".xyz"):
        size = spiral_points(args.output, args.points, long_mm=args.long_mm,
                             closed=args.closed, decimals=max(args.decimals, 5))
        print(f"{args.output}: {size} bytes")
        return
    size = cam_program(args.output, args.lines, feed_mm_min=args.feed,
                       lead_in_mm=args.lead_in_mm, long_every=args.long_every,
                       decimals=args.decimals)
    print(f"{args.output}: {size} bytes")


if __name__ == "__main__":
    main()
