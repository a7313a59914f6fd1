"""A simulated machine with trajectory-following errors, and the compensated walk (section 5).

Each step the machine is sent from its actual position s_i towards the target p_{i+1}, and
lands at ``s_{i+1} = p_{i+1} + e_{i+1}``, with e uniformly distributed in a ball (a disc for a
2-D run, a ball for a 3-D one: the run's dimension) whose radius is ``bubble`` times the step
length l_step of that step.  The sampler compensates (section 3.2): the next target is on the
curve one chord from the actual position, so the commanded length ``|p_{i+1} - s_i|`` is the
chord and eps3 stays at rounding level.  The errors are drawn in advance from
``numpy.random.Generator(PCG64(seed))`` so a seed gives the same run every time.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from subtraj.core.curves.polyline import SubdividedCurve
from subtraj.core.errors import GeometryError
from subtraj.core.geometry import unit_ball
from subtraj.core.toolpath import FloatArray, frozen
from subtraj.core.walk.sampler import Interp, StepSampler, chord_per_vertex

__all__ = ["Simulation", "simulate"]


@dataclass(frozen=True)
class Simulation:
    """A compensated walk on a simulated machine.

    targets_mm : (M, D) p_i, the commanded points (p_0 = the start).
    actual_mm : (M, D) s_i, where the machine was after step i (s_0 = p_0).
    arc_mm : (M,) polyline arc length of each target.  chord_mm : (M - 1,) l_step of each step.
    bubble : the error ball's radius as a fraction of the step length.
    """

    targets_mm: FloatArray
    actual_mm: FloatArray
    arc_mm: FloatArray
    chord_mm: FloatArray
    bubble: float

    @property
    def steps(self) -> int:
        """Steps walked (one chord each)."""
        return len(self.chord_mm)


def simulate(
    curve: SubdividedCurve,
    chord_mm: float | FloatArray,
    *,
    bubble: float,
    seed: int = 0,
    interp: Interp = "exact",
) -> Simulation:
    """Walk ``curve`` with compensation on a machine that misses each target by up to
    ``bubble`` step lengths.  chord_mm : scalar or (P,) per vertex, as for the sampler."""
    if not 0.0 <= bubble < 1.0:
        raise GeometryError(f"the bubble must be in [0, 1), got {bubble}")
    chord_v = chord_per_vertex(curve, chord_mm)
    dim = curve.vertices_mm.shape[1]
    # the compensated walk can fall behind by up to a bubble a step, so allow for it
    max_steps = int(np.ceil(curve.arc_mm[-1] / (chord_v.min() * (1.0 - bubble)))) + 4
    errors = unit_ball(np.random.Generator(np.random.PCG64(seed)), max_steps, dim) * bubble
    sampler = StepSampler(curve, chord_v, interp=interp, expected_steps=max_steps)
    targets = np.empty((max_steps + 1, dim))
    actual = np.empty((max_steps + 1, dim))
    arcs = np.zeros(max_steps + 1)
    chords = np.empty(max_steps)
    targets[0] = actual[0] = curve.vertices_mm[0]
    n = 0
    while not sampler.done:
        if n >= max_steps:  # pragma: no cover - max_steps bounds the walk
            raise GeometryError("internal: the simulated walk did not reach the end")
        chords[n] = sampler.chord_mm
        target, _ = sampler.step(actual[n])
        targets[n + 1] = target
        arcs[n + 1] = sampler.arc_mm
        actual[n + 1] = target + errors[n] * chords[n]
        n += 1
    # the last target is the end of the curve: the machine is taken to be there
    actual[n] = targets[n]
    return Simulation(
        targets_mm=frozen(targets[: n + 1]),
        actual_mm=frozen(actual[: n + 1]),
        arc_mm=frozen(arcs[: n + 1]),
        chord_mm=frozen(chords[:n]),
        bubble=bubble,
    )
