"""Accuracy of the uniform and non-uniform schemes, and fixed vs adaptive levels, in one run.

1. Deviation from the true curve (the analytic curves of ``samples/generate.py``, plus an
   ellipse and an open wave): max distance of the curve to the true one for the uniform
   (paper) scheme, the non-uniform scheme (chord-length and centripetal knots) and a
   chord-length interpolant from scipy (``make_interp_spline``, not-a-knot / periodic), on
   the sample files (about 0.1 mm, +-10 % jitter, 6 decimals) and on point lists made here
   at 0.1 mm with +-15 % jitter; and the max deviation of the default ``generate`` output
   points (non-uniform, the default tolerance) at a few feeds.
2. Fixed vs adaptive levels on the samples (and a CAM-style slot: 1 mm spacing on the straights,
   0.05 mm on the end arcs): polyline vertices at the same guaranteed
   tolerance, and the time per step of the walk (numba kernel over the whole run, and the
   step-wise :class:`StepSampler`), best of a few repeats.

Usage: ``python benchmarks/bench_accuracy.py [--json FILE] [--quick]``.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from scipy.interpolate import make_interp_spline
from scipy.spatial import cKDTree

from subtraj.core.curves import SubdividedCurve, build_curve
from subtraj.core.curves.nonuniform import fit, refine
from subtraj.core.curves.spline import breakpoints, evaluate
from subtraj.core.geometry import drop_repeats
from subtraj.core.job import CurveOptions, make_job
from subtraj.core.pipeline import Recorder, convert
from subtraj.core.toolpath import Run
from subtraj.core.walk.sampler import StepSampler, sample_fixed_chord

ROOT = Path(__file__).resolve().parents[1]
Curve = Callable[[np.ndarray], np.ndarray]



def _curve(**changes: object) -> CurveOptions:
    """The curve options of a measured curve: one level for all intervals of the non-uniform
    curve unless ``changes`` say otherwise."""
    return make_job("points", **{"adaptive": False, **changes}).curve  # type: ignore[arg-type]

def _samples_module() -> Any:
    path = ROOT / "samples" / "generate.py"
    spec = importlib.util.spec_from_file_location("samples_generate", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


GEN = _samples_module()


def ellipse(t: np.ndarray) -> np.ndarray:
    """Ellipse 6 mm by 4 mm."""
    return np.column_stack([3.0 * np.cos(t), 2.0 * np.sin(t)])


def wave(t: np.ndarray) -> np.ndarray:
    """Open wave, 4 mm long (t in [0, 1])."""
    return np.column_stack([4.0 * t, 0.4 * np.sin(5.0 * t) + 0.1 * np.cos(11.0 * t)])


SHAPES: dict[str, tuple[Curve, float, float, bool]] = {
    "gears": (GEN.gear, 0.0, 2 * np.pi, True),
    "flower": (GEN.flower, 0.0, 2 * np.pi, True),
    "figure8": (GEN.figure_eight, 0.0, 2 * np.pi, True),
    "spiral": (GEN.spiral, 0.0, 1.0, False),
    "ellipse": (ellipse, 0.0, 2 * np.pi, True),
    "wave": (wave, 0.0, 1.0, False),
}


class TrueCurve:
    """Distance to an analytic curve: a dense polyline (sag < 1e-8 µm) and segment projection."""

    def __init__(self, curve: Curve, t0: float, t1: float, count: int = 400_001) -> None:
        self.ref = curve(np.linspace(t0, t1, count))
        self.tree = cKDTree(self.ref)

    def distance(self, points: np.ndarray) -> np.ndarray:
        _, index = self.tree.query(points)
        best = np.full(len(points), np.inf)
        for shift in (-1, 0):
            i0 = np.clip(index + shift, 0, len(self.ref) - 2)
            a, b = self.ref[i0], self.ref[i0 + 1]
            d = b - a
            u = np.clip(((points - a) * d).sum(axis=1) / (d * d).sum(axis=1), 0.0, 1.0)
            best = np.minimum(best, np.linalg.norm(a + u[:, None] * d - points, axis=1))
        return best


def slot() -> np.ndarray:
    """Closed obround, CAM-style spacing: straights (4 mm) at 1 mm, end arcs (r 0.5) at 0.05 mm."""
    line = np.linspace(0.0, 4.0, 5)[:-1]
    arc = np.linspace(-np.pi / 2, np.pi / 2, 32)[:-1]  # 31 points, about 0.05 mm apart
    right = np.column_stack([4.0 + 0.5 * np.cos(arc), 0.5 + 0.5 * np.sin(arc)])
    left = np.column_stack([-0.5 * np.cos(arc), 0.5 - 0.5 * np.sin(arc)])
    return np.vstack([np.column_stack([line, np.zeros(4)]), right,
                      np.column_stack([4.0 - line, np.ones(4)]), left])


def load_sample(name: str) -> tuple[np.ndarray, bool]:
    if name == "slot":
        return slot(), True
    q = np.loadtxt(ROOT / "samples" / f"{name}.csv", delimiter=",", comments="#", skiprows=3)
    closed = bool(np.allclose(q[0], q[-1]))
    return q, closed


def jittered(name: str, seed: int) -> tuple[np.ndarray, bool]:
    curve, t0, t1, closed = SHAPES[name]
    q = GEN.resample(curve, t0, t1, closed, np.random.default_rng(seed), jitter=0.15)
    return q, closed


def deviations(q: np.ndarray, closed: bool, true: TrueCurve) -> dict[str, float]:
    """Max distance (µm) of each scheme's curve from the true curve, 64 points per interval."""
    out: dict[str, float] = {}
    for scheme in ("uniform", "nonuniform"):
        curve = build_curve(q, closed, _curve(level=6, scheme=scheme),
                            min_chord_mm=1.0, tolerance_mm=1.0)
        out[scheme] = float(true.distance(curve.vertices_mm).max()) * 1e3
    p = q[drop_repeats(q, closed)]
    spline = fit(p, closed, alpha=0.5)
    for _ in range(6):
        spline = refine(spline)
    u = breakpoints(spline)
    out["centripetal"] = float(true.distance(evaluate(spline, u)).max()) * 1e3
    ring = np.vstack([p, p[:1]]) if closed else p
    par = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(ring, axis=0), axis=1))])
    ref = make_interp_spline(par, ring, k=3, bc_type="periodic" if closed else None)
    x = np.linspace(par[0], par[-1], 64 * (len(par) - 1) + 1)
    out["scipy_chord"] = float(true.distance(ref(x)).max()) * 1e3
    return out


def output_deviation(q: np.ndarray, closed: bool, true: TrueCurve, feed_mm_min: float) -> float:
    """Max distance (µm) of the default conversion's output points from the true curve."""
    recorder = Recorder()
    convert([Run.from_points(q, closed=closed)], make_job("points", feed_mm_min=feed_mm_min),
            recorder)
    points = np.vstack([stream.points_mm for stream in recorder.streams])
    return float(true.distance(points).max()) * 1e3


def time_per_step(
    curve: SubdividedCurve, chord_mm: float, repeats: int
) -> tuple[float, float, int]:
    """(numba walk s/step, StepSampler s/step, steps), best of ``repeats``."""
    os.environ["SUBTRAJ_JIT"] = "1"
    sample_fixed_chord(curve, chord_mm)  # compile / warm up
    best = float("inf")
    steps = 0
    for _ in range(repeats):
        start = time.perf_counter()
        steps = sample_fixed_chord(curve, chord_mm).steps
        best = min(best, time.perf_counter() - start)
    os.environ.pop("SUBTRAJ_JIT")
    best_step = float("inf")
    for _ in range(repeats):
        sampler = StepSampler(curve, chord_mm)
        count = 0
        start = time.perf_counter()
        while not sampler.done:
            sampler.step()
            count += 1
        best_step = min(best_step, (time.perf_counter() - start) / count)
    return best / steps, best_step, steps


def main() -> None:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--json", help="write the results here as well")
    parser.add_argument("--quick", action="store_true", help="fewer seeds and repeats")
    args = parser.parse_args()
    seeds = [1] if args.quick else [1, 2, 3]
    repeats = 3 if args.quick else 7
    results: dict[str, object] = {}

    print("## Max deviation from the true curve (µm)\n")
    print("| data | uniform | non-uniform | centripetal | scipy chord-length "
          "| output at 600 / 3000 / 6000 mm/min |")
    print("|---|---:|---:|---:|---:|---:|")
    accuracy = []
    cases = [(n, "sample", 0) for n in ("gears", "flower", "figure8", "spiral")]
    cases += [(n, "jitter15", s) for n in SHAPES for s in seeds]
    truths = {name: TrueCurve(*SHAPES[name][:3]) for name in SHAPES}
    for name, kind, seed in cases:
        q, closed = load_sample(name) if kind == "sample" else jittered(name, seed)
        dev = deviations(q, closed, truths[name])
        out = [output_deviation(q, closed, truths[name], f) for f in (600.0, 3000.0, 6000.0)]
        label = f"{name}.csv" if kind == "sample" else f"{name} ±15 % seed {seed}"
        print(f"| {label} | {dev['uniform']:.3f} | {dev['nonuniform']:.4f} | "
              f"{dev['centripetal']:.4f} | {dev['scipy_chord']:.4f} | "
              f"{out[0]:.3f} / {out[1]:.3f} / {out[2]:.3f} |")
        accuracy.append({"case": label, **dev, "output_600": out[0], "output_3000": out[1],
                         "output_6000": out[2]})
    results["accuracy_um"] = accuracy

    print("\n## Fixed vs adaptive levels (non-uniform), same guaranteed tolerance\n")
    print("| sample | L mm | tol µm | uniform verts | fixed verts (level) "
          "| adaptive verts (levels) | ratio | bound fixed / adaptive µm "
          "| ns/step numba uniform / fixed / adaptive "
          "| µs/step StepSampler fixed / adaptive |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    levels = []
    for name in ("gears", "flower", "figure8", "spiral", "slot"):
        q, closed = load_sample(name)
        for chord, tol in ((0.01, 1e-3), (0.05, 1e-4), (0.1, 1e-5), (0.2, 1e-6)):
            uni = build_curve(q, closed, _curve(scheme="uniform"),
                              min_chord_mm=chord, tolerance_mm=tol)
            fixed = build_curve(q, closed, _curve(scheme="nonuniform"),
                                min_chord_mm=chord, tolerance_mm=tol)
            adapt = build_curve(q, closed, _curve(scheme="nonuniform", adaptive=True),
                                min_chord_mm=chord, tolerance_mm=tol)
            tu = time_per_step(uni, chord, repeats)
            tf = time_per_step(fixed, chord, repeats)
            ta = time_per_step(adapt, chord, repeats)
            nf, na = len(fixed.vertices_mm), len(adapt.vertices_mm)
            ca = adapt.choice
            print(f"| {name} | {chord:.2f} | {tol * 1e3:.3f} | {len(uni.vertices_mm)} | "
                  f"{nf} ({fixed.level}) | {na} ({ca.min_level}-{ca.max_level}) | "
                  f"{nf / na:.2f} | {fixed.choice.bound_mm * 1e3:.4f} / {ca.bound_mm * 1e3:.4f} | "
                  f"{tu[0] * 1e9:.0f} / {tf[0] * 1e9:.0f} / {ta[0] * 1e9:.0f} | "
                  f"{tf[1] * 1e6:.1f} / {ta[1] * 1e6:.1f} |")
            levels.append({
                "sample": name, "chord_mm": chord, "tolerance_mm": tol,
                "uniform_vertices": len(uni.vertices_mm), "fixed_vertices": nf,
                "adaptive_vertices": na, "fixed_level": fixed.level,
                "adaptive_levels": [ca.min_level, ca.max_level],
                "fixed_bound_mm": fixed.choice.bound_mm, "adaptive_bound_mm": ca.bound_mm,
                "numba_s_per_step": [tu[0], tf[0], ta[0]],
                "stepsampler_s_per_step": [tu[1], tf[1], ta[1]],
                "steps": [tu[2], tf[2], ta[2]],
            })
    results["levels"] = levels
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
