"""Parameters as LinuxCNC 2.9 keeps them: numbered ``#1``-``#5601``, named locals
``#<name>`` (one set per subroutine call) and named globals ``#<_name>``, the read-only
ones the interpreter computes (``#5420``, ``#<_x>``, ``#<_metric>``, ...).

A value is a float or None, a value only the machine knows (see
:mod:`subtraj.gcode.language.expressions`): the probe results ``#5061``-``#5070``, the
persistent range ``#5161``-``#5390`` (homes, G92 and coordinate-system offsets, kept in the
controller's parameter file), ``#5399``-``#5413`` (M66 input, the tool and its offsets),
``#5599``-``#5601`` until the program sets them, and the named values the controller reads
at run time (``#<_hal[...]>``, ``#<_ini[...]>``, spindle, coolant, tool, coordinate system).
``#<_task>`` is 1: a converted program runs in the machine's task, not in a preview.  Every
other numbered parameter starts at 0.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from subtraj.gcode.language.expressions import Value

__all__ = ["Parameters", "Frame", "MAX_PARAMETERS", "SUB_PARAMETERS", "READ_ONLY",
           "POSITION_PARAMETERS", "machine_only"]

#: Numbered parameters run from 1 to this, exclusive (LinuxCNC's RS274NGC_MAX_PARAMETERS).
MAX_PARAMETERS = 5602
#: ``#1``-``#30`` are a subroutine's arguments, local to each call.
SUB_PARAMETERS = 30
#: The current position, program units, in the active coordinate system (X Y Z A B C U V W).
POSITION_PARAMETERS = range(5420, 5429)
#: Numbered parameters a program may not assign (the tool, its offsets, the position).
READ_ONLY = frozenset([*range(5400, 5414), *POSITION_PARAMETERS])
_MACHINE_ONLY = (range(5061, 5071), range(5161, 5391), range(5399, 5414), range(5599, 5602))


def machine_only(index: int) -> bool:
    """Whether numbered parameter ``index`` holds, at the start, a value only the machine
    knows."""
    return any(index in span for span in _MACHINE_ONLY)


@dataclass
class Frame:
    """One subroutine call's parameters: its named locals, the caller's ``#1``-``#30``
    (restored on return) and the sub's name (None: the main program)."""

    sub: str | None = None
    named: dict[str, Value] = field(default_factory=dict)
    saved: list[Value] = field(default_factory=list)


class Parameters:
    """The parameter store of one program run.

    system : (whether a name is a predefined read-only one: ``_x``, ``_metric``, ..., its
    value); position : the value of ``#5420 + i``.
    Named parameters are kept with the names as LinuxCNC reduces them (lower case, no
    blanks)."""

    def __init__(self, system: Callable[[str], tuple[bool, Value]],
                 position: Callable[[int], Value]) -> None:
        self._numbered: dict[int, Value] = {}
        self._locals: list[Value] = [0.0] * SUB_PARAMETERS  # #1-#30 of the current call
        self._globals: dict[str, Value] = {}
        self.frames: list[Frame] = [Frame()]
        self._system = system
        self._position = position

    # --------------------------------------------------------------- numbered
    def numbered(self, index: int) -> Value:
        """``#index`` (1 <= index < MAX_PARAMETERS)."""
        if index <= SUB_PARAMETERS:
            return self._locals[index - 1]
        if index in POSITION_PARAMETERS:
            return self._position(index - POSITION_PARAMETERS.start)
        if index in self._numbered:
            return self._numbered[index]
        return None if machine_only(index) else 0.0

    def set_numbered(self, index: int, value: Value) -> None:
        if index <= SUB_PARAMETERS:
            self._locals[index - 1] = value
        else:
            self._numbered[index] = value

    # ------------------------------------------------------------------ named
    def _scope(self, name: str) -> dict[str, Value]:
        return self._globals if name.startswith("_") else self.frames[-1].named

    def predefined(self, name: str) -> bool:
        """A read-only name the interpreter computes (assigning it is an error)."""
        return name.startswith("_") and self._system(name)[0]

    def named(self, name: str) -> tuple[bool | None, Value]:
        """(exists, value) of ``#<name>``: exists None where only the machine knows
        (``_hal[...]``, ``_ini[...]``)."""
        if name.startswith("_"):
            predefined, value = self._system(name)
            if predefined:
                return True, value
            if name.startswith(("_hal[", "_ini[")):
                return None, None
        scope = self._scope(name)
        if name in scope:
            return True, scope[name]
        return False, 0.0

    def add_named(self, name: str) -> None:
        """Create ``#<name>`` (0) if it does not exist: LinuxCNC does so as it reads an
        assignment, before its value."""
        scope = self._scope(name)
        scope.setdefault(name, 0.0)

    def set_named(self, name: str, value: Value) -> None:
        self._scope(name)[name] = value

    # ------------------------------------------------------------------ calls
    def enter(self, sub: str, arguments: list[Value]) -> None:
        """A call of ``sub`` with ``arguments`` (#1.. ; the rest of #1-#30 are 0)."""
        saved = self._locals
        self._locals = [*arguments, *[0.0] * (SUB_PARAMETERS - len(arguments))]
        self.frames.append(Frame(sub=sub, saved=saved))

    def leave(self) -> None:
        """The return of the innermost call: its locals go, #1-#30 come back."""
        self._locals = self.frames.pop().saved

    @property
    def level(self) -> int:
        """The call level (0: the main program)."""
        return len(self.frames) - 1
