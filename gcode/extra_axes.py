"""The axes beyond X Y Z (rotary A B C, linear U V W): where they stand, and whether a move
changes them.

A feed move that names them without changing them (``G1 X1 Y2 A0.0`` while A is at 0) is a
move in XYZ and may be smoothed; one that changes them, or names one whose position is not
known (start of program, after a tool change, G28, G92, a coordinate-system change), is
written back verbatim: subtraj fits curves in XYZ only.  Values are kept in program terms:
degrees for A B C, mm for U V W (scaled like X Y Z).
"""

from __future__ import annotations

import math

__all__ = ["EXTRA_AXES", "ExtraAxes"]

#: The axis letters beyond X Y Z that LinuxCNC's interpreter reads.
EXTRA_AXES = "ABCUVW"
_ROTARY = "ABC"
_NAN = float("nan")


class ExtraAxes:
    """Where A B C U V W stand (NaN: unknown), for one interpreter."""

    def __init__(self) -> None:
        self.values = dict.fromkeys(EXTRA_AXES, _NAN)

    def forget(self, words: dict[str, float] | None = None) -> None:
        """The named axes (all with None) are where the controller put them: unknown."""
        for letter in EXTRA_AXES:
            if words is None or letter in words:
                self.values[letter] = _NAN

    def move(self, words: dict[str, float], *, incremental: bool, scale: float) -> bool:
        """Move the named axes to the line's words; True if any of them changes or was not
        known (``scale``: mm per program unit, for U V W)."""
        changed = False
        values = self.values
        for letter in EXTRA_AXES:
            word = words.get(letter)
            if word is None:
                continue
            now = values[letter]
            step = word if letter in _ROTARY else word * scale
            if incremental:
                if step != 0.0:
                    changed = True
                    values[letter] = now + step
            elif math.isnan(now) or step != now:
                changed = True
                values[letter] = step
        return changed
