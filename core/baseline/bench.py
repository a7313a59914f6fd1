"""The paper's comparison (section 5.2, Figs. 5-6): per-step generation time and accuracy of
the subdivision walk against the NURBS baseline, on one curve at one (period, feed).

Timing: each method's compiled kernel walks the whole run; the call is timed and divided by
the steps it made; the four methods take turns, round after round, after one untimed warm-up
call each (compile or cache load), and each method's median over the rounds is kept.
Nothing but the walk is inside the timer: the fit, the subdivision and the output buffers
are prepared before.

Accuracy: chord error ``| |p_{i+1} - c_i| - L |`` (c_i = p_i, or the simulated measured
position for the compensating methods) over every step but the last (which lands on the end
point), max and RMS; deviation of the points from a dense reference of the method's
own curve, and from the other method's curve (subdivision vs NURBS; the two interpolants
through the same data differ, since the NURBS is parametrised by chord length).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from scipy.spatial import cKDTree

from subtraj.core.baseline.nurbs_fit import NurbsCurve, fit_nurbs
from subtraj.core.baseline.nurbs_sampler import NurbsMethod, compiled_nurbs, max_steps_for
from subtraj.core.curves import SubdividedCurve, build_curve
from subtraj.core.errors import UsageError
from subtraj.core.geometry import nearest_on_polyline, unit_ball
from subtraj.core.jit import compiled
from subtraj.core.job import CurveOptions
from subtraj.core.toolpath import FloatArray
from subtraj.core.walk import kernel

__all__ = [
    "METHODS",
    "PERIOD_SWEEP_S",
    "FEED_SWEEP_MM_S",
    "QUICK_PERIOD_SWEEP_S",
    "QUICK_FEED_SWEEP_MM_S",
    "SWEEP_FEED_MM_S",
    "SWEEP_PERIOD_S",
    "MethodFigures",
    "BenchRow",
    "CurveBench",
    "polyline_distance",
    "bubble_offsets",
]

Sweep = Literal["period", "feed"]
#: A timed call (returns its step count) and the points it wrote, given that count.
_Call = tuple[Callable[[], int], Callable[[int], FloatArray]]
METHODS = ("subdivision", "nurbs_newton", "nurbs_taylor1", "nurbs_taylor2")
_NURBS: dict[str, NurbsMethod] = {
    "nurbs_newton": "newton",
    "nurbs_taylor1": "taylor1",
    "nurbs_taylor2": "taylor2",
}

#: The paper's sweeps: sampling period at a fixed feed, feed at a fixed period.
SWEEP_FEED_MM_S = 1.0
SWEEP_PERIOD_S = 0.0025
PERIOD_SWEEP_S = (0.0005, 0.001, 0.0025, 0.005, 0.0075, 0.01)
FEED_SWEEP_MM_S = (0.5, 1.0, 2.5, 5.0, 7.5, 10.0)
QUICK_PERIOD_SWEEP_S = (0.001, 0.005)
QUICK_FEED_SWEEP_MM_S = (1.0, 5.0)

#: The subdivision level is the paper's: a tolerance this loose never asks for more.
LOOSE_TOLERANCE_MM = 1.0e3
#: Dense references: the subdivision limit curve at this level (at least level + 3), and
#: the NURBS at this many points per knot span; both ~1e-9 mm from their curves here.
REFERENCE_LEVEL = 12
REFERENCE_PER_SPAN = 4096


@dataclass(frozen=True)
class MethodFigures:
    """One method at one sweep point (lengths mm)."""

    ns_per_step: float
    steps: int
    chord_err_max_mm: float
    chord_err_rms_mm: float
    dev_own_max_mm: float
    dev_other_max_mm: float


@dataclass(frozen=True)
class BenchRow:
    """One sweep point of one curve: the four methods' figures."""

    curve: str
    sweep: Sweep
    period_s: float
    feed_mm_s: float
    level: int
    figures: dict[str, MethodFigures] = field(default_factory=dict)
    bubble: float = 0.0

    @property
    def chord_mm(self) -> float:
        return self.feed_mm_s * self.period_s

    def ratio_vs(self) -> dict[str, float]:
        """Each method's time per step divided by subdivision's."""
        base = self.figures["subdivision"].ns_per_step
        return {name: fig.ns_per_step / base for name, fig in self.figures.items()}

    def as_json(self) -> dict[str, Any]:
        """The row as plain JSON values (the keys of ``subtraj bench --json``)."""

        def per(attr: str) -> dict[str, float]:
            return {name: float(getattr(fig, attr)) for name, fig in self.figures.items()}

        return {
            "curve": self.curve,
            "sweep": self.sweep,
            "period_s": self.period_s,
            "feed_mm_s": self.feed_mm_s,
            "chord_mm": self.chord_mm,
            "level": self.level,
            "bubble": self.bubble,
            "ns_per_step": per("ns_per_step"),
            "ratio_vs": self.ratio_vs(),
            "steps": {name: fig.steps for name, fig in self.figures.items()},
            "chord_err_max": per("chord_err_max_mm"),
            "chord_err_rms": per("chord_err_rms_mm"),
            "dev_own_max": per("dev_own_max_mm"),
            "dev_other_max": per("dev_other_max_mm"),
        }


def _uniform(level: int | None) -> CurveOptions:
    """The paper's uniform curve at ``level`` (None: the paper's level rule chooses)."""
    return CurveOptions(tolerance_mm=LOOSE_TOLERANCE_MM, corner_angle_deg=180.0,
                        scheme="uniform", adaptive=False, level=level)


class _Reference:
    """A dense polyline of a curve with a k-d tree over its vertices."""

    def __init__(self, vertices: FloatArray) -> None:
        self.vertices = np.ascontiguousarray(vertices)
        self.tree = cKDTree(self.vertices)

    def distance(self, points: FloatArray) -> FloatArray:
        return polyline_distance(self.vertices, self.tree, points)


def polyline_distance(vertices: FloatArray, tree: Any, points: FloatArray) -> FloatArray:
    """(M,) distance of each of (M, D) points to the (S, D) polyline ``vertices``.

    ``tree`` is a cKDTree over the vertices; the distance is the smallest to the segments
    around the nearest vertex (exact when segments are short against the curvature).
    """
    _, j = tree.query(points)
    hint = np.clip(np.asarray(j, dtype=np.int64) - 1, 0, len(vertices) - 2)
    distance, _ = nearest_on_polyline(points, vertices, hint, 1)
    return distance

def _median_ns(calls: dict[str, Callable[[], int]], repeats: int) -> dict[str, tuple[float, int]]:
    """Per call: the median over ``repeats`` timed calls of ns per step, and the steps.

    Every call is made once untimed first (warm-up); the timed calls are interleaved (one of
    each per round), so a slow spell of the machine falls on all methods alike.
    """
    steps = {name: call() for name, call in calls.items()}
    times: dict[str, list[float]] = {name: [] for name in calls}
    for _ in range(repeats):
        for name, call in calls.items():
            start = time.perf_counter_ns()
            steps[name] = call()
            times[name].append((time.perf_counter_ns() - start) / steps[name])
    return {name: (float(np.median(times[name])), steps[name]) for name in calls}


def _chord_errors(
    points: FloatArray, chord_mm: float, offsets: FloatArray | None
) -> tuple[float, float]:
    """Max and RMS of | |p_{i+1} - c_i| - L | but for the last step; c_i = p_i (+ offset)."""
    centres = points[:-1] if offsets is None else points[:-1] + offsets[: len(points) - 1]
    chords = np.linalg.norm(points[1:] - centres, axis=1)[:-1]
    if len(chords) == 0:
        return 0.0, 0.0
    err = np.abs(chords - chord_mm)
    return float(err.max()), float(np.sqrt(np.mean(err * err)))


class CurveBench:
    """The benchmark of one curve: what does not depend on the chord is prepared once.

    points_mm : (N, D) data points; closed : the run's topology.
    """

    def __init__(self, name: str, points_mm: FloatArray, closed: bool) -> None:
        walk = compiled(kernel.walk)
        kernels = compiled_nurbs()
        if walk is None or kernels is None:
            raise UsageError("subtraj bench needs numba (the compiled kernels)")
        self.name = name
        self.points_mm = np.ascontiguousarray(points_mm, dtype=np.float64)
        self.closed = closed
        self._walk = walk
        self._newton, self._taylor = kernels
        self.nurbs: NurbsCurve = fit_nurbs(self.points_mm, closed)
        self._nurbs_ref = _Reference(self.nurbs.dense(REFERENCE_PER_SPAN))
        self._subdiv_refs: dict[int, _Reference] = {}

    def _subdiv_reference(self, level: int) -> _Reference:
        ref_level = max(REFERENCE_LEVEL, level + 3)
        if ref_level not in self._subdiv_refs:
            dense = build_curve(self.points_mm, self.closed, _uniform(ref_level),
                                min_chord_mm=1.0, tolerance_mm=LOOSE_TOLERANCE_MM)
            self._subdiv_refs[ref_level] = _Reference(dense.vertices_mm)
        return self._subdiv_refs[ref_level]

    def subdivided(self, chord_mm: float) -> SubdividedCurve:
        """The subdivided curve at the paper's level for chord L."""
        return build_curve(self.points_mm, self.closed, _uniform(None), min_chord_mm=chord_mm,
                           tolerance_mm=LOOSE_TOLERANCE_MM)

    def row(
        self, sweep: Sweep, period_s: float, feed_mm_s: float, repeats: int,
        bubble: float = 0.0,
    ) -> BenchRow:
        """Time and measure the four methods at chord L = feed * period.

        bubble > 0: simulated following error, as the paper's 5.2: the measured position of
        step i is a random point (seeded) within ``bubble * L`` of p_i; the walk and Newton
        centre their circle on it (compensation), the Taylor steps are open-loop.
        """
        chord = feed_mm_s * period_s
        curve = self.subdivided(chord)
        sub_ref = self._subdiv_reference(curve.level)
        offsets = None
        if bubble > 0:
            rows = max(int(np.ceil(curve.length_mm / chord)) + 2,
                       max_steps_for(self.nurbs, chord))
            offsets = bubble_offsets(rows, self.points_mm.shape[1], bubble * chord)
        calls = {"subdivision": self._subdivision_call(curve, chord, offsets)}
        for name, method in _NURBS.items():
            calls[name] = self._nurbs_call(method, chord, offsets)
        timed = _median_ns({name: call for name, (call, _) in calls.items()}, repeats)
        figures: dict[str, MethodFigures] = {}
        for name, (_, points_of) in calls.items():
            ns, steps = timed[name]
            own, other = (sub_ref, self._nurbs_ref) if name == "subdivision" else (
                self._nurbs_ref, sub_ref)
            centred = offsets if name in ("subdivision", "nurbs_newton") else None
            figures[name] = self._figures(points_of(steps), chord, ns, steps, own, other,
                                          centred)
        return BenchRow(
            curve=self.name, sweep=sweep, period_s=period_s, feed_mm_s=feed_mm_s,
            level=curve.level, figures=figures, bubble=bubble,
        )

    @staticmethod
    def _figures(
        points: FloatArray, chord: float, ns: float, steps: int, own: _Reference,
        other: _Reference, offsets: FloatArray | None,
    ) -> MethodFigures:
        err_max, err_rms = _chord_errors(points, chord, offsets)
        return MethodFigures(
            ns_per_step=ns,
            steps=steps,
            chord_err_max_mm=err_max,
            chord_err_rms_mm=err_rms,
            dev_own_max_mm=float(own.distance(points).max()),
            dev_other_max_mm=float(other.distance(points).max()),
        )

    def _subdivision_call(
        self, curve: SubdividedCurve, chord: float, offsets: FloatArray | None
    ) -> _Call:
        """The compiled walk over the whole curve, and its points after ``n`` steps."""
        x, s = curve.vertices_mm, curve.arc_mm
        dim = x.shape[1]
        chord_v = np.full(len(x), chord)
        max_steps = int(np.ceil(s[-1] / chord)) + 2
        out_p = np.empty((max_steps, dim))
        out_seg = np.empty(max_steps, dtype=np.int64)
        out_sig = np.empty(max_steps)
        start = x[0].copy()
        use = offsets is not None
        offs = offsets if offsets is not None else kernel.empty_offsets(dim)
        walk = self._walk

        def call() -> int:
            n, _done = walk(x, s, chord_v, True, 0, 0.0, start, offs, use, max_steps,
                            out_p, out_seg, out_sig)
            return int(n)

        return call, lambda n: np.vstack([x[:1], out_p[:n]])

    def _nurbs_call(
        self, method: NurbsMethod, chord: float, offsets: FloatArray | None
    ) -> _Call:
        """The compiled NURBS walk over the whole curve, and its points after ``n`` steps."""
        curve = self.nurbs
        knots, ctrl = curve.knots, curve.control_mm
        dim = ctrl.shape[1]
        max_steps = max_steps_for(curve, chord)
        out_p = np.empty((max_steps, dim))
        out_u = np.empty(max_steps)
        out_span = np.empty(max_steps, dtype=np.int64)
        start = ctrl[0].copy()
        use = offsets is not None
        offs = offsets if offsets is not None else np.zeros((1, dim))
        newton, taylor = self._newton, self._taylor
        order = 1 if method == "taylor1" else 2

        def call() -> int:
            if method == "newton":
                n, _done = newton(knots, ctrl, chord, 0.0, start, offs, use, max_steps,
                                  out_p, out_u, out_span)
            else:
                n, _done = taylor(knots, ctrl, chord, order, 0.0, max_steps, out_p, out_u,
                                  out_span)
            return int(n)

        return call, lambda n: np.vstack([ctrl[:1], out_p[:n]])


def bubble_offsets(rows: int, dim: int, radius_mm: float, seed: int = 0) -> FloatArray:
    """(rows, dim) points uniformly distributed in the ball of ``radius_mm`` (seeded)."""
    return np.ascontiguousarray(unit_ball(np.random.default_rng(seed), rows, dim) * radius_mm)

def sweep_points(quick: bool) -> list[tuple[Sweep, float, float]]:
    """(sweep, period_s, feed_mm_s) of every point of both sweeps."""
    periods = QUICK_PERIOD_SWEEP_S if quick else PERIOD_SWEEP_S
    feeds = QUICK_FEED_SWEEP_MM_S if quick else FEED_SWEEP_MM_S
    rows: list[tuple[Sweep, float, float]] = [("period", p, SWEEP_FEED_MM_S) for p in periods]
    rows += [("feed", SWEEP_PERIOD_S, f) for f in feeds]
    return rows


def run_bench(
    curves: Sequence[tuple[str, FloatArray, bool]],
    *,
    quick: bool,
    repeats: int,
    bubble: float = 0.0,
    progress: Callable[[BenchRow], None] | None = None,
) -> list[BenchRow]:
    """Both sweeps on every (name, points (N, D), closed) curve (``bubble``: see ``row``)."""
    rows = []
    for name, points, closed in curves:
        bench = CurveBench(name, points, closed)
        for sweep, period_s, feed_mm_s in sweep_points(quick):
            row = bench.row(sweep, period_s, feed_mm_s, repeats, bubble)
            rows.append(row)
            if progress is not None:
                progress(row)
    return rows
