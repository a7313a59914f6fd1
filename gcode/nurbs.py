"""G5.2/G5.3 NURBS blocks as LinuxCNC 2.9 runs them: ``G5.2`` (modal) gathers control
points (X and Y, weight P, order L), ``G5.3`` moves the tool along the curve, which ends at
the last control point (Z and the other axes stay).  The curve is LinuxCNC's to make: the
lines are written back as they are; what the interpreter needs is where the tool ends.
Like :mod:`subtraj.gcode.cycles`, these handlers run on the machine's state.

Control points of a G91 block are relative to where the block started (the tool does not
move until G5.3).  rs274ngc's checks and messages: X and Y together, a positive weight on
every control point after the first, a feed, at least as many points as the order.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from subtraj.gcode.lexer import Block

if TYPE_CHECKING:
    from subtraj.gcode.machine import Machine

__all__ = ["Nurbs", "control_point", "end_nurbs", "NURBS", "NURBS_END"]

#: G5.2 and G5.3 in tenths.
NURBS = 52
NURBS_END = 53


class Nurbs:
    """The control points gathered so far (program coordinates, mm) and the order."""

    def __init__(self) -> None:
        self.points: list[tuple[float, float]] = []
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
        nurbs.points.append((machine.x, machine.y))
        nurbs.order = 3
    if "L" in words and words["L"] > 3:
        nurbs.order = int(words["L"])
    if has_x:
        x, y, _ = machine._target(block)
        nurbs.points.append((x, y))
    machine.motion = NURBS
    machine._moved = True  # a line of a move (the tool goes at G5.3)


def end_nurbs(machine: Machine, block: Block, code: int) -> None:
    """G5.3: the tool runs the curve to its last control point."""
    nurbs = machine.nurbs
    if machine.motion != NURBS:
        raise block.error("G53", "cannot use G5.3 without G5.2 first")
    if len(nurbs.points) < nurbs.order:
        raise block.error("G53", "you must specify a number of control points at least "
                                 f"equal to the order L = {nurbs.order}")
    x, y = nurbs.points[-1]
    nurbs.points.clear()
    machine._set(x, y, machine.z)
    machine._moved = True
    machine.motion = None  # LinuxCNC's -1: axis words alone now need a motion code
