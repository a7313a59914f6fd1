"""O-word control flow as LinuxCNC 2.9 runs it: ``sub/endsub/call/return``,
``if/elseif/else/endif``, ``while/endwhile``, ``do/while``, ``repeat/endrepeat``,
``break/continue``.

LinuxCNC runs control flow by reading its file as text: a false condition starts *skipping*
(every line is read, only the O-word lines with the same label are acted on), a loop's end
seeks back to the offset of the line that opened it, a call seeks to its sub and a return to
the line after the call.  :class:`Control` keeps that state (the labels seen with their
positions, what is being skipped to, the call frames) and :meth:`Control.oword` acts on one
O-word line; a jump is left in :attr:`Control.jump` for the line source to follow.

Labels: ``sub``, ``endsub``, ``call`` and ``return`` labels are global, every other label is
local to the sub it is in (LinuxCNC names it ``sub#label``).  Subroutines must be defined
before they are called (LinuxCNC's manual asks so; called sooner, LinuxCNC fails at the
definition); calls nest at most :data:`CALL_LEVELS` deep.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from subtraj.core.errors import InputError, quote
from subtraj.gcode.language.expressions import Value
from subtraj.gcode.language.parameters import SUB_PARAMETERS, Parameters
from subtraj.gcode.language.reader import LineReader

__all__ = ["Position", "OWord", "Control", "CALL_LEVELS", "KEYWORDS", "read_oword"]

#: Subroutine calls nest at most this deep (LinuxCNC's INTERP_SUB_ROUTINE_LEVELS).
CALL_LEVELS = 10

#: O-word keywords in the order LinuxCNC tries them.
KEYWORDS = ("sub", "endsub", "call", "do", "while", "repeat", "if", "elseif", "else", "endif",
            "break", "continue", "endwhile", "endrepeat", "return")
_GLOBAL = frozenset({"sub", "endsub", "call", "return", ""})
_TESTED = ("while", "repeat", "if", "elseif")


@dataclass(frozen=True)
class Position:
    """Where a line is: ``offset`` in the line store (None: a line that was not kept, read
    from the input as it streams) and its 1-based ``line`` number."""

    offset: int | None
    line: int


@dataclass
class OWord:
    """One O-word line as read: its keyword ('' for a bare ``O123`` program number),
    label as written (reduced), full name (scoped), condition or count (``test``), call
    arguments, return value (``returns``: whether one was given) and column."""

    keyword: str
    label: str
    name: str
    col: int
    test: Value = 0.0
    arguments: list[Value] = field(default_factory=list)
    returned: Value = 0.0
    returns: bool = False
    act: bool = True  # False: read but not evaluated (skipping, or inside a definition)


@dataclass
class _Label:
    keyword: str
    position: Position
    repeat: int = -1  # a repeat loop's remaining count (-1: not counting)


@dataclass
class _Call:
    sub: str
    back: Position  # the line after the call


def read_oword(reader: LineReader, control: Control) -> OWord:
    """Read an O-word line (the reader is at its ``o``), evaluating only what LinuxCNC
    evaluates in the state ``control`` is in."""
    line = reader.line
    start = reader.pos
    reader.pos += 1
    if reader._char() == "<":
        label = reader.name()
    else:
        number = reader.integer_value()
        if number is None:
            raise reader.error("an O-word label only the machine knows: subtraj cannot tell "
                               "which block this is", start)
        label = str(number)
    text = reader.text
    keyword = next((k for k in KEYWORDS if text.startswith(k, reader.pos)), None)
    if keyword is None:
        if reader._char() in ("", "(", ";"):
            keyword = ""
        else:
            raise reader.error("unknown control command in o word: "
                               f"{quote(line.written(start, len(text)))}", start)
    else:
        reader.pos += len(keyword)
    name = label if keyword in _GLOBAL else f"{control.scope_name()}#{label}"
    word = OWord(keyword, label, name, line.col(start))
    skipping = control.skipping
    if keyword in ("sub", ""):
        if control.defining_sub:
            raise reader.error("nested subroutine definition", start)
    elif keyword in ("endsub", "return"):
        if skipping is not None and skipping != name:
            word.act = False
            return word
        if reader._char() == "[":
            word.returned, word.returns = reader.expression(), True
    elif control.defining_sub:
        word.act = False
    elif keyword == "call":
        if skipping is not None:
            word.act = False
            return word
        while reader._char() in ("[", "("):
            if reader._char() == "(":
                reader.pos = text.index(")", reader.pos) + 1
                continue
            if len(word.arguments) >= SUB_PARAMETERS:
                raise reader.error("too many subroutine parameters")
            word.arguments.append(reader.expression())
    elif keyword in _TESTED:
        if skipping is not None and skipping != name:
            word.act = False
            return word
        if reader._char() != "[":
            raise reader.error(f"left bracket missing after {keyword!r}")
        word.test = reader.expression()
    if skipping is not None:
        return word  # the rest of the line is not read while skipping
    while reader.pos < len(text):
        char = reader._char()
        if char == ";":
            break
        if char == "(":
            reader.pos = text.index(")", reader.pos) + 1
            continue
        raise reader.error("unexpected character after O-word: "
                           f"{quote(line.written(reader.pos, len(text)))}")
    return word


class Control:
    """The control-flow state of one program run.

    jump : where the next line is read from, set by :meth:`oword` (None: the next line);
    returned : the last ``endsub``/``return`` value (``#<_value>``) and whether one was given
    (``#<_value_returned>``)."""

    def __init__(self, parameters: Parameters, name: str) -> None:
        self.parameters = parameters
        self.name = name
        self.skipping: str | None = None  # the label being skipped to
        self.defining_sub = False
        self.sub_name: str | None = None  # the sub being defined, or the current call's
        self.labels: dict[str, _Label] = {}
        self.calls: list[_Call] = []
        self.executed_if = False
        self.doing_break = False
        self.doing_continue = False
        self.jump: Position | None = None
        self.returned: tuple[float, bool] = (0.0, False)

    @property
    def level(self) -> int:
        return len(self.calls)

    def scope_name(self) -> str:
        """The prefix of local labels: the sub being run or defined ('' at the top)."""
        if self.calls:
            return self.calls[-1].sub
        return self.sub_name or "" if self.defining_sub else ""

    def reset(self) -> None:
        """After an error: back to the main program, nothing skipped (LinuxCNC's
        unwind_call)."""
        while self.calls:
            self.calls.pop()
            self.parameters.leave()
        self.skipping = None
        self.defining_sub = False
        self.sub_name = None
        self.jump = None

    # --------------------------------------------------------------- one line
    def oword(self, word: OWord, here: Position, after: Position) -> None:
        """Act on O-word line ``word`` at ``here`` (``after``: the line that follows)."""
        if word.keyword in ("endsub", "return") and word.act:
            self.returned = (word.returned, True) if word.returns else (0.0, False)
        if self.skipping is not None and self.skipping != word.name:
            return
        if not word.act and self.skipping is None and self.defining_sub:
            return
        act = getattr(self, "_" + (word.keyword or "program"))
        act(word, here, after)

    def _error(self, word: OWord, here: Position, message: str) -> InputError:
        return InputError(message, file=self.name, line=here.line, col=word.col)

    def _find(self, word: OWord, here: Position) -> _Label:
        found = self.labels.get(word.name)
        if found is None:
            raise self._error(word, here, f"undefined O-word label: o{_shown(word.label)} "
                                          f"{word.keyword}")
        return found

    def _save(self, word: OWord, here: Position) -> None:
        found = self.labels.get(word.name)
        if found is not None:
            if found.position.line == here.line:
                raise self._error(word, here, f"sub o{_shown(word.label)} found in an "
                                              "illegal location")
            raise self._error(word, here, f"redefining sub o{_shown(word.label)}: already "
                                          f"defined in line {found.position.line}")
        self.labels[word.name] = _Label(word.keyword, here)

    def _duplicate(self, word: OWord, here: Position, found: _Label) -> InputError:
        return self._error(word, here, f"duplicate O-word label o{_shown(word.label)}: "
                                       f"already defined in line {found.position.line}")

    def _matching(self, word: OWord, here: Position, keywords: tuple[str, ...]) -> _Label:
        found = self._find(word, here)
        if found.keyword not in keywords:
            raise self._error(word, here, f"no matching {'/'.join(keywords)} label for "
                                          f"o{_shown(word.label)} {word.keyword} (found "
                                          f"{found.keyword!r} in line {found.position.line})")
        return found

    # --------------------------------------------------------------- keywords
    def _program(self, word: OWord, here: Position, after: Position) -> None:
        """A bare ``O123``: a program number (a Fanuc-style program start): nothing."""

    def _sub(self, word: OWord, here: Position, after: Position) -> None:
        if self.calls:
            return  # read again at the start of a call
        if self.defining_sub:
            raise self._error(word, here, "nested subroutine definition")
        self._save(word, here)
        self.skipping = word.name
        self.defining_sub = True
        self.sub_name = word.name

    def _endsub(self, word: OWord, here: Position, after: Position) -> None:
        if not self.calls and self.sub_name is None:
            raise self._error(word, here, f"not in a subroutine definition: "
                                          f"o{_shown(word.label)} {word.keyword}")
        if self.skipping is not None and word.keyword == "endsub":
            self.skipping = None
        if self.calls:
            call = self.calls.pop()
            self.parameters.leave()
            self.jump = call.back
            self.sub_name = self.calls[-1].sub if self.calls else None
        elif word.keyword == "endsub":
            if not self.defining_sub:
                raise self._error(word, here, "not in subroutine definition")
            self.skipping = None
            self.defining_sub = False
            self.sub_name = None

    _return = _endsub

    def _call(self, word: OWord, here: Position, after: Position) -> None:
        if len(self.calls) + 1 >= CALL_LEVELS:
            raise self._error(word, here, "too many subroutine levels")
        target = self.labels.get(word.name)
        if target is None or target.keyword != "sub":
            raise self._error(word, here, f"o{_shown(word.label)} call: the subroutine is "
                              "not defined before this line (subtraj reads only "
                              "subroutines defined in the program before they are called)")
        self.skipping = None
        self.calls.append(_Call(word.name, after))
        self.parameters.enter(word.name, word.arguments)
        self.jump = target.position

    def _do(self, word: OWord, here: Position, after: Position) -> None:
        self.skipping = None
        if word.name not in self.labels:
            self._save(word, here)

    def _repeat(self, word: OWord, here: Position, after: Position) -> None:
        found = self.labels.get(word.name)
        if found is not None and found.position.line != here.line:
            raise self._duplicate(word, here, found)
        if found is None:
            found = self.labels[word.name] = _Label("repeat", here)
        self.skipping = None
        if found.keyword != "repeat":
            return
        if found.repeat == -1:
            count = word.test
            if count is None:
                raise self._error(word, here, "the repeat count is a value only the machine "
                                              "knows: subtraj cannot follow the loop")
            found.repeat = _round(count)
        if found.repeat > 0:
            found.repeat -= 1
        else:
            self.skipping = word.name
            found.repeat = -1

    def _while(self, word: OWord, here: Position, after: Position) -> None:
        found = self.labels.get(word.name)
        if found is not None and found.keyword != "do" and found.position.line != here.line:
            raise self._duplicate(word, here, found)
        if found is None:
            found = self.labels[word.name] = _Label("while", here)
        self.skipping = None
        test = word.test
        if found.keyword == "while":
            if _truth(word, test, self, here):
                return
            self.skipping = word.name
            return
        if found.keyword == "do":
            if _truth(word, test, self, here) and not self.doing_break:
                self.jump = found.position
            else:
                self.doing_break = False

    def _if(self, word: OWord, here: Position, after: Position) -> None:
        found = self.labels.get(word.name)
        if found is not None:
            if found.position.line != here.line:
                raise self._duplicate(word, here, found)
        else:
            self.labels[word.name] = _Label("if", here)
        if _truth(word, word.test, self, here):
            self.skipping = None
            self.executed_if = True
        else:
            self.skipping = word.name
            self.executed_if = False

    def _elseif(self, word: OWord, here: Position, after: Position) -> None:
        self._matching(word, here, ("if",))
        if self.skipping is not None and self.skipping != word.name:
            return
        if self.executed_if:
            self.skipping = word.name
            return
        if _truth(word, word.test, self, here):
            self.skipping = None
            self.executed_if = True

    def _else(self, word: OWord, here: Position, after: Position) -> None:
        self._matching(word, here, ("if",))
        if self.executed_if:
            self.skipping = word.name
            return
        if self.skipping == word.name:
            self.executed_if = True
            self.skipping = None

    def _endif(self, word: OWord, here: Position, after: Position) -> None:
        self._matching(word, here, ("if",))
        self.skipping = None
        self.executed_if = True

    def _break(self, word: OWord, here: Position, after: Position) -> None:
        self._matching(word, here, ("while", "do"))
        self.skipping = word.name
        self.doing_break = True

    def _continue(self, word: OWord, here: Position, after: Position) -> None:
        self._matching(word, here, ("while", "do"))
        if self.skipping == word.name:
            return
        self.skipping = word.name
        self.doing_continue = True

    def _endwhile(self, word: OWord, here: Position, after: Position) -> None:
        found = self._matching(word, here, ("repeat",) if word.keyword == "endrepeat"
                               else ("while",))
        if self.skipping == word.name:
            self.skipping = None
            if self.doing_continue:
                self.doing_continue = False
                self.jump = found.position
            return
        self.jump = found.position

    _endrepeat = _endwhile


def _truth(word: OWord, test: Value, control: Control, here: Position) -> bool:
    if test is None:
        raise control._error(word, here, f"o{_shown(word.label)} {word.keyword}: the "
                             "condition depends on a value only the machine knows (a probe "
                             "result, a HAL pin, an offset): subtraj cannot tell which way "
                             "the program goes")
    return test != 0.0


def _round(value: float) -> int:
    """LinuxCNC's round_to_int."""
    return int(value + 0.5) if value >= 0 else int(value - 0.5)


def _shown(label: str) -> str:
    return label if label.isdigit() or label.startswith("-") else f"<{label}>"
