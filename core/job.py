"""The job: one validated, frozen description of a conversion (in the spirit of black's Mode).

A :class:`Job` is built once, by :func:`make_job` (the checking factory), from the options,
the controller (a profile's motion keys, :class:`Controller`) and the defaults below; every
stage of the pipeline reads it and nothing changes it.  Every default of a conversion lives
in this module.  Lengths are mm, times s, feeds mm/min, accelerations mm/s^2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Literal, Protocol

from subtraj.core.errors import UsageError

__all__ = [
    "Source",
    "InputKind",
    "INPUT_KINDS",
    "Scheme",
    "Method",
    "ToolSide",
    "Controller",
    "Digits",
    "ANY_DIGITS",
    "CurveOptions",
    "FeedLimit",
    "Output",
    "Simulation",
    "Job",
    "make_job",
    "DEFAULT_PERIOD_S",
    "DEFAULT_TOLERANCE_MM",
    "DEFAULT_CORNER_ANGLE_DEG",
    "POLYGON_CORNER_ANGLE_DEG",
    "MAX_DECIMALS",
    "MAX_LEVEL",
    "DEFAULT_MAX_STEPS",
]

Source = Literal["points", "gcode"]
Scheme = Literal["nonuniform", "uniform"]
Method = Literal["subdivision", "nurbs-newton", "nurbs-taylor1", "nurbs-taylor2"]
ToolSide = Literal["centre", "inside", "outside"]

#: Servo period Ts (1 ms, a common servo and trajectory rate).
DEFAULT_PERIOD_S = 0.001
#: The band the output stays in, per kind of input.  G-code: 5 µm around the programmed
#: moves (CAM finishing tolerances are 1-10 µm; see docs/gcode.md).  Point lists: 0.25 µm
#: between the walked polyline and the curve through the points (the non-uniform curve is
#: within about 0.1 µm of smooth data's true shape, so every output point stays within 0.5 µm
#: of it; see docs/method.md).
DEFAULT_TOLERANCE_MM: dict[Source, float] = {"gcode": 0.005, "points": 0.00025}
#: Turns sharper than this are corners, reached exactly.  G-code: 30° (smooth tessellated
#: curves turn less down to radii of about 0.3 mm; programmed corners turn 45° or more).
#: Point lists: none (a point list samples one smooth curve; hairpins narrower than the
#: spacing turn by almost 180° between two points).
DEFAULT_CORNER_ANGLE_DEG: dict[Source, float] = {"gcode": 30.0, "points": 180.0}
#: A corner angle that keeps polygons sharp and sampled smooth curves whole (the sample
#: curves, 0.1 mm apart, turn by up to 45° between points, a hexagon's corners by 60°).
POLYGON_CORNER_ANGLE_DEG = 55.0
#: Digits after the point: at most this many (float64 carries about 16 significant digits).
MAX_DECIMALS = 12
#: No curve is subdivided further than this (2^16 points per data interval).
MAX_LEVEL = 16
#: The most servo periods an input may take at its feed (about 28 hours of motion at 1 ms).
DEFAULT_MAX_STEPS = 1e8


@dataclass(frozen=True)
class InputKind:
    """What an input is to the pipeline (a reader's kind; :data:`INPUT_KINDS`).

    name : 'gcode' or 'points' (messages).  programmed : the input is the programmed path (a
    program's moves): the band is proven against its moves, long segments get graded
    spacing, and each run's digits are fixed before its curve is fitted; otherwise the points
    sample a curve, and the band lies between the walked polyline and the curve through them.
    tolerance_mm, corner_angle_deg : this kind's defaults (:data:`DEFAULT_TOLERANCE_MM`,
    :data:`DEFAULT_CORNER_ANGLE_DEG`).
    """

    name: str
    programmed: bool
    tolerance_mm: float
    corner_angle_deg: float


#: The kinds of input, by name.
INPUT_KINDS: dict[str, InputKind] = {
    kind.name: kind for kind in (
        InputKind("gcode", True, DEFAULT_TOLERANCE_MM["gcode"], DEFAULT_CORNER_ANGLE_DEG["gcode"]),
        InputKind("points", False, DEFAULT_TOLERANCE_MM["points"],
                  DEFAULT_CORNER_ANGLE_DEG["points"]),
    )
}


@dataclass(frozen=True)
class Controller:
    """The machine the output is for, as far as the numbers go (a profile's motion keys).

    period_s : its servo period, used unless the job gives one (None: DEFAULT_PERIOD_S).
    max_feed_mm_min : the highest feed it takes (None: no cap).
    max_velocity_mm_s, axis_accel_mm_s2 : each axis's (X, Y, Z) velocity and acceleration
    limits (None: not known); a servo stream keeps every axis within them.
    How its trajectory planner wants G-code blocks (see :meth:`block_s`): block_periods : the
    fewest servo periods a block may last; block_rate : the most blocks per second it hands
    its planner (None: no limit); lookahead : blocks its planner looks ahead; it plans for
    the axes' acceleration (:attr:`accel_mm_s2`).  blends : its planner blends block joins
    within a tolerance that the output sets (a path mode such as ``G64 P``); blend_share :
    the share of the band that blending may use.  junction_deviation_mm : Grbl's $11, its
    planner slows at every join by it (None: the planner has none; see
    :mod:`subtraj.core.walk.junctions`); baud : the serial line that brings the blocks (None:
    none); steps_per_mm : the axes' resolution ($100...), to which the planner rounds the
    block ends (None: not known).
    """

    period_s: float | None = None
    max_feed_mm_min: float | None = None
    max_velocity_mm_s: tuple[float, float, float] | None = None
    axis_accel_mm_s2: tuple[float, float, float] | None = None
    block_periods: int = 1
    block_rate: int | None = None
    lookahead: int | None = None
    blends: bool = False
    blend_share: float = 0.0
    junction_deviation_mm: float | None = None
    baud: float | None = None
    steps_per_mm: float | None = None

    @property
    def accel_mm_s2(self) -> float | None:
        """The acceleration every axis has: the least of the axes' (None: not known)."""
        return None if self.axis_accel_mm_s2 is None else min(self.axis_accel_mm_s2)

    @property
    def has_limits(self) -> bool:
        """Both the velocity and the acceleration of every axis are known."""
        return self.max_velocity_mm_s is not None and self.axis_accel_mm_s2 is not None

    def block_s(self, period_s: float, feed_mm_min: float) -> float:
        """How long one G-code block lasts at ``feed_mm_min``: a whole number of servo
        periods, at least ``block_periods``, at most ``block_rate`` blocks a second (with a
        margin of two), and long enough that ``lookahead`` blocks hold twice the distance
        the feed needs to stop at ``accel_mm_s2``."""
        least = self.block_periods * period_s
        if self.block_rate:
            least = max(least, 2.0 / self.block_rate)
        if self.lookahead and self.accel_mm_s2:
            speed = feed_mm_min / 60.0
            least = max(least, 2.0 * speed / (self.accel_mm_s2 * self.lookahead))
        return math.ceil(least / period_s - 1e-9) * period_s

    def kink_step_mm(self, period_s: float, block_s: float) -> float | None:
        """The coarsest output resolution (mm) whose rounding keeps a straight-looking join
        under a fifth of the planner's kink budget: ``0.02 a Ts Tb`` (None: no rule)."""
        if not self.accel_mm_s2:
            return None
        return 0.02 * self.accel_mm_s2 * period_s * block_s


class Digits(Protocol):
    """What the output's syntax lets a generated number hold (the writer's format answers;
    the pipeline asks when it chooses a run's digits)."""

    def fit(self, *, max_abs: float, axes: int, feed: float) -> int | None:
        """The most digits after the point that fit coordinates up to ``max_abs`` (output
        units) in a block of ``axes`` coordinates and the F word of ``feed`` (output units
        per minute; 0: none); None: no limit."""
        ...

    def limits(self) -> str:
        """What limits them, for a message ("profile 'grbl' (max_digits 8, ...)")."""
        ...


class _AnyDigits:
    """No limit on a number's digits (a table's numbers)."""

    def fit(self, *, max_abs: float, axes: int, feed: float) -> int | None:
        return None

    def limits(self) -> str:
        return "the output"


#: The syntax of an output that limits no number.
ANY_DIGITS: Digits = _AnyDigits()


@dataclass(frozen=True)
class CurveOptions:
    """How each run becomes a curve and a walk.

    tolerance_mm : the band.  G-code: the output path (its points and the straight blocks
        between them) stays within it of the programmed moves, proven per run.  Point lists:
        the walked polyline stays within it of the curve through the points.
    scheme : 'nonuniform' (chord-length knots) or 'uniform' (the paper's Catmull-Clark curve).
    adaptive : per-interval subdivision levels (non-uniform only; the default there): each
        interval is refined only as far as the tolerance rule asks, so one long segment
        cannot raise the level of its neighbours.
    level : force the subdivision level (None: the level rules choose).
    interp : 'exact' circle-segment intersection or 'paper' (Eq. 5-6 as printed).
    method : 'subdivision' (the method) or a NURBS baseline ('nurbs-newton' exact chord,
        'nurbs-taylor1' / 'nurbs-taylor2' Taylor steps).
    corner_angle_deg : turns sharper than this are corners (180: none).
    closed : point lists: force the topology (None: closed when the last point is the first).
    """

    tolerance_mm: float
    corner_angle_deg: float
    scheme: Scheme = "nonuniform"
    adaptive: bool = True
    level: int | None = None
    interp: Literal["exact", "paper"] = "exact"
    method: Method = "subdivision"
    closed: bool | None = None

    @property
    def nurbs(self) -> bool:
        return self.method != "subdivision"

    @property
    def paper_rule(self) -> bool:
        """Whether every segment must also be shorter than the chord (the paper's level rule):
        for one level over all intervals, and for Eq. (5)-(6), which needs a vertex per step.
        The exact walk intersects the chord's circle with a segment of any length."""
        return self.interp == "paper" or not self.adaptive


@dataclass(frozen=True)
class FeedLimit:
    """The chord-error feed limit of Eq. (1) and the machine's limits.

    chord_error_mm : delta_max (None: no curvature limit).  tool_radius_mm, tool_side : r and
    which side of the contour the tool is ('centre': the points are the tool-centre path).
    max_accel_mm_s2 : look-ahead acceleration limit (None: none).  max_feed_mm_min : the
    machine's (or the profile's) maximum feed.  strict : a gouge is an error, not a warning.
    """

    chord_error_mm: float | None = None
    tool_radius_mm: float = 0.0
    tool_side: ToolSide = "centre"
    max_accel_mm_s2: float | None = None
    max_feed_mm_min: float | None = None
    strict: bool = False


@dataclass(frozen=True)
class Output:
    """What the pipeline writes, as far as its numbers go.

    blocks : blocks for the controller's trajectory planner (G-code: as long as the band
        allows, or one per block period of a feed profile); False: one point per servo
        period (a servo table, or one G-code block per period).
    controller : the machine the output is for (its planner's block rules).
    decimals : digits after the point (None: automatic).  digits : what the output's syntax
        lets a number hold (:class:`Digits`).
    whole_motion : every motion of a program is streamed, in machine coordinates: the moves
        written back verbatim (rapids, moves left alone) and the dwells too (a servo table),
        from ``start_mm`` (x, y, z machine coordinates, mm), where the machine rests first.
    """

    blocks: bool = True
    controller: Controller = field(default_factory=Controller)
    decimals: int | None = None
    digits: Digits = ANY_DIGITS
    whole_motion: bool = False
    start_mm: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Simulation:
    """The simulated machine of the metrics (section 5): each target missed by up to
    ``bubble`` step lengths (None: a perfect machine); ``seed`` of the errors."""

    bubble: float | None = None
    seed: int = 0


@dataclass(frozen=True)
class Job:
    """Everything a conversion needs besides its input (see the module docstring).

    source : the kind of input.  period_s : servo period Ts.  feed_mm_min : overrides the
    programmed feed (None: programmed; point lists need it).  max_steps : the most servo
    periods an input's moves may take at their feed (refused before any work above it).
    """

    source: InputKind
    period_s: float
    curve: CurveOptions
    feed_mm_min: float | None = None
    feed: FeedLimit = field(default_factory=FeedLimit)
    output: Output = field(default_factory=Output)
    simulation: Simulation = field(default_factory=Simulation)
    max_steps: float = DEFAULT_MAX_STEPS

    def step_s(self, feed_mm_min: float) -> float:
        """How long one output step lasts: the servo period, or for blocks the controller's
        shortest block (blocks at one feed are as long as the band allows; a feed profile is
        written in blocks of this period)."""
        if not self.output.blocks:
            return self.period_s
        return self.output.controller.block_s(self.period_s, feed_mm_min)

    def chord_mm(self, feed_mm_min: float) -> float:
        """L = f * T for a feed in mm/min, T one output step (:meth:`step_s`)."""
        return feed_mm_min / 60.0 * self.step_s(feed_mm_min)

    def run_feed_mm_min(self, programmed_mm_min: float | None) -> float:
        """The feed a run is cut at: the override, else the programmed one, capped by the
        machine's maximum."""
        feed = self.feed_mm_min if self.feed_mm_min is not None else programmed_mm_min
        if feed is None:
            raise UsageError("the input has no feed: give one with --feed (e.g. --feed 600mm/min)")
        if not feed > 0:
            raise UsageError(f"a feed move needs a feed greater than zero, got F{feed:.6f}")
        cap = self.feed.max_feed_mm_min
        return feed if cap is None else min(feed, cap)

    def periods(self, programmed_mm_min: float | None, length_mm: float) -> float:
        """Servo periods that ``length_mm`` of moves take at the feed a run of programmed
        feed ``programmed_mm_min`` is cut at."""
        return length_mm / (self.run_feed_mm_min(programmed_mm_min) / 60.0 * self.period_s)

    def with_curve(self, **changes: object) -> Job:
        """A copy with some curve options changed (sweeps, the metrics' reference curves)."""
        return replace(self, curve=replace(self.curve, **changes))  # type: ignore[arg-type]


def _positive(value: float | None, what: str, unit: str) -> None:
    if value is not None and not (value > 0 and math.isfinite(value)):
        raise UsageError(f"{what} must be greater than zero and finite, got {value} {unit}")


def make_job(
    source: Source | InputKind,
    *,
    period_s: float | None = None,
    feed_mm_min: float | None = None,
    tolerance_mm: float | None = None,
    corner_angle_deg: float | None = None,
    scheme: Scheme = "nonuniform",
    adaptive: bool | None = None,
    level: int | None = None,
    interp: Literal["exact", "paper"] = "exact",
    method: Method = "subdivision",
    closed: bool | None = None,
    chord_error_mm: float | None = None,
    tool_radius_mm: float = 0.0,
    tool_side: ToolSide = "centre",
    max_accel_mm_s2: float | None = None,
    max_velocity_mm_s: float | None = None,
    max_feed_mm_min: float | None = None,
    strict: bool = False,
    blocks: bool = True,
    controller: Controller | None = None,
    decimals: int | None = None,
    digits: Digits = ANY_DIGITS,
    whole_motion: bool = False,
    start_mm: tuple[float, float, float] = (0.0, 0.0, 0.0),
    bubble: float | None = None,
    seed: int = 0,
    max_steps: float = DEFAULT_MAX_STEPS,
) -> Job:
    """The checking factory: fills in the defaults (and the controller's period, maximum feed
    and axis limits) and refuses values and combinations that cannot work, naming the rule
    they break.  ``source`` : 'gcode', 'points' or an :class:`InputKind`.
    max_accel_mm_s2, max_velocity_mm_s : every axis's limits, in place of the controller's;
    the acceleration also bounds a feed profile's changes (``--chord-error``).  ``blocks`` and
    the rest: see :class:`Output`."""
    kind = INPUT_KINDS.get(source) if isinstance(source, str) else source
    if kind is None:
        raise UsageError(f"the input kind must be one of {', '.join(INPUT_KINDS)}, got "
                         f"{source!r}")
    machine = controller if controller is not None else Controller()
    _positive(max_accel_mm_s2, "the acceleration", "mm/s^2")
    _positive(max_velocity_mm_s, "the maximum velocity", "mm/s")
    if max_accel_mm_s2 is not None:
        machine = replace(machine, axis_accel_mm_s2=(max_accel_mm_s2,) * 3)
    if max_velocity_mm_s is not None:
        machine = replace(machine, max_velocity_mm_s=(max_velocity_mm_s,) * 3)
    period = period_s if period_s is not None else machine.period_s or DEFAULT_PERIOD_S
    tolerance = tolerance_mm if tolerance_mm is not None else kind.tolerance_mm
    corner = corner_angle_deg if corner_angle_deg is not None else kind.corner_angle_deg
    _positive(period, "the period", "s")
    _positive(feed_mm_min, "the feed", "mm/min")
    _positive(tolerance, "the tolerance", "mm")
    _positive(chord_error_mm, "the chord error", "mm")
    if not 0.0 < corner <= 180.0:
        raise UsageError(f"the corner angle must be above 0 and at most 180 degrees, got {corner}")
    if level is not None and not 0 <= level <= MAX_LEVEL:
        raise UsageError(f"the level must be between 0 and {MAX_LEVEL}, got {level}")
    if decimals is not None and not 0 <= decimals <= MAX_DECIMALS:
        raise UsageError(f"--decimals must be between 0 and {MAX_DECIMALS}, got {decimals}")
    if scheme not in ("nonuniform", "uniform"):
        raise UsageError(f"the scheme must be 'nonuniform' or 'uniform', got {scheme!r}")
    if adaptive and scheme != "nonuniform":
        raise UsageError("adaptive levels need the non-uniform scheme (--scheme nonuniform)")
    if adaptive and level is not None:
        raise UsageError("--adaptive chooses a level per interval: it takes no --level")
    if method not in ("subdivision", "nurbs-newton", "nurbs-taylor1", "nurbs-taylor2"):
        raise UsageError(f"unknown curve {method!r}")
    if adaptive is None:  # the default: per interval wherever the scheme allows it
        adaptive = scheme == "nonuniform" and level is None and method == "subdivision"
    if method != "subdivision":
        if chord_error_mm is not None:
            raise UsageError("the NURBS baseline has no feed limit (--chord-error)")
        if interp != "exact" or level is not None or scheme != "nonuniform":
            raise UsageError("the NURBS baseline takes none of --interp, --scheme, "
                             "--adaptive, --level (they are the subdivision curve's)")
    if tool_radius_mm < 0 or not math.isfinite(tool_radius_mm):
        raise UsageError(f"the tool radius must be zero or more, got {tool_radius_mm} mm")
    if (tool_radius_mm > 0 or tool_side != "centre") and chord_error_mm is None:
        raise UsageError("--tool-radius and --tool-side act in the feed limit: give "
                         "--chord-error as well")
    if tool_side == "centre" and tool_radius_mm > 0:
        raise UsageError("--tool-radius needs --tool-side inside or outside (centre: the "
                         "points already are the tool-centre path)")
    if bubble is not None and not 0.0 <= bubble < 1.0:
        raise UsageError(
            f"the simulated error must be in [0, 100 %) of the step, got {bubble * 100:.3f} %"
        )
    if kind.programmed and closed is not None:
        raise UsageError("--closed/--open are for point lists (a G-code program says itself "
                         "where its moves go)")
    if not max_steps >= 1:
        raise UsageError(f"--max-steps must be at least 1, got {max_steps}")
    caps = [c for c in (max_feed_mm_min, machine.max_feed_mm_min) if c is not None]
    return Job(
        source=kind,
        period_s=period,
        feed_mm_min=feed_mm_min,
        curve=CurveOptions(
            tolerance_mm=tolerance, corner_angle_deg=corner, scheme=scheme, adaptive=adaptive,
            level=level, interp=interp, method=method, closed=closed,
        ),
        feed=FeedLimit(
            chord_error_mm=chord_error_mm, tool_radius_mm=tool_radius_mm, tool_side=tool_side,
            max_accel_mm_s2=machine.accel_mm_s2, max_feed_mm_min=min(caps) if caps else None,
            strict=strict,
        ),
        output=Output(blocks=blocks, controller=machine, decimals=decimals, digits=digits,
                      whole_motion=whole_motion and not blocks, start_mm=start_mm),
        simulation=Simulation(bubble=bubble, seed=seed),
        max_steps=max_steps,
    )
