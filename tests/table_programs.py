"""Programs made here for the servo tables' real-client test and benchmark
(``test_table_rs274.py``, ``benchmarks/bench_table.py``): each is G-code text, and some a
tool table of their own.

* ``circle720`` -- a circle of radius 10 mm as 720 ``G1`` segments (a finely tessellated
  arc, as CAM posts write one), at F1500;
* ``square`` -- a 20 mm square, four sharp corners, at F1500;
* ``pads`` -- pcb isolation of 24 small pads (radius 0.6 mm, 24 segments each): rapids up,
  across and down between short cuts, at F300;
* ``contour`` -- a long smooth closed contour (a wavy ring, 4000 segments of about 0.06 mm)
  at F3000;
* ``features`` -- what a table must place besides cutting: G10 L2 coordinate systems
  (G54/G55), a G92 offset, a tool length from the tool table (G43 H2), dwells (before the
  first motion and between moves), spindle and coolant lines (one on a move's line), an arc
  (G2, G3 by R), a G28 home and the program end.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

__all__ = ["Generated", "GENERATED"]


@dataclass(frozen=True)
class Generated:
    """A program's text and its tool table (tool -> length, mm; empty: none of its own)."""

    text: str
    tool_lengths_mm: dict[int, float] = field(default_factory=dict)


def _lines(*groups: list[str]) -> str:
    return "\n".join(line for group in groups for line in group) + "\n"


def circle720() -> Generated:
    ring = [f"G1 X{10.0 * math.cos(a):.4f} Y{10.0 * math.sin(a):.4f}"
            for a in (2.0 * math.pi * k / 720 for k in range(1, 721))]
    return Generated(_lines(
        ["(a circle as 720 G1 segments)", "G21 G90 G17 G94", "S10000 M3",
         "G0 X10 Y0 Z1", "G1 Z-0.5 F300", "F1500"], ring, ["G0 Z5", "M5", "M2"]))


def square() -> Generated:
    corners = [(20, 0), (20, 20), (0, 20), (0, 0)]
    return Generated(_lines(
        ["(a 20 mm square: four sharp corners)", "G21 G90 G17 G94", "S10000 M3",
         "G0 X0 Y0 Z1", "G1 Z-0.5 F300"],
        [f"G1 X{x} Y{y} F1500" if k == 0 else f"G1 X{x} Y{y}"
         for k, (x, y) in enumerate(corners)],
        ["G0 Z5", "M5", "M2"]))


def pads() -> Generated:
    out = ["(pcb isolation: small pads)", "G21 G90 G17 G94", "S12000 M3", "G0 Z1"]
    radius, segments = 0.6, 24
    for row in range(4):
        for col in range(6):
            cx, cy = 3.0 + 2.54 * col, 3.0 + 2.54 * row
            out += [f"G0 X{cx + radius:.4f} Y{cy:.4f}", "G1 Z-0.05 F100", "F300"]
            out += [f"G1 X{cx + radius * math.cos(a):.4f} Y{cy + radius * math.sin(a):.4f}"
                    for a in (2.0 * math.pi * k / segments for k in range(1, segments + 1))]
            out.append("G0 Z0.5")
    return Generated(_lines(out, ["G0 Z5", "M5", "M2"]))


def contour() -> Generated:
    count = 4000
    points = []
    for k in range(count + 1):
        a = 2.0 * math.pi * k / count
        r = 40.0 + 1.5 * math.sin(7.0 * a) + 0.8 * math.cos(3.0 * a)
        points.append((r * math.cos(a), r * math.sin(a)))
    x0, y0 = points[0]
    return Generated(_lines(
        ["(a long smooth contour)", "G21 G90 G17 G94", "S12000 M3", "M8",
         f"G0 X{x0:.4f} Y{y0:.4f} Z2", "G1 Z-1 F500", "F3000"],
        [f"G1 X{x:.4f} Y{y:.4f}" for x, y in points[1:]], ["G0 Z5", "M9", "M5", "M2"]))


def features() -> Generated:
    return Generated(_lines([
        "(offsets, a tool length, dwells, spindle, coolant, arcs, G28)",
        "G21 G90 G17 G94",
        "G10 L2 P1 X10 Y5 Z0",
        "G10 L2 P2 X-20 Y30 Z-2",
        "T2 M6",
        "G43 H2",
        "S8000 M3",
        "G4 P0.5 (spindle up to speed)",
        "G54",
        "G0 X0 Y0 Z5 M8",
        "G1 Z-1 F300",
        "G1 X20 F1200",
        "G2 X30 Y10 I0 J10",
        "G4 P0.25",
        "G0 Z5",
        "G55",
        "G0 X5 Y5",
        "G92 X0 Y0",
        "G1 Z-0.5 F400",
        "G1 X10 Y10 F900",
        "G3 X0 Y0 R10",
        "M9",
        "G92.1",
        "G28",
        "M5",
        "M2",
    ]), tool_lengths_mm={1: 25.0, 2: 12.5})


GENERATED = {"circle720": circle720, "square": square, "pads": pads, "contour": contour,
             "features": features}
