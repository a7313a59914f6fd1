"""A point list to a servo table within a machine's per-axis limits, end to end.

The points are cut at their sharp corners (turns above ``--corner-angle``: the machine stops
there), each stretch is fitted with the subdivision curve (:func:`subtraj.core.curves.build_curve`
through :func:`subtraj.core.feed.limit.limited_curve`, whose Eq. (1) gives the chord-error
cap of the feed), and the joined polyline becomes one servo stream from rest to rest
(:func:`subtraj.core.motion.servo_stream`), written as the CSV servo table
(:class:`subtraj.gcode.csv_writer.CsvWriter`, the columns of ``subtraj convert --to csv``).
The rows are checked as a consumer sees them; the summary on stderr says how close they come
to each limit.

Usage: ``python benchmarks/servo_table.py samples/gears.csv -o T.csv [--feed 6000]
[--period 0.001] [--chord-error 0.001] [--max-velocity 100] [--max-accel 1000]
[--corner-angle 180] [--decimals N]`` (feed mm/min, period s, lengths mm, mm/s, mm/s^2).
"""

from __future__ import annotations

import argparse
import io
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from subtraj.core.curves.polyline import polyline_curve
from subtraj.core.feed.limit import limited_curve
from subtraj.core.job import make_job
from subtraj.core.motion import ServoStream, axis_limits, limit_ratios, servo_stream
from subtraj.core.motion.profile import polyline_tolerance_mm
from subtraj.core.prepare.corners import corner_mask
from subtraj.core.stream import Piece
from subtraj.core.toolpath import FloatArray, IntArray, Run
from subtraj.gcode.csv_writer import CsvWriter
from subtraj.gcode.points import read_point_run


@dataclass(frozen=True)
class ServoPath:
    """A polyline to stream: vertices (P, D), arc (P,), the speed cap (P,) mm/s, whether it
    closes on itself, and the vertices to stop at (K,)."""

    vertices_mm: FloatArray
    arc_mm: FloatArray
    cap_mm_s: FloatArray
    closed: bool
    stops: IntArray


def servo_path(points_mm: FloatArray, closed: bool, *, feed_mm_min: float, period_s: float,
               chord_error_mm: float, tolerance_mm: float,
               corner_angle_deg: float = 180.0) -> ServoPath:
    """The subdivision polyline of a point list (N, D), cut at its corners (they become
    stops), with the feed cap of Eq. (1) at every vertex."""
    pts = np.asarray(points_mm, dtype=np.float64)
    corners = corner_mask(pts, np.ones(len(pts), dtype=np.int64), corner_angle_deg)
    if closed and len(corners):  # a ring with corners starts at its first corner
        pts = np.vstack([pts[corners[0]:], pts[:corners[0] + 1]])
        corners = corner_mask(pts, np.ones(len(pts), dtype=np.int64), corner_angle_deg)
        closed = False
    cuts = [0, *corners.tolist(), len(pts) - 1]
    vertices, caps, stops = [], [], []
    for a, b in zip(cuts[:-1], cuts[1:], strict=True):
        stretch = pts[a:b + 1]
        ring = closed and len(cuts) == 2
        if len(stretch) == 2:
            curve = polyline_curve(stretch)
            cap = np.full(2, feed_mm_min / 60.0)
        else:
            job = make_job("points", chord_error_mm=chord_error_mm, adaptive=False)
            curve, profile = limited_curve(stretch, ring, feed_mm_min, period_s=period_s,
                                           tolerance_mm=tolerance_mm, options=job.curve,
                                           limit=job.feed)
            cap = profile.feed_mm_min / 60.0
        first = 0 if not vertices else 1  # a stretch starts where the one before ended
        if vertices:
            stops.append(sum(len(v) for v in vertices) - 1)
        vertices.append(curve.vertices_mm[first:])
        caps.append(cap[first:])
    x = np.ascontiguousarray(np.vstack(vertices))
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(x, axis=0), axis=1))])
    return ServoPath(vertices_mm=x, arc_mm=arc, cap_mm_s=np.concatenate(caps),
                     closed=closed and not stops, stops=np.array(stops, dtype=np.int64))


def stream_path(path: ServoPath, *, period_s: float, max_velocity_mm_s: float,
                max_accel_mm_s2: float, decimals: int | None = None) -> ServoStream:
    """The servo stream of ``path`` from rest to rest within the limits (every axis)."""
    limits = axis_limits(max_velocity_mm_s, max_accel_mm_s2, axes=path.vertices_mm.shape[1])
    return servo_stream(path.vertices_mm, path.arc_mm, limits, period_s=period_s,
                        feed_cap_mm_s=path.cap_mm_s, closed=path.closed, stops=path.stops,
                        decimals=decimals)


def table_text(stream: ServoStream, run: Run) -> str:
    """The CSV servo table of ``stream`` (rows of ``run``'s axes)."""
    out = io.StringIO()
    writer = CsvWriter(out, period_s=stream.period_s)
    writer.piece(Piece(points_mm=stream.points_mm, feed_mm_min=stream.feed_mm_min,
                       bound_mm=0.0, decimals=stream.decimals, run=run, stream=None))
    writer.close()
    return out.getvalue()


def read_table(text: str) -> tuple[FloatArray, FloatArray]:
    """(times (N,), positions (N, 3)) of a CSV servo table as a consumer reads it."""
    rows = np.loadtxt(io.StringIO(text), delimiter=",", skiprows=1, usecols=range(8), ndmin=2)
    return rows[:, 0], rows[:, 1:4]


def servo_table(source: Path, *, feed_mm_min: float = 6000.0, period_s: float = 1e-3,
                chord_error_mm: float = 1e-3, tolerance_mm: float = 1e-3,
                max_velocity_mm_s: float = 100.0, max_accel_mm_s2: float = 1000.0,
                corner_angle_deg: float = 180.0,
                decimals: int | None = None) -> tuple[ServoStream, str]:
    """The servo stream of a point-list file and its CSV table.  The curve is subdivided
    until its polyline's kinks cost at most 1 % of the acceleration limit
    (:func:`~subtraj.core.motion.profile.polyline_tolerance_mm`)."""
    run = read_point_run(source.read_text().splitlines(), name=str(source))
    fine = polyline_tolerance_mm(axis_limits(max_velocity_mm_s, max_accel_mm_s2, axes=1),
                                 period_s)
    path = servo_path(run.points_mm[:, :run.dims], run.closed, feed_mm_min=feed_mm_min,
                      period_s=period_s, chord_error_mm=chord_error_mm,
                      tolerance_mm=min(tolerance_mm, fine), corner_angle_deg=corner_angle_deg)
    stream = stream_path(path, period_s=period_s, max_velocity_mm_s=max_velocity_mm_s,
                         max_accel_mm_s2=max_accel_mm_s2, decimals=decimals)
    return stream, table_text(stream, run)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("points", type=Path)
    parser.add_argument("-o", "--output", type=Path)
    parser.add_argument("--feed", type=float, default=6000.0, help="mm/min")
    parser.add_argument("--period", type=float, default=1e-3, help="s")
    parser.add_argument("--chord-error", type=float, default=1e-3, help="mm")
    parser.add_argument("--tolerance", type=float, default=1e-3, help="mm")
    parser.add_argument("--max-velocity", type=float, default=100.0, help="mm/s, every axis")
    parser.add_argument("--max-accel", type=float, default=1000.0, help="mm/s^2, every axis")
    parser.add_argument("--corner-angle", type=float, default=180.0, help="degrees")
    parser.add_argument("--decimals", type=int)
    args = parser.parse_args(argv)
    stream, text = servo_table(args.points, feed_mm_min=args.feed, period_s=args.period,
                               chord_error_mm=args.chord_error, tolerance_mm=args.tolerance,
                               max_velocity_mm_s=args.max_velocity,
                               max_accel_mm_s2=args.max_accel,
                               corner_angle_deg=args.corner_angle, decimals=args.decimals)
    if args.output is None:
        sys.stdout.write(text)
    else:
        args.output.write_text(text)
    _, rows = read_table(text)
    limits = axis_limits(args.max_velocity, args.max_accel, axes=3)
    ratios = limit_ratios(rows, args.period, limits)
    print(f"servo_table: {stream.steps} steps, {stream.duration_s:.3f} s, "
          f"{stream.repairs} repairs; of the limits, from the written rows: velocity "
          f"{ratios.velocity.max():.4f}, acceleration {ratios.accel.max():.4f}",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
