"""Reading one line of the rs274ngc language as LinuxCNC 2.9 reads it, left to right,
evaluating as it goes: every parameter read and expression on a line is evaluated when the
line is read, before anything on it is executed, and its first error is the one LinuxCNC
meets first.

:class:`LineReader` reads a :class:`~subtraj.gcode.language.text.LineText` against a
:class:`Scope` (the parameters): :meth:`LineReader.items` the words, parameter settings,
comments and polar words of a line that is not an O-word line; :meth:`LineReader.value` and
:meth:`LineReader.expression` the values the O-word reader needs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol

from subtraj.core.errors import InputError, quote
from subtraj.gcode.lexer import ACTIVE_COMMENTS
from subtraj.gcode.language.expressions import (
    PRECEDENCE,
    Refusal,
    Value,
    atan,
    binary,
    checked,
    unary,
)
from subtraj.gcode.language.text import LineText

__all__ = ["Scope", "Word", "Setting", "Items", "LineReader", "WORD_LETTERS", "integer"]

#: The letters that start a word (N and O are read apart).
WORD_LETTERS = frozenset("abcdefghijklmpqrstuvwxyz")
_OPERATORS = ("**", "*", "/", "+", "-", "]", "and", "mod", "or", "xor", "eq", "ne", "ge",
              "gt", "le", "lt")
_FUNCTIONS = ("abs", "acos", "asin", "atan", "cos", "exp", "exists", "fix", "fup", "ln",
              "round", "sin", "sqrt", "tan")
_ACTIVE = tuple(key.replace(" ", "") for key in ACTIVE_COMMENTS)


class Scope(Protocol):
    """What a line reader reads parameters from (:class:`~.parameters.Parameters` and the
    O-word state)."""

    def read_numbered(self, index: int) -> Value: ...

    def read_named(self, name: str) -> tuple[bool | None, Value]: ...

    def assignable(self, index: int) -> bool: ...

    def add_named(self, name: str) -> None: ...

    @property
    def defining_sub(self) -> bool: ...


@dataclass
class Word:
    """A word: its upper-case letter, value (None: only the machine knows it), 1-based
    column and text as written."""

    letter: str
    value: Value
    col: int
    text: str


@dataclass
class Setting:
    """A parameter setting ``#target = value``: target is an int (numbered) or a str
    (named, as reduced)."""

    target: int | str
    value: Value
    col: int


@dataclass
class Items:
    """What a line that is not an O-word line holds, in line order per kind."""

    words: list[Word] = field(default_factory=list)
    settings: list[Setting] = field(default_factory=list)
    comments: list[str] = field(default_factory=list)
    active: bool = False
    radius: Word | None = None  # '@'
    theta: Word | None = None  # '^'


def integer(value: float) -> int | None:
    """``value`` as the integer it is within 0.0001 of (None: not close to one), as
    LinuxCNC's read_integer_value rounds."""
    low = math.floor(value)
    if value - low > 0.9999:
        return int(math.ceil(value))
    if value - low > 0.0001:
        return None
    return int(low)


class LineReader:
    """Reads values from one reduced line; ``pos`` is the index of the next character."""

    def __init__(self, text: LineText, scope: Scope) -> None:
        self.line = text
        self.text = text.text
        self.scope = scope
        self.pos = 0

    # ------------------------------------------------------------ errors
    def error(self, message: str, at: int | None = None) -> InputError:
        return self.line.error(self.pos if at is None else at, message)

    def _char(self, offset: int = 0) -> str:
        index = self.pos + offset
        return self.text[index] if index < len(self.text) else ""

    # ------------------------------------------------------------ values
    def value(self) -> Value:
        """A real value: a number, a parameter, a function, an expression, with a sign."""
        start = self.pos
        char, after = self._char(), self._char(1)
        if char == "" or char == ";":
            raise self.error("no characters found in reading real value")
        if char == "[":
            value = self.expression()
        elif char == "#":
            value = self.parameter()
        elif char in "+-" and after != "" and not after.isdigit() and after != ".":
            self.pos += 1
            value = self.value()
            if char == "-" and value is not None:
                value = -value
        elif "a" <= char <= "z":
            value = self.function()
        else:
            value = self.number()
        try:
            return checked(value)
        except Refusal as refusal:
            raise self.error(str(refusal), start) from None

    def number(self) -> float:
        """An explicit number: signs, then digits and points."""
        text, start = self.text, self.pos
        end = start
        while end < len(text) and text[end] in "+-":
            end += 1
        while end < len(text) and (text[end].isdigit() or text[end] == "."):
            end += 1
        written = text[start:end]
        body = written.lstrip("+-")
        signs = written[:len(written) - len(body)]
        if (len(signs) > 1 or not any(c.isdigit() for c in body) or body.count(".") > 1):
            shown = self.line.written(start, max(end, start + 1))
            raise self.error(f"bad number format: {quote(shown)}", start)
        self.pos = end
        return float(written)

    def integer_value(self) -> int | None:
        """A value that must be an integer (within 0.0001); None: only the machine knows."""
        start = self.pos
        value = self.value()
        if value is None:
            return None
        whole = integer(value)
        if whole is None:
            raise self.error("non integer value for integer", start)
        return whole

    def expression(self) -> Value:
        """``[ ... ]``, evaluated as LinuxCNC does: a value stack and an operator stack,
        operators of one precedence applied left to right."""
        assert self._char() == "["
        self.pos += 1
        values: list[Value] = [self.value()]
        operators: list[tuple[str, int]] = [self.operator()]
        while operators[0][0] != "]":
            values.append(self.value())
            operators.append(self.operator())
            while len(operators) > 1 and (PRECEDENCE[operators[-1][0]]
                                          <= PRECEDENCE[operators[-2][0]]):
                name, at = operators[-2]
                right = values.pop()
                try:
                    values[-1] = binary(name, values[-1], right)
                except Refusal as refusal:
                    raise self.error(str(refusal), at) from None
                last = operators.pop()
                operators[-1] = last
        return values[0]

    def operator(self) -> tuple[str, int]:
        """A binary operator or the closing ``]``, with its position."""
        start = self.pos
        for name in _OPERATORS:
            if self.text.startswith(name, start):
                self.pos += len(name)
                return name, start
        char = self._char()
        if char == "" or char == ";":
            raise self.error("unclosed expression", start)
        if char in "amoxengl":
            raise self.error(f"unknown operation name starting with {char.upper()}", start)
        raise self.error(f"unknown operation {quote(self.line.written(start, start + 1))}",
                         start)

    def function(self) -> Value:
        """A function of a bracketed argument (``ATAN[y]/[x]``, ``EXISTS[#<name>]``)."""
        start = self.pos
        name = next((f for f in _FUNCTIONS if self.text.startswith(f, start)), None)
        if name is None:
            raise self.error("unknown word where unary operation could be", start)
        self.pos += len(name)
        if self._char() != "[":
            raise self.error("left bracket missing after unary operation name")
        if name == "exists":
            return self.exists()
        argument = self.expression()
        if name == "atan":
            if self._char() != "/":
                raise self.error("slash missing after first atan argument")
            self.pos += 1
            if self._char() != "[":
                raise self.error("left bracket missing after slash with atan")
            return atan(argument, self.expression())
        try:
            return unary(name, argument)
        except Refusal as refusal:
            raise self.error(str(refusal), start) from None

    def exists(self) -> Value:
        """``EXISTS[#<name>]``: 1 if the named parameter exists, else 0."""
        self.pos += 1
        if self._char() != "#":
            raise self.error("expected # reading parameter")
        self.pos += 1
        if self._char() == "<":
            found, _ = self.scope.read_named(self.name())
            result: Value = None if found is None else float(found)
        else:
            index = self.integer_value()
            result = None if index is None else float(1 <= index < _MAX)
        if self._char() != "]":
            raise self.error("expected ] reading bracketed parameter")
        self.pos += 1
        return result

    def name(self) -> str:
        """``<name>`` (the reader is at the ``<``); its reduced text."""
        start = self.pos
        end = self.text.find(">", start + 1)
        if end < 0:
            raise self.error("named parameter not terminated", start)
        self.pos = end + 1
        return self.text[start + 1:end]

    def parameter(self) -> Value:
        """``#index``, ``##index``, ``#[expr]`` or ``#<name>``."""
        start = self.pos
        self.pos += 1
        if self._char() == "<":
            name = self.name()
            found, value = self.scope.read_named(name)
            if found is False:
                if self.scope.defining_sub:
                    return 0.0
                raise self.error(f"named parameter #<{name}> not defined", start)
            return value
        index = self.integer_value()
        if index is None:
            raise self.error("a parameter number only the machine knows: subtraj cannot tell "
                             "which parameter this is", start)
        if not 1 <= index < _MAX:
            raise self.error("parameter number out of range", start)
        return self.scope.read_numbered(index)

    # ------------------------------------------------------------ items
    def prefix(self) -> tuple[bool, int | None]:
        """The ``/`` block delete and the ``N`` line number that may open a line."""
        delete = self._char() == "/"
        if delete:
            self.pos += 1
        number = None
        if self._char() == "n":
            self.pos += 1
            start = self.pos
            while self._char().isdigit():
                self.pos += 1
            if self.pos == start:
                raise self.error("bad format unsigned integer (after N)", start - 1)
            number = int(self.text[start:self.pos])
            if self._char() == ".":  # N12.5: the fraction is read and dropped
                self.pos += 1
                start = self.pos
                while self._char().isdigit():
                    self.pos += 1
                if self.pos == start:
                    raise self.error("bad format unsigned integer (after N)", start - 1)
        return delete, number

    def items(self) -> Items:
        """The rest of a line that is not an O-word line: words, parameter settings,
        comments, polar words (``@`` distance, ``^`` angle)."""
        out = Items()
        seen: set[str] = set()
        text = self.text
        while self.pos < len(text):
            char = text[self.pos]
            start = self.pos
            if char == "(":
                end = text.index(")", start)
                out.comments.append(self.line.written(start + 1, end))
                out.active = out.active or _is_active(text[start + 1:end])
                self.pos = end + 1
            elif char == ";":
                out.comments.append(self.line.raw[self.line.col(start):])
                self.pos = len(text)
            elif char == "#":
                out.settings.append(self.setting())
            elif char in "@^":
                self.pos += 1
                word = Word(char, self.value(), self.line.col(start), "")
                word.text = self.line.written(start, self.pos)
                if char == "@":
                    out.radius = word
                else:
                    out.theta = word
            elif char in WORD_LETTERS:
                letter = char.upper()
                if letter in seen and letter not in "GM":
                    raise self.error(f"{quote(letter)}: more than one {letter} word on "
                                     "the line", start)
                self.pos += 1
                value = self.value()
                seen.add(letter)
                out.words.append(Word(letter, value, self.line.col(start),
                                      self.line.written(start, self.pos)))
            else:
                raise self.error(_bad_character(self.line.written(start, start + 1) or char),
                                 start)
        return out

    def setting(self) -> Setting:
        """``#index = value`` or ``#<name> = value``."""
        start = self.pos
        self.pos += 1
        target: int | str
        if self._char() == "<":
            target = self.name()
            self.scope.add_named(target)
        else:
            index = self.integer_value()
            if index is None:
                raise self.error("a parameter number only the machine knows: subtraj cannot "
                                 "tell which parameter this sets", start)
            if not 1 <= index < _MAX:
                raise self.error("parameter number out of range", start)
            if not self.scope.assignable(index):
                raise self.error(f"parameter #{index} is read-only", start)
            target = index
        if self._char() != "=":
            raise self.error("equal sign missing in parameter setting")
        self.pos += 1
        return Setting(target, self.value(), self.line.col(start))


_MAX = 5602


def _is_active(body: str) -> bool:
    """Whether a comment (as written) is one LinuxCNC acts on (MSG, DEBUG, ...)."""
    key = body.lstrip(" \t").replace(" ", "").upper()
    return key.startswith(_ACTIVE)


def _bad_character(char: str) -> str:
    code = ord(char[0])
    if code < 32 or code == 127:
        return f"control character {code:#04x} (binary data?)"
    if code > 127:
        return f"character {char[0]!r} ({code:#04x}) outside a comment (only ASCII there)"
    return f"bad character {char[0]!r}"
