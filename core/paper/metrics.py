"""The error metrics of section 4 (eps1 ... eps5), the chord error, and gouge warnings.

Per step i (from p_i to p_{i+1}; s_i is where the machine actually was, s_i = p_i without a
simulated machine):

* eps1 = L_actual - L_commanded, with L_actual = |s_{i+1} - s_i|, L_commanded = |p_{i+1} - s_i|
* eps2 = L_actual - l_step, with l_step = f_i Ts the step length at the commanded feed
* eps3 = L_commanded - l_step
* eps4 = arc - chord: the arc length of the curve between p_i and p_{i+1} minus |p_{i+1} - p_i|
* eps5 = |s_{i+1} - p_{i+1}|

The paper writes ``<a - b> = sqrt(sum (a_i - b_i)^2)``, a root of a *sum*, which grows with the
number of steps; its figures (Fig. 7: a 10 % bubble gives eps1 of about 5 %) are a root *mean*
square in % of the step length.  So the summaries here are RMS, in mm and in % of l_step.

"The curve" is the run's interpolating spline (of the scheme walked), evaluated as limit points
a few subdivision levels finer than the walked polyline (the reference), so the
chord error and eps4 measure the walked polyline's own discretisation error as well.  The
last step of a run lands on the end point and is shorter by design: it is left out of eps1,
eps2, eps3 and eps5.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from subtraj.core.curves import SubdividedCurve, build_curve
from subtraj.core.feed.gouge import gouges, nearest_data_point
from subtraj.core.geometry import nearest_on_polyline, point_segment_distance
from subtraj.core.job import MAX_LEVEL, CurveOptions, Job, Scheme
from subtraj.core.paper.machine import Simulation
from subtraj.core.stream import Stream
from subtraj.core.toolpath import FloatArray, IntArray

__all__ = [
    "StepErrors",
    "GougeWarning",
    "RunMetrics",
    "reference_curve",
    "project",
    "chord_errors",
    "run_metrics",
    "tool_warnings",
    "summary",
    "rms",
]

#: The chord errors are measured this many reference vertices at a time (bounded memory).
CHORD_VERTICES = 1 << 16

#: The reference curve is this many levels finer than the walked one (fewer if too large).
REFERENCE_EXTRA_LEVELS = 3
#: Largest reference polyline (vertices).
REFERENCE_MAX_VERTICES = 2_000_000


@dataclass(frozen=True)
class StepErrors:
    """Per-step values, (n,) float64 each for n steps.

    l_step_mm, commanded_mm, actual_mm : l_step, L_commanded, L_actual.
    chord_mm, arc_mm : |p_{i+1} - p_i| and the curve's arc between them.
    eps1..eps5 : as in the module docstring (signed differences; eps5 >= 0).
    chord_error_mm : largest distance of the curve between p_i and p_{i+1} from that chord.
    feed_mm_min : commanded feed; full : (n,) bool, False for the run's last (short) step.
    """

    l_step_mm: FloatArray
    commanded_mm: FloatArray
    actual_mm: FloatArray
    chord_mm: FloatArray
    arc_mm: FloatArray
    eps1: FloatArray
    eps2: FloatArray
    eps3: FloatArray
    eps4: FloatArray
    eps5: FloatArray
    chord_error_mm: FloatArray
    feed_mm_min: FloatArray
    full: np.ndarray

    @property
    def steps(self) -> int:
        return len(self.l_step_mm)


@dataclass(frozen=True)
class GougeWarning:
    """A place where the tool may gouge.

    kind : 'chord' (eps4 says a chord strays more than the limit from the curve) or 'tool'
    (the tool radius exceeds the contour's radius on the concave side).
    first_step, last_step : step range ('tool': -1); point : index of the nearest input point
    in the run; line : its input line (0 = unknown); value_mm : the largest estimated chord
    error ('chord') or the smallest contour radius ('tool').
    """

    kind: str
    run: int
    first_step: int
    last_step: int
    point: int
    line: int
    value_mm: float


@dataclass(frozen=True)
class RunMetrics:
    """A run's metrics: per-step errors, level, feed-limited steps, warnings."""

    errors: StepErrors
    level: int
    reference_level: int
    bound_mm: float
    programmed_feed_mm_min: float
    limited_steps: int
    warnings: tuple[GougeWarning, ...]
    chord_limit_mm: float


def rms(values: FloatArray) -> float:
    """Root mean square, 0.0 for no values."""
    v = np.asarray(values, dtype=np.float64)
    return float(np.sqrt(np.mean(v * v))) if len(v) else 0.0


def reference_curve(
    points_mm: FloatArray,
    closed: bool,
    level: int,
    *,
    scheme: Scheme = "nonuniform",
    extra_levels: int = REFERENCE_EXTRA_LEVELS,
) -> SubdividedCurve:
    """The run's limit curve (points_mm : (N, D) its data points), one level for all spans:
    ``extra_levels`` finer than the walked curve's ``level``, fewer (below ``level`` if need
    be) where its polyline would exceed :data:`REFERENCE_MAX_VERTICES` (bounded memory).
    scheme : the walked curve's scheme."""
    spans = max(len(points_mm) - (0 if closed else 1), 1)
    fine = min(MAX_LEVEL, level + extra_levels)
    while fine > 0 and spans * 2 ** fine + 1 > REFERENCE_MAX_VERTICES:
        fine -= 1
    options = CurveOptions(tolerance_mm=1.0, corner_angle_deg=180.0, scheme=scheme,
                           adaptive=False, level=fine)
    return build_curve(points_mm, closed, options, min_chord_mm=1.0, tolerance_mm=1.0)


def project(
    reference: SubdividedCurve,
    points_mm: FloatArray,
    guess_arc_mm: FloatArray,
    window: int,
) -> tuple[FloatArray, IntArray, FloatArray]:
    """Nearest points of ``reference`` to ``points_mm`` (M, D), searched within ``window``
    segments of the arc-length guess.  Returns (arc (M,), segment (M,), distance (M,))."""
    s = reference.arc_mm
    guess = np.clip(np.searchsorted(s, guess_arc_mm, side="right") - 1, 0, len(s) - 2)
    dist, param = nearest_on_polyline(points_mm, reference.vertices_mm, guess, window)
    seg = np.minimum(np.floor(param).astype(np.int64), len(s) - 2)
    t = param - seg
    return s[seg] + t * (s[seg + 1] - s[seg]), seg, dist

def chord_errors(
    reference: SubdividedCurve, points_mm: FloatArray, segment: IntArray, distance: FloatArray
) -> FloatArray:
    """Largest distance of the reference curve between p_i and p_{i+1} from that chord.

    points_mm : (M, D); segment, distance : (M,) from :func:`project`.  Returns (M - 1,):
    the reference vertices strictly between the two projections and the chord ends' own
    distances from the curve.
    """
    x = reference.vertices_mm
    steps = len(points_mm) - 1
    err = np.maximum(distance[:-1], distance[1:]).astype(np.float64)
    counts = np.maximum(segment[1:] - segment[:-1], 0)
    ends = np.cumsum(counts)
    done = 0
    while done < steps:  # steps in groups of at most CHORD_VERTICES vertices (bounded memory)
        base = int(ends[done - 1]) if done else 0
        stop = max(done + 1, int(np.searchsorted(ends, base + CHORD_VERTICES, side="right")))
        stop = min(stop, steps)
        part = counts[done:stop]
        total = int(part.sum())
        if total:
            step_of = np.repeat(np.arange(done, stop), part)
            first = np.repeat(segment[done:stop] + 1, part)
            within = np.arange(total) - np.repeat(np.cumsum(part) - part, part)
            gap, _ = point_segment_distance(x[first + within], points_mm[step_of],
                                            points_mm[step_of + 1])
            np.maximum.at(err, step_of, gap)
        done = stop
    return err


def _index_guess(
    walked: SubdividedCurve, reference: SubdividedCurve, arc_mm: FloatArray
) -> tuple[FloatArray, int]:
    """Reference arc length of each walked arc length, and a search window (segments).

    A walked point at fraction t of segment j sits at vertex "index" j + t; the data points
    are vertices of both polylines, so the index maps piecewise linearly through them (exact
    for uniform subdivision, where the reference's vertex k 2^e is the walked vertex k).
    """
    s = walked.arc_mm
    seg = np.clip(np.searchsorted(s, arc_mm, side="right") - 1, 0, len(s) - 2)
    length = s[seg + 1] - s[seg]
    t = np.divide(arc_mm - s[seg], length, out=np.zeros_like(length), where=length > 0)
    index = seg + np.clip(t, 0.0, 1.0)
    wd, rd = walked.data_index, reference.data_index
    if walked.closed:
        wd = np.concatenate([wd, [len(walked.vertices_mm) - 1]])
        rd = np.concatenate([rd, [len(reference.vertices_mm) - 1]])
    ratio = (len(reference.vertices_mm) - 1) / max(1, len(walked.vertices_mm) - 1)
    if len(wd) == len(rd) and len(wd) > 1 and np.all(np.diff(wd) > 0):
        ref_index = np.interp(index, wd, rd)
        local = float((np.diff(rd) / np.diff(wd)).max())  # per span: adaptive levels differ
        window = int(min(512, local // 2 + 4))
    else:
        ref_index = index * ratio
        window = int(min(1024, 4 * ratio + 8))
    k = np.clip(np.floor(ref_index).astype(np.int64), 0, len(reference.arc_mm) - 2)
    frac = ref_index - k
    r = reference.arc_mm
    return np.asarray(r[k] + frac * (r[k + 1] - r[k])), window


def _chord_warnings(
    run_index: int, stream: Stream, errors: StepErrors, step_arc: FloatArray, limit_mm: float
) -> list[GougeWarning]:
    """eps4-based: on a circle ``arc - chord = 8 e^2 / (3 c)`` for a chord c with sagitta e,
    so ``e = sqrt(3 c eps4 / 8)``; steps where that exceeds the limit, grouped in ranges."""
    estimate = np.sqrt(3.0 * errors.chord_mm * np.maximum(errors.eps4, 0.0) / 8.0)
    flagged = np.flatnonzero(estimate > limit_mm)
    if len(flagged) == 0:
        return []
    breaks = np.flatnonzero(np.diff(flagged) > 1)
    starts = np.concatenate([[0], breaks + 1])
    ends = np.concatenate([breaks, [len(flagged) - 1]])
    out: list[GougeWarning] = []
    for a, b in zip(starts, ends, strict=True):
        first, last = int(flagged[a]), int(flagged[b])
        worst = first + int(np.argmax(estimate[first : last + 1]))
        point = int(nearest_data_point(stream.curve, step_arc[worst : worst + 1])[0])
        out.append(
            GougeWarning(
                kind="chord",
                run=run_index,
                first_step=first,
                last_step=last,
                point=point,
                line=_line(stream, point),
                value_mm=float(estimate[worst]),
            )
        )
    return out


def _line(stream: Stream, point: int) -> int:
    lines = stream.lines
    return int(lines[point]) if 0 <= point < len(lines) else 0

def tool_warnings(run_index: int, stream: Stream) -> list[GougeWarning]:
    """Where the tool radius exceeds the contour's radius on the concave side (from the feed
    profile), one warning per group of consecutive vertices, at its sharpest vertex."""
    if stream.profile is None:
        return []
    return [
        GougeWarning(kind="tool", run=run_index, first_step=-1, last_step=-1, point=g.point,
                     line=g.line, value_mm=g.radius_mm)
        for g in gouges(stream.curve, stream.profile, stream.lines)
    ]


def run_metrics(
    stream: Stream,
    job: Job,
    *,
    simulation: Simulation | None = None,
    reference: SubdividedCurve | None = None,
    run_index: int = 0,
) -> RunMetrics:
    """The metrics of one run's stream (or of its simulated, compensated walk)."""
    curve = stream.curve
    if simulation is not None:
        targets, actual = simulation.targets_mm, simulation.actual_mm
        arc, l_step = simulation.arc_mm, simulation.chord_mm
        feed = l_step / stream.step_s * 60.0
    else:
        targets = actual = stream.points_mm
        arc, l_step = stream.samples.arc_mm, stream.samples.chord_mm
        feed = stream.feed_mm_min
    if reference is None:
        reference = reference_curve(stream.data_mm, stream.closed, curve.level,
                                    scheme=job.curve.scheme)
    guess, window = _index_guess(curve, reference, arc)
    ref_arc, ref_seg, ref_dist = project(reference, targets, guess, window)
    chord = np.linalg.norm(np.diff(targets, axis=0), axis=1)
    commanded = np.linalg.norm(targets[1:] - actual[:-1], axis=1)
    travelled = np.linalg.norm(np.diff(actual, axis=0), axis=1)
    steps = len(chord)
    full = np.ones(steps, dtype=bool)
    full[-1] = False
    errors = StepErrors(
        l_step_mm=np.asarray(l_step, dtype=np.float64),
        commanded_mm=commanded,
        actual_mm=travelled,
        chord_mm=chord,
        arc_mm=np.diff(ref_arc),
        eps1=travelled - commanded,
        eps2=travelled - l_step,
        eps3=commanded - l_step,
        eps4=np.diff(ref_arc) - chord,
        eps5=np.linalg.norm(actual[1:] - targets[1:], axis=1),
        chord_error_mm=chord_errors(reference, targets, ref_seg, ref_dist),
        feed_mm_min=np.asarray(feed, dtype=np.float64),
        full=full,
    )
    programmed = (
        stream.profile.programmed_mm_min if stream.profile is not None else float(feed.max())
    )
    limited = int(np.count_nonzero(errors.feed_mm_min < programmed * (1.0 - 1e-9)))
    limit = job.feed.chord_error_mm
    limit_mm = limit if limit is not None else job.curve.tolerance_mm
    step_arc = 0.5 * (arc[:-1] + arc[1:])
    warnings = tool_warnings(run_index, stream) + _chord_warnings(
        run_index, stream, errors, step_arc, limit_mm
    )
    return RunMetrics(
        errors=errors,
        level=curve.level,
        reference_level=reference.level,
        bound_mm=curve.choice.bound_mm,
        programmed_feed_mm_min=programmed,
        limited_steps=limited,
        warnings=tuple(warnings),
        chord_limit_mm=limit_mm,
    )


def _eps(values: FloatArray, l_step: FloatArray) -> dict[str, float]:
    return {
        "rms_mm": rms(values),
        "rms_pct_of_step": 100.0 * rms(values / l_step) if len(values) else 0.0,
        "max_abs_mm": float(np.abs(values).max()) if len(values) else 0.0,
    }


def summary(runs: Sequence[RunMetrics]) -> dict[str, Any]:
    """The ``metrics`` object of the JSON report, over all steps of all runs."""

    def cat(name: str, full_only: bool) -> FloatArray:
        parts = []
        for r in runs:
            v = getattr(r.errors, name)
            parts.append(v[r.errors.full] if full_only else v)
        return np.concatenate(parts) if parts else np.zeros(0)

    out: dict[str, Any] = {}
    for index, name in enumerate(("eps1", "eps2", "eps3", "eps4", "eps5"), start=1):
        full_only = index != 4
        out[name] = _eps(cat(name, full_only), cat("l_step_mm", full_only))
    chord_error = cat("chord_error_mm", False)
    steps = sum(r.errors.steps for r in runs)
    limited = sum(r.limited_steps for r in runs)
    levels = [r.level for r in runs]
    out.update(
        {
            "chord_error_max_mm": float(chord_error.max()) if len(chord_error) else 0.0,
            "chord_error_limit_mm": max((r.chord_limit_mm for r in runs), default=0.0),
            "steps": steps,
            "feed_limited_steps": limited,
            "feed_limited_fraction": limited / steps if steps else 0.0,
            "subdivision_level": max(levels) if levels else 0,
            "subdivision_levels": levels,
            "reference_levels": [r.reference_level for r in runs],
            "polyline_bound_mm": max((r.bound_mm for r in runs), default=0.0),
            "feed_min_mm_min": float(cat("feed_mm_min", False).min()) if steps else 0.0,
            "feed_max_mm_min": float(cat("feed_mm_min", False).max()) if steps else 0.0,
            "gouge_warnings": sum(len(r.warnings) for r in runs),
        }
    )
    return out
