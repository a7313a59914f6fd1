"""G5.2/G5.3 NURBS blocks as LinuxCNC 2.9 runs them: ``G5.2`` (modal) gathers control
points (X and Y, weight P, order L), ``G5.3`` moves the tool along the curve, which ends at
the last control point (Z and the other axes stay).  The curve is LinuxCNC's to make: the
lines are written back as they are; what the interpreter needs is where the tool ends.
Like :mod:`subtraj.gcode.cycles`, these handlers run on the machine's state.

For an output that streams every motion, :func:`nurbs_steps` gives the arcs LinuxCNC's
task makes of the curve (``emccanon.cc``'s NURBS_FEED, the rules followed here): the knots
are clamped and uniform (``k`` zeros, 1 .. n - k + 1, ``k`` times n - k + 2 for n + 1
points of order k); the curve is cut at ``4 (n + 1)`` equal steps of the parameter, each
step is one biarc (two tangent arcs, the first leaving the step's start along the curve's
tangent there, the second arriving at its end along the tangent there; the tangents are
central differences 1e-5 wide, one-sided at the ends), and an arc whose chord is nearly
along its tangent is a straight move.

Control points of a G91 block are relative to where the block started (the tool does not
move until G5.3).  rs274ngc's checks and messages: X and Y together, a positive weight on
every control point after the first, a feed, at least as many points as the order.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from subtraj.gcode.events import Step
from subtraj.gcode.lexer import Block

if TYPE_CHECKING:
    from subtraj.gcode.machine import Machine

__all__ = ["Nurbs", "control_point", "end_nurbs", "nurbs_steps", "NURBS", "NURBS_END"]

#: G5.2 and G5.3 in tenths.
NURBS = 52
NURBS_END = 53


class Nurbs:
    """The control points gathered so far (x, y program coordinates in mm, and the weight)
    and the order."""

    def __init__(self) -> None:
        self.points: list[tuple[float, float, float]] = []
        self.order = 3


def control_point(machine: Machine, block: Block, code: int) -> None:
    """A G5.2 line (or a line in G5.2 mode): one more control point."""
    nurbs = machine.nurbs
    words = block.words
    key = "G52" if NURBS in block.g else next((a for a in "XYPL" if a in words), "G52")
    has_x, has_y = "X" in words, "Y" in words
    weight = words.get("P", -1.0)
    if has_x != has_y:
        raise block.error(key, "you must specify both X and Y coordinates for control points")
    if not has_x and weight > 0 and nurbs.points:
        raise block.error(key, "can specify P without X and Y only for the first control "
                               "point")
    if weight <= 0 and nurbs.points:
        raise block.error(key, "must specify positive weight P for every control point")
    if not machine.feed_mm_min:
        raise block.error(key, "cannot make a NURBS with 0 feedrate")
    if machine.motion != NURBS:
        nurbs.points.clear()
    if not nurbs.points:
        first = weight if not has_x and weight > 0 else 1.0
        nurbs.points.append((machine.x, machine.y, first))
        nurbs.order = 3
    if "L" in words and words["L"] > 3:
        nurbs.order = int(words["L"])
    if has_x:
        x, y, _ = machine._target(block)
        nurbs.points.append((x, y, weight))
    machine.motion = NURBS
    machine._moved = True  # a line of a move (the tool goes at G5.3)
    machine._steps = ()


def end_nurbs(machine: Machine, block: Block, code: int) -> None:
    """G5.3: the tool runs the curve to its last control point."""
    nurbs = machine.nurbs
    if machine.motion != NURBS:
        raise block.error("G53", "cannot use G5.3 without G5.2 first")
    if len(nurbs.points) < nurbs.order:
        raise block.error("G53", "you must specify a number of control points at least "
                                 f"equal to the order L = {nurbs.order}")
    if machine.plane != "G17":
        machine._why = f"a NURBS curve in the {machine.plane} plane (streamed in the XY " \
                       "plane, G17)"
    else:
        machine._steps, machine._why = nurbs_steps(nurbs.points, nurbs.order, machine.z,
                                                   scale=machine.scale)
    x, y, _ = nurbs.points[-1]
    nurbs.points.clear()
    machine._set(x, y, machine.z)
    machine._moved = True
    machine.motion = None  # LinuxCNC's -1: axis words alone now need a motion code


#: The parameter step of LinuxCNC's tangents (its DU), and the least ``2 (chord x tangent)``
#: (program units) for which a piece of a biarc is an arc, not a straight move.
_TANGENT_DU = 1e-5
_STRAIGHT = 1e-6


def nurbs_steps(points: list[tuple[float, float, float]], order: int, z_mm: float, *,
                scale: float = 1.0) -> tuple[tuple[Step, ...] | None, str]:
    """The arcs and straight moves LinuxCNC makes of the NURBS curve of ``points`` ((x, y)
    mm and the weight, the first where the tool is) and ``order`` (the module docstring's
    rules), at the height ``z_mm``; found in program units (``scale`` mm each), as LinuxCNC
    finds them.  (None, why) where its biarcs are not defined (parallel tangents at both
    ends of a step)."""
    from scipy.interpolate import BSpline  # here: half a second to import, NURBS are rare

    cloud = np.array(points, dtype=np.float64)
    weights = cloud[:, 2]
    xy = cloud[:, :2] / scale
    n, k = len(points) - 1, order
    top = n - k + 2
    knots = np.concatenate([np.zeros(k), np.arange(1, n - k + 2, dtype=np.float64),
                            np.full(k, float(top))])
    curve = BSpline(knots, np.column_stack([xy * weights[:, None], weights]), k - 1,
                    extrapolate=False)

    def at(u: np.ndarray) -> np.ndarray:
        value = curve(u)
        return value[:, :2] / value[:, 2:]

    div = 4 * len(points)
    u = top * np.arange(div + 1) / div
    low, high = np.maximum(0.0, u - _TANGENT_DU), np.minimum(float(top), u + _TANGENT_DU)
    tangent = (at(high) - at(low)) / (high - low)[:, None]
    length = np.hypot(tangent[:, 0], tangent[:, 1])
    tangent = np.where(length[:, None] > 0.0, tangent / np.where(length > 0.0, length,
                                                                   1.0)[:, None], tangent)
    where = at(u)
    z = z_mm / scale
    steps: list[Step] = []
    for i in range(div):
        pieces = _biarc(where[i], tangent[i], where[i + 1], tangent[i + 1])
        if pieces is None:
            return None, "a NURBS curve whose biarcs LinuxCNC cannot make (a straight " \
                         "stretch between two steps)"
        for start, end, direction in pieces:
            steps.append(_piece(start, end, direction, z, scale))
    return tuple(steps), ""


def _biarc(p0: np.ndarray, start_tangent: np.ndarray, p4: np.ndarray,
           end_tangent: np.ndarray) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]] | None:
    """The two pieces (start, end, tangent at the start) of the biarc from ``p0`` leaving
    along ``start_tangent`` to ``p4`` arriving along ``end_tangent`` (unit vectors), the
    two arcs equally long in their tangent legs (LinuxCNC's ratio 1); None where LinuxCNC
    finds none."""
    v = p0 - p4
    both = start_tangent + end_tangent
    c = float(v @ v)
    b = 2.0 * float(v @ both)
    a = 2.0 * (float(start_tangent @ end_tangent) - 1.0)
    discriminant = b * b - 4.0 * a * c
    if discriminant < 0.0 or a == 0.0:
        return None
    root = math.sqrt(discriminant)
    beta1, beta2 = (-b - root) / 2.0 / a, (-b + root) / 2.0 / a
    if beta1 > 0.0 and beta2 > 0.0:
        return None
    beta = max(beta1, beta2)
    alpha = beta
    p1 = p0 + alpha * start_tangent
    p3 = p4 - beta * end_tangent
    p2 = (p1 * beta + p3 * alpha) / (alpha + beta)
    middle = p3 - p2
    norm = math.hypot(float(middle[0]), float(middle[1]))
    if norm != 0.0:
        middle = middle / norm
    if not (np.isfinite(p2).all() and np.isfinite(middle).all()):
        return None
    return [(p0, p2, start_tangent), (p2, p4, middle)]


def _piece(start: np.ndarray, end: np.ndarray, direction: np.ndarray, z: float,
           scale: float) -> Step:
    """One piece of a biarc from ``start`` leaving along ``direction`` to ``end`` (program
    units), as a step in mm: an arc tangent to ``direction``, or a straight move where the
    chord is nearly along it."""
    chord = end - start
    den = 2.0 * float(chord[1] * direction[0] - chord[0] * direction[1])
    x1, y1 = float(end[0]) * scale, float(end[1]) * scale
    if abs(den) <= _STRAIGHT:
        return Step("line", (x1, y1, z * scale))
    radius = -float(chord @ chord) / den
    cx = float(start[0] + direction[1] * radius) * scale
    cy = float(start[1] - direction[0] * radius) * scale
    return Step("arc", (x1, y1, z * scale), centre_mm=(cx, cy, z * scale),
                clockwise=radius >= 0.0)
