"""The interpreter's machine: the modal state rs274ngc tracks and one handler per code.

It tracks what LinuxCNC's rs274ngc tracks for the tool position: motion mode (modal, so
``Y0 X-1.6 R1.6`` continues the last G2/G3), feed (modal F), plane, units (positions always
in mm in the events; ``modal.units`` keeps the program's own), G90/G91 and G90.1/G91.1.
The position is NaN where the controller decides it (start of program, G28/G30, G53,
coordinate-system and tool-offset changes, probing, tool change, G92.1/.2/.3, G10).

Execution order within a line is LinuxCNC's: F (in the units in force before the line's
G20/G21), tool change, units/plane/distance modes, then tool length and coordinate system,
then G28/G30/G10/G92, then motion, then program stops.  Codes are dispatched by table
(``cmd_G1``, ``cmd_G2``, ...); the tables and rs274ngc's word checks are in
:mod:`subtraj.gcode.codes`, arc centres in :mod:`subtraj.gcode.arc_centres`.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from typing import Literal

from subtraj.core.errors import InputError, quote
from subtraj.gcode.arc_centres import ArcProblem, arc_ijk, arc_r
from subtraj.gcode.codes import (
    ALL_AXES,
    AXES,
    AXIS_USERS_0,
    PLANE_AXES,
    PLANE_NAMES,
    PLANE_OFFSETS,
    PLANES,
    UNKNOWN_MOTION,
    check_words,
    code_name,
    modal_groups,
)
from subtraj.gcode.cycles import canned_cycle
from subtraj.gcode.dialect import RS274NGC, Dialect
from subtraj.gcode.events import Event, Feed, Modal, Passthrough, Plane, Step, Vec3, vec
from subtraj.gcode.extra_axes import ExtraAxes
from subtraj.gcode.left_alone import left_alone, mode_words
from subtraj.gcode.lexer import Block, tokenize
from subtraj.gcode.numbers import fixed
from subtraj.gcode.nurbs import NURBS_END, Nurbs, control_point, end_nurbs

__all__ = ["Machine", "MM_PER_INCH"]

MM_PER_INCH = 25.4
NAN = float("nan")
_UNKNOWN = (NAN, NAN, NAN)
_CONTROL = re.compile(r"[\x00-\x08\x0a-\x1f\x7f]")


def _path_mode(code: int, words: dict[str, float]) -> str:
    """The path control mode a G61 / G61.1 / G64 [P] [Q] line sets, as a line of its own."""
    text = code_name("G", code)
    for letter in "PQ" if code == 640 else "":
        if letter in words:
            text += f" {letter}{fixed(words[letter], 10).rstrip('0').rstrip('.') or '0'}"
    return text


class Machine:
    """The interpreter state (program coordinates, mm) and one handler per code.

    knows_offsets : the offsets are known (a fresh machine): a move in machine coordinates
    is a move like any other."""

    knows_offsets = False

    def __init__(self, name: str, dialect: Dialect = RS274NGC) -> None:
        self.name = name
        self.x, self.y, self.z = _UNKNOWN
        self._position: Vec3 | None = None
        self.units: Literal["G20", "G21"] = "G21"
        self.scale = 1.0  # mm per program unit
        self.distance: Literal["G90", "G91"] = "G90"
        self.arc_distance: Literal["G90.1", "G91.1"] = "G91.1"
        self.plane: Plane = "G17"
        self.feed_mm_min: float | None = None
        self.path_mode: str | None = None  # the program's G61 / G61.1 / G64 [P Q], as set
        # machine minus program coordinates: 0 here (the controller's offsets are not known;
        # positions become unknown where they change), known on a fresh machine
        self.offset_mm: tuple[float, float, float] = (0.0, 0.0, 0.0)
        self.modal = Modal()
        self.motion: int | None = None  # current motion mode (tenths); None = G80
        self.spindle_on = False
        # G99 True (retract to R), G98 False (to the old Z); None: not programmed yet, so the
        # controller's own state decides (rs274 starts in G99, others in G98): Z unknown
        self.retract_to_r: bool | None = None
        self.cycle: dict[str, float] = {}  # sticky canned-cycle words, program units
        self.cycle_level = NAN  # Z where the current run of canned cycles started, mm
        self.extra = ExtraAxes()  # A B C U V W
        self.nurbs = Nurbs()  # the control points of a G5.2 block
        self.ended = False
        self.tape = False
        self.seen_text = False
        self.dialect = dialect
        self._motion_handlers = self._handlers(dialect.motion)
        self._nonmodal_handlers = self._handlers(dialect.nonmodal)
        # per-line scratch, set by step()
        self._dwell_s = 0.0
        self._motion_code: int | None = None
        self._via: Vec3 | None = None  # the point a G28/G30 passes, where known
        self._moved = False
        self._arc: tuple[Vec3, bool, int] | None = None
        self._extra_moved = False
        # the motions of a line that makes several (a cycle, a NURBS curve), or why a
        # stream of every motion cannot follow its motion
        self._steps: tuple[Step, ...] | None = None
        self._why = ""

    def _handlers(self, registry: Mapping[int, str]) -> dict[int, Callable[[Block, int], None]]:
        """The dialect's registry (code -> method name) bound to this machine's methods."""
        return {code: getattr(self, name) for code, name in registry.items()}

    # ----------------------------------------------------------------- events
    def position(self) -> Vec3:
        """The current position as a read-only (3,) array (shared until it changes)."""
        if self._position is None:
            self._position = vec(self.x, self.y, self.z)
        return self._position

    def _set(self, x: float, y: float, z: float) -> None:
        self.x, self.y, self.z = x, y, z
        self._position = None

    # ------------------------------------------ what the fast paths change
    def set_feed(self, feed_mm_min: float) -> None:
        """The modal feed becomes ``feed_mm_min`` (an F word that a fast path read)."""
        self.feed_mm_min = feed_mm_min
        self._refresh_modal()

    def arrive(self, motion: int, x: float, y: float, z: float) -> Vec3:
        """A move that a fast path read (:mod:`subtraj.gcode.fastpath`): the motion mode
        becomes ``motion`` (tenths), the tool is at (x, y, z) mm, and a '%' from now on
        closes the program.  Returns the position, a read-only (3,) array."""
        self.seen_text = True
        self.motion = motion
        self.x, self.y, self.z = x, y, z
        position = self._position = vec(x, y, z)
        return position

    def _refresh_modal(self) -> None:
        modal = self.modal
        if (modal.units != self.units or modal.distance != self.distance
                or modal.arc_distance != self.arc_distance or modal.plane != self.plane
                or modal.feed_mm_min != self.feed_mm_min or modal.path_mode != self.path_mode
                or modal.offset_mm != self.offset_mm):
            self.modal = Modal(units=self.units, distance=self.distance,
                               arc_distance=self.arc_distance, plane=self.plane,
                               feed_mm_min=self.feed_mm_min, path_mode=self.path_mode,
                               offset_mm=self.offset_mm)

    def _verbatim(self, block: Block, motion: bool, reason: str = "") -> Passthrough:
        codes = tuple(code_name("G", code) for code in block.g) + tuple(
            code_name("M", code) for code in block.m)
        code = self._motion_code if motion else None
        arc = self._arc if code in (20, 30) else None
        feed_only = (not codes and len(block.words) == 1 and "F" in block.words
                     and not block.comments and not block.block_delete)
        return Passthrough(block.line, block.text, self.position(), self.modal, motion,
                           codes=codes, reason=reason, motion_code=code, arc=arc,
                           dwell_s=self._dwell_s, via_mm=self._via if motion else None,
                           steps=self._steps if motion else None,
                           why=self._why if motion else "", feed_only=feed_only)

    def forget(self, *, motion: bool = False, retract: bool = False) -> None:
        """From here the controller decides where the tool is (and, with ``motion``, the
        motion mode; with ``retract``, the canned cycles' retract mode): after a block of the
        language that may or may not run (an ``if`` on a probe result)."""
        self._set(*_UNKNOWN)
        self.extra.forget()
        if motion:
            self.motion = UNKNOWN_MOTION
        if retract:
            self.retract_to_r = None

    def after_end(self, text: str, line: int) -> Passthrough:
        """Lines after M2/M30 or the closing '%': not executed, written back as they are."""
        bad = _CONTROL.search(text)
        if bad is not None:
            raise InputError(f"control character {ord(bad.group()):#04x} (binary data?)",
                             file=self.name, line=line, col=bad.start() + 1)
        return Passthrough(line, text, self.position(), self.modal, False)

    # ------------------------------------------------------------------ a line
    def line(self, raw: str, number: int) -> Event:
        """The event of one input line, read by the general path (tokenize and step)."""
        text = raw.rstrip("\r\n")  # LF, CRLF, CR CR LF
        if self.ended:
            return self.after_end(text, number)
        return self.step(tokenize(text, name=self.name, line=number))

    def step(self, block: Block) -> Event:
        """The event of one line's block (the general path: every code, every check)."""
        self._dwell_s = 0.0
        self._via = None
        self._steps = None
        self._why = ""
        if block.empty:
            if block.percent:
                if not self.seen_text:
                    self.tape = True
                elif self.tape:
                    self.ended = True
                else:
                    raise InputError("'%' tape marker in the middle of a program that did "
                                     "not open with one", file=self.name, line=block.line,
                                     col=block.text.index("%") + 1)
            if block.text.strip():
                self.seen_text = True
            return self._verbatim(block, False)
        self.seen_text = True
        return self._general(block)

    def _general(self, block: Block) -> Event:
        dialect = self.dialect
        groups = modal_groups(block, "G", dialect.g_groups, dialect.refused_g)
        mgroups = modal_groups(block, "M", dialect.m_groups, dialect.refused_m)
        words = block.words
        motion_code = groups.get(1)
        nonmodal = groups.get(0)
        effective = motion_code if motion_code is not None else self.motion
        has_axes = not ALL_AXES.isdisjoint(words)
        check_words(block, groups, mgroups, effective, has_axes)
        if block.block_delete:
            self._check_block_delete(block, groups)
        start = (self.x, self.y, self.z)
        start_array = self._position
        motion_before = self.motion
        self._moved = False
        self._arc = None
        self._dwell_s = 0.0
        self._motion_code = None

        # modes first (rs274ngc order: feed mode, F, S, T, M6, spindle, ..., plane, units)
        if "F" in words:  # before this line's G20/G21, as in rs274ngc (F is step 3, units 12)
            self.feed_mm_min = words["F"] * self.scale
        if 6 in groups:
            self.units = "G20" if groups[6] == 200 else "G21"
            self.scale = MM_PER_INCH if self.units == "G20" else 1.0
        if 60 in block.m:
            self._tool_change(block)
        spindle = mgroups.get(7)
        if spindle in (30, 40):
            self.spindle_on = True
        elif spindle == 50:
            self.spindle_on = False
        if 610 in block.m and "Q" not in words:
            raise block.error("M61", "M61 needs a Q word (the tool number)")
        if 2 in groups:
            self.plane = PLANES[groups[2]]
        if 3 in groups:
            self.distance = "G90" if groups[3] == 900 else "G91"
        if 4 in groups:
            self.arc_distance = "G90.1" if groups[4] == 901 else "G91.1"
        if 10 in groups:
            self.retract_to_r = groups[10] == 990
        if 13 in groups:
            self.path_mode = _path_mode(groups[13], words)
        if 8 in groups:
            self._tool_length(block, groups[8])
        if 12 in groups:
            self._coordinate_system(groups[12])
        self._refresh_modal()
        self._extra_moved = False
        if nonmodal is not None:
            self._nonmodal_handlers[nonmodal](block, nonmodal)
            if self._moved:  # G28, G30: through a point to a stored one
                self._motion_code = nonmodal
            if nonmodal in (100, 921, 922, 923):  # offsets changed: where is unknown
                self.extra.forget()
            elif nonmodal in AXIS_USERS_0:
                self.extra.forget(words)
        if motion_code is not None or (has_axes and nonmodal not in AXIS_USERS_0
                                       and groups.get(8) != 431):
            assert effective is not None  # _check_words refused axis words without motion
            if nonmodal == 530:
                self._g53_motion(block, effective)
                self.extra.forget(words)
                # in machine coordinates: where nothing knows the offsets, a move of its own
                self._motion_code = effective if self.knows_offsets else 530
            else:
                self._motion_handlers[effective](block, effective)
                if self._moved:
                    self._motion_code = effective
                    self._extra_moved = self.extra.move(
                        words, incremental=self.distance == "G91", scale=self.scale)
        if mgroups.get(4) in (20, 300):
            self.ended = True
        if block.block_delete:
            if self._moved:
                self._forget_moved(block, start)
                self.extra.forget(words)
            if self.motion != motion_before:
                self.motion = UNKNOWN_MOTION
        return self._event(block, groups, start, start_array)

    def _event(self, block: Block, groups: dict[int, int], start: tuple[float, ...],
               start_array: Vec3 | None) -> Event:
        if not self._moved:
            return self._verbatim(block, False)
        motion = groups.get(1, self.motion)
        if groups.get(0) == NURBS_END:  # the NURBS curve: LinuxCNC's move
            motion = NURBS_END
        reason = left_alone(block, groups, motion, start, plane=self.plane,
                            extra_moved=self._extra_moved)
        if reason is not None:
            return self._verbatim(block, True, reason)
        start_mm = start_array
        if start_mm is None:
            start_mm = vec(*start)
        modes = mode_words(block)
        if motion == 10:
            return Feed(block.line, block.text, "line", start_mm, self.position(), self.modal,
                        modes=modes)
        assert self._arc is not None
        centre, clockwise, turns = self._arc
        return Feed(block.line, block.text, "arc", start_mm, self.position(), self.modal,
                    centre_mm=centre, clockwise=clockwise, turns=turns, modes=modes)

    # ------------------------------------------ offsets and tools (a fresh machine knows them)
    def _tool_change(self, block: Block) -> None:
        """M6: a tool change may move the machine (to a change position)."""
        self._set(*_UNKNOWN)
        self.extra.forget()

    def _tool_length(self, block: Block, code: int) -> None:
        """G43/G43.1/G43.2/G49: the program Z shifts by the tool length offset (G43.1: the
        named axes).  Tool tables with X/Y offsets (lathe tools) are outside what subtraj
        handles."""
        named = [a for a in AXES if a in block.words] if code == 431 else ["Z"]
        self._set(*(NAN if letter in named else value
                    for letter, value in zip(AXES, (self.x, self.y, self.z), strict=True)))

    def _coordinate_system(self, code: int) -> None:
        """G54..G59.3: another coordinate system, its offsets unknown here."""
        self._set(*_UNKNOWN)
        self.extra.forget()

    def _check_block_delete(self, block: Block, groups: dict[int, int]) -> None:
        """A '/' line may run or not (operator's switch): it may not change modal state."""
        for group, code in groups.items():
            if group == 1 or code == 40:
                continue  # a motion-mode change leaves the mode unknown (see _general)
            raise block.error(f"G{code}", "a '/' block-delete line may not change the modal "
                                          "state: whether it runs depends on the operator")
        if "F" in block.words:
            raise block.error("F", "a '/' block-delete line may not set the feed: whether "
                                   "it runs depends on the operator")

    def _forget_moved(self, block: Block, start: tuple[float, ...]) -> None:
        """After a '/' line that moves, the moved axes are where the switch put them."""
        now = (self.x, self.y, self.z)
        same = (a == b or (a != a and b != b) for a, b in zip(start, now, strict=True))
        self._set(*(value if keep else NAN for value, keep in zip(now, same, strict=True)))

    def _zero_feed(self, block: Block, what: str) -> InputError:
        key = "G10" if 10 in block.g else f"G{block.g[0]}" if block.g else \
            next((a for a in AXES if a in block.words), "F")
        return block.error(key, f"cannot do {what} with zero feed rate (no F word yet)")

    # -------------------------------------------------------------- targets
    def _target(self, block: Block, incremental: bool | None = None) -> tuple[float, ...]:
        """End point (mm) of a move to the line's X/Y/Z words."""
        words = block.words
        scale = self.scale
        inc = self.distance == "G91" if incremental is None else incremental
        current = (self.x, self.y, self.z)
        out = []
        for index, letter in enumerate(AXES):
            value = words.get(letter)
            if value is None:
                out.append(current[index])
            elif inc:
                out.append(current[index] + value * scale)
            else:
                out.append(value * scale)
        return tuple(out)

    # ------------------------------------------------------ motion handlers
    def cmd_G0(self, block: Block, code: int) -> None:
        self.motion = code
        if self._axes_named(block):
            self._set(*self._target(block))
            self._moved = True

    def cmd_G1(self, block: Block, code: int) -> None:
        self.motion = code
        if not self.feed_mm_min:  # even 'G1 F0' alone: rs274ngc checks before the axes
            raise self._zero_feed(block, "G1")
        if self._axes_named(block):
            self._set(*self._target(block))
            self._moved = True

    def cmd_G2(self, block: Block, code: int) -> None:
        self._arc_move(block, code, clockwise=True)

    def cmd_G3(self, block: Block, code: int) -> None:
        self._arc_move(block, code, clockwise=False)

    def cmd_G38(self, block: Block, code: int) -> None:
        """Probing: the tool stops where the probe trips."""
        self.motion = code
        if self._axes_named(block):
            if not self.feed_mm_min:
                raise self._zero_feed(block, "a probe move")
            self._set(*_UNKNOWN)
            self._moved = True
            self._why = f"a probe move ({code_name('G', code)}): where it stops is the " \
                        "machine's (the probe trips)"

    def cmd_G80(self, block: Block, code: int) -> None:
        self.motion = None

    def _g53_start(self, block: Block, effective: int) -> None:
        """The checks of ``G53 G0/G1`` (rs274ngc's), then its motion mode in force."""
        if effective not in (0, 10):
            raise block.error("G530", "G53 needs G0 or G1 on the line or active")
        if self.distance == "G91":
            raise block.error("G530", "cannot use G53 incremental (G91)")
        if effective == 10 and not self.feed_mm_min:
            raise self._zero_feed(block, "G1")
        self.motion = effective

    def _g53_motion(self, block: Block, effective: int) -> None:
        """``G53 G0/G1``: machine coordinates; the named axes end unknown in program ones."""
        self._g53_start(block, effective)
        words = block.words
        self._set(*(NAN if letter in words else value
                    for letter, value in zip(AXES, (self.x, self.y, self.z), strict=True)))
        self._moved = self._axes_named(block)

    def _axes_named(self, block: Block) -> bool:
        words = block.words
        return any(letter in words for letter in "XYZABCUVW")

    def _arc_move(self, block: Block, code: int, *, clockwise: bool) -> None:
        self.motion = code
        words = block.words
        key = f"G{code}" if code in block.g else next(
            (a for a in "XYZIJKR" if a in words), "G")
        plane = self.plane
        first, second, normal = PLANE_AXES[plane]
        off1, off2, wrong = PLANE_OFFSETS[plane]
        has_r = "R" in words
        has_ijk = any(letter in words for letter in "IJK")
        if has_r and has_ijk:
            raise block.error("R", "mixed radius and IJK format for arc")
        if not has_r and not has_ijk:
            raise block.error(key, "R, I, J, K words all missing for arc (no centre, no radius)")
        if wrong in words:
            raise block.error(wrong, f"{wrong} word given for arc in {PLANE_NAMES[plane]} "
                                     f"plane ({plane})")
        turns = 1
        if "P" in words:
            value = words["P"]
            turns = round(value)
            if abs(value - turns) > 1e-9:
                raise block.error("P", "P value not an integer with G2 or G3")
            if turns < 1:
                raise block.error("P", "P value should be 1 or greater with G2 or G3")
        if not self.feed_mm_min:
            raise self._zero_feed(block, "an arc")
        start = (self.x, self.y, self.z)
        end = self._target(block)
        scale = self.scale
        s1, s2 = start[first], start[second]
        e1, e2 = end[first], end[second]
        centre = [NAN, NAN, NAN]
        try:
            if has_r:
                c1, c2 = self.arc_r(s1, s2, e1, e2, words["R"] * scale, clockwise)
            else:
                c1, c2 = self.arc_ijk(s1, s2, e1, e2, words.get(off1, 0.0) * scale,
                                      words.get(off2, 0.0) * scale)
        except ArcProblem as problem:
            raise self._arc_error(block, "R" if problem.at_r else key, str(problem)) from None
        centre[first], centre[second], centre[normal] = c1, c2, start[normal]
        self._arc = (vec(*centre), clockwise, turns)
        self._set(*end)
        self._moved = True

    def _arc_letters(self) -> tuple[str, str]:
        first, second, _ = PLANE_AXES[self.plane]
        return AXES[first], AXES[second]

    def arc_ijk(self, s1: float, s2: float, e1: float, e2: float, i_mm: float,
                j_mm: float) -> tuple[float, float]:
        """The centre of an IJK arc in the current plane (raises ArcProblem)."""
        return arc_ijk((s1, s2), (e1, e2), (i_mm, j_mm), absolute=self.arc_distance == "G90.1",
                       units=self.units, scale=self.scale, letters=self._arc_letters())

    def arc_r(self, s1: float, s2: float, e1: float, e2: float, radius: float,
              clockwise: bool) -> tuple[float, float]:
        """The centre of an R arc in the current plane (raises ArcProblem)."""
        return arc_r((s1, s2), (e1, e2), radius, clockwise, units=self.units, scale=self.scale)

    def _arc_error(self, block: Block, key: str, message: str) -> InputError:
        col, _ = block.where(key)
        return InputError(f"{quote(block.text.strip())}: {message}", file=self.name,
                          line=block.line, col=col)

    def cmd_G5_2(self, block: Block, code: int) -> None:
        """G5.2 NURBS control points (:func:`subtraj.gcode.nurbs.control_point`)."""
        control_point(self, block, code)

    def cmd_G5_3(self, block: Block, code: int) -> None:
        """G5.3: the NURBS curve runs (:func:`subtraj.gcode.nurbs.end_nurbs`)."""
        end_nurbs(self, block, code)

    def cmd_cycle(self, block: Block, code: int) -> None:
        """Canned cycles G73/G74/G81-G89 (:func:`subtraj.gcode.cycles.canned_cycle`)."""
        canned_cycle(self, block, code)

    # -------------------------------------------------- non-modal handlers
    def cmd_nothing(self, block: Block, code: int) -> None:
        """G28.1/G30.1 (store a position), G53 (handled with the motion)."""

    def cmd_G4(self, block: Block, code: int) -> None:
        if "P" not in block.words:
            raise block.error("G40", "dwell time (P word) missing with G4")
        if block.words["P"] < 0:
            raise block.error("P", "negative dwell time with G4")
        self._dwell_s = block.words["P"]  # seconds, as LinuxCNC reads P

    def cmd_G10(self, block: Block, code: int) -> None:
        """Tool table / coordinate system data: the active offsets may change."""
        self._g10_checked(block)
        self._set(*_UNKNOWN)

    @staticmethod
    def _g10_checked(block: Block) -> None:
        """rs274ngc's checks of a G10 line: an L it knows, and a P."""
        if block.words.get("L") not in (1.0, 2.0, 10.0, 11.0, 20.0):
            raise block.error("G100", "G10 needs L1, L2, L10, L11 or L20")
        if "P" not in block.words:
            raise block.error("G100", "G10 needs a P word")

    def cmd_G28(self, block: Block, code: int) -> None:
        """G28/G30: through the named point (rapid) to the stored home, which we don't know."""
        words = block.words
        self._moved = True
        if not self._axes_named(block):
            self._set(*_UNKNOWN)
            return
        through = self._target(block)
        self._set(*(NAN if letter in words else value
                    for letter, value in zip(AXES, through, strict=True)))

    def cmd_G52(self, block: Block, code: int) -> None:
        if not self._axes_named(block):
            raise block.error("G520", "all axes missing with G52")
        words = block.words
        self._set(*(NAN if letter in words else value
                    for letter, value in zip(AXES, (self.x, self.y, self.z), strict=True)))

    def cmd_G92(self, block: Block, code: int) -> None:
        """The named axes become the given values (absolute, whatever G90/G91)."""
        if not self._axes_named(block):
            raise block.error("G920", "all axes missing with G92")
        words = block.words
        scale = self.scale
        self._set(*(words[letter] * scale if letter in words else value
                    for letter, value in zip(AXES, (self.x, self.y, self.z), strict=True)))

    def cmd_forget(self, block: Block, code: int) -> None:
        """G92.1/G92.2/G92.3: the G92 offset changes to one we don't know."""
        self._set(*_UNKNOWN)

