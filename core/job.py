"""The job: one validated, frozen description of a conversion (in the spirit of black's Mode).

A :class:`Job` is built once, by :func:`make_job` (the checking factory), from the command
line's options, the machine profile and the defaults below; every stage of the pipeline reads
it and nothing changes it.  Every default of a conversion lives in this module.  Lengths are
mm, times s, feeds mm/min, accelerations mm/s^2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Literal

from subtraj.core.errors import UsageError

__all__ = [
    "Source",
    "Scheme",
    "Method",
    "ToolSide",
    "Profile",
    "code_name",
    "normal_code",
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
]

Source = Literal["points", "gcode"]
Scheme = Literal["nonuniform", "uniform"]
Method = Literal["subdivision", "nurbs-newton", "nurbs-taylor1", "nurbs-taylor2"]
ToolSide = Literal["centre", "inside", "outside"]
OutputKind = Literal["gcode", "csv"]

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


def code_name(letter: str, tenths: int) -> str:
    """('G', 901) -> 'G90.1'; ('M', 30) -> 'M3'."""
    whole, tenth = divmod(tenths, 10)
    return f"{letter}{whole}.{tenth}" if tenth else f"{letter}{whole}"



def normal_code(text: str) -> str | None:
    """'g01' -> 'G1', 'G90.10' -> 'G90.1'; None if not a G or M code."""
    text = str(text).strip().upper()
    if len(text) < 2 or text[0] not in "GM":
        return None
    try:
        value = float(text[1:])
    except ValueError:
        return None
    tenths = round(value * 10)
    if not math.isfinite(value) or value < 0 or abs(value * 10 - tenths) > 1e-6:
        return None
    return code_name(text[0], tenths)



@dataclass(frozen=True)
class Profile:
    """What the target controller needs.  None means 'no limit' (or 'choose', for decimals).

    period_s : the servo (or block) period used unless ``--period`` is given.
    max_feed_mm_min : feed cap.  decimals : digits after the point of generated coordinates
    (None: enough for the chord and the band).  max_line_length : characters per line after
    stripping.  max_digits : digits per number.  codes : accepted G/M codes ('G64', 'M3';
    None = all); refuse : codes refused anyway.  source : where it came from (file name).

    How the controller's trajectory planner wants its blocks (see :meth:`block_s`):
    block_periods : the fewest servo periods a block may last; block_rate : the most blocks
    per second the controller hands its planner (None: no limit); lookahead : blocks its
    planner looks ahead; accel_mm_s2 : the axis acceleration to plan for;
    junction_deviation_mm : Grbl's $11 (None: the planner has none); baud : the serial line
    that brings the blocks (None: none); steps_per_mm : the axes' resolution ($100...), to
    which the planner rounds the block ends.  path_mode : the
    line each run needs (``{band}`` stands for its share of the band, in program units), and
    path_share that share; default_mode : the path mode where a program sets none (restored
    after each run).

    What it reads of a program: checksums : ``*NN`` line checksums are allowed;
    program_end : a program without M2, M30 or a closing '%' is warned about.
    """

    name: str = "linuxcnc"
    period_s: float | None = None
    max_feed_mm_min: float | None = None
    decimals: int | None = None
    max_line_length: int | None = None
    max_digits: int | None = None
    codes: frozenset[str] | None = None
    refuse: frozenset[str] = frozenset()
    block_periods: int = 1
    block_rate: int | None = None
    lookahead: int | None = None
    accel_mm_s2: float | None = None
    junction_deviation_mm: float | None = None
    baud: float | None = None
    steps_per_mm: float | None = None
    path_mode: str | None = None
    path_share: float = 0.0
    default_mode: str | None = None
    checksums: bool = True
    program_end: bool = False
    source: str = ""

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
    def accepts(self, code: str) -> bool:
        """Whether the controller takes ``code`` ('G64', 'g01', 'M3')."""
        name = normal_code(code) or code
        if name in self.refuse:
            return False
        return self.codes is None or name in self.codes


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
    adaptive: bool = False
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
    """What is written: kind ('gcode' blocks or a 'csv' servo table), decimals (None:
    automatic), the controller's profile and the version named in the header."""

    kind: OutputKind = "gcode"
    decimals: int | None = None
    profile: Profile = field(default_factory=Profile)
    version: str = ""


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
    programmed feed (None: programmed; point lists need it).
    """

    source: Source
    period_s: float
    curve: CurveOptions
    feed_mm_min: float | None = None
    feed: FeedLimit = field(default_factory=FeedLimit)
    output: Output = field(default_factory=Output)
    simulation: Simulation = field(default_factory=Simulation)

    def step_s(self, feed_mm_min: float) -> float:
        """How long one output step lasts: the servo period for a CSV servo table; for
        G-code the profile's shortest block (blocks at one feed are as long as the band
        allows; a feed profile is written in blocks of this period)."""
        if self.output.kind == "csv":
            return self.period_s
        return self.output.profile.block_s(self.period_s, feed_mm_min)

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
            raise UsageError(f"a feed move needs a feed greater than zero, got F{feed:g}")
        cap = self.feed.max_feed_mm_min
        return feed if cap is None else min(feed, cap)

    def with_curve(self, **changes: object) -> Job:
        """A copy with some curve options changed (sweeps, the metrics' reference curves)."""
        return replace(self, curve=replace(self.curve, **changes))  # type: ignore[arg-type]


def _positive(value: float | None, what: str, unit: str) -> None:
    if value is not None and not (value > 0 and math.isfinite(value)):
        raise UsageError(f"{what} must be greater than zero and finite, got {value} {unit}")


def make_job(
    source: Source,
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
    max_feed_mm_min: float | None = None,
    strict: bool = False,
    kind: OutputKind = "gcode",
    decimals: int | None = None,
    profile: Profile | None = None,
    version: str = "",
    bubble: float | None = None,
    seed: int = 0,
) -> Job:
    """The checking factory: fills in the defaults (and the profile's period and maximum feed)
    and refuses values and combinations that cannot work, naming the rule they break."""
    if source not in ("points", "gcode"):
        raise UsageError(f"the input kind must be 'points' or 'gcode', got {source!r}")
    machine = profile if profile is not None else Profile()
    period = period_s if period_s is not None else machine.period_s or DEFAULT_PERIOD_S
    tolerance = tolerance_mm if tolerance_mm is not None else DEFAULT_TOLERANCE_MM[source]
    corner = corner_angle_deg if corner_angle_deg is not None else DEFAULT_CORNER_ANGLE_DEG[source]
    _positive(period, "the period", "s")
    _positive(feed_mm_min, "the feed", "mm/min")
    _positive(tolerance, "the tolerance", "mm")
    _positive(chord_error_mm, "the chord error", "mm")
    _positive(max_accel_mm_s2, "the acceleration", "mm/s^2")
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
    if adaptive is None:  # the default: per interval wherever the scheme allows it
        adaptive = scheme == "nonuniform" and level is None and method == "subdivision"
    if method not in ("subdivision", "nurbs-newton", "nurbs-taylor1", "nurbs-taylor2"):
        raise UsageError(f"unknown curve {method!r}")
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
    if source == "gcode" and closed is not None:
        raise UsageError("--closed/--open are for point lists (a G-code program says itself "
                         "where its moves go)")
    caps = [c for c in (max_feed_mm_min, machine.max_feed_mm_min) if c is not None]
    return Job(
        source=source,
        period_s=period,
        feed_mm_min=feed_mm_min,
        curve=CurveOptions(
            tolerance_mm=tolerance, corner_angle_deg=corner, scheme=scheme, adaptive=adaptive,
            level=level, interp=interp, method=method, closed=closed,
        ),
        feed=FeedLimit(
            chord_error_mm=chord_error_mm, tool_radius_mm=tool_radius_mm, tool_side=tool_side,
            max_accel_mm_s2=max_accel_mm_s2, max_feed_mm_min=min(caps) if caps else None,
            strict=strict,
        ),
        output=Output(kind=kind, decimals=decimals, profile=machine, version=version),
        simulation=Simulation(bubble=bubble, seed=seed),
    )
