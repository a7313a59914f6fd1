"""Compiling one line of the rs274ngc language, read as LinuxCNC 2.9 reads it.

LinuxCNC evaluates a line as it reads it, left to right: every parameter read and
expression on a line is evaluated when the line is read, before anything on it is executed,
and its first error is the one met first.  Here a line is compiled once
(:func:`compile_line`; :class:`LineCache` keeps them by text, so a loop body is read once
however often it runs)
into items whose values are closures over the parameters (:mod:`~.items`, :mod:`~.nodes`);
:func:`~subtraj.gcode.language.items.evaluate_items` evaluates them in line order.  An item
the compiler could not read ends the line with its error, raised when the evaluation gets
there (so an error in an earlier value comes first).  Expressions become trees built with
LinuxCNC's precedence, evaluated in the order its value stack evaluates them.

The O-word part of a line (:class:`~subtraj.gcode.language.items.OLine`) is evaluated by
:func:`~subtraj.gcode.language.control.read_oword`, which evaluates only what LinuxCNC
evaluates in the control state it is in.
"""

from __future__ import annotations

import re

from subtraj.core.errors import quote
from subtraj.gcode.language.expressions import PRECEDENCE, UNARY, Refusal, Value, atan, checked
from subtraj.gcode.language.items import (
    Compiled,
    LineError,
    Node,
    OLine,
    Scope,
    Setting,
    Word,
)
from subtraj.gcode.language.nodes import (
    MAX_PARAMETER,
    binary_node,
    checked_index,
    checked_value,
    const,
    constant_of,
    index_of,
    label_of,
    setting_index,
)
from subtraj.gcode.language.text import LineText
from subtraj.gcode.lexer import ACTIVE_COMMENTS

__all__ = ["compile_line", "LineCache", "WORD_LETTERS", "CACHE_LINES", "KEYWORDS"]

#: The letters that start a word (N and O are read apart).
WORD_LETTERS = frozenset("abcdefghijklmpqrstuvwxyz")
#: Distinct line texts kept compiled.
CACHE_LINES = 4096
_OPERATORS = ("**", "*", "/", "+", "-", "]", "and", "mod", "or", "xor", "eq", "ne", "ge",
              "gt", "le", "lt")
_FUNCTIONS = ("abs", "acos", "asin", "atan", "cos", "exp", "exists", "fix", "fup", "ln",
              "round", "sin", "sqrt", "tan")
_ACTIVE = tuple(key.replace(" ", "") for key in ACTIVE_COMMENTS)
_NUMBER = re.compile(r"[+-]?([0-9.]*)")
_OPERATORS_BY_CHAR: dict[str, tuple[str, ...]] = {}
for _name in _OPERATORS:
    _OPERATORS_BY_CHAR[_name[0]] = (*_OPERATORS_BY_CHAR.get(_name[0], ()), _name)
#: O-word keywords in the order LinuxCNC tries them.
KEYWORDS = ("sub", "endsub", "call", "do", "while", "repeat", "if", "elseif", "else", "endif",
            "break", "continue", "endwhile", "endrepeat", "return")
_TESTED = ("while", "repeat", "if", "elseif")


# ------------------------------------------------------------------ compiling
def compile_line(raw: str, *, name: str, line: int) -> Compiled:
    """The compiled form of line ``raw`` (raises InputError for an unclosed or nested
    comment, with ``name`` and ``line``)."""
    return _Compiler(LineText(raw, name=name, line=line)).line()


class LineCache:
    """The compiled lines of one program run, by text (a compiled line depends on its text
    alone): at most :data:`CACHE_LINES` of them, the cache emptied when full."""

    def __init__(self) -> None:
        self._lines: dict[str, Compiled] = {}

    def compile(self, raw: str, *, name: str, line: int) -> Compiled:
        """:func:`compile_line`, once per text."""
        found = self._lines.get(raw)
        if found is None:
            found = compile_line(raw, name=name, line=line)
            if len(self._lines) >= CACHE_LINES:
                self._lines.clear()
            self._lines[raw] = found
        return found


class _Compiler:
    """Compiles one reduced line; ``pos`` is the index of the next character."""

    def __init__(self, text: LineText) -> None:
        self.line_text = text
        self.text = text.text
        self.pos = 0

    def _char(self, offset: int = 0) -> str:
        index = self.pos + offset
        return self.text[index] if index < len(self.text) else ""

    def error(self, message: str, at: int | None = None) -> LineError:
        return LineError(self.line_text.col(self.pos if at is None else at), message)

    # ------------------------------------------------------------ the line
    def line(self) -> Compiled:
        try:
            delete, number = self.prefix()
        except LineError as err:
            return Compiled(False, None, None, (err,), prefix=err)
        if self._char() == "o":
            return Compiled(delete, number, self.oline(), ())
        items: list[object] = []
        comments: list[str] = []
        active = False
        try:
            active = self.items(items, comments)
        except LineError as err:
            items.append(err)
        return Compiled(delete, number, None, tuple(items), tuple(comments), active)

    def prefix(self) -> tuple[bool, int | None]:
        """The ``/`` block delete and the ``N`` line number that may open a line."""
        delete = self._char() == "/"
        if delete:
            self.pos += 1
        number = None
        if self._char() == "n":
            self.pos += 1
            number = self._digits()
            if self._char() == ".":  # N12.5: the fraction is read and dropped
                self.pos += 1
                self._digits()
        return delete, number

    def _digits(self) -> int:
        start = self.pos
        while self._char().isdigit():
            self.pos += 1
        if self.pos == start:
            raise self.error("bad format unsigned integer (after N)", start - 1)
        return int(self.text[start:self.pos])

    def items(self, items: list[object], comments: list[str]) -> bool:
        """The items of a line that is not an O-word line; whether it has an active
        comment."""
        seen: set[str] = set()
        text, line = self.text, self.line_text
        active = False
        while self.pos < len(text):
            char = text[self.pos]
            start = self.pos
            if char == "(":
                end = text.index(")", start)
                comments.append(line.written(start + 1, end))
                active = active or _is_active(text[start + 1:end])
                self.pos = end + 1
            elif char == ";":
                comments.append(line.raw[line.col(start):])
                self.pos = len(text)
            elif char == "#":
                items.append(self.setting())
            elif char in "@^" or char in WORD_LETTERS:
                letter = char.upper()
                if letter in seen and letter not in "GM@^":
                    raise self.error(f"{quote(letter)}: more than one {letter} word on the "
                                     "line", start)
                self.pos += 1
                value = self.value()
                seen.add(letter)
                constant = constant_of(value)
                items.append(Word(letter, value if constant is None else constant, line,
                                  start, self.pos))
            else:
                raise self.error(_bad_character(line.written(start, start + 1) or char),
                                 start)
        return active

    def setting(self) -> Setting:
        """``#index = value`` or ``#<name> = value``."""
        start = self.pos
        line = self.line_text
        self.pos += 1
        target: int | str | Node
        if self._char() == "<":
            target = self.name()
        else:
            index = self.value()
            constant = constant_of(index)
            target = setting_index(index, line, start) if constant is None else \
                checked_index(constant, line, start)
        if self._char() != "=":
            raise self.error("equal sign missing in parameter setting")
        self.pos += 1
        return Setting(target, self.value(), line.col(start))

    def oline(self) -> OLine:
        """An O-word line (the compiler is at its ``o``)."""
        start = self.pos
        col = self.line_text.col(start)
        self.pos += 1
        label: str | Node
        try:
            if self._char() == "<":
                label = self.name()
            else:
                label = label_of(self.value(), self.line_text, start)
        except LineError as err:
            return OLine("", "", col, fail=err)
        text = self.text
        keyword = next((k for k in KEYWORDS if text.startswith(k, self.pos)), None)
        if keyword is None:
            if self._char() not in ("", "(", ";"):
                shown = self.line_text.written(start, len(text))
                return OLine(label, "?", col, fail=LineError(
                    col, f"unknown control command in o word: {quote(shown)}"))
            keyword = ""
        else:
            self.pos += len(keyword)
        test: Node | None = None
        arguments: list[Node] = []
        returned: Node | None = None
        fail: LineError | None = None
        try:
            if keyword in ("endsub", "return"):
                if self._char() == "[":
                    returned = self.expression()
            elif keyword == "call":
                while self._char() in ("[", "("):
                    if self._char() == "(":
                        self.pos = text.index(")", self.pos) + 1
                        continue
                    if len(arguments) >= 30:
                        raise self.error("too many subroutine parameters")
                    arguments.append(self.expression())
            elif keyword in _TESTED:
                if self._char() != "[":
                    raise self.error(f"left bracket missing after {keyword!r}")
                test = self.expression()
        except LineError as err:
            fail = err
        trailing = None
        while fail is None and self.pos < len(text):
            char = self._char()
            if char == ";":
                break
            if char == "(":
                self.pos = text.index(")", self.pos) + 1
                continue
            trailing = self.error("unexpected character after O-word: "
                                  f"{quote(self.line_text.written(self.pos, len(text)))}")
            break
        return OLine(label, keyword, col, test, tuple(arguments), returned, fail, trailing)

    # ------------------------------------------------------------ values
    def value(self) -> Node:
        """A real value: a number, a parameter, a function, an expression, with a sign."""
        start = self.pos
        text = self.text
        char = text[start] if start < len(text) else ""
        if char.isdigit() or char == ".":  # the common value: a number
            return self._number_node(start)
        after = text[start + 1] if start + 1 < len(text) else ""
        if char == "" or char == ";":
            raise self.error("no characters found in reading real value")
        if char == "[":
            return self.expression()
        if char == "#":
            return self.parameter()
        if char in "+-" and after != "" and not after.isdigit() and after != ".":
            self.pos += 1
            inner = self.value()
            if char == "+":
                return inner

            def negative(scope: Scope) -> Value:
                value = inner(scope)
                return None if value is None else -value
            return negative
        if "a" <= char <= "z":
            return self.function()
        return self._number_node(start)

    def _number_node(self, start: int) -> Node:
        value = self.number()
        try:
            checked(value)
        except Refusal as refusal:
            raise self.error(str(refusal), start) from None
        return const(value)

    def number(self) -> float:
        """An explicit number: a sign, then digits and points."""
        text, start = self.text, self.pos
        match = _NUMBER.match(text, start)
        assert match is not None
        end = match.end()
        body = match.group(1)
        if not body.strip(".") or body.count(".") > 1:
            shown = self.line_text.written(start, max(end, start + 1))
            raise self.error(f"bad number format: {quote(shown)}", start)
        self.pos = end
        return float(text[start:end])

    def expression(self) -> Node:
        """``[ ... ]``: a tree built with LinuxCNC's precedence (its value stack and
        operator stack, operators of one precedence applied left to right)."""
        assert self._char() == "["
        start = self.pos
        self.pos += 1
        values: list[Node] = [self.value()]
        operators: list[tuple[str, int]] = [self.operator()]
        while operators[0][0] != "]":
            values.append(self.value())
            operators.append(self.operator())
            while len(operators) > 1 and (PRECEDENCE[operators[-1][0]]
                                          <= PRECEDENCE[operators[-2][0]]):
                name, at = operators[-2]
                right = values.pop()
                values[-1] = binary_node(name, values[-1], right, self.line_text, at)
                last = operators.pop()
                operators[-1] = last
        return checked_value(values[0], self.line_text, start)

    def operator(self) -> tuple[str, int]:
        """A binary operator or the closing ``]``, with its position."""
        start = self.pos
        char = self._char()
        for name in _OPERATORS_BY_CHAR.get(char, ()):
            if self.text.startswith(name, start):
                self.pos += len(name)
                return name, start
        if char == "" or char == ";":
            raise self.error("unclosed expression", start)
        if char in "amoxengl":
            raise self.error(f"unknown operation name starting with {char.upper()}", start)
        raise self.error(f"unknown operation {quote(self.line_text.written(start, start + 1))}",
                         start)

    def function(self) -> Node:
        """A function of a bracketed argument (``ATAN[y]/[x]``, ``EXISTS[#<name>]``)."""
        start = self.pos
        line = self.line_text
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
            second = self.expression()
            return checked_value(lambda scope: atan(argument(scope), second(scope)), line, start)
        function = UNARY[name]

        def apply(scope: Scope) -> Value:
            value = argument(scope)
            if value is None:
                return None
            try:
                return function(value)
            except Refusal as refusal:
                raise LineError(line.col(start), str(refusal)) from None
        return checked_value(apply, line, start)

    def exists(self) -> Node:
        """``EXISTS[#<name>]``: 1 if the named parameter exists, else 0."""
        self.pos += 1
        if self._char() != "#":
            raise self.error("expected # reading parameter")
        self.pos += 1
        node: Node
        if self._char() == "<":
            name = self.name()

            def named(scope: Scope) -> Value:
                found, _ = scope.read_named(name)
                return None if found is None else float(found)
            node = named
        else:
            index = self.value()
            line, at = self.line_text, self.pos

            def numbered(scope: Scope) -> Value:
                value = index_of(index(scope), line, at)
                return None if value is None else float(1 <= value < MAX_PARAMETER)
            node = numbered
        if self._char() != "]":
            raise self.error("expected ] reading bracketed parameter")
        self.pos += 1
        return node

    def name(self) -> str:
        """``<name>`` (the compiler is at the ``<``); its reduced text."""
        start = self.pos
        end = self.text.find(">", start + 1)
        if end < 0:
            raise self.error("named parameter not terminated", start)
        self.pos = end + 1
        return self.text[start + 1:end]

    def parameter(self) -> Node:
        """``#index``, ``##index``, ``#[expr]`` or ``#<name>``."""
        start = self.pos
        line = self.line_text
        self.pos += 1
        if self._char() == "<":
            name = self.name()

            def named(scope: Scope) -> Value:
                found, value = scope.read_named(name)
                if found is False:
                    if scope.defining_sub:
                        return 0.0
                    raise LineError(line.col(start), f"named parameter #<{name}> not defined")
                return value
            return named
        index = self.value()
        constant = constant_of(index)
        if constant is not None:
            number = checked_index(constant, line, start)
            return lambda scope: scope.read_numbered(number)

        def numbered(scope: Scope) -> Value:
            which = index_of(index(scope), line, start)
            if which is None:
                raise LineError(line.col(start), "a parameter number only the machine "
                                "knows: subtraj cannot tell which parameter this is")
            return scope.read_numbered(checked_index(which, line, start))
        return numbered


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


