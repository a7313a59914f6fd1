"""Polar words as LinuxCNC 2.9 reads them: ``@`` a distance and ``^`` an angle (degrees,
counter-clockwise from +X) from the XY origin of the active coordinate system, in the XY
plane only.  Absolute (G90): ``@`` alone keeps the current angle, ``^`` alone the current
distance.  Incremental (G91): ``@`` adds to the current distance, ``^`` to the current angle
(both from the origin, so a G91 ``^90`` turns the tool a quarter round the origin).

:func:`polar_xy` gives the X and Y words the line moves to, in the distance mode the move
runs in (so the interpreter reads them as it reads X and Y); :func:`polar_cycle_xy` those of
an incremental canned cycle, whose L repeats each turn (and stretch) the last position about
the origin, as a bolt circle does (``G91 G81 ^60 ... L6``), and :func:`polar_cycle_holes`
where each repeat drills.
"""

from __future__ import annotations

import math

from subtraj.gcode.language.expressions import Value

__all__ = ["polar_xy", "polar_cycle_xy", "polar_cycle_holes", "PolarProblem"]


def _radians(degrees: float) -> float:
    """LinuxCNC's D2R: ``degrees * (pi / 180)``."""
    return degrees * (math.pi / 180.0)


class PolarProblem(Exception):
    """A polar move LinuxCNC refuses: its message."""


def polar_xy(radius: Value | bool, theta: Value | bool, *, x: float, y: float,
             incremental: bool) -> tuple[float, float]:
    """(X, Y) words, program units, for polar words ``radius`` (``@``) and ``theta``
    (``^``): False where not given, None where only the machine knows the value.  x, y :
    where the tool is (program units, NaN unknown); the result is NaN where unknown.
    incremental : G91 (the words are then increments from x, y)."""
    nan = math.nan
    unknown = (radius is None or theta is None or x != x or y != y)
    at_origin = not unknown and x == 0.0 and y == 0.0
    if incremental:
        if radius is not False and at_origin:
            raise PolarProblem("incremental motion with polar coordinates is indeterminate "
                               "when at the origin")
        if theta is not False and at_origin:
            raise PolarProblem("G91 motion with polar coordinates is indeterminate when at "
                               "the origin")
        if unknown:
            return nan, nan
        px, py = x, y
        if radius is not False:
            assert isinstance(radius, float)
            angle, length = math.atan2(py, px), math.hypot(py, px) + radius
            px, py = length * math.cos(angle), length * math.sin(angle)
        if theta is not False:
            assert isinstance(theta, float)
            angle, length = math.atan2(py, px) + _radians(theta), math.hypot(py, px)
            px, py = length * math.cos(angle), length * math.sin(angle)
        return px - x, py - y
    if radius is not False and theta is not False:
        if radius is None or theta is None:
            return nan, nan
        assert isinstance(radius, float) and isinstance(theta, float)
        return radius * math.cos(_radians(theta)), radius * math.sin(_radians(theta))
    if radius is not False:
        if at_origin:
            raise PolarProblem("must specify angle in polar coordinate if at the origin")
        if unknown:
            return nan, nan
        assert isinstance(radius, float)
        angle = math.atan2(y, x)
        return radius * math.cos(angle), radius * math.sin(angle)
    if unknown:
        return nan, nan
    assert isinstance(theta, float)
    length = math.hypot(y, x)
    return length * math.cos(_radians(theta)), length * math.sin(_radians(theta))


def polar_cycle_xy(radius: Value | bool, theta: Value | bool, *, x: float, y: float,
                   repeats: int) -> tuple[float, float, list[tuple[float, float]] | None]:
    """(X, Y) words of an incremental (G91) canned cycle with polar words and ``repeats``
    L repeats, and its holes (:func:`polar_cycle_holes`): the interpreter moves a cycle by
    ``repeats`` times its X and Y words, so these are the mean step that ends where
    LinuxCNC's last hole is."""
    holes = polar_cycle_holes(radius, theta, x=x, y=y, repeats=repeats)
    if holes is None:
        return math.nan, math.nan, None
    px, py = holes[-1]
    return (px - x) / repeats, (py - y) / repeats, holes


def polar_cycle_holes(radius: Value | bool, theta: Value | bool, *, x: float, y: float,
                      repeats: int) -> list[tuple[float, float]] | None:
    """Where each of the ``repeats`` L repeats of an incremental (G91) canned cycle with
    polar words drills (program units, from the tool's x, y): each repeat adds ``@`` to the
    distance from the origin, then ``^`` to the angle, as LinuxCNC does (a bolt circle:
    ``G91 G81 ^60 ... L6``).  None where only the machine knows a value or the position."""
    if radius is None or theta is None or x != x or y != y:
        return None
    px, py = x, y
    holes = []
    for _ in range(repeats):
        if radius is not False and radius != 0.0:
            if px == 0.0 and py == 0.0:
                raise PolarProblem("incremental motion with polar coordinates is "
                                   "indeterminate when at the origin")
            assert isinstance(radius, float)
            angle, length = math.atan2(py, px), math.hypot(py, px) + radius
            px, py = length * math.cos(angle), length * math.sin(angle)
        if theta is not False and theta != 0.0:
            if px == 0.0 and py == 0.0:
                raise PolarProblem("incremental motion with polar coordinates is "
                                   "indeterminate when at the origin")
            assert isinstance(theta, float)
            angle, length = math.atan2(py, px) + _radians(theta), math.hypot(py, px)
            px, py = length * math.cos(angle), length * math.sin(angle)
        holes.append((px, py))
    return holes
