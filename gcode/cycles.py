"""Canned cycles (G73, G74, G81-G89): their sticky words, rs274ngc's checks, and where they
leave the tool (X, Y and the clearance level, as LinuxCNC does; in the XZ/YZ planes and for
G87 the position is left unknown)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from subtraj.gcode.codes import AXES, CYCLES, code_name
from subtraj.gcode.lexer import Block

if TYPE_CHECKING:
    from subtraj.gcode.machine import Machine

__all__ = ["canned_cycle"]

NAN = float("nan")


def canned_cycle(machine: Machine, block: Block, code: int) -> None:
    """Canned cycles G73/G74/G81-G89: the end is (X, Y, clear level) as LinuxCNC does."""
    entering = machine.motion != code
    if machine.motion not in CYCLES:
        # rs274ngc's initial level (cycle_il): latched by the first cycle block after
        # another motion mode, kept while cycles follow cycles
        machine.cycle_level = machine.z
    machine.motion = code
    words = block.words
    name = code_name("G", code)
    key = f"G{code}" if code in block.g else next((a for a in AXES if a in words), "R")
    sticky = machine.cycle
    if entering:
        sticky.clear()
    for letter in "RZQP":
        if letter in words:
            sticky[letter] = words[letter]
    if "R" not in sticky:
        raise block.error(key, f"R clearance plane unspecified in {name} cycle")
    if "Z" not in sticky:
        raise block.error(key, f"Z value unspecified in {name} cycle")
    if code in (730, 830) and "Q" not in sticky:
        raise block.error(key, f"Q word missing with {name}")
    if code in (740, 840) and not machine.spindle_on:
        raise block.error(key, f"spindle not turning in {name}")
    if not machine.feed_mm_min:
        raise machine._zero_feed(block, name)
    if not any(letter in words for letter in AXES):
        return
    repeats = block.whole("L") if "L" in words else 1
    if repeats == 0:
        raise block.error("L", f"cannot do zero repeats of the {name} cycle")
    incremental = machine.distance == "G91"
    if (sticky["Z"] > 0) if incremental else (sticky["R"] < sticky["Z"]):
        raise block.error(key, f"R less than Z in {name} cycle (the hole is above the "
                               "clearance plane)")
    machine._moved = True
    scale = machine.scale
    old_z = machine.cycle_level
    if incremental:
        r_level = old_z + sticky["R"] * scale
        x = machine.x + repeats * words.get("X", 0.0) * scale
        y = machine.y + repeats * words.get("Y", 0.0) * scale
    else:
        r_level = sticky["R"] * scale
        x = words["X"] * scale if "X" in words else machine.x
        y = words["Y"] * scale if "Y" in words else machine.y
    if machine.retract_to_r:
        clear = r_level
    elif machine.retract_to_r is None or old_z != old_z or r_level != r_level:
        clear = NAN
    else:
        clear = max(old_z, r_level)
    if machine.plane != "G17" or code == 870:
        x = y = clear = NAN  # other planes / back boring: not tracked
    machine._set(x, y, clear)

