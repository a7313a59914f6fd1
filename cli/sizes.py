"""What the summary says about the output's size, and the warning for a huge one.

:func:`size_note` is the summary's word on the output's size; :func:`size_warning` warns of
an output far bigger than its input (a servo table: a very big one), naming a cheaper way
(the format's, or for a feed profile a longer period).
"""

from __future__ import annotations

from subtraj.core.units import plain
from subtraj.gcode.settings import Settings
from subtraj.gcode.verdict import human_bytes

__all__ = ["size_note", "size_warning", "WARN_RATIO", "WARN_BYTES"]

#: An output this many times its input, or this big, is warned about.
WARN_RATIO = 50.0
WARN_BYTES = 100 * 1000 * 1000


def size_note(input_bytes: int, output_bytes: int) -> str:
    """'output 1.2 MB, 35x the input' ('' where nothing was written)."""
    if not output_bytes:
        return ""
    if not input_bytes:
        return f", output {human_bytes(output_bytes)}"
    return (f", output {human_bytes(output_bytes)} ({plain(output_bytes / input_bytes)}x the "
            "input)")


def size_warning(name: str, settings: Settings, input_bytes: int,
                 output_bytes: int, *, warn_bytes: int = WARN_BYTES) -> str | None:
    """A warning for an output over :data:`WARN_RATIO` times its input or over ``warn_bytes``,
    naming a cheaper way to the same path; None if it is not.  A servo table is as long as
    its motion lasts, whatever its input: it is warned about by its size alone."""
    ratio = output_bytes / input_bytes if input_bytes else 0.0
    fmt = settings.format
    if fmt.streams_motion:
        if output_bytes <= warn_bytes:
            return None
        return (f"{name}: warning: the output is {human_bytes(output_bytes)}, one row per "
                f"servo period: {fmt.cheaper}")
    if ratio <= WARN_RATIO and output_bytes <= warn_bytes:
        return None
    if fmt.blocks and settings.job.feed.chord_error_mm is not None:
        cheaper = ("without --chord-error the moves at one feed are written as blocks as long "
                   "as the band allows; or a longer --period")
    else:
        cheaper = fmt.cheaper
    return (f"{name}: warning: the output is {human_bytes(output_bytes)}, {plain(ratio)}x its "
            f"input: {cheaper}")
