"""Why a line that moves the tool is written back verbatim rather than smoothed.

A feed move joins a run only when its line does nothing else and starts where the tool is
known to be (:func:`left_alone` returns None); otherwise it names the reason, which the
conversion counts and reports (stderr, the metrics report).
"""

from __future__ import annotations

from subtraj.gcode.codes import (
    AXES,
    FEED_ARC_WORDS,
    FEED_LINE_WORDS,
    G_GROUP,
    PLANE_AXES,
    code_name,
)
from subtraj.gcode.events import UNKNOWN_START, Plane
from subtraj.gcode.extra_axes import EXTRA_AXES
from subtraj.gcode.lexer import Block
from subtraj.gcode.nurbs import NURBS, NURBS_END

__all__ = ["left_alone", "mode_words", "MODE_GROUPS"]

_PROBES = (382, 383, 384, 385)
#: Modal groups whose codes may stand on a smoothed move's line: plane (G17-G19), distance
#: (G90/G91) and units (G20/G21).  They set the state the move runs in; the reader writes
#: them back on a line of their own (:func:`mode_words`).
MODE_GROUPS = frozenset({2, 3, 6})
MODE_CODES = frozenset(code for code, group in G_GROUP.items() if group in MODE_GROUPS)


def mode_words(block: Block) -> tuple[str, ...]:
    """The plane, distance and units codes of a line ('G18', 'G91'), in line order."""
    g = block.g
    if not g or (len(g) == 1 and g[0] not in MODE_CODES):  # the common line: a motion code
        return ()
    return tuple(code_name("G", code) for code in g if code in MODE_CODES)


def left_alone(block: Block, groups: dict[int, int], motion: int | None,
               start: tuple[float, ...], *, plane: Plane, extra_moved: bool) -> str | None:
    """The reason a moving line is written back verbatim ('' for a rapid, never smoothed),
    or None for a feed move of a run.

    groups : the line's G codes by modal group (tenths); motion : the motion mode it ran in;
    start : (3,) where it started, mm (NaN unknown); plane : the plane after the line;
    extra_moved : it moved an axis beyond X Y Z (or named one not known)."""
    if motion == 0 or motion == NURBS:  # never smoothed (G5.2: the tool goes at G5.3)
        return ""
    if motion == NURBS_END:
        return "a NURBS block (G5.2 ... G5.3): LinuxCNC makes its curve"
    if motion not in (10, 20, 30):
        return "a probe move" if motion in _PROBES else "a canned cycle"
    if groups.get(0) == 530:
        return "a move in machine coordinates (G53)"
    if block.block_delete:
        return "a '/' block-delete line"
    if block.m or block.active:
        return "M codes or an active comment on the line"
    motion_codes = 1 if 1 in groups else 0
    if len(block.g) - len(MODE_CODES.intersection(block.g)) > motion_codes:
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
