"""Every key a machine profile may hold, each declared once: :data:`KEYS`.

A :class:`Key` names its YAML key, the part of the profile it sets (``profile`` itself,
``reading`` the input, ``writing`` the output, ``controller`` the planner model of
:class:`~subtraj.core.job.Controller`) and the attribute there, the kind of value it takes
(type, bounds, unit: a :class:`Kind`) and a one-line doc.  The parser, the reference table
of the docs and the validation (:mod:`subtraj.gcode.profiles`) all come from this one
declaration; a key's default is its attribute's default.
"""

from __future__ import annotations

import math
import unicodedata
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal

from subtraj.core.errors import InputError, UsageError
from subtraj.core.units import (
    parse_accel_mm_s2,
    parse_duration_s,
    parse_length_mm,
    parse_speed_mm_min,
    plain,
)
from subtraj.gcode.codes import normal_code
from subtraj.gcode.lexer import tokenize

__all__ = ["Kind", "Key", "KEYS", "KEYS_BY_NAME", "Part", "BadValue"]

Part = Literal["profile", "reading", "writing", "controller"]


class BadValue(ValueError):
    """A value a key does not take (its message says what the key wants)."""


class Kind:
    """The values a key takes: :meth:`parse` checks one (``None``: YAML's ``null``) and
    returns it in internal units, raising :class:`BadValue`; :attr:`wants` says what it
    takes, for the docs and the messages."""

    wants: str = ""
    nullable: bool = False

    def parse(self, value: Any) -> Any:
        if value is None:
            if not self.nullable:
                raise BadValue(f"must be {self.wants}, not null")
            return None
        return self.check(value)

    def check(self, value: Any) -> Any:
        raise NotImplementedError


@dataclass(frozen=True)
class Text(Kind):
    """One line of printable text, at most ``most`` characters."""

    most: int = 64

    @property
    def wants(self) -> str:  # type: ignore[override]
        return f"one line of text (at most {self.most} characters)"

    def check(self, value: Any) -> Any:
        if not isinstance(value, str) or not value.strip():
            raise BadValue(f"must be {self.wants}, got {value!r}")
        if len(value) > self.most:
            raise BadValue(f"must be {self.wants}, got {len(value)} characters")
        bad = next((c for c in value if unicodedata.category(c).startswith("C")), None)
        if bad is not None:
            raise BadValue(f"must be {self.wants}: it holds the control character "
                           f"{ord(bad):#04x}")
        return value


@dataclass(frozen=True)
class Flag(Kind):
    """true or false."""

    wants: str = "true or false"

    def check(self, value: Any) -> Any:
        if not isinstance(value, bool):
            raise BadValue(f"must be {self.wants}, got {value!r}")
        return value


@dataclass(frozen=True)
class Number(Kind):
    """A number from ``least`` to ``most``; with ``whole``, a whole number (an int)."""

    least: float = 0
    most: float = 10**6
    whole: bool = True
    nullable: bool = True

    @property
    def wants(self) -> str:  # type: ignore[override]
        what = "a whole number" if self.whole else "a number"
        return f"{what} from {_short(self.least)} to {_short(self.most)}" + (
            " or null" if self.nullable else "")

    def check(self, value: Any) -> Any:
        kinds = (int,) if self.whole else (int, float)
        if isinstance(value, bool) or not isinstance(value, kinds) or not (
                self.least <= value <= self.most):
            raise BadValue(f"must be {self.wants}, got {value!r}")
        return value if self.whole else float(value)


@dataclass(frozen=True)
class Count(Number):
    """A whole number from ``least`` to ``most``, or null."""


@dataclass(frozen=True)
class Share(Number):
    """A share: a number from 0 to ``most``."""

    most: float = 0.9
    whole: bool = False
    nullable: bool = False


@dataclass(frozen=True)
class Quantity(Kind):
    """A quantity with a unit (``1ms``, ``5000mm/min``), from ``least`` to ``most`` internal
    units (``unit``); a bare number is in ``unit``."""

    read: Callable[[str], float] = parse_duration_s
    unit: str = "s"
    example: str = "1ms"
    least: float = 0.0
    most: float = math.inf
    nullable: bool = True

    @property
    def wants(self) -> str:  # type: ignore[override]
        return (f"a quantity like {self.example}, from {_short(self.least)} to "
                f"{_short(self.most)} {self.unit}" + (" or null" if self.nullable else ""))

    def check(self, value: Any) -> Any:
        if isinstance(value, bool) or not isinstance(value, (int, float, str)):
            raise BadValue(f"must be {self.wants}, got {value!r}")
        try:
            result = float(self.read(str(value)))
        except UsageError as err:
            raise BadValue(err.message) from None
        if not self.least <= result <= self.most:
            raise BadValue(f"must be {self.wants}, got {value!r}")
        return result


@dataclass(frozen=True)
class PerAxis(Kind):
    """A quantity for every axis (X, Y, Z): one value, or a list of three."""

    each: Quantity = field(default_factory=Quantity)
    nullable: bool = True

    @property
    def wants(self) -> str:  # type: ignore[override]
        return (f"{self.each.wants.removesuffix(' or null')}, or a list of three (X, Y, Z)"
                + (", or null" if self.nullable else ""))

    def check(self, value: Any) -> Any:
        values = value if isinstance(value, list) else [value] * 3
        if len(values) != 3:
            raise BadValue(f"must be {self.wants}, got {len(values)} values")
        try:
            return tuple(self.each.check(item) for item in values)
        except BadValue as err:
            raise BadValue(f"must be {self.wants}: {err}") from None


def _number(text: str) -> float:
    """A plain number (no unit)."""
    try:
        return float(text)
    except ValueError:
        raise UsageError(f"{text!r} is not a number") from None


def _short(value: float) -> str:
    """A bound as written in the docs: 0.000001, 10000000, 0.5."""
    return plain(value, 6)


@dataclass(frozen=True)
class Decimals(Kind):
    """``auto`` (None) or a whole number of digits."""

    most: int = 12
    wants: str = "auto or a whole number from 0 to 12"

    def check(self, value: Any) -> Any:
        if value == "auto":
            return None
        if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= self.most:
            raise BadValue(f"must be {self.wants}, got {value!r}")
        return value


@dataclass(frozen=True)
class Codes(Kind):
    """A list of G/M codes (``[G0, G1, M3]``), as a frozenset of names; with ``every``, also
    ``all`` (None: every code)."""

    every: bool = False

    @property
    def wants(self) -> str:  # type: ignore[override]
        return "all or a list of codes like [G0, G1, M3]" if self.every else \
            "a list of codes like [G64, M7]"

    def check(self, value: Any) -> Any:
        if self.every and value == "all":
            return None
        if not isinstance(value, list):
            raise BadValue(f"must be {self.wants}, got {value!r}")
        names = set()
        for item in value:
            code = normal_code(item) if isinstance(item, str) else None
            if code is None:
                raise BadValue(f"{item!r} is not a G or M code (like G64 or M3)")
            names.add(code)
        return frozenset(names)


@dataclass(frozen=True)
class PathMode(Kind):
    """A path control line: G61, G61.1 or G64 with P and Q of zero or more; with
    ``template``, P may be ``{band}`` (the run's share of the band)."""

    template: bool = False
    nullable: bool = True

    @property
    def wants(self) -> str:  # type: ignore[override]
        band = " (P may be {band}, each run's share of the band)" if self.template else ""
        return f"G61, G61.1 or G64 [P..] [Q..] with P, Q of zero or more{band}, or null"

    def check(self, value: Any) -> Any:
        if not isinstance(value, str):
            raise BadValue(f"must be {self.wants}, got {value!r}")
        text = value.replace("{band}", "0.001") if self.template else value
        try:
            block = tokenize(text, name="profile")
        except InputError as err:
            raise BadValue(f"not a G-code line: {err.message}") from None
        if block.m or block.words.keys() - {"P", "Q"} or block.g not in ([610], [611], [640]):
            raise BadValue(f"must be {self.wants}, got {value!r}")
        negative = [letter for letter, number in block.words.items() if not number >= 0]
        if negative:
            raise BadValue(f"{negative[0]} must be zero or more (LinuxCNC reads a negative "
                           f"{negative[0]} as no limit at all), got {value!r}")
        return value


@dataclass(frozen=True)
class Key:
    """One profile key: ``name`` in YAML, the ``part`` and ``attribute`` it sets, the
    ``kind`` of value it takes, and ``doc``, one line for the reference."""

    name: str
    part: Part
    attribute: str
    kind: Kind
    doc: str


_PERIOD = Quantity(parse_duration_s, "s", "1ms", least=1e-6, most=1.0)
_FEED = Quantity(parse_speed_mm_min, "mm/min", "5000mm/min", least=1e-3, most=1e7)
_ACCEL = Quantity(parse_accel_mm_s2, "mm/s^2", "1000mm/s^2", least=1e-3, most=1e8)
_VELOCITY = Quantity(lambda text: parse_speed_mm_min(text) / 60.0, "mm/s", "100mm/s",
                     least=1e-3, most=1e5)

#: Every key of a profile, in the order of the reference.
KEYS: tuple[Key, ...] = (
    Key("name", "profile", "name", Text(64), "a short name, written in the output's header"),
    Key("description", "profile", "description", Text(400), "free text"),
    Key("period", "controller", "period_s", _PERIOD,
        "the servo period, used unless `--period` is given"),
    Key("max_feed", "controller", "max_feed_mm_min", _FEED,
        "the highest feed the controller takes (feeds above it are capped)"),
    Key("checksums", "reading", "checksums", Flag(),
        "whether lines may end in a `*NN` checksum"),
    Key("program_end", "reading", "program_end", Flag(),
        "whether a program without `M2`, `M30` or a closing `%` is warned about"),
    Key("decimals", "writing", "decimals", Decimals(),
        "digits after the point of generated numbers"),
    Key("max_line_length", "writing", "max_line_length", Count(20, 65536),
        "the longest line (characters, after stripping): a longer input line is refused as "
        "it is read, generated numbers get fewer decimals"),
    Key("max_digits", "writing", "max_digits", Count(4, 17),
        "the most digits in one number (coordinates and F)"),
    Key("codes", "writing", "codes", Codes(every=True),
        "the G/M codes the controller accepts, in verbatim and generated lines alike"),
    Key("refuse", "writing", "refuse", Codes(),
        "codes refused even when `codes` is `all`"),
    Key("path_mode", "writing", "path_mode", PathMode(template=True),
        "the path mode line written before each run"),
    Key("default_mode", "writing", "default_mode", PathMode(),
        "the path mode the controller is in where a program sets none (written back after "
        "each run)"),
    Key("block_periods", "controller", "block_periods", Count(1, 1000, nullable=False),
        "the fewest servo periods one G-code block may last (1: any)"),
    Key("block_rate", "controller", "block_rate", Count(1, 10**6),
        "the most blocks per second the controller hands its planner"),
    Key("lookahead", "controller", "lookahead", Count(1, 10**6),
        "how many blocks its planner looks ahead"),
    Key("max_velocity", "controller", "max_velocity_mm_s", PerAxis(_VELOCITY),
        "each axis's highest velocity: a servo table keeps to it (a bare number is mm/min, "
        "as for every speed)"),
    Key("accel", "controller", "axis_accel_mm_s2", PerAxis(_ACCEL),
        "each axis's acceleration: a servo table keeps to it, a feed profile's changes and "
        "turns too, and the planner plans blocks for the least of them"),
    Key("path_share", "controller", "blend_share", Share(most=0.9),
        "the share of the band the path mode's blending may use"),
    Key("junction_deviation", "controller", "junction_deviation_mm",
        Quantity(parse_length_mm, "mm", "0.01mm", least=1e-6, most=10.0),
        "Grbl's `$11`: how far its planner's joins may cut; the blocks are chosen so that no "
        "join turns more than the speed there allows"),
    Key("baud", "controller", "baud", Count(300, 10**7),
        "the serial line's speed in bits per second (8N1) that brings the blocks"),
    Key("steps_per_mm", "controller", "steps_per_mm",
        Quantity(lambda text: _number(text), "steps/mm", "250", least=1e-3, most=1e7),
        "the axes' steps per mm (Grbl's `$100`-`$102`): the planner rounds block ends to them"),
)

#: The keys by YAML name.
KEYS_BY_NAME: dict[str, Key] = {key.name: key for key in KEYS}

