"""What an output format is: :class:`Format` (the registry is :mod:`subtraj.gcode.formats`).

A :class:`Format` says what it is called (``--to NAME``) and which file suffixes choose it,
which input kinds it takes, the one fact the pipeline needs (``blocks``: blocks for the
controller's planner, or one point per servo period), whether the profile's writing rules
apply to it, how big one output step is (for the up-front estimate), and it makes its
:class:`Writer`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar, Protocol

from subtraj.core.errors import UsageError
from subtraj.core.job import ANY_DIGITS, Digits
from subtraj.core.pipeline import Sink

if TYPE_CHECKING:
    from subtraj.gcode.profiles import Profile
    from subtraj.gcode.settings import Settings

__all__ = ["Format", "Writer", "TextOut"]


class TextOut(Protocol):
    """Where a writer's text goes: anything with ``write`` (a text file, ``io.StringIO``)."""

    def write(self, text: str, /) -> int: ...


class Writer(Sink, Protocol):
    """A format's writer: a sink of the pipeline that is closed at the end."""

    def close(self) -> None:
        """After the last item: what the format writes at its end."""


class Format:
    """One output format (subclass it; see the module docstring).

    name : ``--to`` name.  suffixes : output suffixes that choose it ('.csv').  help : one line
    for ``--help``.  takes : the input kinds it converts.  blocks : it writes blocks for the
    controller's planner (:attr:`subtraj.core.job.Output.blocks`).  uses_profile : the
    profile's writing rules apply (``--profile`` is for it).  streams_motion : it streams
    every motion of a program (a table in machine coordinates: its rapids and the moves left
    alone too, its other lines as events), so a program is read as a fresh machine reads it
    (:class:`~subtraj.gcode.fresh_machine.FreshMachine`).  step_chars : characters of one
    output step, for the estimate of a big output.  cheaper : what to say where its output is
    far bigger than its input.
    """

    name: ClassVar[str]
    suffixes: ClassVar[tuple[str, ...]] = ()
    help: ClassVar[str]
    takes: ClassVar[frozenset[str]] = frozenset({"gcode", "points"})
    blocks: ClassVar[bool] = False
    uses_profile: ClassVar[bool] = False
    streams_motion: ClassVar[bool] = False
    step_chars: ClassVar[int] = 40
    cheaper: ClassVar[str] = ""

    def writer(self, out: TextOut, settings: Settings, *, source_name: str,
               newline: str = "\n") -> Writer:
        """The writer of this format into ``out`` for one input (``source_name``: for its
        header and errors; ``newline``: the input's line ending)."""
        raise NotImplementedError

    def digits(self, profile: Profile) -> Digits:
        """What a written number may hold under ``profile`` (default: anything)."""
        return ANY_DIGITS

    def check(self, settings: Settings) -> None:
        """Refuse settings this format cannot write (UsageError), before any work."""

    def check_feed(self, feed_mm_min: float, settings: Settings) -> None:
        """Refuse a programmed feed this format cannot write (UsageError), before any work."""

    def refuse_input(self, kind: str) -> UsageError:
        """The error for an input kind it does not take."""
        return UsageError(f"{kind} input does not convert to {self.name} (--to {self.name} "
                          f"takes {', '.join(sorted(self.takes))})")

    def __repr__(self) -> str:
        return f"<format {self.name}>"
