"""The settings of one conversion, made once: :class:`Settings` and :func:`make_settings`.

The numerics are core's :class:`~subtraj.core.job.Job`; the settings add what is written
(the :class:`~subtraj.gcode.output_format.Format`), for which controller (the
:class:`~subtraj.gcode.profiles.Profile`) and the version named in the output's header.
:func:`make_settings` is the checking factory: it loads the profile (``linuxcnc`` where
none is named), takes its period, maximum feed, decimals and planner model into the job,
and refuses what the format cannot write.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from subtraj.core.errors import UsageError
from subtraj.core.job import Job, make_job
from subtraj.gcode.formats import format_named
from subtraj.gcode.output_format import Format
from subtraj.gcode.profiles import Profile, load_profile
from subtraj.gcode.scan import LineRules

__all__ = ["Settings", "make_settings"]


@dataclass(frozen=True)
class Settings:
    """Everything a conversion needs besides its input (see the module docstring).

    job : the numerics.  format : what is written.  profile : the controller.  version : the
    subtraj version named in the output's header.  start_mm : where the tool starts, machine
    coordinates (mm), for an output that streams every motion (a homed machine: 0, 0, 0);
    tool_lengths : (tool, length offset mm) of a tool table, for it (others: 0).
    """

    job: Job
    format: Format
    profile: Profile
    version: str = ""
    start_mm: tuple[float, float, float] = (0.0, 0.0, 0.0)
    tool_lengths: tuple[tuple[int, float], ...] = ()

    @property
    def line_rules(self) -> LineRules:
        """How the input is read for this output: the controller's longest line (where the
        format writes lines the controller reads back, the verbatim ones among them) and
        whether it takes ``*NN`` checksums."""
        writing, reading = self.profile.writing, self.profile.reading
        return LineRules(max_line=writing.max_line_length if self.format.uses_profile else None,
                         checksums=reading.checksums)


def make_settings(
    source: str,
    *,
    to: str | Format = "gcode",
    profile: str | Profile | None = None,
    version: str = "",
    decimals: int | None = None,
    blocks: str = "band",
    start_mm: tuple[float, float, float] = (0.0, 0.0, 0.0),
    tool_lengths: Mapping[int, float] | None = None,
    **options: Any,
) -> Settings:
    """The settings for an input of kind ``source`` ('gcode' or 'points') written in format
    ``to``, for ``profile`` (a name, a FILE.yaml, a :class:`Profile`; None: ``linuxcnc``).

    decimals : digits after the point (None: the profile's, where its writing rules apply,
    else automatic).  blocks : 'band', the format's own steps (G-code: blocks as long as
    the band allows, for the controller's planner), or 'chord', one step per servo period
    (G-code: one block a period).  start_mm : where a stream of every motion starts (a table
    from a program: machine coordinates, mm); tool_lengths : tool -> length offset (mm), a
    tool table's (:mod:`subtraj.gcode.tool_table`).  options : the job's
    (:func:`~subtraj.core.job.make_job`: period_s, feed_mm_min, tolerance_mm, ...)."""
    fmt = format_named(to) if isinstance(to, str) else to
    machine = profile if isinstance(profile, Profile) else load_profile(profile)
    if source not in fmt.takes:
        raise fmt.refuse_input(source)
    if blocks not in ("band", "chord"):
        raise UsageError(f"--blocks must be band or chord, got {blocks!r}")
    if decimals is None and fmt.uses_profile:
        decimals = machine.writing.decimals
    if len(start_mm) != 3 or not all(math.isfinite(v) for v in start_mm):
        raise UsageError(f"the start must be three finite coordinates X,Y,Z, got {start_mm}")
    start = (float(start_mm[0]), float(start_mm[1]), float(start_mm[2]))
    job = make_job(source, blocks=fmt.blocks and blocks == "band",  # type: ignore[arg-type]
                   controller=machine.controller, decimals=decimals,
                   digits=fmt.digits(machine), whole_motion=fmt.streams_motion,
                   start_mm=start, **options)
    if not job.output.blocks and not job.output.controller.has_limits:
        raise UsageError(f"one point per servo period goes straight to the drives: it keeps "
                         f"each axis within the machine's limits, and profile "
                         f"{machine.name!r} gives none: give --max-velocity and --max-accel "
                         f"(your machine's)")
    settings = Settings(job=job, format=fmt, profile=machine, version=version,
                        start_mm=start,
                        tool_lengths=tuple(sorted((tool_lengths or {}).items())))
    fmt.check(settings)
    return settings
