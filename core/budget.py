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
from subtraj.core.job import MAX_DECIMALS, Controller, Digits, Job
from subtraj.core.units import plain
from subtraj.core.walk.junctions import POLYLINE_SHARE, step_decimals

__all__ = ["Budget", "budget_for", "decimals_for_chord", "run_decimals", "ARC_SHARE",
           "FIT_SHARE"]

#: Share of the tolerance the arc sampling may use.
ARC_SHARE = 0.125
#: Share of the certified band given to the walked polyline's distance from the spline.
FIT_SHARE = 0.25
#: Share of a point list's tolerance automatic decimals may take by rounding.
ROUNDING_SHARE = 0.125
#: A run's end segment is a block of its own from this many bands (:meth:`Budget.end_block_mm`).
END_BLOCK_BANDS = 4.0


@dataclass(frozen=True)
class Budget:
    """A run's share of the tolerance (mm) and the digits its output is written with.

    decimals : digits after the point, in the run's output units (unit_mm mm each).
    rounding_mm : how far writing them can move a point.  band_mm : the distance the certify
    stage must prove (G-code: output to programmed polyline; points: polyline to curve).
    fit_mm : the curve's polyline-to-spline tolerance.  against : what the band is measured
    against: the programmed 'moves' (G-code) or the 'curve' through the points (point lists).
    controller : the machine the output is for (its planner's block rules).  total_mm : the
    whole tolerance (what is not proven used goes to the planner's blending).  merge_short :
    G-code blocks (planned along the curve, no short first or last step).
    """

    decimals: int
    unit_mm: float
    rounding_mm: float
    band_mm: float
    fit_mm: float
    against: Literal["moves", "curve"]
    controller: Controller
    total_mm: float = 0.0
    merge_short: bool = False

    def end_block_mm(self, feed_mm_min: float) -> float:
        """How long a run's first (last) programmed segment must be to be a block of its own
        (inf: never): for a planner that blends joins, which rounds one by the smaller
        tolerance of its two blocks and by at most a quarter of either, at least
        :data:`END_BLOCK_BANDS` bands, so that the run's corner is rounded by all the band
        leaves (a block on the programmed segment is off it by nothing); and at least the
        way the feed ``feed_mm_min`` (mm/min) needs from rest at the controller's
        acceleration at half of it (``v^2 / A``), which the planner uses along a block its
        blends take whole (360-gons at F1200, their first chord 2.6 to 8.7 periods long,
        ran 0.1-0.3 % slower with it a block of its own; small pads at F300-F600 ran
        faster)."""
        accel = self.controller.accel_mm_s2
        if not self.blends or not accel:
            return math.inf
        speed = feed_mm_min / 60.0
        return max(END_BLOCK_BANDS * self.band_mm, speed * speed / accel)

    @property
    def blends(self) -> bool:
        """The controller's planner blends this run's joins within what the band leaves
        (blocks for a planner that takes a path tolerance)."""
        return self.merge_short and self.controller.blends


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
    digits: Digits,
    requested: int | None = None,
    feed: float = 0.0,
    least: int = 0,
) -> int:
    """Digits after the point for a run's coordinates, in output units.

    ``requested`` (``--decimals``, or the profile's) wins, else enough for the chord
    (:func:`decimals_for_chord`) and for the planner's kink rule (``least``).  Automatic
    decimals are lowered to what the output's syntax holds (``digits``); requested ones that
    do not fit, or a block that cannot fit at all, raise :class:`UsageError`.
    max_abs : largest |coordinate| written (output units); axes : words per block;
    feed : the highest F a block carries (output units per minute; 0: none).
    """
    automatic = max(decimals_for_chord(chord_mm, 3, unit_mm), least)
    wanted = min(requested if requested is not None else automatic, MAX_DECIMALS)
    room = digits.fit(max_abs=max_abs, axes=axes, feed=feed)
    fit = wanted if room is None else min(wanted, room)
    if fit < 0 or (requested is not None and fit < requested):
        raise UsageError(f"{wanted} decimals do not fit {digits.limits()} for coordinates up "
                         f"to {max_abs:.3f}")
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
            f"the tolerance {plain(tolerance_mm * 1000, 4)} um is below what float64 arithmetic "
            f"resolves at coordinates up to {plain(max(max_abs_mm, 1.0), 6)} mm "
            f"(about {plain(100.0 * floor * 1000, 2)} um): loosen --tolerance"
        )


def _kink_decimals(job: Job, step_s: float, unit_mm: float) -> int:
    """The fewest digits (output units) whose rounding the planner does not see as kinks
    (blocks for a controller that names its acceleration; 0 otherwise)."""
    output = job.output
    step = output.controller.kink_step_mm(job.period_s, step_s) if output.blocks else None
    if step is None:
        return 0
    return min(MAX_DECIMALS, max(0, math.ceil(math.log10(unit_mm / step) - 1e-9)))


def budget_for(
    job: Job, *, chord_mm: float, step_s: float, max_abs_mm: float, dims: int, unit_mm: float,
    reference_error_mm: float, feed: float,
) -> Budget:
    """The budget of one run: ``chord_mm`` its (programmed) chord, ``step_s`` the time of one
    output step, ``max_abs_mm`` its largest |coordinate|, ``reference_error_mm`` how far its
    polyline may be from the programmed moves (arc sampling), ``feed`` the F its blocks carry
    (output units per minute; 0: none).  Blocks for a planner that blends get its
    ``blend_share`` of the band."""
    tolerance = job.curve.tolerance_mm
    output = job.output
    controller = output.controller
    blocks = output.blocks
    planner = controller.blend_share * tolerance if blocks and controller.blends else 0.0
    kink = _kink_decimals(job, step_s, unit_mm)
    if blocks:  # whole steps of the axes: the planner rounds block ends to them
        kink = max(kink, step_decimals(controller.steps_per_mm, unit_mm))
    _check_resolution(tolerance, max_abs_mm)
    if not job.source.programmed:
        requested = output.decimals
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
                f"{decimals} output decimals move a point by up to {plain(rounding * 1000, 4)} um, "
                f"which leaves nothing of the tolerance {plain(tolerance * 1000, 4)} um"
                + (f" (the planner's share: {plain(planner * 1000, 4)} um)" if planner else "")
                + (f": give --decimals {least} or more" if requested is not None
                   and least <= MAX_DECIMALS else "")
            )
        return Budget(decimals=decimals, unit_mm=unit_mm, rounding_mm=rounding,
                      band_mm=band, fit_mm=band, against="curve", controller=controller,
                      total_mm=tolerance, merge_short=blocks)
    decimals = run_decimals(
        chord_mm=chord_mm, unit_mm=unit_mm, max_abs=(max_abs_mm + tolerance) / unit_mm,
        axes=dims, digits=output.digits, requested=output.decimals, feed=feed, least=kink,
    )
    rounding = 0.5 * 10.0 ** (-decimals) * unit_mm * math.sqrt(dims)
    band = tolerance - reference_error_mm - rounding - planner
    if not band > 0:
        raise UsageError(
            f"the tolerance {plain(tolerance * 1000, 4)} um is too small for the arc sampling "
            f"({plain(reference_error_mm * 1000)} um), {decimals} output decimals "
            f"({plain(rounding * 1000)} um) and the planner's blending ({plain(planner * 1000)} um)"
        )
    return Budget(decimals=decimals, unit_mm=unit_mm, rounding_mm=rounding, band_mm=band,
                  fit_mm=band * (FIT_SHARE if controller.junction_deviation_mm is None
                                 else POLYLINE_SHARE), against="moves", controller=controller,
                  total_mm=tolerance, merge_short=blocks)
