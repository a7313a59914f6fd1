"""The options of ``convert`` and ``metrics``, declared once, and the one place they become
:class:`~subtraj.gcode.settings.Settings`.

:func:`job_options` adds the options that describe a conversion to a click command;
:meth:`CommandLine.settings` checks that every option the user gave applies to the input and
the output at hand (refusing the ones that do not) and builds the settings with
:func:`~subtraj.gcode.settings.make_settings`, which fills in the defaults.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import click

from subtraj.cli.params import ACCEL, DURATION, FRACTION, LENGTH, LENGTH_OR_ZERO, SPEED
from subtraj.core.errors import UsageError
from subtraj.core.job import DEFAULT_MAX_STEPS, MAX_LEVEL
from subtraj.core.units import parse_length_mm
from subtraj.gcode.output_format import Format
from subtraj.gcode.profiles import DEFAULT_PROFILE
from subtraj.gcode.settings import Settings, make_settings
from subtraj.gcode.tool_table import MAX_TOOL_TABLE_BYTES, read_tool_table

__all__ = ["job_options", "CommandLine", "CORE_OPTIONS", "FEED_OPTIONS"]

#: The options of the conversion itself (help lists them first).
CORE_OPTIONS: list[Callable[[Callable[..., Any]], Callable[..., Any]]] = [
    click.option("--period", type=DURATION, show_default="1ms, or the profile's",
                 help="Servo sampling period Ts: 1ms, 250us, 0.001s."),
    click.option("--feed", type=SPEED,
                 help="Feed, overriding the programmed one: 600mm/min, 10mm/s."),
    click.option("--tolerance", type=LENGTH, show_default="5um G-code, 0.25um point lists",
                 help="G-code: the band around the programmed path the output stays in; "
                      "point lists: the walked polyline's distance from the curve."),
    click.option("--from", "from_", type=click.Choice(["points", "gcode"]),
                 help="Input kind (default: from the suffix, else from the content)."),
    click.option("--interp", type=click.Choice(["exact", "paper"]), default="exact",
                 show_default=True,
                 help="exact: circle-segment intersection; paper: Eq. (5)-(6) as printed."),
    click.option("--closed/--open", "closed", default=None,
                 help="Point lists: force the topology."),
    click.option("--level", type=click.IntRange(0, MAX_LEVEL),
                 help="Force the subdivision level."),
    click.option("--scheme", type=click.Choice(["nonuniform", "uniform"]), default="nonuniform",
                 show_default=True,
                 help="nonuniform: chord-length knots (follows uneven spacing); "
                      "uniform: the paper's curve."),
    click.option("--adaptive/--no-adaptive", "adaptive", default=None,
                 show_default="adaptive for the non-uniform scheme",
                 help="Per-interval subdivision levels (flat spans stay coarse), or one level "
                      "for the whole curve."),
    click.option("--curve", "curve_kind",
                 type=click.Choice(["subdivision", "nurbs", "nurbs-taylor1", "nurbs-taylor2"]),
                 default="subdivision", show_default=True,
                 help="The baseline instead: NURBS (A9.1) walked by Newton (exact chord) or a "
                      "Taylor step."),
    click.option("--corner-angle", type=click.FloatRange(0, 180, min_open=True),
                 show_default="30 G-code, 180 (none) point lists",
                 help="Turns sharper than this (degrees) are corners: reached exactly by "
                      "blocks, rounded inside the band by a servo table."),
    click.option("--profile", default=DEFAULT_PROFILE, show_default=True, metavar="NAME|FILE.yaml",
                 help="The machine: its controller's period, axis limits and G-code rules "
                      "(linuxcnc, grbl, generic or a YAML file)."),
    click.option("--start", "start", metavar="X,Y,Z",
                 help="A table of a program: where the machine starts (machine coordinates, "
                      "mm; default 0,0,0, a homed machine)."),
    click.option("--tool-table", "tool_table", metavar="FILE",
                 help="A table of a program: LinuxCNC's tool table, for G43's tool length "
                      "offsets (default: every tool's is 0)."),
    click.option("--max-steps", type=click.FloatRange(min=1), default=DEFAULT_MAX_STEPS,
                 show_default="100,000,000", metavar="N",
                 help="Refuse (before any work) an input whose moves take more servo periods "
                      "than this at their feed."),
]
#: The feed limit and the simulated machine (help lists them after the core options).
FEED_OPTIONS: list[Callable[[Callable[..., Any]], Callable[..., Any]]] = [
    click.option("--chord-error", type=LENGTH,
                 help="Feed limit of Eq. (1): no chord strays more than this from the curve."),
    click.option("--tool-radius", type=LENGTH_OR_ZERO, default=0.0,
                 help="Tool radius r of Eq. (1) (with --tool-side inside|outside)."),
    click.option("--tool-side", type=click.Choice(["centre", "inside", "outside"]),
                 default="centre", show_default=True,
                 help="centre: the points are the tool-centre path; inside/outside: the points "
                      "are the contour and the tool is on that side."),
    click.option("--max-accel", type=ACCEL,
                 help="The machine's axis acceleration, in place of the profile's: a servo "
                      "table keeps every axis within it, a feed profile its changes and turns "
                      "(500mm/s^2, 2m/s^2; plain: mm/s^2)."),
    click.option("--max-velocity", type=SPEED,
                 help="The machine's axis velocity, in place of the profile's: a servo table "
                      "keeps every axis within it (100mm/s)."),
    click.option("--strict", is_flag=True,
                 help="Refuse (exit 2) where the tool radius would gouge, instead of warning."),
    click.option("--simulate-error", type=FRACTION,
                 help="Simulated machine: miss each target by up to this share of the step "
                      "(10%); only the metrics see it, the program is unchanged."),
    click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True,
                 help="Seed of the simulated machine's errors."),
]
_NAMES = ("period", "feed", "tolerance", "from_", "interp", "closed", "level", "scheme",
          "adaptive", "curve_kind", "corner_angle", "profile", "chord_error", "tool_radius",
          "tool_side", "max_accel", "max_velocity", "strict", "simulate_error", "seed",
          "decimals", "max_steps", "blocks", "start", "tool_table")


def job_options(func: Callable[..., Any]) -> Callable[..., Any]:
    """Add :data:`CORE_OPTIONS` and :data:`FEED_OPTIONS` to a click command callback."""
    for option in reversed([*CORE_OPTIONS, *FEED_OPTIONS]):
        func = option(func)
    return func


@dataclass(frozen=True)
class CommandLine:
    """The values of the job options, and which of them the user gave."""

    values: dict[str, Any]
    given: frozenset[str]

    @staticmethod
    def take(values: dict[str, Any]) -> CommandLine:
        """Take the job options out of a command's keyword arguments (in place)."""
        ctx = click.get_current_context()
        taken = {name: values.pop(name) for name in _NAMES if name in values}
        given = frozenset(
            name for name in taken
            if ctx.get_parameter_source(name) not in (None, click.core.ParameterSource.DEFAULT)
        )
        return CommandLine(taken, given)

    @property
    def input_kind(self) -> str | None:
        """``--from``, if given."""
        kind: str | None = self.values.get("from_")
        return kind

    def _refuse(self, name: str, why: str) -> None:
        if name in self.given:
            flag = "--" + name.rstrip("_").replace("_", "-")
            if name == "closed":
                flag = "--closed/--open"
            if name == "curve_kind":
                flag = "--curve"
            raise UsageError(f"{flag} {why}")

    def settings(self, source: str, fmt: Format | None, *, version: str,
                 metrics: bool) -> Settings:
        """The settings for one input of kind ``source`` written as ``fmt`` (None: the
        metrics alone, nothing written, which run the default format's numbers);
        ``metrics``: a report is made."""
        v = self.values
        if fmt is not None and not fmt.uses_profile:
            self._refuse("blocks", "chooses G-code blocks: it is for G-code output")
        if not metrics:
            self._refuse("simulate_error", "only changes the metrics: give --metrics FILE.json "
                                           "(or use subtraj metrics)")
        if v.get("simulate_error") is None:
            self._refuse("seed", "seeds the simulated machine: give --simulate-error as well")
        if not v.get("tool_radius"):
            self._refuse("strict", "refuses gouges of the tool: give --tool-radius and "
                                   "--tool-side as well")
        if fmt is not None and not fmt.streams_motion:
            self._refuse("start", "places a table of a program: it is for --to csv or hal")
            self._refuse("tool_table", "gives a table of a program its tool lengths: it is "
                                       "for --to csv or hal")
        curve = str(v.get("curve_kind") or "subdivision")
        method = curve if curve == "subdivision" or curve.startswith("nurbs-") else "nurbs-newton"
        return make_settings(
            source,
            to=fmt if fmt is not None else "gcode",
            profile=str(v.get("profile") or DEFAULT_PROFILE),
            version=version,
            decimals=v.get("decimals"),
            period_s=v.get("period"),
            feed_mm_min=v.get("feed"),
            tolerance_mm=v.get("tolerance"),
            corner_angle_deg=v.get("corner_angle"),
            scheme=v.get("scheme") or "nonuniform",
            adaptive=v.get("adaptive"),
            level=v.get("level"),
            interp=v.get("interp") or "exact",
            method=method,
            closed=v.get("closed"),
            chord_error_mm=v.get("chord_error"),
            tool_radius_mm=float(v.get("tool_radius") or 0.0),
            tool_side=v.get("tool_side") or "centre",
            max_accel_mm_s2=v.get("max_accel"),
            max_velocity_mm_s=None if v.get("max_velocity") is None
            else float(v["max_velocity"]) / 60.0,
            blocks=str(v.get("blocks") or "band"),
            start_mm=_start(v.get("start")),
            tool_lengths=_tool_lengths(v.get("tool_table")),
            strict=bool(v.get("strict")),
            bubble=v.get("simulate_error"),
            seed=int(v.get("seed") or 0),
            max_steps=float(v.get("max_steps") or DEFAULT_MAX_STEPS),
        )


def _start(text: str | None) -> tuple[float, float, float]:
    """``--start X,Y,Z`` (mm; units allowed: 1in,0,-5mm) as a point."""
    if text is None:
        return (0.0, 0.0, 0.0)
    parts = text.split(",")
    if len(parts) != 3:
        raise UsageError(f"--start {text!r}: give three coordinates X,Y,Z (e.g. 0,0,50)")
    x, y, z = (parse_length_mm(part, allow_zero=True) if not part.strip().startswith("-")
               else -parse_length_mm(part.strip()[1:], allow_zero=True) for part in parts)
    return (x, y, z)


def _tool_lengths(path: str | None) -> dict[int, float] | None:
    """The tool lengths of ``--tool-table FILE``."""
    if path is None:
        return None
    try:
        with open(path, "rb") as handle:
            data = handle.read(MAX_TOOL_TABLE_BYTES + 1)
    except OSError as err:
        raise UsageError(f"cannot read the tool table {path}: "
                         f"{(err.strerror or str(err)).lower()}") from None
    if len(data) > MAX_TOOL_TABLE_BYTES:
        raise UsageError("the tool table is larger than 1 MiB: not a tool table", file=path)
    return read_tool_table(data.decode("latin-1"), source=path)

