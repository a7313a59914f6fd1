"""How the tolerance is shared between the stages, and the digits of the output.

The band of a G-code run is ``tolerance = arc sampling + output rounding + certified band``:

* arc sampling gets :data:`ARC_SHARE` of it (arcs become polylines before fitting);
* output rounding is what writing ``decimals`` digits can move a point (``sqrt(D)/2 10^-d``);
* the rest is the band the certify stage proves between the walked output and the programmed
  polyline, and the curve's own polyline gets :data:`FIT_SHARE` of that.

A point list's band is the tolerance less the output rounding (automatic decimals take at
most :data:`ROUNDING_SHARE` of it), between the walked polyline and the curve.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from subtraj.core.errors import UsageError
from subtraj.core.job import MAX_DECIMALS, Job, Profile
from subtraj.core.walk.junctions import POLYLINE_SHARE, step_decimals

__all__ = ["Budget", "budget_for", "decimals_for_chord", "run_decimals", "ARC_SHARE",
           "FIT_SHARE"]

#: Share of the tolerance the arc sampling may use.
ARC_SHARE = 0.125
#: Share of the certified band given to the walked polyline's distance from the spline.
FIT_SHARE = 0.25
#: Share of a point list's tolerance automatic decimals may take by rounding.
ROUNDING_SHARE = 0.125


@dataclass(frozen=True)
class Budget:
    """A run's share of the tolerance (mm) and the digits its output is written with.

    decimals : digits after the point, in the run's output units (unit_mm mm each).
    rounding_mm : how far writing them can move a point.  band_mm : the distance the certify
    stage must prove (G-code: output to programmed polyline; points: polyline to curve).
    fit_mm : the curve's polyline-to-spline tolerance.  against : what the band is measured
    against: the programmed 'moves' (G-code) or the 'curve' through the points (point lists).
    profile : the controller the output is for (its planner's block rules).  total_mm : the
    whole tolerance (what is not proven used goes to the planner's blending).  merge_short :
    G-code blocks (planned along the curve, no short first or last step).
    """

    decimals: int
    unit_mm: float
    rounding_mm: float
    band_mm: float
    fit_mm: float
    against: Literal["moves", "curve"]
    profile: Profile
    total_mm: float = 0.0
    merge_short: bool = False

def decimals_for_chord(chord_mm: float, dims: int, unit_mm: float = 1.0) -> int:
    """Digits needed so rounding changes a chord by less than 0.1 % of it.

    Rounding both ends of a step to 10^-d (in output units of ``unit_mm`` mm) moves its length
    by at most sqrt(dims) * 10^-d; that must stay below 0.001 * chord.
    """
    if not chord_mm > 0:
        raise ValueError("chord must be positive")
    need = math.sqrt(dims) * unit_mm / (1e-3 * chord_mm)
    return max(3, math.ceil(math.log10(need) + 1e-12))


def _int_digits(value: float) -> int:
    """Digits before the point of ``value`` written in fixed notation (at least 1)."""
    return max(1, len(str(int(abs(value)))))


def run_decimals(
    *,
    chord_mm: float,
    unit_mm: float,
    max_abs: float,
    axes: int,
    profile: Profile,
    requested: int | None = None,
    feed_text: str = "",
    least: int = 0,
) -> int:
    """Digits after the point for a run's coordinates, in output units.

    ``requested`` (``--decimals``) wins, else the profile's, else enough for the chord
    (:func:`decimals_for_chord`) and for the planner's kink rule (``least``).  Automatic
    decimals are lowered to fit the profile's digits per number and line length; requested
    ones that do not fit, or a line that cannot fit at all, raise :class:`UsageError`.
    max_abs : largest |coordinate| written (output units); axes : words per block;
    feed_text : the longest F word a block carries.
    """
    explicit = requested if requested is not None else profile.decimals
    automatic = max(decimals_for_chord(chord_mm, 3, unit_mm), least)
    wanted = min(explicit if explicit is not None else automatic, MAX_DECIMALS)
    digits = _int_digits(max_abs)
    fit = wanted
    if profile.max_digits is not None:
        fit = min(fit, profile.max_digits - digits)
    if profile.max_line_length is not None:
        # "G1" + per axis " X-<digits>.<decimals>" + feed word
        room = profile.max_line_length - 2 - len(feed_text) - axes * (4 + digits)
        fit = min(fit, room // axes)
    if fit < 0 or (explicit is not None and fit < explicit):
        raise UsageError(
            f"{wanted} decimals do not fit profile {profile.name!r} "
            f"(max_digits {profile.max_digits}, max_line_length {profile.max_line_length}) "
            f"for coordinates up to {max_abs:.3f}"
        )
    return fit


def _decimals_within(rounding_mm: float, dims: int, unit_mm: float) -> int:
    """The fewest decimals whose rounding (``sqrt(D)/2 10^-d`` output units) is at most
    ``rounding_mm``."""
    if not rounding_mm > 0.0:
        return MAX_DECIMALS + 1
    return max(0, math.ceil(math.log10(0.5 * math.sqrt(dims) * unit_mm / rounding_mm) - 1e-12))


#: Coordinates are resolved to this share of their size (float64 carries 2.2e-16; the fit,
#: the subdivision and the proofs each lose some of it).
RESOLUTION = 1e-12


def _check_resolution(tolerance_mm: float, max_abs_mm: float) -> None:
    """Refuse a tolerance finer than float64 resolves at coordinates up to ``max_abs_mm``."""
    floor = RESOLUTION * max(max_abs_mm, 1.0)
    if not tolerance_mm > 100.0 * floor:
        raise UsageError(
            f"the tolerance {tolerance_mm * 1000:.4g} um is below what float64 arithmetic "
            f"resolves at coordinates up to {max(max_abs_mm, 1.0):.6g} mm "
            f"(about {100.0 * floor * 1000:.2g} um): loosen --tolerance"
        )


def _kink_decimals(job: Job, step_s: float, unit_mm: float) -> int:
    """The fewest digits (output units) whose rounding the planner does not see as kinks
    (G-code for a profile that names its acceleration; 0 otherwise)."""
    profile = job.output.profile
    step = profile.kink_step_mm(job.period_s, step_s) if job.output.kind == "gcode" else None
    if step is None:
        return 0
    return min(MAX_DECIMALS, max(0, math.ceil(math.log10(unit_mm / step) - 1e-9)))


def budget_for(
    job: Job, *, chord_mm: float, step_s: float, max_abs_mm: float, dims: int, unit_mm: float,
    reference_error_mm: float, feed_text: str,
) -> Budget:
    """The budget of one run: ``chord_mm`` its (programmed) chord, ``step_s`` the time of one
    output step, ``max_abs_mm`` its largest |coordinate|, ``reference_error_mm`` how far its
    polyline may be from the programmed moves (arc sampling), ``feed_text`` the longest F word
    its blocks carry.  For G-code the planner's path mode gets ``path_share`` of the band."""
    tolerance = job.curve.tolerance_mm
    profile = job.output.profile
    planner = profile.path_share * tolerance if (
        job.output.kind == "gcode" and profile.path_mode) else 0.0
    kink = max(_kink_decimals(job, step_s, unit_mm), step_decimals(profile.steps_per_mm, unit_mm))
    blocks = job.output.kind == "gcode"
    _check_resolution(tolerance, max_abs_mm)
    if job.source == "points":
        requested = job.output.decimals
        decimals = requested
        if decimals is None:  # enough for the chord, the planner and an eighth of the band
            decimals = min(max(decimals_for_chord(chord_mm, dims, unit_mm), kink,
                               _decimals_within(ROUNDING_SHARE * tolerance, dims, unit_mm)),
                           MAX_DECIMALS)
        rounding = 0.5 * 10.0 ** (-decimals) * unit_mm * math.sqrt(dims)
        band = tolerance - planner - rounding
        if not band > 0:
            least = _decimals_within(tolerance - planner, dims, unit_mm) + 1
            raise UsageError(
                f"{decimals} output decimals move a point by up to {rounding * 1000:.4g} um, "
                f"which leaves nothing of the tolerance {tolerance * 1000:.4g} um"
                + (f" (the planner's share: {planner * 1000:.4g} um)" if planner else "")
                + (f": give --decimals {least} or more" if requested is not None
                   and least <= MAX_DECIMALS else "")
            )
        return Budget(decimals=decimals, unit_mm=unit_mm, rounding_mm=rounding,
                      band_mm=band, fit_mm=band, against="curve", profile=profile,
                      total_mm=tolerance, merge_short=blocks)
    decimals = run_decimals(
        chord_mm=chord_mm, unit_mm=unit_mm, max_abs=(max_abs_mm + tolerance) / unit_mm,
        axes=dims, profile=profile, requested=job.output.decimals, feed_text=feed_text,
        least=kink,
    )
    rounding = 0.5 * 10.0 ** (-decimals) * unit_mm * math.sqrt(dims)
    band = tolerance - reference_error_mm - rounding - planner
    if not band > 0:
        raise UsageError(
            f"the tolerance {tolerance * 1000:.4g} um is too small for the arc sampling "
            f"({reference_error_mm * 1000:.3g} um), {decimals} output decimals "
            f"({rounding * 1000:.3g} um) and the planner's blending ({planner * 1000:.3g} um)"
        )
    return Budget(decimals=decimals, unit_mm=unit_mm, rounding_mm=rounding, band_mm=band,
                  fit_mm=band * (FIT_SHARE if profile.junction_deviation_mm is None
                                 else POLYLINE_SHARE), against="moves", profile=profile,
                  total_mm=tolerance, merge_short=blocks)
