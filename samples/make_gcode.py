"""Write the G-code samples in this folder (our own programs, in the habits of common CAM posts).

    python samples/make_gcode.py        # rewrites samples/*.nc, *.ngc, *.tap

* fusion_flower.nc — Fusion 360 style: ``%`` markers, trailing-dot numbers, G43 with Z,
  arc lead-in/out, thousands of short G1 segments on a smooth contour, G28 G91 Z0 at the end.
* vectric_pocket.tap — Vectric style: compact words, G00/G01 with leading zeros, R arcs both
  ways (negative R beyond 180°), full circle, helical ramp, a zig-zag with sharp corners,
  XZ and YZ arcs.
* mach3_inch.tap — Mach3 style, inch: N numbers on every line, CRLF endings, latin-1 comments
  (° and Ø), tool change with G43, G55, M4, mist, dwell, a G91 incremental section, a
  two-turn helix (P2).
* pcb2gcode_iso.ngc — pcb2gcode style: commented modal lines, G64 P, dwell, isolation
  traces with 45°/90° corners and round pads made of short segments.
* sheetcam_laser.ngc — SheetCam style for a laser or plasma table: no Z word anywhere (the Z
  position stays unknown, it is smoothed in X and Y only), M3/M5 at every pierce, a contour of
  short segments, a rounded rectangle of lines and G2 arcs, a full-circle G3 hole.
* pycam_params.ngc — PyCAM style: safety height and depth in ``#1``/``#2``, read by every
  plunge and retract; a contour of plain segments and one of ``[ ]`` expressions.
* ocode_parts.ngc — LinuxCNC's own language: named parameters, an O-word sub called from a
  repeat loop, a while loop, if/else, a polar bolt circle (``G91 G81 ^60 L6``), a G5.2 NURBS
  curve, ``G17 G2`` arcs with their plane on every line.
* drill_cycles.ngc — a CAM post's drilling operations (Fusion 360 / HSM style, mm): spot
  drilling with G81 and G82 dwells, peck drilling with G83, chip breaking with G73, boring with
  G85 and G89, G98 and G99 retracts, a G91 row of holes with L repeats, cycles that follow
  cycles with only X and Y.
"""

from __future__ import annotations

import math
from pathlib import Path

HERE = Path(__file__).resolve().parent


def num(value: float, decimals: int = 3, trailing_dot: bool = False) -> str:
    """Fixed decimals with trailing zeros removed, as CAM posts write them."""
    text = f"{value:.{decimals}f}".rstrip("0")
    if text.endswith(".") and not trailing_dot:
        text = text[:-1]
    if text in ("-0", "-0.", "-"):
        text = "0." if trailing_dot else "0"
    if text.startswith("-0."):
        text = "-" + text[2:]
    elif text.startswith("0."):
        text = text[1:] if len(text) > 2 else text
    return text or "0"


def flower(theta: float) -> tuple[float, float]:
    r = 20.0 + 3.0 * math.cos(5.0 * theta)
    return 40.0 + r * math.cos(theta), 30.0 + r * math.sin(theta)


def fusion_flower() -> str:
    out = [
        "%",
        "(FLOWER CONTOUR)",
        "(Machine)",
        "(  vendor: generic 3-axis)",
        "(T1  D=6. CR=0. - ZMIN=-1.5 - flat end mill)",
        "G90 G94 G17",
        "G21",
        "",
        "(2D Contour1)",
        "T1 M6",
        "S12000 M3",
        "G54",
        "M8",
    ]
    x0, y0 = flower(0.0)
    out += [f"G0 X{num(x0 + 3, trailing_dot=True)} Y{num(y0 - 3, trailing_dot=True)}",
            "G43 Z15. H1", "G0 Z5.", "G1 Z-1.5 F300."]
    # lead-in: quarter arc, tangent to the contour at its start (which heads +Y)
    out.append(f"G2 X{num(x0)} Y{num(y0)} I0. J3. F1200.")
    count = 2400
    prev = (x0, y0)
    for k in range(1, count + 1):
        x, y = flower(2 * math.pi * k / count)
        words = []
        if num(x) != num(prev[0]):
            words.append(f"X{num(x)}")
        if num(y) != num(prev[1]):
            words.append(f"Y{num(y)}")
        if words:
            out.append("G1 " + " ".join(words) if k == 1 else " ".join(words))
        prev = (x, y)
    out += [
        f"G2 X{num(x0 + 3)} Y{num(y0 + 3)} I3. J0.",
        "G0 Z15.",
        "",
        "(Drill ring)",
        "G0 X70. Y30.",
        "G1 Z-0.5 F200.",
        "G2 X70. Y30. I-5. J0. F800.",
        "G0 Z15.",
        "M9",
        "M5",
        "G28 G91 Z0.",
        "G90",
        "M30",
        "%",
    ]
    return "\n".join(out) + "\n"


def vectric_pocket() -> str:
    out = [
        "( VECTRIC-STYLE POCKET )",
        "( File created by make_gcode.py )",
        "( Toolpath: Pocket 1 )",
        "T1 M06",
        "G21 G17 G90 G40 G49 G80",
        "G94",
        "G00 Z10.000",
        "S16000 M03",
        "G00 X0.000 Y0.000 Z5.000",
        "G01 Z-1.000 F250.0",
        "G01X20.000Y0.000F1500.0",
        "G03X30.000Y10.000R10.000",
        "G02X40.000Y20.000R10.000",
        "G03X40.000Y40.000R-15.000",  # more than half a turn
        "G02X20.000Y40.000R10.000",
        "G01X0.000Y40.000",
        "G01X0.000Y0.000",
    ]
    # zig-zag clearing: sharp 90° corners, long and short moves mixed
    y = 2.0
    x_left, x_right = 2.0, 18.0
    out.append(f"G01X{x_left:.3f}Y{y:.3f}")
    for row in range(6):
        x_to = x_right if row % 2 == 0 else x_left
        out.append(f"G01X{x_to:.3f}")
        y += 3.0
        out.append(f"G01Y{y:.3f}")
    out += [
        "G00 Z5.000",
        "( Toolpath: Ring 1 - full circle and helical ramp )",
        "G00 X60.000 Y20.000",
        "G01 Z0.000 F250.0",
        "G02 X60.000 Y20.000 Z-0.800 I-6.000 J0.000 F600.0",
        "G02 X60.000 Y20.000 Z-1.600 I-6.000 J0.000",
        "G02 X60.000 Y20.000 I-6.000 J0.000",
        "G03 X48.000 Y20.000 I-6.000 J0.000",
        "G00 Z5.000",
        "( Toolpath: Profile in XZ and YZ )",
        "G00 X80.000 Y0.000",
        "G01 Z0.000 F300.0",
        "G18",
        "G02 X90.000 Z0.000 I5.000 K0.000",
        "G03 X100.000 Z0.000 R5.000",
        "G19",
        "G02 Y10.000 Z0.000 J5.000 K0.000",
        "G03 Y14.000 Z-2.000 R5.000",
        "G17",
        "G00 Z10.000",
        "G00 X0.000 Y0.000",
        "M05",
        "M02",
    ]
    return "\n".join(out) + "\n"


def mach3_inch() -> str:
    lines = [
        "(Sign text - inch, Mach3-style post)",
        "(Tool: \xd8 1/4in end mill, 90\xb0 V-bit for the chamfer)",
        "G20 G90 G40 G17",
        "G64",
        "T2 M6",
        "G43 H2",
        "G55",
        "S8000 M4",
        "M7",
        "G0 Z0.2",
        "G0 X1. Y1.",
        "G4 P0.5",
        "G1 Z-0.02 F15.",
        "G1 X1.5 F40.",
    ]
    # a sine wave of short segments, inch
    for k in range(1, 301):
        x = 1.5 + 2.0 * k / 300
        y = 1.0 + 0.25 * math.sin(2 * math.pi * k / 150)
        lines.append(f"X{x:.4f} Y{y:.4f}")
    lines += [
        "G2 X3.5 Y0.5 I0. J-0.25",
        "G3 X4. Y0. R0.5",
        "G0 Z0.2",
        "G91",
        "G0 X0.5",
        "G1 Z-0.22 F15.",
        "G1 X0.25 Y0.25 F30.",
        "X0.25 Y0.",
        "X0. Y-0.25",
        "X-0.25 Y-0.25",
        "G0 Z0.22",
        "G90",
        "G0 X6. Y1.",
        "G1 Z0. F15.",
        "G2 X6. Y1. Z-0.05 I0.25 J0. P2 F20.",
        "G0 Z0.2",
        "M9",
        "M5",
        "M2",
    ]
    numbered = [f"N{10 * (i + 1)} {text}" for i, text in enumerate(lines)]
    return "\r\n".join(numbered) + "\r\n"


def _pad(cx: float, cy: float, r: float, segments: int = 64) -> list[str]:
    out = []
    for k in range(1, segments + 1):
        a = 2 * math.pi * k / segments
        out.append(f"G01 X{cx + r * math.cos(a):.4f} Y{cy + r * math.sin(a):.4f}")
    return out


def pcb2gcode_iso() -> str:
    out = [
        "( pcb2gcode-style isolation routing )",
        "( Software-independent Gcode )",
        "G94 ( Millimeters per minute feed rate. )",
        "G21 ( Units == Millimeters. )",
        "G90 ( Absolute coordinates. )",
        "G64 P0.01 ( set maximum deviation from commanded toolpath )",
        "T1 M6",
        "S10000 ( RPM spindle speed. )",
        "M3 ( Spindle on clockwise. )",
        "G04 P1.0 ( Wait for spindle to get up to speed )",
        "G00 Z2.0 ( Retract )",
        "",
        "F300.0",
    ]
    pads = [(5.0, 5.0), (25.0, 5.0), (25.0, 20.0), (5.0, 20.0)]
    for i, (cx, cy) in enumerate(pads):
        r = 1.2
        out += [f"G00 X{cx + r:.4f} Y{cy:.4f}", "G01 Z-0.05000 F100.0", "F300.0"]
        out += _pad(cx, cy, r)
        # a trace to the next pad, with a 45° dog-leg
        nx, ny = pads[(i + 1) % len(pads)]
        mx, my = (cx + nx) / 2, (cy + ny) / 2
        out += [
            f"G01 X{mx + 1.0:.4f} Y{my + 1.0:.4f}",
            f"G01 X{mx + 1.0:.4f} Y{my + 3.0:.4f}",
            f"G01 X{nx + r:.4f} Y{ny:.4f}",
            "G00 Z2.00000",
        ]
    out += ["G04 P0 ( dwell for no time -- G64 should not smooth over this point )",
            "G00 Z10.000 ( retract )", "", "M5 ( Spindle off. )", "M9 ( Coolant off. )",
            "M2 ( Program end. )"]
    return "\n".join(out) + "\n"


def sheetcam_laser() -> str:
    out = [
        "(SheetCam-style laser profile: the machine has no Z axis)",
        "(Part: cam plate, 3 mm mild steel)",
        "G21 G90 G17 G94",
        "G40",
        "M5",
    ]
    # the cam contour: an egg curve in 0.1 mm segments, cut at F1500
    x0, y0 = 60.0, 40.0
    out += [f"G0 X{x0 + 25.0:.3f} Y{y0:.3f}", "M3 S1000 (laser on)", "G4 P0.2"]
    segments = 1400
    for k in range(1, segments + 1):
        a = 2 * math.pi * k / segments
        r = 20.0 + 5.0 * math.cos(a) + 1.5 * math.cos(2 * a)
        feed = " F1500" if k == 1 else ""
        out.append(f"G1 X{x0 + r * math.cos(a):.3f} Y{y0 + r * math.sin(a):.3f}{feed}")
    out += ["M5 (laser off)"]
    # a rounded rectangle: lines and 90° G2 arcs of radius 4, clockwise
    left, bottom, right, top, rad = 10.0, 10.0, 40.0, 30.0, 4.0
    out += [f"G0 X{left:.3f} Y{bottom + rad:.3f}", "M3 S800", "G4 P0.2",
            f"G1 X{left:.3f} Y{top - rad:.3f} F1200",
            f"G2 X{left + rad:.3f} Y{top:.3f} I{rad:.3f} J0",
            f"G1 X{right - rad:.3f} Y{top:.3f}",
            f"G2 X{right:.3f} Y{top - rad:.3f} I0 J{-rad:.3f}",
            f"G1 X{right:.3f} Y{bottom + rad:.3f}",
            f"G2 X{right - rad:.3f} Y{bottom:.3f} I{-rad:.3f} J0",
            f"G1 X{left + rad:.3f} Y{bottom:.3f}",
            f"G2 X{left:.3f} Y{bottom + rad:.3f} I0 J{rad:.3f}",
            "M5"]
    # a hole: full circle, counter-clockwise, with a short straight lead-in
    out += ["G0 X22.000 Y20.000", "M3 S800", "G4 P0.2", "G1 X25.000 Y20.000 F900",
            "G3 X25.000 Y20.000 I-3.000 J0", "M5", "G0 X0 Y0", "M2"]
    return "\n".join(out) + "\n"


def pycam_params() -> str:
    """PyCAM style: the safety height and the depth in numbered parameters, every plunge
    and retract reading them; a contour of plain segments and one written with
    expressions."""
    out = ["(PyCAM-style program: parameters for the safety height and depth)",
           "G21 (metric)", "G90 (absolute)", "G40 G49 G54 G61", "#1=5.000 (safety height)",
           "#2=-1.500 (cutting depth)", "#3=0.5 (step)", "T1 M6", "S8000 M3",
           "G0 Z#1", "G0 X10.000 Y10.000", "G1 Z#2 F150"]
    count = 240
    for k in range(1, count + 1):
        a = 2 * math.pi * k / count
        r = 15.0 + 2.0 * math.sin(3 * a)
        feed = " F600" if k == 1 else ""
        out.append(f"G1 X{25 + r * math.cos(a) - 15:.4f} Y{10 + r * math.sin(a):.4f}{feed}")
    out += ["G0 Z#1", "G0 X40.000 Y10.000", "G1 Z[#2 + #3] F150", "F600"]
    for k in range(1, 121):  # the same contour, its points computed by the controller
        out.append(f"G1 X[40 + 8 * COS[{3 * k}]] Y[10 + 8 * SIN[{3 * k}]]")
    out += ["G0 Z#1", "M5", "M2"]
    return "\n".join(out) + "\n"


def ocode_parts() -> str:
    """A hand-written LinuxCNC program: named parameters, a sub called for each pocket
    depth from a repeat loop, a while loop engraving a spiral, if/else on a parameter, a
    polar bolt circle of drilled holes, a NURBS curve, plane selects on arc lines and a
    finishing contour written with expressions."""
    out = ["(LinuxCNC program: O-word subs and loops, named parameters)",
           "G21 G90 G17 G94", "#<_z_safe> = 5", "#<depth> = -0.5", "#<passes> = 3",
           "#<_feed_xy> = 500", "T2 M6", "S9000 M3", "G0 Z#<_z_safe>", "",
           "o<slot> sub (slot at depth #1, centre #2 #3)",
           "  G0 X[#2 - 5] Y[#3 - 2]", "  G1 Z#1 F200",
           "  G1 X[#2 + 5] F#<_feed_xy>", "  G17 G3 X[#2 + 5] Y[#3 + 2] I0 J2",
           "  G1 X[#2 - 5]", "  G17 G3 X[#2 - 5] Y[#3 - 2] I0 J-2",
           "  G0 Z#<_z_safe>", "o<slot> endsub", "",
           "#<pass> = 1", "o100 repeat [#<passes>]",
           "  o<slot> call [#<depth> * #<pass>] [20] [20]",
           "  #<pass> = [#<pass> + 1]", "o100 endrepeat", "",
           "(a spiral, evaluated by the controller)", "#<a> = 0",
           "G0 X60 Y20", "G1 Z-0.2 F200",
           "o110 while [#<a> LT 720]",
           "  G1 X[60 + #<a> / 72 * COS[#<a>]] Y[20 + #<a> / 72 * SIN[#<a>]] F#<_feed_xy>",
           "  #<a> = [#<a> + 15]", "o110 endwhile", "G0 Z#<_z_safe>", "",
           "o120 if [#<passes> GT 2]", "  (MSG, deep slots: a spring pass)",
           "  o<slot> call [#<depth> * #<passes>] [20] [20]", "o120 else",
           "  G0 X0 Y0", "o120 endif", "",
           "(six holes on a bolt circle of radius 12 about X80 Y20: a polar canned cycle)",
           "G10 L2 P2 X80 Y20 (G55: the circle's centre)", "G55", "G0 X12 Y0 Z#<_z_safe>",
           "G91 G98 G81 ^60 Z-3 R-4 L6 F150", "G90 G80", "G54", "G0 Z#<_z_safe>", "",
           "(a NURBS curve)", "G0 X100 Y0", "G1 Z-0.2 F200",
           "G5.2 X100 Y10 P1 L3", "X110 Y10 P1", "X110 Y0 P2", "X120 Y0 P1", "G5.3",
           "G0 Z#<_z_safe>", "",
           "(the finishing contour: arcs with their plane on every line, expressions)",
           "G0 X20 Y40", "G1 Z#<depth> F200", "F#<_feed_xy>"]
    x, y = 20.0, 40.0
    for k in range(24):
        r = 3.0 + k % 3
        out.append(f"G17 G2 X{x + 2 * r:.3f} Y{y:.3f} I{r:.3f} J0")
        x += 2 * r
        out.append(f"G17 G1 X[{x:.3f} + 0.5] Y[{y:.3f} + SIN[{15 * k}]]")
        x += 0.5
        y += math.sin(math.radians(15 * k))
    out += ["G0 Z#<_z_safe>", "M5", "M2"]
    return "\n".join(out) + "\n"


def drill_cycles() -> str:
    """A CAM post's drilling program (mm): four tools' canned cycles over a plate of holes,
    as HSM-style posts write them (one cycle line with every word, then X Y only)."""
    out = ["%", "(DRILL CYCLES - PLATE 60 X 40)", "(T1 D=6. - SPOT DRILL)",
           "(T2 D=5. - PECK DRILL, ZMIN=-12.)", "(T3 D=8. - BORE)",
           "G90 G94 G17 G91.1", "G21", "G53 G0 Z0.", "",
           "(SPOT DRILL)", "T1 M6", "S3000 M3", "G54", "G0 X10. Y10.", "G43 Z15. H1",
           "G0 Z5.", "G98 G81 X10. Y10. Z-1. R2. F200.", "X30.", "X50.",
           "G99 G82 X50. Y30. Z-1.5 R2. P0.3 F150.", "X30.", "X10.", "G80", "G0 Z15.", "",
           "(PECK DRILL)", "M5", "T2 M6", "S2500 M3", "G0 X10. Y10.", "G43 Z15. H2",
           "G0 Z5.", "G98 G83 X10. Y10. Z-12. R2. Q3. F120.", "X30.",
           "G99 G73 X50. Y10. Z-8. R1. Q2.5 F150.", "Y30.", "G98 X30.",
           "G83 X10. Y30. Z-10. R2. Q4. F120.", "G80", "G0 Z15.", "",
           "(BORE, A ROW OF HOLES: G91 WITH L REPEATS)", "M5", "T3 M6", "S1200 M3",
           "G0 X5. Y20.", "G43 Z15. H3", "G0 Z10.",
           "G91 G98 G85 X12.5 Z-6. R-8. L4 F90.", "G90 G80",
           "G0 X50. Y20.", "G99 G89 X55. Y20. Z-5. R1. P0.5 F60.", "G80", "G0 Z15.", "",
           "M5", "G53 G0 Z0.", "M30", "%"]
    return "\n".join(out) + "\n"


def main() -> None:
    files = {
        "fusion_flower.nc": fusion_flower(),
        "vectric_pocket.tap": vectric_pocket(),
        "mach3_inch.tap": mach3_inch(),
        "pcb2gcode_iso.ngc": pcb2gcode_iso(),
        "sheetcam_laser.ngc": sheetcam_laser(),
        "pycam_params.ngc": pycam_params(),
        "ocode_parts.ngc": ocode_parts(),
        "drill_cycles.ngc": drill_cycles(),
    }
    for name, text in files.items():
        (HERE / name).write_bytes(text.encode("latin-1"))
        print(f"wrote {name}: {text.count(chr(10))} lines")


if __name__ == "__main__":
    main()
