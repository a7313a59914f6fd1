"""What the scan of a whole program decides before any curve is fitted, and what the
summary says about the output's size.

:func:`verdict` refuses a program with a refused line (the first, and how many more), or
whose moves would take more servo periods than ``--max-steps``; it returns the warnings
(no program end where the controller wants one).  :func:`size_note` is the summary's word
on the output's size, and :func:`size_warning` the warning for an output far bigger than
its input, naming a cheaper way.
"""

from __future__ import annotations

import math

from subtraj.core.errors import InputError, UsageError
from subtraj.core.job import Job
from subtraj.gcode.scan import Scan

__all__ = ["verdict", "size_note", "size_warning", "WARN_RATIO", "WARN_BYTES"]

#: An output this many times its input, or this big, is warned about.
WARN_RATIO = 50.0
WARN_BYTES = 100 * 1000 * 1000
#: Characters of one CSV servo row, for the up-front estimate.
_CSV_ROW_CHARS = 40


def verdict(scan: Scan, job: Job, name: str, *, max_steps: float) -> tuple[str, ...]:
    """Raise the scan's first refusal (with the count of the others), or a UsageError if
    the moves take more than ``max_steps`` servo periods; else the warnings."""
    first = scan.first
    if first is not None:
        raise InputError(first.message + _more(scan), file=first.file or name,
                         line=first.line, col=first.col)
    if not math.isfinite(scan.feed_periods):
        raise UsageError("its feed moves are too long to measure in float64 (a coordinate of "
                         "1e150 mm or more?)", file=name)
    if scan.feed_periods > max_steps:
        raise UsageError(_too_long(scan, job, max_steps), file=name)
    warnings = []
    profile = job.output.profile
    if job.output.kind == "gcode" and profile.program_end and not scan.ended:
        warnings.append(
            f"{name}:{scan.lines}: warning: the program has no end (M2, M30 or a closing '%'); "
            f"{profile.name} wants one (LinuxCNC: 'File ended with no percent sign or program "
            f"end')")
    return tuple(warnings)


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


def _too_long(scan: Scan, job: Job, max_steps: float) -> str:
    period_ms = job.period_s * 1000.0
    what = (f"a {_bytes(scan.feed_periods * _CSV_ROW_CHARS)} table" if job.output.kind == "csv"
            else "that many servo points to compute")
    took = _duration(scan.feed_periods * job.period_s)
    return (f"its feed moves ({scan.feed_mm:.6g} mm) take {scan.feed_periods:.3g} servo "
            f"periods of {period_ms:g} ms at their feed ({took}): {what}; the limit is "
            f"{max_steps:.3g} (--max-steps N raises it)")


def _duration(seconds: float) -> str:
    for unit, size in (("days", 86400.0), ("hours", 3600.0), ("min", 60.0)):
        if seconds >= size:
            return f"{seconds / size:.1f} {unit}"
    return f"{seconds:.1f} s"


def _bytes(count: float) -> str:
    for unit, size in (("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if count >= size:
            return f"{count / size:.1f} {unit}"
    return f"{count:.0f} bytes"


def size_note(input_bytes: int, output_bytes: int) -> str:
    """'output 1.2 MB, 35x the input' ('' where nothing was written)."""
    if not output_bytes:
        return ""
    if not input_bytes:
        return f", output {_bytes(output_bytes)}"
    return f", output {_bytes(output_bytes)} ({output_bytes / input_bytes:.3g}x the input)"


def size_warning(name: str, job: Job, input_bytes: int, output_bytes: int) -> str | None:
    """A warning for an output over :data:`WARN_RATIO` times its input or over
    :data:`WARN_BYTES`, naming a cheaper way to the same path; None if it is not."""
    ratio = output_bytes / input_bytes if input_bytes else 0.0
    if ratio <= WARN_RATIO and output_bytes <= WARN_BYTES:
        return None
    if job.output.kind == "csv":
        cheaper = ("G-code output (-o FILE.ngc) writes blocks as long as the band allows, "
                   "which the controller's planner samples itself")
    elif job.feed.chord_error_mm is not None:
        cheaper = ("without --chord-error the moves at one feed are written as blocks as long "
                   "as the band allows; or a longer --period")
    else:
        cheaper = "a wider --tolerance makes longer blocks"
    return (f"{name}: warning: the output is {_bytes(output_bytes)}, {ratio:.3g}x its input: "
            f"{cheaper}")
