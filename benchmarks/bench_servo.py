"""Servo streams within per-axis limits: our passes against TOPP-RA and Ruckig, and corners.

For each path (the four sample curves, a tessellated circle, a square, a diagonal line; the
point lists fitted as ``benchmarks/servo_table.py`` does, with Eq. (1)'s chord-error cap):

* ``ours``: :func:`subtraj.core.motion.time_parameterise` on the smooth model at the full
  limits: the duration of the profile and the time to compute it;
* ``stream``: :func:`subtraj.core.motion.servo_stream`, the rows one period apart within the
  limits as the consumer sees them (rounding, polyline kinks and a 1 % share held back):
  rows x Ts, the time to compute and check it;
* ``toppra``: TOPP-RA (``toppra``) on a cubic spline through the same vertices, on the same
  grid, with the feed cap as the velocity limit of an extra coordinate s (its acceleration
  unlimited): the duration of its parameterisation and the time to compute it;
* ``ruckig``: Ruckig (``ruckig``) point to point with a jerk limit of 1e12 mm/s^3 (no jerk
  limit, as the others) and each axis's velocity limit lowered to its share of the feed,
  for the paths made of straight moves between stops only: a community Ruckig has no
  intermediate waypoints, so it cannot follow a curve.

Then corners: the square and polygons stop at every corner, or round it with an arc inside a
band (:func:`subtraj.core.motion.corners.fillet_corners`); the streams' durations.

toppra and ruckig are imported only where present (they are not dependencies): run it with
them on the path, e.g. ``PYTHONPATH=/tmp/toppra-venv/lib/python3.11/site-packages
.venv/bin/python benchmarks/bench_servo.py [--repeat 3] [--json FILE]``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from subtraj.core.curves.polyline import polyline_curve
from subtraj.core.motion import axis_limits, path_grid, servo_stream, time_parameterise
from subtraj.core.motion.corners import fillet_corners
from subtraj.core.motion.path import sharp_vertices
from subtraj.core.motion.profile import polyline_tolerance_mm
from subtraj.gcode.points import read_point_run

sys.path.insert(0, str(Path(__file__).resolve().parent))
from servo_table import ServoPath, servo_path  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
PERIOD_S = 1e-3
VELOCITY = 100.0  # mm/s, every axis
ACCEL = 1000.0  # mm/s^2, every axis
FEED = 6000.0  # mm/min
CHORD_ERROR = 1e-3  # mm


def best_of(repeat: int, work: Callable[[], Any]) -> tuple[float, Any]:
    """(best wall time of ``repeat`` runs, the last result)."""
    best, result = math.inf, None
    for _ in range(repeat):
        start = time.perf_counter()
        result = work()
        best = min(best, time.perf_counter() - start)
    return best, result


def fitted(points: np.ndarray, closed: bool, corner_angle_deg: float = 180.0) -> ServoPath:
    """Fitted as servo_table does: a polyline whose kinks cost at most 1 % of the limit."""
    fine = polyline_tolerance_mm(axis_limits(VELOCITY, ACCEL, axes=1), PERIOD_S)
    return servo_path(points, closed, feed_mm_min=FEED, period_s=PERIOD_S,
                      chord_error_mm=CHORD_ERROR, tolerance_mm=fine,
                      corner_angle_deg=corner_angle_deg)


def straight(points: np.ndarray) -> ServoPath:
    """A polyline of straight moves that stops at every interior vertex."""
    curve = polyline_curve(np.asarray(points, dtype=np.float64))
    count = len(curve.vertices_mm)
    return ServoPath(vertices_mm=curve.vertices_mm, arc_mm=curve.arc_mm,
                     cap_mm_s=np.full(count, FEED / 60.0), closed=False,
                     stops=np.arange(1, count - 1, dtype=np.int64))


def polygon(sides: int, radius: float) -> np.ndarray:
    t = np.linspace(0.0, 2.0 * np.pi, sides + 1)
    return np.column_stack([radius * np.cos(t), radius * np.sin(t)])


def cases() -> dict[str, ServoPath]:
    out = {}
    for name in ("gears", "spiral", "flower", "figure8"):
        run = read_point_run((ROOT / "samples" / f"{name}.csv").read_text().splitlines())
        out[name] = fitted(run.points_mm[:, :run.dims], run.closed)
    out["circle360"] = fitted(polygon(360, 10.0)[:-1], True)
    out["square10"] = straight(np.array([[0, 0], [10, 0], [10, 10], [0, 10], [0, 0]], float))
    out["line"] = straight(np.array([[0.0, 0.0], [30.0, 20.0]]))
    return out


def pieces(path: ServoPath) -> list[tuple[int, int]]:
    """The vertex ranges between stops (inclusive)."""
    cuts = [0, *path.stops.tolist(), len(path.vertices_mm) - 1]
    return list(zip(cuts[:-1], cuts[1:], strict=True))


def ours(path: ServoPath, repeat: int) -> dict[str, Any]:
    limits = axis_limits(VELOCITY, ACCEL, axes=path.vertices_mm.shape[1])
    spacing = min(float(path.cap_mm_s.max()), VELOCITY) * PERIOD_S
    grid = path_grid(path.vertices_mm, path.arc_mm, path.cap_mm_s, spacing_mm=spacing,
                     closed=path.closed, stops=path.stops)
    seconds, profile = best_of(repeat, lambda: time_parameterise(grid, limits))
    stream_s, stream = best_of(repeat, lambda: servo_stream(
        path.vertices_mm, path.arc_mm, limits, period_s=PERIOD_S, feed_cap_mm_s=path.cap_mm_s,
        closed=path.closed, stops=path.stops))
    return {"vertices": len(path.vertices_mm), "grid": len(grid.arc_mm),
            "length_mm": float(path.arc_mm[-1]), "duration_s": profile.duration_s,
            "compute_s": seconds, "stream_s": stream.duration_s, "stream_compute_s": stream_s,
            "stream_worst": stream.ratios.worst, "repairs": stream.repairs,
            "grid_arc": grid.arc_mm}


def toppra_run(path: ServoPath, grid_arc: np.ndarray, repeat: int) -> dict[str, Any] | None:
    try:
        import toppra
        import toppra.algorithm
        import toppra.constraint
    except ImportError:
        return None
    toppra.setup_logging("ERROR") if hasattr(toppra, "setup_logging") else None
    dim = path.vertices_mm.shape[1]
    total, seconds = 0.0, 0.0
    for a, b in pieces(path):
        s = path.arc_mm[a:b + 1] - path.arc_mm[a]
        way = np.column_stack([path.vertices_mm[a:b + 1], s])
        caps = path.cap_mm_s[a:b + 1]
        spline = toppra.SplineInterpolator(s, way)
        inside = grid_arc[(grid_arc >= path.arc_mm[a]) & (grid_arc <= path.arc_mm[b])]
        gridpoints = np.unique(np.concatenate([[0.0], inside - path.arc_mm[a], [s[-1]]]))
        gridpoints = gridpoints[gridpoints <= s[-1]]

        def vlim(at: float, s: np.ndarray = s, caps: np.ndarray = caps) -> np.ndarray:
            cap = float(np.interp(at, s, caps))
            return np.array([[-VELOCITY, VELOCITY]] * dim + [[-cap, cap]])

        alim = np.array([[-ACCEL, ACCEL]] * dim + [[-1e9, 1e9]])
        constraints = [toppra.constraint.JointVelocityConstraintVarying(vlim),
                       toppra.constraint.JointAccelerationConstraint(alim)]

        def solve(constraints: list = constraints, spline: Any = spline,
                  gridpoints: np.ndarray = gridpoints) -> np.ndarray:
            algo = toppra.algorithm.TOPPRA(constraints, spline, gridpoints=gridpoints)
            return algo.compute_parameterization(0.0, 0.0)[1]

        took, sd = best_of(repeat, solve)
        if sd is None or not np.isfinite(sd).all():
            return {"failed": True}
        both = sd[:-1] + sd[1:]
        total += float(np.sum(2.0 * np.diff(gridpoints) / both))
        seconds += took
    return {"duration_s": total, "compute_s": seconds}


def ruckig_run(path: ServoPath, repeat: int) -> dict[str, Any] | None:
    try:
        import ruckig
    except ImportError:
        return None
    if any(b - a != 1 for a, b in pieces(path)):
        return None  # curves: a community Ruckig has no intermediate waypoints
    dim = path.vertices_mm.shape[1]
    total, seconds = 0.0, 0.0
    for a, b in pieces(path):
        otg = ruckig.Ruckig(dim)
        inp = ruckig.InputParameter(dim)
        inp.current_position = path.vertices_mm[a].tolist()
        inp.target_position = path.vertices_mm[b].tolist()
        inp.current_velocity = inp.current_acceleration = [0.0] * dim
        inp.target_velocity = inp.target_acceleration = [0.0] * dim
        # the feed caps the path speed: on a straight move that is each axis's share of it
        share = np.abs(path.vertices_mm[b] - path.vertices_mm[a]) / (path.arc_mm[b]
                                                                    - path.arc_mm[a])
        feed = float(min(path.cap_mm_s[a], path.cap_mm_s[b]))
        inp.max_velocity = np.minimum(VELOCITY, np.maximum(feed * share, 1e-9)).tolist()
        inp.max_acceleration = [ACCEL] * dim
        inp.max_jerk = [1e12] * dim
        inp.synchronization = ruckig.Synchronization.Phase  # a straight line
        trajectory = ruckig.Trajectory(dim)

        def solve(otg: Any = otg, inp: Any = inp, trajectory: Any = trajectory) -> float:
            otg.calculate(inp, trajectory)
            return float(trajectory.duration)

        took, duration = best_of(repeat, solve)
        total += duration
        seconds += took
    return {"duration_s": total, "compute_s": seconds}


def corner_study(bands_mm: tuple[float, ...]) -> list[dict[str, Any]]:
    """Stop at every corner, or round it inside each band: the streams' durations."""
    limits = axis_limits(VELOCITY, ACCEL, axes=2)
    shapes = {"square10": np.array([[0, 0], [10, 0], [10, 10], [0, 10], [0, 0]], float),
              "hexagon5": polygon(6, 5.0), "12-gon5": polygon(12, 5.0),
              "zigzag": np.array([[0.0, 0.0], [2, 1], [4, 0], [6, 1], [8, 0], [10, 1]])}
    rows = []
    for name, points in shapes.items():
        corners = sharp_vertices(points, 1.0)
        stop = straight(points)
        stopped = servo_stream(stop.vertices_mm, stop.arc_mm, limits, period_s=PERIOD_S,
                               feed_cap_mm_s=FEED / 60.0, stops=stop.stops)
        row: dict[str, Any] = {"shape": name, "stop_s": stopped.duration_s}
        for band in bands_mm:
            x, arc = fillet_corners(points, corners, band,
                                    sagitta_mm=polyline_tolerance_mm(limits, PERIOD_S))
            rounded = servo_stream(x, arc, limits, period_s=PERIOD_S, feed_cap_mm_s=FEED / 60.0)
            row[f"round_{band * 1e3:g}um_s"] = rounded.duration_s
        rows.append(row)
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    report: dict[str, Any] = {"limits": {"velocity_mm_s": VELOCITY, "accel_mm_s2": ACCEL,
                                         "feed_mm_min": FEED, "chord_error_mm": CHORD_ERROR,
                                         "period_s": PERIOD_S}, "paths": {}}
    print("| path | vertices | grid | ours s | stream s | toppra s | ruckig s | ours/toppra "
          "| compute ours ms | stream ms | toppra ms | ruckig ms |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name, path in cases().items():
        mine = ours(path, args.repeat)
        grid_arc = mine.pop("grid_arc")
        topp = toppra_run(path, grid_arc, args.repeat)
        ruck = ruckig_run(path, args.repeat)
        report["paths"][name] = {"ours": mine, "toppra": topp, "ruckig": ruck}

        def cell(part: dict[str, Any] | None, key: str, scale: float = 1.0,
                 digits: int = 4) -> str:
            if part is None or key not in part:
                return "-"
            return f"{part[key] * scale:.{digits}f}"

        ratio = (f"{mine['duration_s'] / topp['duration_s']:.4f}"
                 if topp and "duration_s" in topp else "-")
        print(f"| {name} | {mine['vertices']} | {mine['grid']} | {mine['duration_s']:.4f} | "
              f"{mine['stream_s']:.3f} | {cell(topp, 'duration_s')} | "
              f"{cell(ruck, 'duration_s')} | {ratio} | {mine['compute_s'] * 1e3:.2f} | "
              f"{mine['stream_compute_s'] * 1e3:.2f} | {cell(topp, 'compute_s', 1e3, 1)} | "
              f"{cell(ruck, 'compute_s', 1e3, 3)} |")
    corners = corner_study((0.001, 0.01, 0.1))
    report["corners"] = corners
    print("\n| shape | stop at corners s | " + " | ".join(
        k.removeprefix("round_").removesuffix("_s") + " band s" for k in corners[0]
        if k.startswith("round_")) + " |")
    print("|---|---|" + "---|" * (len(corners[0]) - 2))
    for row in corners:
        print(f"| {row['shape']} | {row['stop_s']:.3f} | " + " | ".join(
            f"{v:.3f}" for k, v in row.items() if k.startswith("round_")) + " |")
    if args.json is not None:
        args.json.write_text(json.dumps(report, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
