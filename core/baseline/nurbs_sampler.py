"""Fixed-chord sampling of the NURBS baseline: the kernels of
:mod:`subtraj.core.baseline.nurbs_walk`, compiled with numba exactly like the subdivision walk
and chosen by the same rule (:func:`subtraj.core.jit.use_compiled`).
"""

from __future__ import annotations

from collections.abc import Callable
from functools import lru_cache
from typing import Any, Literal

import numpy as np

from subtraj.core.baseline import nurbs_walk
from subtraj.core.baseline.nurbs_fit import NurbsCurve
from subtraj.core.errors import GeometryError
from subtraj.core.jit import compiled, use_compiled
from subtraj.core.toolpath import FloatArray, IntArray
from subtraj.core.walk.sampler import Samples

__all__ = [
    "NurbsMethod",
    "NURBS_METHODS",
    "compiled_nurbs",
    "nurbs_function",
    "walk_nurbs",
    "sample_nurbs",
]

NurbsMethod = Literal["newton", "taylor1", "taylor2"]
NURBS_METHODS: tuple[NurbsMethod, ...] = ("newton", "taylor1", "taylor2")


@lru_cache(maxsize=1)
def compiled_nurbs() -> tuple[Callable[..., Any], Callable[..., Any]] | None:
    """The numba-compiled (newton_walk, taylor_walk), or None without numba.

    The helpers (:func:`~subtraj.core.nurbs_walk.span_at`, ``deboor``) are registered as
    jit-able, so numba inlines them into the two kernels, which it compiles unchanged.
    """
    try:
        from numba.extending import register_jitable
    except ImportError:  # pragma: no cover - numba is a dependency, but stay usable without
        return None
    register_jitable(nurbs_walk.span_at)
    register_jitable(nurbs_walk.deboor)
    newton, taylor = compiled(nurbs_walk.newton_walk), compiled(nurbs_walk.taylor_walk)
    if newton is None or taylor is None:  # pragma: no cover - without numba
        return None
    return newton, taylor


def nurbs_function(method: NurbsMethod, expected_steps: int) -> Callable[..., Any]:
    """The kernel for ``method`` (newton_walk or taylor_walk), compiled for long walks."""
    kernels = compiled_nurbs() if use_compiled(expected_steps) else None
    if kernels is not None:
        return kernels[0] if method == "newton" else kernels[1]
    return nurbs_walk.newton_walk if method == "newton" else nurbs_walk.taylor_walk


def max_steps_for(curve: NurbsCurve, chord_mm: float) -> int:
    """An upper bound on the step count of a walk with chord ``chord_mm``.

    The control polygon is at least as long as the curve, and a Taylor step's arc is at
    least about L / 2 whenever its chord is not grossly off (the factor 2 covers that).
    """
    poly = float(np.linalg.norm(np.diff(curve.control_mm, axis=0), axis=1).sum())
    return int(np.ceil(2.0 * poly / chord_mm)) + 4


def walk_nurbs(
    curve: NurbsCurve,
    chord_mm: float,
    method: NurbsMethod,
    *,
    kernel: Callable[..., Any] | None = None,
) -> tuple[FloatArray, FloatArray, IntArray]:
    """Walk the whole curve with chord L: (points (M, D), params (M,), spans (M,) int64).

    Point 0 is the curve's start (u = 0); the last is its end.  ``kernel`` overrides the
    kernel choice (the benchmark passes the compiled one).
    """
    if not chord_mm > 0 or not np.isfinite(chord_mm):
        raise GeometryError(f"chord must be finite and greater than zero, got {chord_mm}")
    max_steps = max_steps_for(curve, chord_mm)
    fn = kernel if kernel is not None else nurbs_function(method, max_steps)
    ctrl = curve.control_mm
    dim = ctrl.shape[1]
    out_p = np.empty((max_steps, dim))
    out_u = np.empty(max_steps)
    out_span = np.empty(max_steps, dtype=np.int64)
    if method == "newton":
        n, done = fn(
            curve.knots, ctrl, float(chord_mm), 0.0, ctrl[0].copy(), np.zeros((1, dim)), False,
            max_steps, out_p, out_u, out_span,
        )
    else:
        order = 1 if method == "taylor1" else 2
        n, done = fn(curve.knots, ctrl, float(chord_mm), order, 0.0, max_steps, out_p, out_u,
                     out_span)
    if not done:  # pragma: no cover - max_steps bounds the step count
        raise GeometryError("internal: the NURBS walk did not reach the end of the curve")
    points = np.vstack([ctrl[:1], out_p[:n]])
    params = np.concatenate([[0.0], out_u[:n]])
    spans = np.concatenate([[3], out_span[:n]]).astype(np.int64)
    return points, params, spans


def _method(name: str) -> NurbsMethod:
    """'newton' or a job's 'nurbs-newton' -> 'newton' (likewise taylor1, taylor2)."""
    short = name.removeprefix("nurbs-")
    if short not in NURBS_METHODS:
        raise GeometryError(f"unknown NURBS method {name!r}")
    return short


def sample_nurbs(curve: NurbsCurve, chord_mm: float, method: str) -> Samples:
    """The whole walk as :class:`~subtraj.core.sampler.Samples` (what the writers read).

    segment : the knot span of each point; arc_mm : arc length along the NURBS curve
    (Gauss–Legendre); chord_mm : L for every step.  A last step shorter than 1e-9 L is merged
    into the one before it, as the subdivision sampler does.
    """
    points, params, spans = walk_nurbs(curve, chord_mm, _method(method))
    if len(points) > 2 and np.linalg.norm(points[-1] - points[-2]) < 1e-9 * chord_mm:
        points = np.vstack([points[:-2], points[-1:]])
        params = np.concatenate([params[:-2], params[-1:]])
        spans = np.concatenate([spans[:-2], spans[-1:]])
    arc = np.concatenate([[0.0], np.cumsum(curve.arc_between(params))])
    chords = np.full(len(points) - 1, float(chord_mm))
    for array in (points, spans, arc, chords):
        array.setflags(write=False)
    return Samples(points_mm=points, segment=spans, arc_mm=arc, chord_mm=chords)
