"""Fixed-chord sampling of a subdivided curve (section 3.2 of the paper).

:func:`sample_fixed_chord` walks a whole run; :class:`StepSampler` is the step-wise form for
real-time use: it takes the measured spindle position s_i and returns the next target
p_{i+1} (on the curve, one chord from s_i) and the trajectory ``T_i = p_{i+1} - s_i``.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Literal

import numpy as np

from subtraj.core.curves.polyline import SubdividedCurve
from subtraj.core.errors import GeometryError
from subtraj.core.toolpath import FloatArray, IntArray
from subtraj.core.walk.jit import walk_function
from subtraj.core.walk.kernel import empty_offsets

__all__ = ["Samples", "sample_fixed_chord", "walk_chunks", "walk_until", "join_samples",
           "StepSampler", "chord_per_vertex", "Interp", "CHUNK_STEPS"]

Interp = Literal["exact", "paper"]


@dataclass(frozen=True)
class Samples:
    """The walk's result.

    points_mm : (M, D) float64, p_0 = the curve's start, then one point per step.
    segment : (M,) int64 polyline segment of each point; arc_mm : (M,) arc length of each.
    chord_mm : (M - 1,) float64 the chord each step was asked for (the last step of a run
        is shorter: it lands on the end point).
    """

    points_mm: FloatArray
    segment: IntArray
    arc_mm: FloatArray
    chord_mm: FloatArray

    @property
    def steps(self) -> int:
        return len(self.points_mm) - 1


def chord_per_vertex(curve: SubdividedCurve, chord_mm: float | FloatArray) -> FloatArray:
    """Broadcast a chord (scalar, or one per polyline vertex) to (P,) float64, checked > 0."""
    count = len(curve.vertices_mm)
    chord = np.broadcast_to(np.asarray(chord_mm, dtype=np.float64), (count,))
    if not np.isfinite(chord).all() or (chord <= 0).any():
        raise GeometryError("every chord must be finite and greater than zero")
    return np.ascontiguousarray(chord)


#: Steps per chunk of a chunked walk: memory is this many steps, whatever the curve.
CHUNK_STEPS = 1 << 16


def walk_chunks(
    curve: SubdividedCurve,
    chord_mm: float | FloatArray,
    *,
    interp: Interp = "exact",
    chunk_steps: int = CHUNK_STEPS,
) -> Iterator[Samples]:
    """The walk of the whole curve in chunks of at most ``chunk_steps`` steps.

    Each chunk starts with the point the previous one ended on (the first with p_0), so its
    ``steps`` are its own; concatenated they are :func:`sample_fixed_chord`'s walk.  A last
    step shorter than 1e-9 L (a zero move after rounding) is merged into the one before it.
    """
    x, s = curve.vertices_mm, curve.arc_mm
    chord_v = chord_per_vertex(curve, chord_mm)
    kernel = walk_function(int(np.ceil(s[-1] / chord_v.min())) + 2)
    exact = interp == "exact"
    dim = x.shape[1]
    offsets = empty_offsets(dim)
    tiny = 1e-9 * float(chord_v.min())
    last = len(x) - 1
    out_p = np.empty((chunk_steps, dim))
    out_seg = np.empty(chunk_steps, dtype=np.int64)
    out_sig = np.empty(chunk_steps)
    points, seg, arc = x[:1].copy(), np.zeros(1, dtype=np.int64), np.zeros(1)
    held: tuple[FloatArray, IntArray, FloatArray] | None = None
    done = False
    while not done:
        start = points[-1].copy()
        n, done = kernel(x, s, chord_v, exact, int(min(seg[-1], last - 1)), float(arc[-1]),
                         start, offsets, False, chunk_steps, out_p, out_seg, out_sig)
        chunk = (np.vstack([points[-1:], out_p[:n]]),
                 np.concatenate([seg[-1:], out_seg[:n]]),
                 np.concatenate([arc[-1:], out_sig[:n]]))
        if done:
            # a tiny last step: the point before it moves onto the end instead
            if held is None:
                pts, sg, ar = chunk
            else:
                pts = np.concatenate([held[0], chunk[0][1:]])
                sg = np.concatenate([held[1], chunk[1][1:]])
                ar = np.concatenate([held[2], chunk[2][1:]])
            if len(pts) > 2 and np.linalg.norm(pts[-1] - pts[-2]) < tiny:
                pts, sg, ar = pts[:-1].copy(), sg[:-1].copy(), ar[:-1].copy()
                pts[-1], sg[-1], ar[-1] = x[last], last - 1, s[last]
            yield _samples(pts, sg, ar, s, chord_v)
            return
        if held is not None:
            yield _samples(*held, s, chord_v)
        held = chunk
        points, seg, arc = chunk


def walk_until(curve: SubdividedCurve, chord_v: FloatArray, *, interp: Interp, segment: int,
               arc_mm: float, point_mm: FloatArray,
               stop_arc_mm: float) -> tuple[FloatArray, IntArray, FloatArray]:
    """The walk from ``point_mm`` (on polyline segment ``segment`` at arc length ``arc_mm``)
    up to arc length ``stop_arc_mm``: its points (K, D), segments and arc lengths, the start
    left out, every point before ``stop_arc_mm``.  chord_v : (P,) the chord per vertex.

    Every point of the polyline between the last of them and the walk's next point lies
    within one chord of that last point (the walk takes the first crossing of the chord's
    circle), so a point there joins on with a step no longer than the chord."""
    x, s = curve.vertices_mm, curve.arc_mm
    dim = x.shape[1]
    kernel = walk_function(0)
    steps = 64
    out_p, out_seg, out_sig = (np.empty((steps, dim)), np.empty(steps, dtype=np.int64),
                               np.empty(steps))
    parts: list[tuple[FloatArray, IntArray, FloatArray]] = []
    at = np.array(point_mm, dtype=np.float64)
    seg, arc = int(min(segment, len(x) - 2)), float(arc_mm)
    while True:
        n, done = kernel(x, s, chord_v, interp == "exact", seg, arc, at, empty_offsets(dim),
                         False, steps, out_p, out_seg, out_sig)
        keep = int(np.searchsorted(out_sig[:n], stop_arc_mm, side="left"))
        parts.append((out_p[:keep].copy(), out_seg[:keep].copy(), out_sig[:keep].copy()))
        if keep < n or done or n == 0:
            break
        at, seg, arc = out_p[n - 1].copy(), int(out_seg[n - 1]), float(out_sig[n - 1])
    return (np.vstack([p for p, _, _ in parts]), np.concatenate([g for _, g, _ in parts]),
            np.concatenate([a for _, _, a in parts]))


def _samples(points: FloatArray, seg: IntArray, arc: FloatArray, s: FloatArray,
             chord_v: FloatArray) -> Samples:
    chords = np.interp(arc[:-1], s, chord_v)
    for array in (points, seg, arc, chords):
        array.setflags(write=False)
    return Samples(points_mm=points, segment=seg, arc_mm=arc, chord_mm=chords)


def sample_fixed_chord(
    curve: SubdividedCurve,
    chord_mm: float | FloatArray,
    *,
    interp: Interp = "exact",
) -> Samples:
    """Walk the whole curve with chord ``chord_mm`` (scalar or (P,) per vertex), at once.

    Every step but the last has ``|p_{i+1} - p_i| = L`` (exact to rounding with
    ``interp='exact'``; short by Eq. (6)'s linear estimate with ``'paper'``); the last lands
    on the end of an open curve or back on the start of a closed one.  Memory grows with the
    steps: the pipeline walks in chunks (:func:`walk_chunks`).
    """
    chunks = list(walk_chunks(curve, chord_mm, interp=interp, chunk_steps=_whole(curve,
                                                                                   chord_mm)))
    if len(chunks) == 1:
        return chunks[0]
    return join_samples(chunks)


def _whole(curve: SubdividedCurve, chord_mm: float | FloatArray) -> int:
    """A chunk size that holds the whole walk (an upper bound on its steps)."""
    chord = float(np.min(np.asarray(chord_mm, dtype=np.float64)))
    return int(np.ceil(curve.arc_mm[-1] / chord)) + 2 if chord > 0 else CHUNK_STEPS


def join_samples(chunks: list[Samples]) -> Samples:
    """Consecutive chunks of one walk as one :class:`Samples` (each chunk's first point is the
    previous one's last)."""
    points = np.vstack([chunks[0].points_mm, *[c.points_mm[1:] for c in chunks[1:]]])
    seg = np.concatenate([chunks[0].segment, *[c.segment[1:] for c in chunks[1:]]])
    arc = np.concatenate([chunks[0].arc_mm, *[c.arc_mm[1:] for c in chunks[1:]]])
    chords = np.concatenate([c.chord_mm for c in chunks])
    for array in (points, seg, arc, chords):
        array.setflags(write=False)
    return Samples(points_mm=points, segment=seg, arc_mm=arc, chord_mm=chords)


class StepSampler:
    """Step-wise fixed-chord generation with compensation, for real-time use.

    ``step(measured)`` returns ``(target, trajectory)``: the next point p_{i+1} on the curve at
    distance L from the measured position s_i (so the commanded step length stays L), and
    ``T_i = p_{i+1} - s_i``.  Progress never goes backwards.  ``done`` turns True once the
    end of the curve has been targeted.
    """

    def __init__(
        self,
        curve: SubdividedCurve,
        chord_mm: float | FloatArray,
        *,
        interp: Interp = "exact",
        expected_steps: int = 0,
    ) -> None:
        """expected_steps : about how many steps will be taken (a long walk runs the compiled
        kernel, see :func:`subtraj.core.walk.jit.walk_function`)."""
        self._x = curve.vertices_mm
        self._s = curve.arc_mm
        self._chord = chord_per_vertex(curve, chord_mm)
        self._exact = interp == "exact"
        self._kernel = walk_function(expected_steps)
        dim = self._x.shape[1]
        self._segment = 0
        self._arc = 0.0
        self._target = self._x[0].copy()
        self._offset = np.zeros((1, dim))
        self._out_p = np.empty((1, dim))
        self._out_seg = np.empty(1, dtype=np.int64)
        self._out_sig = np.empty(1)
        self.done = False

    @property
    def target_mm(self) -> FloatArray:
        """The current target p_i, (D,) float64 (a copy)."""
        return self._target.copy()

    @property
    def arc_mm(self) -> float:
        """Arc length of the current target along the polyline."""
        return self._arc

    @property
    def chord_mm(self) -> float:
        """The chord L the next step asks for (interpolated at the current target)."""
        j, s = self._segment, self._s
        length = s[j + 1] - s[j]
        u = (self._arc - s[j]) / length if length > 0.0 else 0.0
        return float(self._chord[j] + (self._chord[j + 1] - self._chord[j]) * u)

    def step(self, measured_mm: FloatArray | None = None) -> tuple[FloatArray, FloatArray]:
        """Advance one step from the measured position s_i (default: the last target)."""
        if self.done:
            raise GeometryError("the end of the curve has already been reached")
        centre = self._target if measured_mm is None else np.asarray(measured_mm, float)
        self._offset[0] = centre - self._target
        _, done = self._kernel(
            self._x, self._s, self._chord, self._exact, self._segment, self._arc,
            self._target, self._offset, True, 1, self._out_p, self._out_seg, self._out_sig,
        )
        self._target = self._out_p[0].copy()
        self._segment = int(min(self._out_seg[0], len(self._x) - 2))
        self._arc = float(self._out_sig[0])
        self.done = bool(done)
        return self._target.copy(), self._target - centre
