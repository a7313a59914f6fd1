"""A line read by the language reader as the interpreter's :class:`~subtraj.gcode.lexer.Block`:
evaluated numbers in place of expressions, G and M codes checked as LinuxCNC reads them,
polar words as the X and Y words they move to, and the columns of every word kept for the
interpreter's errors.

A value only the machine knows (see :mod:`subtraj.gcode.language.expressions`) may stand in
an axis word (X Y Z A B C U V W), an arc's I J K R or S: it goes to the interpreter as NaN
(the axis is then unknown, as after a probe move) and the line is written back as it is.
Anywhere else (F, P, a G or M code, ...) subtraj cannot follow the program and refuses it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from subtraj.core.errors import InputError, quote
from subtraj.gcode.codes import AXIS_USERS_0, CYCLES, G_GROUP
from subtraj.gcode.language.expressions import Value
from subtraj.gcode.language.items import Items, Word, integer
from subtraj.gcode.language.polar import PolarProblem, polar_cycle_xy, polar_xy
from subtraj.gcode.lexer import Block

__all__ = ["block_of", "UNKNOWN_ALLOWED", "PolarState"]

#: Words that may hold a value only the machine knows.
UNKNOWN_ALLOWED = frozenset("XYZABCUVWIJKRS")
MM_PER_INCH = 25.4


@dataclass(frozen=True)
class PolarState:
    """What a polar move needs of the interpreter before the line: plane, distance mode,
    units (mm per program unit), the position (mm, NaN unknown) and the motion mode."""

    plane: str
    incremental: bool
    scale: float
    x_mm: float
    y_mm: float
    motion: int | None


def _g_code(value: float, word: Word, at: _Where) -> int:
    """A G word's code in tenths, as LinuxCNC's read_g rounds and checks it."""
    tenths = 10.0 * value
    if not math.isfinite(tenths):
        raise at(word.col, word.text, "G code out of range")
    code = math.floor(tenths)
    if tenths - code > 0.999:
        code = math.ceil(tenths)
    elif tenths - code > 0.001:
        raise at(word.col, word.text, "G code out of range")
    if code > 999:
        raise at(word.col, word.text, "G code out of range")
    if code < 0:
        raise at(word.col, word.text, "negative G code used")
    return int(code)


def _m_code(value: float, word: Word, at: _Where) -> int:
    """An M word's code in tenths: an integer 0-199, as LinuxCNC's read_m checks it."""
    number = integer(value)
    if number is None:
        raise at(word.col, word.text, "non integer value for integer")
    if number < 0:
        raise at(word.col, word.text, "negative M code used")
    if number > 199:
        raise at(word.col, word.text, "M code greater than 199")
    return number * 10


class _Spans(dict[str, tuple[int, str]]):
    """A block's word columns and texts (:meth:`~subtraj.gcode.lexer.Block.where`), found
    on the first look (only errors look)."""

    def __init__(self) -> None:
        super().__init__()
        self.words: list[tuple[str, Word]] = []
        self.polar: tuple[int, str] | None = None

    def get(self, key: str, default: object = None) -> object:  # type: ignore[override]
        if self.words:
            for name, word in self.words:
                if name[0] in "GM":
                    self.setdefault(name, (word.col, word.text))
                else:
                    self[name] = (word.col, word.text)
            self.words = []
            if self.polar is not None:
                self["X"] = self["Y"] = self.polar
        return super().get(key, default)


class _Where:
    """Errors of one line."""

    def __init__(self, name: str, line: int) -> None:
        self.name = name
        self.line = line

    def __call__(self, col: int, text: str, message: str) -> InputError:
        return InputError(f"{quote(text)}: {message}", file=self.name, line=self.line, col=col)


def block_of(raw: str, items: Items, *, line: int, name: str, delete: bool,
             number: int | None, polar: PolarState | None) -> tuple[Block, bool]:
    """The block of an evaluated line (``raw``: its text, line ``line`` of ``name``) and
    whether a value only the machine knows is in it.  polar : the interpreter's state,
    where the line has polar words."""
    at = _Where(name, line)
    block = Block(line, raw, name)
    spans = _Spans()
    unknown = False
    for letter, value, word in items.words:
        if value is None and letter not in UNKNOWN_ALLOWED:
            raise at(word.col, word.text, f"the {letter} word is a value only the machine "
                     "knows (a probe result, a HAL pin, an offset): subtraj cannot follow "
                     "the program from here")
        if letter == "G":
            assert value is not None
            code = _g_code(value, word, at)
            block.g.append(code)
            spans.words.append((f"G{code}", word))
        elif letter == "M":
            assert value is not None
            code = _m_code(value, word, at)
            block.m.append(code)
            spans.words.append((f"M{code}", word))
        else:
            if value is None:
                unknown = True
                value = math.nan
            block.words[letter] = value
            spans.words.append((letter, word))
    block.comments = items.comments
    block.active = items.active
    block.block_delete = delete
    block.number = number
    if items.radius is not None or items.theta is not None:
        assert polar is not None
        unknown = _polar(block, items, polar, spans, at) or unknown
    block.set_spans(spans)
    return block, unknown


def _polar(block: Block, items: Items, state: PolarState, spans: _Spans,
           at: _Where) -> bool:
    """Put the X and Y words of the line's polar words in ``block``; whether only the
    machine knows them."""
    first = items.radius if items.radius is not None else items.theta
    assert first is not None

    def refuse(message: str) -> InputError:
        return at(first[1].col, first[1].text, message)

    groups = {G_GROUP.get(code): code for code in block.g}
    if state.plane != "G17":
        raise refuse("cannot use polar coordinate except in G17 plane")
    for letter in "XY":
        if letter in block.words:
            raise refuse(f"cannot specify both polar coordinate and {letter} word")
    if groups.get(0) == 530:
        raise refuse("cannot use polar coordinates with G53")
    if groups.get(0) in AXIS_USERS_0:
        raise refuse("polar coordinates can only be used for motion")
    incremental = state.incremental if 3 not in groups else groups[3] == 910
    motion = groups.get(1, state.motion)
    scale = state.scale if 6 not in groups else (MM_PER_INCH if groups[6] == 200 else 1.0)
    x, y = state.x_mm / scale, state.y_mm / scale
    if 60 in block.m or 12 in groups:  # the tool change or offsets decide where it is
        x = y = math.nan
    radius: Value | bool = False if items.radius is None else items.radius[0]
    theta: Value | bool = False if items.theta is None else items.theta[0]
    repeats = block.words.get("L", 1.0)
    try:
        if incremental and motion in CYCLES and repeats == repeats and repeats >= 1:
            px, py, block.holes = polar_cycle_xy(radius, theta, x=x, y=y,
                                                 repeats=round(repeats))
        else:
            px, py = polar_xy(radius, theta, x=x, y=y, incremental=incremental)
    except PolarProblem as problem:
        raise refuse(str(problem)) from None
    block.words["X"], block.words["Y"] = px, py
    spans.polar = (first[1].col, " ".join(w[1].text for w in (items.radius, items.theta) if w))
    return radius is None or theta is None
