"""The interpreter of a machine as ``rs274`` starts it: homed, with a fresh parameter file.

:class:`FreshMachine` knows what the plain :class:`~subtraj.gcode.machine.Machine` leaves
to the controller: where the tool starts (machine 0, 0, 0, or a given start), and every
offset the program sets, because a fresh parameter file holds none of its own: the nine
coordinate systems (G54..G59.3, set by G10 L2/L20), the G92 offset (G92, G92.1/.2/.3, G52)
and a tool length given in the program (G43.1, G49); G28 and G30 go through their point to
the stored position (machine 0 until G28.1/G30.1 stores one), G53 moves in machine
coordinates, and a tool change (M6) does not move the tool.  A tool's length offset (G43,
G43.2) is the tool table's (``--tool-table``), 0 for a tool it does not list.  Positions
stay in program coordinates, as for the plain machine; ``offset_mm`` (in every event's modal
state) is the machine's position less the program's.  So an output that streams every motion
in machine coordinates (a servo table) can place every move.  Refused here, with its line:
G10 with an R rotation.
"""

from __future__ import annotations

from collections.abc import Mapping

from subtraj.gcode.codes import AXES
from subtraj.gcode.dialect import RS274NGC, Dialect
from subtraj.gcode.events import Event, vec
from subtraj.gcode.lexer import Block
from subtraj.gcode.machine import Machine

__all__ = ["FreshMachine", "COORDINATE_SYSTEMS"]

#: G54..G59.3 (tenths) -> the coordinate system's number (1..9).
COORDINATE_SYSTEMS = {540: 1, 550: 2, 560: 3, 570: 4, 580: 5, 590: 6, 591: 7, 592: 8, 593: 9}

_ZERO = (0.0, 0.0, 0.0)


class FreshMachine(Machine):
    """A :class:`~subtraj.gcode.machine.Machine` whose offsets are known (see the module
    docstring); ``start_mm`` : where the tool starts, machine coordinates (mm)."""

    knows_offsets = True

    def __init__(self, name: str, dialect: Dialect = RS274NGC, *,
                 start_mm: tuple[float, float, float] = _ZERO,
                 tool_lengths: Mapping[int, float] | None = None) -> None:
        super().__init__(name, dialect)
        self.tool_lengths = dict(tool_lengths or {})  # tool -> length offset, mm
        self.tool_number = 0  # the tool in the spindle (M6, M61 Q)
        self.next_tool = 0  # the tool a T word selected
        self.systems = {number: list(_ZERO) for number in range(1, 10)}
        self.system = 1  # G54
        self.g92 = list(_ZERO)
        self.g92_saved = list(_ZERO)
        self.tool = list(_ZERO)
        self.stored = {280: list(_ZERO), 300: list(_ZERO)}  # G28 / G30 positions, machine
        self._set(*start_mm)
        self._offsets_changed()

    # ------------------------------------------------------------------ offsets
    def machine_mm(self) -> list[float]:
        """Where the tool is in machine coordinates."""
        return [p + o for p, o in zip((self.x, self.y, self.z), self.offset_mm, strict=True)]

    def _offset(self) -> tuple[float, float, float]:
        work = self.systems[self.system]
        x, y, z = (w + g + t for w, g, t in zip(work, self.g92, self.tool, strict=True))
        return (x, y, z)

    def _offsets_changed(self, at_mm: list[float] | None = None) -> None:
        """The offsets changed; the tool did not move (``at_mm``: where it is, machine
        coordinates; default: where it was)."""
        here = self.machine_mm() if at_mm is None else at_mm
        self.offset_mm = self._offset()
        self._set(*(h - o for h, o in zip(here, self.offset_mm, strict=True)))
        self._refresh_modal()

    def _named(self, block: Block) -> list[int]:
        return [axis for axis, letter in enumerate(AXES) if letter in block.words]

    def step(self, block: Block) -> Event:
        """A line, after the tool numbers it names (T selects, M61 Q sets the one in use)."""
        if "T" in block.words:
            self.next_tool = block.whole("T")
        if 610 in block.m and "Q" in block.words:
            self.tool_number = block.whole("Q")
        return super().step(block)

    def _tool_change(self, block: Block) -> None:
        """M6: the selected tool goes in where the tool is (no change position on a fresh
        machine)."""
        self.tool_number = self.next_tool

    def _tool_length(self, block: Block, code: int) -> None:
        here = self.machine_mm()
        if code == 431:  # G43.1: the lengths given
            for axis in self._named(block):
                self.tool[axis] = block.words[AXES[axis]] * self.scale
        elif code == 490:  # G49
            self.tool = list(_ZERO)
        else:  # G43 [H]: the tool's length from the table (G43.2: added to the one in force)
            number = block.whole("H") if "H" in block.words else self.tool_number
            length = self.tool_lengths.get(number, 0.0)
            self.tool = [0.0, 0.0, length + (self.tool[2] if code == 432 else 0.0)]
        self._offsets_changed(here)

    def _coordinate_system(self, code: int) -> None:
        here = self.machine_mm()
        self.system = COORDINATE_SYSTEMS[code]
        self._offsets_changed(here)

    # ------------------------------------------------------- non-modal handlers
    def cmd_G10(self, block: Block, code: int) -> None:
        self._g10_checked(block)
        words = block.words
        if words["L"] not in (2.0, 20.0):
            return  # the tool table: no offset in force here comes from it (G43 H refused)
        if "R" in words:
            raise block.error("R", "G10 with a rotation (R) is not supported")
        number = block.whole("P")
        number = self.system if number == 0 else number
        if not 1 <= number <= 9:
            raise block.error("P", f"P{number}: a coordinate system is 1 to 9")
        here = self.machine_mm()
        system = self.systems[number]
        for axis in self._named(block):
            value = words[AXES[axis]] * self.scale
            if words["L"] == 2.0:
                system[axis] = value
            else:  # L20: the position now is the value in that system
                system[axis] = here[axis] - value - self.g92[axis] - self.tool[axis]
        self._offsets_changed(here)

    def cmd_G92(self, block: Block, code: int) -> None:
        if not self._axes_named(block):
            raise block.error("G920", "all axes missing with G92")
        here = self.machine_mm()
        work = self.systems[self.system]
        for axis in self._named(block):
            self.g92[axis] = (here[axis] - work[axis] - self.tool[axis]
                              - block.words[AXES[axis]] * self.scale)
        self.g92_saved = list(self.g92)
        self._offsets_changed(here)

    def cmd_G52(self, block: Block, code: int) -> None:
        """G52: a local offset, which LinuxCNC keeps as the G92 offset."""
        if not self._axes_named(block):
            raise block.error("G520", "all axes missing with G52")
        here = self.machine_mm()
        for axis in self._named(block):
            self.g92[axis] = block.words[AXES[axis]] * self.scale
        self.g92_saved = list(self.g92)
        self._offsets_changed(here)

    def cmd_forget(self, block: Block, code: int) -> None:
        """G92.1 (reset, and forget), G92.2 (suspend), G92.3 (restore)."""
        here = self.machine_mm()
        if code == 921:
            self.g92 = list(_ZERO)
            self.g92_saved = list(_ZERO)
        elif code == 922:
            self.g92 = list(_ZERO)
        else:
            self.g92 = list(self.g92_saved)
        self._offsets_changed(here)

    def cmd_nothing(self, block: Block, code: int) -> None:
        """G28.1 / G30.1 store where the tool is; G53 moves with the motion."""
        if code in (281, 301):
            self.stored[code - 1] = self.machine_mm()

    def cmd_G28(self, block: Block, code: int) -> None:
        """G28/G30: a rapid through the named point to the stored position (machine
        coordinates), the named axes only; all axes where none is named."""
        self._moved = True
        stored = self.stored[code]
        named = self._named(block) or [0, 1, 2]
        if self._axes_named(block):
            through = self._target(block)
            self._via = vec(through[0], through[1], through[2])
        else:
            through = (self.x, self.y, self.z)
        end = list(through)
        for axis in named:
            end[axis] = stored[axis] - self.offset_mm[axis]
        self._set(*end)

    def _g53_motion(self, block: Block, effective: int) -> None:
        """``G53 G0/G1``: the named axes move to machine coordinates."""
        self._g53_start(block, effective)
        end = [self.x, self.y, self.z]
        for axis in self._named(block):
            end[axis] = block.words[AXES[axis]] * self.scale - self.offset_mm[axis]
        self._set(*end)
        self._moved = self._axes_named(block)

