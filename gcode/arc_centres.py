"""Arc centres as rs274ngc finds and checks them (``arc_data_ijk`` / ``arc_data_r`` of
LinuxCNC 2.9): the radius tolerance, the spiral tolerance (absolute and relative), R arcs of
more than 180° (negative R), with rs274ngc's messages.

Coordinates are mm in the arc's plane (first, second axis); ``scale`` is mm per program unit
and ``units`` the program's ('G20' or 'G21'), because the tolerances are in program units.
"""

from __future__ import annotations

import math

from subtraj.core.units import plain

__all__ = ["ArcProblem", "arc_ijk", "arc_r"]

# rs274ngc (LinuxCNC 2.9, interp_internal.hh) tolerances, in program units.
_RADIUS_TOLERANCE = {"G20": 0.00005, "G21": 0.00005 * 25.4}
_SPIRAL_ABS_TOLERANCE = {"G20": 2 * 0.001 * math.sqrt(2), "G21": 2 * 0.01 * math.sqrt(2)}
_SPIRAL_REL_TOLERANCE = 0.001
_TINY = 1e-12


class ArcProblem(Exception):
    """An arc LinuxCNC refuses (message in rs274ngc's words); ``at_r``: point at the R word."""

    def __init__(self, message: str, *, at_r: bool = False) -> None:
        super().__init__(message)
        self.at_r = at_r


def _known(*values: float) -> bool:
    return all(value - value == 0.0 for value in values)  # not NaN, not inf


def arc_ijk(
    start: tuple[float, float], end: tuple[float, float], offset: tuple[float, float], *,
    absolute: bool, units: str, scale: float, letters: tuple[str, str],
) -> tuple[float, float]:
    """The centre of an IJK arc (``absolute``: G90.1), checked for a zero radius and for start
    and end radii that disagree (raises :class:`ArcProblem`).  An unknown start or end (NaN)
    is not checked."""
    (s1, s2), (e1, e2) = start, end
    c1, c2 = offset if absolute else (s1 + offset[0], s2 + offset[1])
    if _known(s1, s2, e1, e2):
        _check_radii(s1, s2, c1, c2, e1, e2, units=units, scale=scale, letters=letters)
    return c1, c2


def _check_radii(
    s1: float, s2: float, c1: float, c2: float, e1: float, e2: float, *,
    units: str, scale: float, letters: tuple[str, str],
) -> None:
    r1 = math.hypot(c1 - s1, c2 - s2)
    r2 = math.hypot(c1 - e1, c2 - e2)

    def points() -> str:
        a, b = letters
        return (f"start=({a}{s1 / scale:.4f},{b}{s2 / scale:.4f}) "
                f"center=({a}{c1 / scale:.4f},{b}{c2 / scale:.4f}) "
                f"end=({a}{e1 / scale:.4f},{b}{e2 / scale:.4f}) "
                f"r1={r1 / scale:.4f} r2={r2 / scale:.4f}")

    radius_tolerance = _RADIUS_TOLERANCE[units] * scale
    if r1 < radius_tolerance or r2 < radius_tolerance:
        raise ArcProblem(f"Zero-radius arc: {points()}")
    abs_err = abs(r1 - r2)
    rel_err = abs_err / max(r1, r2)
    spiral = _SPIRAL_ABS_TOLERANCE[units] * scale
    if abs_err > spiral * 100.0 or (rel_err > _SPIRAL_REL_TOLERANCE and abs_err > spiral):
        raise ArcProblem(f"Radius to end of arc differs from radius to start: {points()} "
                         f"abs_err={plain(abs_err / scale, 4)} rel_err={rel_err * 100:.4f}%")


def arc_r(
    start: tuple[float, float], end: tuple[float, float], radius: float, clockwise: bool, *,
    units: str, scale: float,
) -> tuple[float, float]:
    """The centre of an R arc (negative R: more than 180°); raises :class:`ArcProblem`.
    An unknown start or end gives an unknown centre."""
    (s1, s2), (e1, e2) = start, end
    if not _known(s1, s2, e1, e2):
        return math.nan, math.nan
    if e1 == s1 and e2 == s2:
        raise ArcProblem("Current point same as end point of arc "
                         "(an R arc cannot be a full circle)")
    abs_radius = abs(radius)
    mid1, mid2 = (e1 + s1) / 2.0, (e2 + s2) / 2.0
    half = math.hypot(mid1 - e1, mid2 - e2)
    if half - abs_radius > _RADIUS_TOLERANCE[units] * scale:
        raise ArcProblem(f"Arc radius too small to reach end point: R={radius / scale:.4f} "
                         f"but half the chord is {half / scale:.4f}", at_r=True)
    if abs_radius == 0.0 or half / abs_radius > 1 - _TINY:
        half = abs_radius
    heading = math.atan2(e2 - s2, e1 - s1)
    theta = heading - math.pi / 2 if clockwise == (radius > 0) else heading + math.pi / 2
    offset = abs_radius * math.cos(math.asin(half / abs_radius)) if abs_radius else 0.0
    return mid1 + offset * math.cos(theta), mid2 + offset * math.sin(theta)
