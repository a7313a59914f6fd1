"""The settings of one conversion, made once: :class:`Settings` and :func:`make_settings`.

The numerics are core's :class:`~subtraj.core.job.Job`; the settings add what is written
(the :class:`~subtraj.gcode.output_format.Format`), for which controller (the
:class:`~subtraj.gcode.profiles.Profile`) and the version named in the output's header.
:func:`make_settings` is the checking factory: it loads the profile (``linuxcnc`` where
none is named), takes its period, maximum feed, decimals and planner model into the job,
and refuses what the format cannot write.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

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
    subtraj version named in the output's header.
    """

    job: Job
    format: Format
    profile: Profile
    version: str = ""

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
    **options: Any,
) -> Settings:
    """The settings for an input of kind ``source`` ('gcode' or 'points') written in format
    ``to``, for ``profile`` (a name, a FILE.yaml, a :class:`Profile`; None: ``linuxcnc``).

    decimals : digits after the point (None: the profile's, where its writing rules apply,
    else automatic).  options : the job's (:func:`~subtraj.core.job.make_job`: period_s,
    feed_mm_min, tolerance_mm, ...)."""
    fmt = format_named(to) if isinstance(to, str) else to
    machine = profile if isinstance(profile, Profile) else load_profile(profile)
    if source not in fmt.takes:
        raise fmt.refuse_input(source)
    if decimals is None and fmt.uses_profile:
        decimals = machine.writing.decimals
    job = make_job(source, blocks=fmt.blocks, controller=machine.controller,  # type: ignore[arg-type]
                   decimals=decimals, digits=fmt.digits(machine), **options)
    settings = Settings(job=job, format=fmt, profile=machine, version=version)
    fmt.check(settings)
    return settings
