"""The parts of a compiled line of the rs274ngc language and their evaluation.

A line is compiled once (:mod:`subtraj.gcode.language.reader`) into :class:`Compiled`: its
block delete and N number, and either its O-word part (:class:`OLine`) or its items
(:class:`Word`, :class:`Setting`, and a final :class:`LineError` where the compiler could not
read on).  Values are :data:`Node` closures over a :class:`Scope` (the parameters);
:func:`evaluate_items` evaluates the items in line order, as LinuxCNC reads them.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

from subtraj.gcode.language.expressions import Value
from subtraj.gcode.language.text import LineText

__all__ = ["Scope", "Node", "LineError", "Word", "Setting", "Items", "OLine", "Compiled",
           "integer", "evaluate_items"]


class Scope(Protocol):
    """What a line is evaluated against (the parameters and the O-word state)."""

    def read_numbered(self, index: int) -> Value: ...

    def read_named(self, name: str) -> tuple[bool | None, Value]: ...

    def assignable(self, index: int) -> bool: ...

    def add_named(self, name: str) -> None: ...

    @property
    def defining_sub(self) -> bool: ...


#: A compiled value: evaluated against a scope.
Node = Callable[[Scope], Value]


class LineError(Exception):
    """An error of a line at ``col`` (1-based, as written)."""

    def __init__(self, col: int, message: str) -> None:
        super().__init__(message)
        self.col = col
        self.message = message


class Word:
    """A word: upper-case letter, value (a float, or a node to evaluate), and where it is
    (its 1-based column and text as written, found when asked: for errors)."""

    __slots__ = ("letter", "value", "_line", "_start", "_stop")

    def __init__(self, letter: str, value: float | Node, line: LineText, start: int,
                 stop: int) -> None:
        self.letter = letter
        self.value = value
        self._line = line
        self._start = start
        self._stop = stop

    @property
    def col(self) -> int:
        return self._line.col(self._start)

    @property
    def text(self) -> str:
        return self._line.written(self._start, self._stop)


@dataclass(frozen=True)
class Setting:
    """``#target = value``: target an int, a node (``#[expr]=``) or a str (named, as
    reduced)."""

    target: int | str | Node
    value: Node
    col: int


@dataclass
class Items:
    """A line that is not an O-word line, evaluated: words (letter, value: None only the
    machine knows it, the word), settings (target, value), comments, active, polar words
    (value, the word; None: not given)."""

    words: list[tuple[str, Value, Word]] = field(default_factory=list)
    settings: list[tuple[int | str, Value]] = field(default_factory=list)
    comments: list[str] = field(default_factory=list)
    active: bool = False
    radius: tuple[Value, Word] | None = None  # '@'
    theta: tuple[Value, Word] | None = None  # '^'


@dataclass(frozen=True)
class OLine:
    """An O-word line, compiled: the label (a name, or a node for ``o[expr]``), keyword
    ('' for a bare ``O123``), column; the condition or count, the call arguments, the
    return value (nodes, None where not given); ``fail``: an error met reading the rest
    (raised where LinuxCNC reads that far); ``trailing``: text after the O-word that is
    not a comment (an error where LinuxCNC checks it: when not skipping)."""

    label: str | Node
    keyword: str
    col: int
    test: Node | None = None
    arguments: tuple[Node, ...] = ()
    returned: Node | None = None
    fail: LineError | None = None
    trailing: LineError | None = None


@dataclass(frozen=True)
class Compiled:
    """One line, compiled: block delete, N number, and its O-word part or its items
    (words, settings, comments, polar words, a final LineError)."""

    delete: bool
    number: int | None
    oline: OLine | None
    items: tuple[object, ...]
    comments: tuple[str, ...] = ()
    active: bool = False
    prefix: LineError | None = None  # a bad N word: LinuxCNC reads it even when skipping


def integer(value: float) -> int | None:
    """``value`` as the integer it is within 0.0001 of (None: not close to one), as
    LinuxCNC's read_integer_value rounds."""
    low = math.floor(value)
    if value - low > 0.9999:
        return int(math.ceil(value))
    if value - low > 0.0001:
        return None
    return int(low)



def evaluate_items(compiled: Compiled, scope: Scope) -> Items:
    """The items of a compiled line that is not an O-word line, evaluated in line order
    (raises LineError)."""
    out = Items(comments=list(compiled.comments), active=compiled.active)
    words = out.words
    for item in compiled.items:
        if type(item) is Word:
            value = item.value
            result: Value = value if type(value) is float else value(scope)  # type: ignore[operator]
            if item.letter == "@":
                out.radius = (result, item)
            elif item.letter == "^":
                out.theta = (result, item)
            else:
                words.append((item.letter, result, item))
        elif type(item) is Setting:
            target = item.target
            if isinstance(target, str):
                scope.add_named(target)
            elif not isinstance(target, int):
                whole = target(scope)
                assert whole is not None
                target = int(whole)
            if isinstance(target, int) and not scope.assignable(target):
                raise LineError(item.col, f"parameter #{target} is read-only")
            out.settings.append((target, item.value(scope)))
        else:
            assert isinstance(item, LineError)
            raise item
    return out
