"""The language stage: the rs274ngc language evaluated in front of the interpreter.

Plain lines outside any O-word block go to the interpreter's own paths unchanged (its fast
paths included), a chunk at a time: a program without parameters, expressions, O-words or
polar words costs one look at each chunk's error column.  Every other line is read here
(:mod:`~subtraj.gcode.language.reader`), its values evaluated, and the interpreter
(:class:`~subtraj.gcode.machine.Machine`) runs the block of numbers it makes.  Each input
line still gives exactly one event, in order:

* a move outside any O-word block whose words use parameters or expressions is a move like
  any other: its values are known, and it may be smoothed;
* a line that assigns a parameter is written back as it is (the lines after it read it);
* every line of a ``sub``, ``if``, loop body (and the O-word lines themselves) is written
  back as it is: one text runs as often as the block runs.  It is run all the same, as
  LinuxCNC runs it (a loop as often as it loops, a sub when it is called), so that the tool
  position and the modal state after the block are known;
* a value only the machine knows (a probe result, a HAL pin, an offset kept by the
  controller) makes the axes it reaches unknown, and the line is written back as it is.

For an output that streams every motion (``every_motion``: a servo table) the events say
what each line did rather than what is written back: a move inside a block is a move like
any other (a feed move a :class:`~subtraj.gcode.events.Feed`, which may be smoothed); each
line run again from the kept lines (a loop's next turn, a sub's call) gives its own event
after the O-word line that ran it, ``again`` (a Feed, or a Passthrough with its motion);
O-word lines, lines that only assign parameters and lines that do not run are
``acts=False`` (no event on a table), and move nothing.

The lines of subs and loops are kept in a :class:`~subtraj.gcode.language.store.LineStore`
as they stream by, and read from there when the program runs them again.  A program that
goes on running kept lines (an endless loop: LinuxCNC would never end it either) is stopped
after :data:`MAX_REPEATED_LINES` lines run again for one input line.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from subtraj.core.errors import InputError
from subtraj.gcode import lex_kernel as k
from subtraj.gcode.codes import code_name
from subtraj.gcode.events import BatchedEvent, Event, Feed, Passthrough
from subtraj.gcode.language.blocks import PolarState, block_of
from subtraj.gcode.language.control import Control, OWord, Position, read_oword
from subtraj.gcode.language.expressions import Value
from subtraj.gcode.language.items import Compiled, Items, LineError, evaluate_items
from subtraj.gcode.language.parameters import READ_ONLY, Parameters
from subtraj.gcode.language.reader import LineCache
from subtraj.gcode.language.store import LineStore
from subtraj.gcode.lexer import Block, Chunk

if TYPE_CHECKING:
    from subtraj.gcode.machine import Machine

__all__ = ["Stage", "LANGUAGE_ERRORS", "MAX_REPEATED_LINES", "IN_BLOCK", "ASSIGNS",
           "MACHINE_VALUE"]

#: The lexer's refusals that are the language: lines read by this stage.
LANGUAGE_ERRORS = (k.ERR_O_WORD, k.ERR_PARAMETER, k.ERR_EXPRESSION, k.ERR_POLAR_DISTANCE,
                   k.ERR_POLAR_ANGLE)
_LANGUAGE = frozenset(LANGUAGE_ERRORS)
#: What LinuxCNC still refuses in a line it skips (its comments, its length), and the
#: control bytes subtraj refuses anywhere.
_SKIPPED_ERRORS = frozenset({k.ERR_UNCLOSED_COMMENT, k.ERR_NESTED_COMMENT,
                             k.ERR_COMMENT_CONTROL, k.ERR_CONTROL, k.ERR_LINE_TOO_LONG})
#: Lines run again from the store (loops, calls) for one input line before the program is
#: taken for an endless loop.
MAX_REPEATED_LINES = 2_000_000

#: Why a feed move is written back as it is (the left-alone report).
IN_BLOCK = "inside an O-word block (sub, loop or if): its text runs as often as the block"
ASSIGNS = "a parameter assignment on the line"
MACHINE_VALUE = "it uses a value only the machine knows (a probe result, a HAL pin, an offset)"

_LOOPS = frozenset({"sub", "do", "while", "repeat"})
_NAN = math.nan

#: The interpreter's plain path: (machine, chunk, name, refused, start, stop) -> events.
PlainPath = Callable[["Machine", Chunk, str, "list[InputError] | None", int, int],
                     Iterator[BatchedEvent]]


@dataclass
class _Line:
    """A line as read: its O-word, or its items (None: a plain line for the lexer's
    block), or skipped (not read: LinuxCNC is skipping)."""

    skipped: bool = False
    word: OWord | None = None
    items: Items | None = None
    compiled: Compiled | None = None


class Stage:
    """The language stage of one program run (see the module doc).

    machine : the interpreter; plain : its plain path for runs of plain lines; refused :
    None, the first error is raised; a list, errors are appended and the line is dropped
    (the control flow starts again from the main program); every_motion : the events of an
    output that streams every motion (see the module doc)."""

    def __init__(self, machine: Machine, *, name: str, plain: PlainPath,
                 refused: list[InputError] | None = None, every_motion: bool = False) -> None:
        self.machine = machine
        self.every_motion = every_motion
        self.name = name
        self.plain = plain
        self.refused = refused
        self.parameters = Parameters(self._system, self._position)
        self.control = Control(self.parameters, name)
        self.store = LineStore()
        self.lines = LineCache()
        self.blocks: list[tuple[str, str]] = []  # the O-word blocks open in the text
        self.number = 0  # the line being read
        self.budget = MAX_REPEATED_LINES

    # ------------------------------------------------------------ the input
    def events(self, chunks: Iterable[Chunk]) -> Iterator[BatchedEvent]:
        """One event per line of ``chunks`` (consecutive, from line 1)."""
        last = 0
        try:
            for chunk in chunks:
                yield from self._chunk(chunk)
                last = chunk.first_line + len(chunk) - 1
            try:
                self.control.end_of_input(last)
            except InputError as err:
                if self.refused is None:
                    raise
                self.refused.append(err)
        finally:
            self.store.close()

    def _at_top(self) -> bool:
        control = self.control
        return not self.blocks and control.skipping is None and not control.defining_sub

    def _chunk(self, chunk: Chunk) -> Iterator[BatchedEvent]:
        errors = chunk.lines[:, k.L_ERROR]
        language: list[int] = []
        if errors.any():  # (a plain program's chunk has no error at all)
            language = np.flatnonzero(np.isin(errors, LANGUAGE_ERRORS)).tolist()
            bad = np.flatnonzero(errors == k.ERR_BAD_NUMBER).tolist()
            if bad:  # 'X-SIN[30]', 'X--1': values the lexer does not read
                language = sorted(language + [row for row in bad if _computed(chunk, row)])
        count = len(chunk)
        index = 0
        texts: list[str] | None = None
        while index < count:
            if self._at_top():
                found = bisect.bisect_left(language, index)
                stop = language[found] if found < len(language) else count
                if stop > index:
                    self.store.passed()
                    yield from self.plain(self.machine, chunk, self.name, self.refused, index,
                                          stop)
                    index = stop
                    continue
            if texts is None:
                texts = chunk.texts()
            event = self._live(chunk, index, texts[index])
            if event is not None:
                yield event
            if self.control.jump is not None:
                yield from self._jumps()
            index += 1

    # ------------------------------------------------------------ one line
    def _live(self, chunk: Chunk, index: int, text: str) -> Event | None:
        """The event of input line ``index`` of ``chunk`` (None: refused and counted)."""
        number = chunk.first_line + index
        machine = self.machine
        self.number = number
        try:
            if machine.ended:
                self.store.passed()
                return machine.after_end(text, number)
            opened = bool(self.blocks)
            skipping = self.control.skipping is not None
            line = self._read(chunk, index, text, number)
            kept_before = self._keeping()
            if line.word is not None:
                self._structure(line.word)
            if kept_before or self._keeping():
                offset = self.store.keep([text], number)[0]
                here = Position(offset, number)
                after = Position(offset + len(text) + 1, number + 1)
            else:
                self.store.passed()
                here, after = Position(None, number), Position(None, number + 1)
            in_block = opened or bool(self.blocks) or skipping
            return self._run(chunk, index, text, line, here, after, in_block)
        except InputError as err:
            self._refuse(err)
            return None

    def _refuse(self, err: InputError) -> None:
        """A line refused: raised, or counted (the control flow starts again from the main
        program)."""
        if self.refused is None:
            raise err
        self.refused.append(err)
        self.control.reset()

    def _jumps(self) -> Iterator[Event]:
        """Where the line just run jumped (a loop's end, a call): the kept lines the program
        runs from there until it comes back to the input (their events, for an output that
        streams every motion)."""
        self.budget = MAX_REPEATED_LINES
        try:
            yield from self._follow()
        except InputError as err:
            self._refuse(err)

    def _keeping(self) -> bool:
        """Lines are kept while a sub or a loop is open in the text."""
        return any(keyword in _LOOPS for keyword, _ in self.blocks)

    def _structure(self, word: OWord) -> None:
        """The O-word blocks open in the text, after O-word line ``word``."""
        keyword, label = word.keyword, word.label
        closes = {"endsub": "sub", "endwhile": "while", "endrepeat": "repeat", "endif": "if"}
        if keyword in ("sub", "do", "repeat", "if"):
            self.blocks.append((keyword, label))
        elif keyword == "while":
            if ("do", label) in self.blocks:
                self._close(("do", label))
            else:
                self.blocks.append((keyword, label))
        elif keyword in closes:
            self._close((closes[keyword], label))

    def _close(self, block: tuple[str, str]) -> None:
        if block in self.blocks:
            where = len(self.blocks) - 1 - self.blocks[::-1].index(block)
            del self.blocks[where:]

    def _read(self, chunk: Chunk, index: int, text: str, number: int) -> _Line:
        """Read line ``index`` of ``chunk`` as LinuxCNC reads it in the current state."""
        row = chunk.lines[index]
        error = int(row[k.L_ERROR])
        skipping = self.control.skipping is not None
        if error and error not in _LANGUAGE and not (error == k.ERR_BAD_NUMBER
                                                     and _computed(chunk, index)):
            if skipping and error not in _SKIPPED_ERRORS:
                return _Line(skipped=True)
            found = chunk.error(index, self.name)
            assert found is not None
            raise found
        if not error and not int(row[k.L_FLAGS]) & k.LF_PROGRAM:
            return _Line(skipped=skipping)
        compiled = self.lines.compile(text, name=self.name, line=number)
        try:
            if compiled.oline is not None:
                if compiled.delete:
                    raise LineError(compiled.oline.col, "an O-word on a '/' block-delete "
                                    "line: whether it runs depends on the operator")
                return _Line(word=read_oword(compiled.oline, self, self.control),
                             compiled=compiled)
            if compiled.prefix is not None:
                raise compiled.prefix  # the N word: read even while skipping
            if skipping:
                return _Line(skipped=True, compiled=compiled)
            return _Line(items=evaluate_items(compiled, self), compiled=compiled)
        except LineError as err:
            raise InputError(err.message, file=self.name, line=number, col=err.col) from None

    def _run(self, chunk: Chunk, index: int, text: str, line: _Line, here: Position,
             after: Position, in_block: bool) -> Event:
        """Run a read line; its event (written back as it is where ``in_block``)."""
        machine = self.machine
        if line.word is not None:  # may run moves: the writer's path mode goes back first
            self._oword(line, here, after)
            if self.every_motion:
                return self._quiet(here.line, text)
            return self._verbatim(here.line, text, (), "")
        if line.skipped:
            self._unsure_of(chunk, index, line, here.line)
            if self.every_motion:
                return self._quiet(here.line, text)
            codes, feed = _codes_of(chunk, index)
            return self._verbatim(here.line, text, codes, IN_BLOCK if feed else "")
        event, block, assigns, unknown = self._execute(chunk, index, line)
        if self.every_motion:  # what it did, inside a block or not
            if isinstance(event, Feed) or _acts(block, assigns):
                return event
            return replace(event, acts=False)
        if isinstance(event, Feed):
            reason = IN_BLOCK if in_block else ASSIGNS if assigns else \
                MACHINE_VALUE if unknown else None
            if reason is None:
                return event
            motion = True
        elif in_block or (unknown and event.motion):  # a feed move's reason: its values
            reason = MACHINE_VALUE if unknown and event.reason else event.reason
            motion = True
        else:
            return event
        return Passthrough(event.line, event.text, machine.position(), machine.modal, motion,
                        codes=_codes(block), reason=reason)

    def _oword(self, line: _Line, here: Position, after: Position) -> None:
        """Run an O-word line; an if on a value only the machine knows that ends here makes
        what its branches could change unknown."""
        word, control = line.word, self.control
        assert word is not None
        unsure = control.unsure
        if unsure is not None and word.name != unsure.name:
            assert line.compiled is not None
            unsure.language(line.compiled, here.line, word.keyword, word.label, word.col)
        control.oword(word, here, after)
        settled = control.settled
        if settled is not None:
            control.settled = None
            if settled.moves:
                self.machine.forget(motion=settled.motion, retract=settled.retract)
            for index in settled.numbered:
                self.parameters.set_numbered(index, None)
            for name in settled.named:
                self.parameters.set_named(name, None)

    def _unsure_of(self, chunk: Chunk, index: int, line: _Line, number: int) -> None:
        """A skipped line, in the branches of an if on a value only the machine knows."""
        unsure = self.control.unsure
        if unsure is not None:
            if line.compiled is None:
                unsure.plain(chunk, index)
            else:
                unsure.language(line.compiled, number)

    def _quiet(self, number: int, text: str) -> Passthrough:
        """An O-word line or a line that does not run, for an output that streams every
        motion: no motion of its own, no event."""
        machine = self.machine
        return Passthrough(number, text, machine.position(), machine.modal, False, codes=(),
                           acts=False)

    def _verbatim(self, number: int, text: str, codes: tuple[str, ...],
                  reason: str) -> Passthrough:
        """A line of a block or an O-word line: written back as it is; it may run moves
        (a call, a loop), so it counts as moving the tool for the writer."""
        machine = self.machine
        return Passthrough(number, text, machine.position(), machine.modal, True, codes=codes,
                        reason=reason)

    def _execute(self, chunk: Chunk, index: int, line: _Line
                 ) -> tuple[Event, Block, bool, bool]:
        """Execute a line that is not an O-word line: (its event, its block, whether it
        assigns parameters, whether a value only the machine knows is in it)."""
        machine = self.machine
        if line.items is None:
            block = chunk.block(index, self.name)
            return machine.step(block), block, False, False
        items, compiled = line.items, line.compiled
        assert compiled is not None
        polar = None
        if items.radius is not None or items.theta is not None:
            polar = PolarState(machine.plane, machine.distance == "G91", machine.scale,
                               machine.x, machine.y, machine.motion)
        block, unknown = block_of(chunk.texts()[index], items, line=chunk.first_line + index,
                                  name=self.name, delete=compiled.delete,
                                  number=compiled.number, polar=polar)
        parameters = self.parameters
        settings = items.settings
        for target, value in [s for s in settings if isinstance(s[0], int)] + \
                [s for s in settings if isinstance(s[0], str)]:
            if compiled.delete:
                value = None  # whether it runs is the operator's switch
            if isinstance(target, int):
                parameters.set_numbered(target, value)
            else:
                parameters.set_named(target, value)
        return machine.step(block), block, bool(settings), unknown

    # ------------------------------------------------------------ kept lines
    def _follow(self) -> Iterator[Event]:
        """Run kept lines from where the control flow jumped, until it comes back to the
        input line after the current one (their events: :meth:`_run_kept`)."""
        control = self.control
        while control.jump is not None:
            jump, control.jump = control.jump, None
            if jump.offset is None or jump.offset >= self.store.size:
                self._back_to_input(jump)
                return
            yield from self._run_kept(jump)

    def _back_to_input(self, jump: Position) -> None:
        following = self.number + 1
        if jump.line != following or (jump.offset is not None and self.store.live != following):
            raise InputError(f"the program jumps to line {jump.line}, which subtraj did not "
                             "keep (an O-word label used out of its block?)", file=self.name,
                             line=self.number, col=1)

    def _run_kept(self, start: Position) -> Iterator[Event]:
        """Run kept lines from ``start`` until a jump leaves the store (or the program
        ends); for an output that streams every motion, the event of each line that acts
        (``again``)."""
        assert start.offset is not None
        offset, number = start.offset, start.line
        control, machine, store = self.control, self.machine, self.store
        live_line = self.number
        try:
            while True:
                if offset >= store.size:
                    self.number = live_line
                    self._back_to_input(Position(offset, number))
                    return
                self.budget -= 1
                if self.budget < 0:
                    raise InputError(
                        f"more than {MAX_REPEATED_LINES:,} lines run again in loops and "
                        f"subroutines for line {live_line} (an endless loop?): subtraj stops "
                        "here", file=self.name, line=number, col=1)
                chunk, index, following = store.line_at(offset, number)
                text = chunk.texts()[index]
                self.number = number
                line = self._read(chunk, index, text, number)
                if line.word is not None:
                    self._oword(line, Position(offset, number), Position(following, number + 1))
                elif line.skipped:
                    self._unsure_of(chunk, index, line, number)
                else:
                    event, block, assigns, _ = self._execute(chunk, index, line)
                    if self.every_motion and (isinstance(event, Feed) or (
                            _acts(block, assigns) and (event.motion or event.text.strip()))):
                        yield event if isinstance(event, Feed) else replace(event, again=True)
                if machine.ended:
                    return
                jump = control.jump
                if jump is not None:
                    control.jump = None
                    if jump.offset is None or jump.offset >= store.size:
                        self.number = live_line
                        self._back_to_input(jump)
                        return
                    offset, number = jump.offset, jump.line
                else:
                    if following < store.size and not store.follows(following):
                        self.number = live_line
                        self._back_to_input(Position(following, number + 1))
                    offset, number = following, number + 1
        finally:
            self.number = live_line

    # ------------------------------------------------------------ the scope
    def read_numbered(self, index: int) -> Value:
        return self.parameters.numbered(index)

    def read_named(self, name: str) -> tuple[bool | None, Value]:
        return self.parameters.named(name)

    def assignable(self, index: int) -> bool:
        return index not in READ_ONLY

    def add_named(self, name: str) -> None:
        if self.parameters.predefined(name) or name.startswith(("_hal[", "_ini[")):
            raise InputError(f"cannot assign to read-only parameter #<{name}>",
                             file=self.name, line=self.number, col=1)
        self.parameters.add_named(name)

    @property
    def defining_sub(self) -> bool:
        return self.control.defining_sub

    def _position(self, axis: int) -> Value:
        """``#5420 + axis``: the position in program units (None: unknown)."""
        machine = self.machine
        if axis < 3:
            value = (machine.x, machine.y, machine.z)[axis] / machine.scale
        else:
            letter = "ABCUVW"[axis - 3]
            value = machine.extra.values[letter]
            if axis >= 6:
                value /= machine.scale
        return None if value != value else value

    def _system(self, name: str) -> tuple[bool, Value]:
        """(whether ``name`` is a predefined named parameter, its value)."""
        machine, control = self.machine, self.control
        axis = _AXES.get(name)
        if axis is not None:
            return True, self._position(axis)
        if name in _FIXED:
            return True, _FIXED[name]
        if name in _MACHINE_ONLY:
            return True, None
        if name == "_line":
            return True, float(self.number)
        if name == "_motion_mode":
            motion = machine.motion
            return True, 800.0 if motion is None else None if motion < 0 else float(motion)
        if name == "_plane":
            return True, {"G17": 170.0, "G18": 180.0, "G19": 190.0}[machine.plane]
        flags = {"_metric": machine.units == "G21", "_imperial": machine.units == "G20",
                 "_absolute": machine.distance == "G90",
                 "_incremental": machine.distance == "G91",
                 "_ijk_absolute_mode": machine.arc_distance == "G90.1"}
        if name in flags:
            return True, float(flags[name])
        if name in ("_retract_r_plane", "_retract_old_z"):
            to_r = machine.retract_to_r
            return True, None if to_r is None else float(to_r == (name == "_retract_r_plane"))
        if name == "_feed":
            feed = machine.feed_mm_min
            return True, 0.0 if feed is None else feed / machine.scale
        if name == "_value":
            return True, control.returned[0]
        if name == "_value_returned":
            return True, float(control.returned[1])
        if name == "_call_level":
            return True, float(control.level)
        return False, None


_AXES = {f"_{letter}": axis for axis, letter in enumerate("xyzabcuvw")}
#: Predefined values that never change here (G93, G95, G96, G7, cutter compensation and
#: remapping are not read by subtraj).
_FIXED: dict[str, Value] = {
    "_ccomp": 400.0, "_inverse_time": 0.0, "_units_per_minute": 1.0, "_units_per_rev": 0.0,
    "_spindle_rpm_mode": 1.0, "_spindle_css_mode": 0.0, "_lathe_diameter_mode": 0.0,
    "_lathe_radius_mode": 1.0, "_remap_level": 0.0,
    "_task": 1.0,  # the converted program runs in the machine's task, not in a preview
}
#: Predefined values only the machine knows.
_MACHINE_ONLY = frozenset({
    "_vmajor", "_vminor", "_metric_machine", "_coord_system", "_tool_offset", "_spindle_on",
    "_spindle_cw", "_mist", "_flood", "_speed_override", "_feed_override", "_adaptive_feed",
    "_feed_hold", "_rpm", "_current_tool", "_current_pocket", "_selected_pocket",
    "_selected_tool", "_abs_x", "_abs_y", "_abs_z", "_abs_a", "_abs_b", "_abs_c",
})


def _computed(chunk: Chunk, index: int) -> bool:
    """Whether the word the lexer found no number in (line ``index``) holds a value it
    does not read: a function (``X SIN[30]``) or a sign before a sign or an expression
    (``X--1``, ``X-[1]``)."""
    row = chunk.lines[index]
    text = chunk.source[int(row[k.L_ERROR_START]) + 1:int(row[k.L_END])].lstrip(" \t")
    if text[:1] in ("+", "-"):
        text = text[1:].lstrip(" \t")
        return text[:1] in ("+", "-", "[", "#") or text[:1].isalpha()
    return text[:1].isalpha()


def _acts(block: Block, assigns: bool) -> bool:
    """Whether an executed line acts on the machine: all but a line that only assigns
    parameters (no word, code or comment besides)."""
    return not (assigns and block.empty and not block.comments)


def _codes(block: Block) -> tuple[str, ...]:
    return tuple(code_name("G", code) for code in block.g) + tuple(
        code_name("M", code) for code in block.m)


def _codes_of(chunk: Chunk, index: int) -> tuple[tuple[str, ...], bool]:
    """The G and M codes the lexer read on line ``index`` of ``chunk`` (up to an error),
    and whether the line looks like a feed move (an axis word or G1-G3, no G0)."""
    row = chunk.lines[index]
    first, count = int(row[k.L_FIRST_WORD]), int(row[k.L_WORDS])
    letters = chunk.words[first:first + count, k.W_LETTER].tolist()
    values = chunk.values[first:first + count].tolist()
    g = [round(v * 10) for letter, v in zip(letters, values, strict=True)
         if letter == 71 and v == v]
    m = [round(v * 10) for letter, v in zip(letters, values, strict=True)
         if letter == 77 and v == v]
    feed = 0 not in g and (any(code in (10, 20, 30) for code in g)
                           or any(chr(letter) in "XYZABCUVW" for letter in letters))
    return tuple(code_name("G", c) for c in g) + tuple(code_name("M", c) for c in m), feed
