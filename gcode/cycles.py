"""Canned cycles (G73, G74, G81-G89): their sticky words, rs274ngc's checks, where they
leave the tool (X, Y and the clearance level, as LinuxCNC does; in the XZ/YZ planes and for
G87 the position is left unknown), and for an output that streams every motion the rapids,
feeds and dwells LinuxCNC 2.9 makes of them (:func:`cycle_steps`).

How rs274ngc runs a cycle in the XY plane (``interp_cycles.cc``), the rules followed here:
where the initial level (the Z latched by the first cycle of a run of cycles) is below R,
the tool first rises straight to R; the clearance level is R (G99) or the initial level
(G98, R where that is lower).  Each of the L repeats (the hole moves by X, Y each repeat in
G91, stays in G90) traverses in XY, at the level the tool is at on the first repeat where
that is above R and at the clearance level after, then down to R, then runs the cycle:

* G81: feed to the bottom, rapid to the clearance level;
* G82: the same with a dwell of P seconds at the bottom;
* G73: feed down Q at a time, rapid back up by :data:`PECK_BACK_OFF_INCH` after each peck
  (chip breaking), then feed to the bottom and rapid to the clearance level;
* G83: feed down Q at a time, rapid out to R and back down to the last depth less
  :data:`PECK_BACK_OFF_INCH` after each peck (deep hole), then the same;
* G85: feed to the bottom, feed back to R, rapid to the clearance level;
* G89: feed to the bottom, dwell P, feed to the clearance level.

A G91 cycle's Z is from R and its R from the initial level.  G74/G84 (tapping: the spindle
reverses at the bottom), G86/G87/G88 (the spindle stops, is oriented or the operator
retracts it) and cycles in the XZ/YZ planes are not streamed: their line says so.
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

from subtraj.gcode.codes import AXES, CYCLES, code_name
from subtraj.gcode.events import Step
from subtraj.gcode.lexer import Block

if TYPE_CHECKING:
    from subtraj.gcode.machine import Machine

__all__ = ["canned_cycle", "cycle_steps", "STREAMED_CYCLES", "PECK_BACK_OFF_INCH"]

NAN = float("nan")
MM_PER_INCH = 25.4
#: The cycles a stream of every motion follows (tenths).
STREAMED_CYCLES = frozenset({730, 810, 820, 830, 850, 890})
#: How far G73 backs off after a peck and G83 stops short of the last depth when it goes
#: back in (LinuxCNC 2.9's G83_RAPID_DELTA, 0.010 in; 0.254 mm in a G21 program).
PECK_BACK_OFF_INCH = 0.010
#: What the cycles not streamed do that a stream of positions cannot.
_NOT_STREAMED = {
    740: "the spindle reverses at the bottom (left-hand tapping)",
    840: "the spindle reverses at the bottom (tapping)",
    860: "the spindle stops for the retract",
    870: "the spindle stops and is oriented (back boring)",
    880: "the operator retracts the spindle by hand",
}


def canned_cycle(machine: Machine, block: Block, code: int) -> None:
    """Canned cycles G73/G74/G81-G89: the end is (X, Y, clear level) as LinuxCNC does; the
    motions for a stream of every motion in the machine's line scratch (``_steps``, or
    ``_why`` it cannot follow them)."""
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
    if code in (820, 860, 880, 890) and "P" not in sticky:
        raise block.error(key, f"dwell time P word missing with {name}")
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
    if code in (730, 830) and sticky["Q"] <= 0.0:
        raise block.error("Q" if "Q" in words else key, "negative or zero Q value used")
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
    machine._steps, machine._why = _streamed(machine, block, code, repeats)
    machine._set(x, y, clear)


def _streamed(machine: Machine, block: Block, code: int, repeats: int
              ) -> tuple[tuple[Step, ...] | None, str]:
    """The motions of a cycle, mm (None where a stream cannot follow it), and why not.
    They are found in program units, as rs274ngc finds them (so that the pecks are as
    many), then scaled."""
    name = code_name("G", code)
    if code in _NOT_STREAMED:
        return None, f"{name}: {_NOT_STREAMED[code]}"
    if machine.plane != "G17":
        return None, f"{name} in the {machine.plane} plane (a canned cycle is streamed in " \
                     "the XY plane, G17)"
    if machine.retract_to_r is None:
        return None, f"{name} before G98 or G99: where it retracts to is the controller's " \
                     "(its retract mode)"
    sticky, scale, words = machine.cycle, machine.scale, block.words
    x, y, z = machine.x / scale, machine.y / scale, machine.z / scale
    initial = machine.cycle_level / scale
    holes: list[tuple[float, float]] = []
    if machine.distance == "G91":
        r_level = sticky["R"] + initial
        bottom = r_level + sticky["Z"]
        if block.holes is not None:  # a bolt circle: polar words turn each repeat
            holes = list(block.holes)
        else:
            for _ in range(repeats):
                x, y = x + words.get("X", 0.0), y + words.get("Y", 0.0)
                holes.append((x, y))
    else:
        r_level, bottom = sticky["R"], sticky["Z"]
        holes = [(words.get("X", x), words.get("Y", y))] * repeats
    clear = r_level if machine.retract_to_r else max(initial, r_level)
    back = PECK_BACK_OFF_INCH * (1.0 if machine.units == "G20" else MM_PER_INCH)
    steps = cycle_steps(code, (machine.x / scale, machine.y / scale, z), initial, holes,
                        r_level=r_level, bottom=bottom, clear=clear,
                        peck=sticky.get("Q", 0.0), back_off=back,
                        dwell_s=sticky.get("P", 0.0))
    if scale == 1.0:
        return steps, ""
    return tuple(replace(step, end_mm=(step.end_mm[0] * scale, step.end_mm[1] * scale,
                                       step.end_mm[2] * scale)) for step in steps), ""


def cycle_steps(code: int, start: tuple[float, float, float], initial_z: float,
                holes: list[tuple[float, float]], *, r_level: float, bottom: float,
                clear: float, peck: float = 0.0, back_off: float = 0.0,
                dwell_s: float = 0.0) -> tuple[Step, ...]:
    """The rapids, feeds and dwells of cycle ``code`` (one of :data:`STREAMED_CYCLES`) in
    the XY plane, as LinuxCNC 2.9 makes them (the module docstring's rules).

    start : where the tool is (x, y, z); initial_z : the initial level (the Z where this run
    of cycles started); holes : the (x, y) of each repeat; r_level, bottom, clear : the R,
    hole-bottom and clearance levels; peck : Q (G73, G83); back_off : the peck's back-off;
    dwell_s : P (G82, G89).  All lengths in one unit (the program's, as rs274ngc counts
    the pecks)."""
    steps: list[Step] = []

    def rapid(x: float, y: float, z: float) -> None:
        steps.append(Step("rapid", (x, y, z)))

    def feed(x: float, y: float, z: float) -> None:
        steps.append(Step("line", (x, y, z)))

    level = start[2]
    if initial_z < r_level:  # below R: straight up to it first
        rapid(start[0], start[1], r_level)
        level = r_level
    for index, (x, y) in enumerate(holes):
        if index == 0 and level > r_level:
            rapid(x, y, level)
            rapid(x, y, r_level)
        else:
            rapid(x, y, clear)
            if clear > r_level:
                rapid(x, y, r_level)
        if code in (730, 830):
            depth = r_level - peck
            while depth > bottom:
                feed(x, y, depth)
                if code == 830:
                    rapid(x, y, r_level)
                rapid(x, y, depth + back_off)
                depth -= peck
        feed(x, y, bottom)
        if code in (820, 890):
            steps.append(Step("dwell", (x, y, bottom), dwell_s=dwell_s))
        if code == 850:
            feed(x, y, r_level)
        if code == 890:
            feed(x, y, clear)
        else:
            rapid(x, y, clear)
    return tuple(steps)

