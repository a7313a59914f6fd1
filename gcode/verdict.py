"""What reading an input decides before any curve is fitted.

:func:`verdict` judges a G-code program's scan (:func:`subtraj.gcode.scan.scan_gcode`): it
refuses a program with a refused line (the first, and how many more), or whose moves would
take more servo periods than the job's ``max_steps`` (a big table or that many servo points
to compute); it returns the warnings (no program end where the controller wants one).
:class:`StepBudget` applies the same limit to a point list as its parts are read.
"""

from __future__ import annotations

import math

from subtraj.core.errors import InputError, UsageError
from subtraj.core.prepare.arcs import run_length_mm
from subtraj.core.toolpath import Run
from subtraj.core.units import plain
from subtraj.gcode.scan import Scan
from subtraj.gcode.settings import Settings

__all__ = ["verdict", "StepBudget", "human_bytes"]


def verdict(scan: Scan, settings: Settings, name: str) -> tuple[str, ...]:
    """Raise the scan's first refusal (with the count of the others), or a UsageError if
    the moves take more than ``max_steps`` servo periods or a feed that the output cannot
    write; else the warnings."""
    first = scan.first
    if first is not None:
        raise InputError(first.message + _more(scan), file=first.file or name,
                         line=first.line, col=first.col)
    _within(scan.feed_periods, scan.feed_mm, settings, name)
    profile = settings.profile
    warnings = []
    if settings.format.uses_profile:
        for feed in sorted(scan.feeds):
            settings.format.check_feed(feed, settings)
        if profile.reading.program_end and not scan.ended:
            warnings.append(
                f"{name}:{scan.lines}: warning: the program has no end (M2, M30 or a closing "
                f"'%'); {profile.name} wants one (LinuxCNC: 'File ended with no percent sign "
                "or program end')")
    return tuple(warnings)


class StepBudget:
    """The job's ``max_steps`` applied to a point list as its runs are read: :meth:`take`
    refuses the run whose moves would bring the total past it, before it is converted."""

    def __init__(self, settings: Settings, name: str) -> None:
        self.settings = settings
        self.name = name
        self.periods = 0.0
        self.length_mm = 0.0

    def take(self, run: Run) -> Run:
        """``run``, counted; UsageError if the input's moves so far take too long."""
        length = run_length_mm(run.points_mm, run.arcs)
        if run.closed and len(run.points_mm) > 1 and not run.continues:
            length += float(((run.points_mm[-1] - run.points_mm[0]) ** 2).sum() ** 0.5)
        self.length_mm += length
        self.periods += self.settings.job.periods(run.feed_mm_min, length)
        _within(self.periods, self.length_mm, self.settings, self.name)
        return run


def _within(periods: float, length_mm: float, settings: Settings, name: str) -> None:
    if not math.isfinite(periods):
        raise UsageError("its feed moves are too long to measure in float64 (a coordinate of "
                         "1e150 mm or more?)", file=name)
    if periods > settings.job.max_steps:
        raise UsageError(_too_long(periods, length_mm, settings), file=name)


def _more(scan: Scan) -> str:
    """' (and N more refused lines ...)' for the message of the first refusal."""
    more = scan.refusals - 1
    first = scan.first
    assert first is not None
    if scan.complete:
        if more == 0:
            return ""
        return f" (and {more} more refused line{'s' * (more != 1)})"
    upto = f"up to line {scan.scanned_to}, where the scan stopped"
    if more == 0:
        return f" (no more refused lines {upto})"
    return f" (and {more} more refused line{'s' * (more != 1)} {upto})"


def _too_long(periods: float, length_mm: float, settings: Settings) -> str:
    job = settings.job
    period_ms = job.period_s * 1000.0
    what = ("that many servo points to compute" if settings.format.blocks
            else f"a {human_bytes(periods * settings.format.step_chars)} table")
    took = _duration(periods * job.period_s)
    return (f"its feed moves ({plain(length_mm, 6)} mm) take {periods:,.0f} servo periods of "
            f"{plain(period_ms, 6)} ms at their feed ({took}): {what}; the limit is "
            f"{job.max_steps:,.0f} (--max-steps N raises it)")


def _duration(seconds: float) -> str:
    for unit, size in (("days", 86400.0), ("hours", 3600.0), ("min", 60.0)):
        if seconds >= size:
            return f"{seconds / size:.1f} {unit}"
    return f"{seconds:.1f} s"


def human_bytes(count: float) -> str:
    """'1.2 MB', '35.0 kB', '812 bytes'."""
    for unit, size in (("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if count >= size:
            return f"{count / size:.1f} {unit}"
    return f"{count:.0f} bytes"
