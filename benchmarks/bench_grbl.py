"""Grbl 1.1h's own planner and stepper on the samples and their conversions: cycle times at
the programmed feeds and with the cutting feeds scaled to 2400, 4000 and 6000 mm/min,
streamed with character counting and with send-and-wait, the blocks, and the deviation.

    .venv/bin/python benchmarks/bench_grbl.py [PROG ...] [--no-samples] [--extra]
        [--json OUT] [--tolerance 0.01] [--cpu-ms 0] [--driver PATH]

Every program is first made acceptable to stock Grbl 1.1h (``grbl_client.grbl_valid``: tool
changes, G43 H, G64 and M7 taken out, LinuxCNC's helix turns written as single turns), then
converted with ``subtraj convert --profile grbl --tolerance <band>mm``.  The machine is
``grbl_client.MACHINE`` (250 steps/mm, 6000 mm/min, 500 mm/s^2, $11 0.01 mm, $12 0.002 mm);
the driver is built from ``tests/grbl/`` into ``~/.cache/subtraj/grbl`` (or ``--driver``).

``--extra`` adds programs that are not samples, written by :func:`extra_programs`: circles
of 360 and 3600 chords, small pads of 8 to 64 chords, an Archimedean spiral and a sine wave
of short segments, a gear outline tessellated by turning angle.

Columns: the cycle time of the original and of the output, and their ratio, with character
counting (stream.py's 127-byte window) and with send-and-wait (one line, then its reply), at
115200 baud; the planner blocks of each; the deviation: the output's planned path from the
original's (Grbl's own arc chords, sampled every 0.5 um), and the machine's positions after
every step from the original's planned path (one step is 4 um).  Markdown on stdout.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))

import numpy as np  # noqa: E402
from grbl_client import (  # noqa: E402
    GrblRun,
    build_driver,
    grbl_valid,
    path_deviation,
    run,
    scale_feeds,
)
from lcnc_analysis import nearest_distances  # noqa: E402
from lcnc_client import convert  # noqa: E402

SAMPLES = ["fusion_flower.nc", "pcb2gcode_iso.ngc", "sheetcam_laser.ngc", "mach3_inch.tap",
           "vectric_pocket.tap"]
FEEDS: list[float | None] = [None, 2400.0, 4000.0, 6000.0]


def _polyline(points: np.ndarray, feed: float, depth: float = -0.5) -> list[str]:
    return ([f"G0 X{points[0, 0]:.4f} Y{points[0, 1]:.4f}", f"G1 Z{depth} F250", f"F{feed:g}"]
            + [f"G1 X{x:.4f} Y{y:.4f}" for x, y in points[1:].tolist()] + ["G0 Z3"])


def _ring(radius: float, chords: int, cx: float = 0.0, cy: float = 0.0) -> np.ndarray:
    angle = np.linspace(0.0, 2.0 * np.pi, chords + 1)
    return np.column_stack([cx + radius * np.cos(angle), cy + radius * np.sin(angle)])


def extra_programs(folder: Path) -> list[Path]:
    """Programs that are not samples (see the module docstring), written into ``folder``."""
    head = ["G21 G90 G17 G94", "G0 Z3"]
    programs: dict[str, list[str]] = {
        "circle360_r10.ngc": _polyline(_ring(10.0, 360), 1200.0),
        "circle3600_r10.ngc": _polyline(_ring(10.0, 3600), 1200.0),
    }
    pads: list[str] = []
    for k, (radius, chords) in enumerate([(0.5, 24), (0.8, 32), (1.2, 48), (2.0, 64),
                                          (0.6, 16), (0.3, 8)]):
        pads += _polyline(_ring(radius, chords, 5.0 * k, 0.0), 600.0, -0.05)
    programs["pads.ngc"] = pads
    turn = np.arange(0.0, 20.0 * np.pi, 0.02)
    radius = 1.0 + 9.0 * turn / turn[-1]
    programs["spiral.ngc"] = _polyline(np.column_stack([radius * np.cos(turn),
                                                        radius * np.sin(turn)]), 2000.0)
    x = np.arange(0.0, 40.001, 0.05)
    programs["sine.ngc"] = _polyline(np.column_stack([x, 3.0 * np.sin(x / 2.0)]), 1000.0)
    angle = np.linspace(0.0, 2.0 * np.pi, 4001)
    gear = 20.0 + 1.5 * np.tanh(4.0 * np.sin(20.0 * angle))
    outline = np.column_stack([gear * np.cos(angle), gear * np.sin(angle)])
    keep, bent = [0], 0.0
    for i in range(1, len(outline) - 1):  # a CAM-style tessellation: a point every 3 degrees
        a, b = outline[i] - outline[keep[-1]], outline[i + 1] - outline[i]
        bent += abs(np.arctan2(a[0] * b[1] - a[1] * b[0], a @ b))
        if bent > 0.05 or np.linalg.norm(a) > 1.0:
            keep.append(i)
            bent = 0.0
    programs["gear.ngc"] = _polyline(outline[keep + [len(outline) - 1]], 1500.0)
    paths = []
    for name, body in programs.items():
        path = folder / name
        path.write_text("\n".join([*head, *body, "M2"]) + "\n")
        paths.append(path)
    return paths


def trace_deviation(output: GrblRun, original: GrblRun) -> float:
    """The largest distance (mm) of the machine's positions (every step of the output's run)
    from the original's planned path (rapids are the same lines in both)."""
    path = original.planned_path
    if not len(output.trace):
        return 0.0
    return float(nearest_distances(output.trace[:, 1:4], path[:-1], path[1:]).max())


def case(driver: Path, source: Path, feed: float | None, work: Path, tolerance_mm: float,
         cpu_ms: float) -> dict[str, object]:
    """One program at one feed: both runs, both streamings."""
    text = grbl_valid(source.read_text(encoding="latin-1"))
    label = "own" if feed is None else f"{feed:.0f}"
    original = work / f"{source.stem}-{label}{source.suffix}"
    original.write_text(text if feed is None else scale_feeds(text, feed), encoding="latin-1")
    output = work / f"{source.stem}-{label}.grbl{source.suffix}"
    done = convert(original, output, tolerance_mm, ["--profile", "grbl"])
    if done.returncode != 0:
        return {"program": source.name, "feed": label, "error": done.stderr.strip()}
    row: dict[str, object] = {"program": source.name, "feed": label}
    counting = [run(driver, p, cpu_ms=cpu_ms) for p in (original, output)]
    waiting = [run(driver, p, window=0, cpu_ms=cpu_ms, trace=False) for p in (original, output)]
    row.update(
        cc_original_s=counting[0].cycle_time_s, cc_output_s=counting[1].cycle_time_s,
        sw_original_s=waiting[0].cycle_time_s, sw_output_s=waiting[1].cycle_time_s,
        blocks_original=len(counting[0].blocks), blocks_output=len(counting[1].blocks),
        errors_original=len(counting[0].errors), errors_output=len(counting[1].errors),
        dev_plan_um=1000.0 * path_deviation(counting[1].planned_path,
                                            counting[0].planned_path, 0.0005,
                                            counting[1].feed_segments),
        dev_steps_um=1000.0 * trace_deviation(counting[1], counting[0]),
    )
    return row


def _pair(row: dict[str, object], kind: str) -> tuple[str, str]:
    a, b = float(row[f"{kind}_original_s"]), float(row[f"{kind}_output_s"])  # type: ignore[arg-type]
    return f"{a:.3f} / {b:.3f}", f"{b / a:.4f}"


def table(rows: list[dict[str, object]]) -> str:
    out = ["| program | feed | char counting: original / output s | ratio | "
           "send-and-wait: original / output s | ratio | blocks | planned path µm | "
           "steps µm |", "|---|---|---|---|---|---|---|---|---|"]
    for row in rows:
        if "error" in row:
            out.append(f"| {row['program']} | {row['feed']} | {row['error']} |||||||")
            continue
        cc, cc_ratio = _pair(row, "cc")
        sw, sw_ratio = _pair(row, "sw")
        errors = int(row["errors_output"])  # type: ignore[call-overload]
        note = f" ({errors} errors)" if errors else ""
        out.append(f"| {row['program']} | {row['feed']} | {cc} | {cc_ratio} | {sw} | "
                   f"{sw_ratio} | {row['blocks_original']} / {row['blocks_output']}{note} | "
                   f"{row['dev_plan_um']:.2f} | {row['dev_steps_um']:.2f} |")
    return "\n".join(out)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("programs", nargs="*", type=Path)
    parser.add_argument("--no-samples", action="store_true")
    parser.add_argument("--extra", action="store_true", help="add the generated programs")
    parser.add_argument("--json", type=Path)
    parser.add_argument("--tolerance", type=float, default=0.01, help="the band, mm")
    parser.add_argument("--cpu-ms", type=float, default=0.0,
                        help="AVR time per planned block (a 328P: about 2.5)")
    parser.add_argument("--driver", type=Path, help="a built grbl_driver")
    args = parser.parse_args()
    cache = Path.home() / ".cache" / "subtraj" / "grbl"
    cache.mkdir(parents=True, exist_ok=True)
    driver = args.driver or build_driver(cache)
    sources = ([] if args.no_samples else [ROOT / "samples" / name for name in SAMPLES])
    sources += args.programs
    rows = []
    start = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="bench-grbl-") as folder:
        if args.extra:
            extra = Path(folder) / "extra"
            extra.mkdir()
            sources += extra_programs(extra)
        for source in sources:
            for feed in FEEDS:
                rows.append(case(driver, source, feed, Path(folder), args.tolerance,
                                 args.cpu_ms))
                print(f"{source.name} {rows[-1]['feed']}: done", file=sys.stderr, flush=True)
    print(table(rows))
    print(f"\n{len(rows)} cases in {time.monotonic() - start:.0f} s "
          f"(band {args.tolerance * 1000:g} um, AVR {args.cpu_ms:g} ms a block)")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
