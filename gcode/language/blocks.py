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

from subtraj.core.errors import InputError, quote
from subtraj.gcode.codes import AXIS_USERS_0, CYCLES, G_GROUP
from subtraj.gcode.language.polar import PolarProblem, polar_xy
from subtraj.gcode.language.reader import Items, Word, integer
from subtraj.gcode.language.text import LineText
from subtraj.gcode.lexer import Block

__all__ = ["block_of", "UNKNOWN_ALLOWED", "PolarState"]

#: Words that may hold a value only the machine knows.
UNKNOWN_ALLOWED = frozenset("XYZABCUVWIJKRS")
MM_PER_INCH = 25.4


class PolarState:
    """What a polar move needs of the interpreter before the line: plane, distance mode,
    units (mm per program unit), the position (mm, NaN unknown) and the motion mode."""

    __slots__ = ("plane", "incremental", "scale", "x_mm", "y_mm", "motion")

    def __init__(self, plane: str, incremental: bool, scale: float, x_mm: float,
                 y_mm: float, motion: int | None) -> None:
        self.plane = plane
        self.incremental = incremental
        self.scale = scale
        self.x_mm = x_mm
        self.y_mm = y_mm
        self.motion = motion


def _g_code(word: Word, text: LineText) -> int:
    """A G word's code in tenths, as LinuxCNC's read_g rounds and checks it."""
    assert word.value is not None
    tenths = 10.0 * word.value
    code = math.floor(tenths)
    if tenths - code > 0.999:
        code = math.ceil(tenths)
    elif tenths - code > 0.001:
        raise _at(word, text, "G code out of range")
    if code > 999:
        raise _at(word, text, "G code out of range")
    if code < 0:
        raise _at(word, text, "negative G code used")
    return int(code)


def _m_code(word: Word, text: LineText) -> int:
    """An M word's code in tenths: an integer 0-199, as LinuxCNC's read_m checks it."""
    assert word.value is not None
    number = integer(word.value)
    if number is None:
        raise _at(word, text, "non integer value for integer")
    if number < 0:
        raise _at(word, text, "negative M code used")
    if number > 199:
        raise _at(word, text, "M code greater than 199")
    return number * 10


def _at(word: Word, text: LineText, message: str) -> InputError:
    return InputError(f"{quote(word.text)}: {message}", file=text.name, line=text.line,
                      col=word.col)


def block_of(text: LineText, items: Items, *, delete: bool, number: int | None,
             polar: PolarState | None) -> tuple[Block, bool]:
    """The block of a read line and whether a value only the machine knows is in it.
    polar : the interpreter's state, where the line has polar words."""
    block = Block(text.line, text.raw, text.name)
    spans: dict[str, tuple[int, str]] = {}
    unknown = False
    for word in items.words:
        letter = word.letter
        if word.value is None and letter not in UNKNOWN_ALLOWED:
            raise _at(word, text, f"the {letter} word is a value only the machine knows (a "
                                  "probe result, a HAL pin, an offset): subtraj cannot "
                                  "follow the program from here")
        if letter == "G":
            code = _g_code(word, text)
            block.g.append(code)
            spans.setdefault(f"G{code}", (word.col, word.text))
        elif letter == "M":
            code = _m_code(word, text)
            block.m.append(code)
            spans.setdefault(f"M{code}", (word.col, word.text))
        else:
            value = word.value
            if value is None:
                unknown = True
                value = math.nan
            block.words[letter] = value
            spans[letter] = (word.col, word.text)
    block.comments = items.comments
    block.active = items.active
    block.block_delete = delete
    block.number = number
    if items.radius is not None or items.theta is not None:
        assert polar is not None
        unknown = _polar(block, items, text, polar, spans) or unknown
    block.set_spans(spans)
    return block, unknown


def _polar(block: Block, items: Items, text: LineText, state: PolarState,
           spans: dict[str, tuple[int, str]]) -> bool:
    """Put the X and Y words of the line's polar words in ``block``; whether only the
    machine knows them."""
    first = items.radius if items.radius is not None else items.theta
    assert first is not None

    def refuse(message: str) -> InputError:
        return _at(first, text, message)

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
    if incremental and motion in CYCLES:
        raise refuse("polar words in an incremental (G91) canned cycle are not supported")
    scale = state.scale if 6 not in groups else (MM_PER_INCH if groups[6] == 200 else 1.0)
    x, y = state.x_mm / scale, state.y_mm / scale
    if 60 in block.m or 12 in groups:  # the tool change or offsets decide where it is
        x = y = math.nan
    radius = False if items.radius is None else items.radius.value
    theta = False if items.theta is None else items.theta.value
    try:
        px, py = polar_xy(radius, theta, x=x, y=y, incremental=incremental)
    except PolarProblem as problem:
        raise refuse(str(problem)) from None
    block.words["X"], block.words["Y"] = px, py
    shown = (first.col, " ".join(w.text for w in (items.radius, items.theta) if w))
    spans["X"] = spans["Y"] = shown
    return radius is None or theta is None
