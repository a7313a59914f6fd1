"""Why a line that moves the tool is written back verbatim rather than smoothed.

A feed move joins a run only when its line does nothing else and starts where the tool is
known to be (:func:`left_alone` returns None); otherwise it names the reason, which the
conversion counts and reports (stderr, the metrics report).
"""

from __future__ import annotations

from subtraj.gcode.codes import AXES, FEED_ARC_WORDS, FEED_LINE_WORDS, PLANE_AXES
from subtraj.gcode.events import UNKNOWN_START, Plane
from subtraj.gcode.extra_axes import EXTRA_AXES
from subtraj.gcode.lexer import Block

__all__ = ["left_alone"]

_PROBES = (382, 383, 384, 385)


def left_alone(block: Block, groups: dict[int, int], motion: int | None,
               start: tuple[float, ...], *, plane: Plane, extra_moved: bool) -> str | None:
    """The reason a moving line is written back verbatim ('' for a rapid, never smoothed),
    or None for a feed move of a run.

    groups : the line's G codes by modal group (tenths); motion : the motion mode it ran in;
    start : (3,) where it started, mm (NaN unknown); plane : the plane after the line;
    extra_moved : it moved an axis beyond X Y Z (or named one not known)."""
    if motion == 0:
        return ""
    if motion not in (10, 20, 30):
        return "a probe move" if motion in _PROBES else "a canned cycle"
    if groups.get(0) == 530:
        return "a move in machine coordinates (G53)"
    if block.block_delete:
        return "a '/' block-delete line"
    if block.m or block.active:
        return "M codes or an active comment on the line"
    if len(block.g) > (1 if 1 in groups else 0):
        return "other G codes on the line"
    if extra_moved:
        return "it moves an axis beyond X Y Z (A B C U V W)"
    words = block.words
    allowed = FEED_ARC_WORDS if motion in (20, 30) else FEED_LINE_WORDS
    other = sorted(words.keys() - allowed - set(EXTRA_AXES))
    if other:
        return f"other words on the line ({' '.join(other)})"
    # unknown axes must not be named (they stay unknown, untouched); an arc needs its
    # plane's two axes known
    in_plane = PLANE_AXES[plane][:2] if motion in (20, 30) else ()
    named_known = all(value - value == 0.0 or (letter not in words and axis not in in_plane)
                      for axis, (letter, value) in enumerate(zip(AXES, start, strict=True)))
    if not (named_known and any(value - value == 0.0 for value in start)):
        return UNKNOWN_START
    return None
