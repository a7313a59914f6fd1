"""O-word control flow as LinuxCNC 2.9 runs it: ``sub/endsub/call/return``,
``if/elseif/else/endif``, ``while/endwhile``, ``do/while``, ``repeat/endrepeat``,
``break/continue``.

LinuxCNC runs control flow by reading its file as text: a false condition starts *skipping*
(every line is read, only the O-word lines with the same label are acted on), a loop's end
seeks back to the offset of the line that opened it, a call seeks to its sub and a return to
the line after the call.  :class:`Control` keeps that state (the labels seen with their
positions, what is being skipped to, the call frames) and :meth:`Control.oword` acts on one
O-word line; a jump is left in :attr:`Control.jump` for the line source to follow.

An ``if`` on a value only the machine knows runs none of its branches: what they could change
becomes unknown at its ``endif`` (:mod:`~subtraj.gcode.language.unsure`); a loop on one is
refused.

Labels: ``sub``, ``endsub``, ``call`` and ``return`` labels are global, every other label is
local to the sub it is in (LinuxCNC names it ``sub#label``).  Subroutines must be defined
before they are called, as LinuxCNC's manual asks: a sub called sooner is sought further on,
as LinuxCNC seeks it, and the program is refused where LinuxCNC fails (at the definition, or
at the end of the file: subroutine files are not read); calls nest at most
:data:`CALL_LEVELS` deep.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from subtraj.core.errors import InputError
from subtraj.gcode.language.expressions import Value
from subtraj.gcode.language.items import LineError, OLine, Scope, integer
from subtraj.gcode.language.parameters import Parameters
from subtraj.gcode.language.unsure import Unsure

__all__ = ["Position", "OWord", "Control", "CALL_LEVELS", "read_oword"]

#: Subroutine calls nest at most this deep (LinuxCNC's INTERP_SUB_ROUTINE_LEVELS).
CALL_LEVELS = 10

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


def read_oword(oline: OLine, scope: Scope, control: Control) -> OWord:
    """Evaluate compiled O-word line ``oline`` as LinuxCNC reads it in the state
    ``control`` is in: only what it evaluates there (raises LineError)."""
    if oline.keyword == "?" or (oline.fail is not None and not oline.keyword):
        assert oline.fail is not None
        raise oline.fail
    label = oline.label
    if not isinstance(label, str):
        number = label(scope)
        if number is None:
            raise LineError(oline.col, "an O-word label only the machine knows: subtraj "
                                       "cannot tell which block this is")
        whole = integer(number)
        if whole is None:
            raise LineError(oline.col, "non integer value for integer")
        label = str(whole)
    keyword = oline.keyword
    name = label if keyword in _GLOBAL else f"{control.scope_name()}#{label}"
    word = OWord(keyword, label, name, oline.col)
    skipping = control.skipping
    if keyword in ("sub", ""):
        if control.defining_sub:
            raise LineError(oline.col, "nested subroutine definition")
    elif keyword in ("endsub", "return"):
        if skipping is not None and skipping != name:
            word.act = False
            return word
        if oline.returned is not None:
            word.returned, word.returns = oline.returned(scope), True
    elif control.defining_sub:
        word.act = False
    elif keyword == "call":
        if skipping is not None:
            word.act = False
            return word
        if oline.fail is not None:
            raise oline.fail
        word.arguments = [argument(scope) for argument in oline.arguments]
    elif keyword in _TESTED:
        if skipping is not None and skipping != name:
            word.act = False
            return word
        if oline.fail is not None:
            raise oline.fail
        assert oline.test is not None
        word.test = oline.test(scope)
    if oline.fail is not None:
        raise oline.fail
    if skipping is None and oline.trailing is not None:
        raise oline.trailing  # the rest of the line is not read while skipping
    return word


class Control:
    """The control-flow state of one program run.

    jump : where the next line is read from, set by :meth:`oword` (None: the next line);
    returned : the last ``endsub``/``return`` value (``#<_value>``) and whether one was given
    (``#<_value_returned>``)."""

    def __init__(self, parameters: Parameters, name: str) -> None:
        self.parameters = parameters
        self.name = name
        self._skipping: str | None = None  # the label being skipped to
        self.skipped_from = 0  # the line where skipping started
        self._line = 0  # the line being run
        self.defining_sub = False
        self.sub_name: str | None = None  # the sub being defined, or the current call's
        self.labels: dict[str, _Label] = {}
        self.calls: list[_Call] = []
        self.executed_if = False
        self.doing_break = False
        self.doing_continue = False
        self.jump: Position | None = None
        self.returned: tuple[Value, bool] = (0.0, False)
        # a call of a sub not defined yet: (its label, the call's line); LinuxCNC reads on
        # to find it, and fails there (or at the end of the file)
        self.forward: tuple[str, int] | None = None
        # an if on a value only the machine knows, being skipped; and one that just ended
        self.unsure: Unsure | None = None
        self.settled: Unsure | None = None

    @property
    def skipping(self) -> str | None:
        """The name of the O-word line the program skips to (None: not skipping)."""
        return self._skipping

    @skipping.setter
    def skipping(self, name: str | None) -> None:
        if name is not None and self._skipping is None:
            self.skipped_from = self._line
        self._skipping = name

    @property
    def level(self) -> int:
        return len(self.calls)

    def scope_name(self) -> str:
        """The prefix of local labels: the sub being run or defined ('' at the top)."""
        if self.calls:
            return self.calls[-1].sub
        return self.sub_name or "" if self.defining_sub else ""

    def end_of_input(self, line: int) -> None:
        """The input ended (``line``: its last line): a sub called but never defined is
        LinuxCNC's error there."""
        if self.forward is not None:
            label, called = self.forward
            raise InputError(f"the file ends while seeking sub o{_shown(label)}, called in "
                             f"line {called} (subroutine files are not read)", file=self.name,
                             line=line, col=1)
        if self.skipping is not None:
            label = self.skipping.rpartition("#")[2]
            what = (f"the definition of sub o{_shown(label)} has no endsub" if
                    self.defining_sub else f"o{_shown(label)} is not closed")
            raise InputError(f"{what}: the file ends before it", file=self.name,
                             line=self.skipped_from, col=1)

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
        self.forward = None
        self.unsure = self.settled = None

    # --------------------------------------------------------------- one line
    def oword(self, word: OWord, here: Position, after: Position) -> None:
        """Act on O-word line ``word`` at ``here`` (``after``: the line that follows)."""
        self._line = here.line
        if word.keyword in ("endsub", "return") and word.act:
            self.returned = (word.returned, True) if word.returns else (0.0, False)
        if not word.act or (self.skipping is not None and self.skipping != word.name):
            return
        if self.forward is not None and word.keyword != "sub":
            return  # seeking a sub: only its definition counts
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
        if self.forward is not None:
            raise self._error(word, here, f"o{_shown(word.label)} sub: called in line "
                              f"{self.forward[1]}, before it is defined (LinuxCNC runs it "
                              "from there and then fails here: a sub found in an illegal "
                              "location)")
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
        if target is None or target.keyword != "sub":  # read on to find it
            self.skipping = word.name
            self.forward = (word.label, here.line)
            return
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
        if word.test is None:
            self._unsure(word, here)
        elif _truth(word, word.test, self, here):
            self.skipping = None
            self.executed_if = True
        else:
            self.skipping = word.name
            self.executed_if = False

    def _unsure(self, word: OWord, here: Position) -> None:
        """An if (or elseif) on a value only the machine knows: none of its branches is run;
        :attr:`unsure` notes what they could change (the stage shows it their lines)."""
        self.skipping = word.name
        self.executed_if = True  # what follows is skipped to the endif
        self.unsure = Unsure(word.name, here.line, self.name)

    def _elseif(self, word: OWord, here: Position, after: Position) -> None:
        self._matching(word, here, ("if",))
        if self.skipping is not None and self.skipping != word.name:
            return
        if self.executed_if:
            self.skipping = word.name
            return
        if word.test is None:
            self._unsure(word, here)
        elif _truth(word, word.test, self, here):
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
        if self.unsure is not None and self.unsure.name == word.name:
            self.settled, self.unsure = self.unsure, None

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
