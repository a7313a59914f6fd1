"""Parsing of quantities with units: durations, speeds and lengths.

Internal units are seconds, millimetres and millimetres per minute.  Every parser raises
:class:`~subtraj.core.errors.UsageError` naming the accepted units.
"""

from __future__ import annotations

import math
import re

from subtraj.core.errors import UsageError

_NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
_QUANTITY = re.compile(rf"^\s*({_NUMBER})\s*([a-zA-Zµ/%]*)\s*$")

_DURATION_S = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "µs": 1e-6}
_LENGTH_MM = {"mm": 1.0, "um": 1e-3, "µm": 1e-3, "cm": 10.0, "m": 1000.0, "in": 25.4}
_SPEED_MM_MIN = {
    "mm/min": 1.0,
    "mm/s": 60.0,
    "m/min": 1000.0,
    "um/s": 0.06,
    "µm/s": 0.06,
    "in/min": 25.4,
    "in/s": 25.4 * 60.0,
    "ipm": 25.4,
}


def _split(text: str, what: str, table: dict[str, float], default_unit: str | None) -> float:
    match = _QUANTITY.match(text)
    if match is None:
        raise UsageError(f"{what} {text!r} is not a number with a unit (e.g. {_example(table)})")
    value, unit = float(match.group(1)), match.group(2)
    if not unit:
        if default_unit is None:
            raise UsageError(f"{what} {text!r} needs a unit: one of {', '.join(table)}")
        unit = default_unit
    if unit not in table:
        raise UsageError(f"{what} {text!r}: unknown unit {unit!r}; use one of {', '.join(table)}")
    result = value * table[unit]
    if not math.isfinite(result):
        raise UsageError(f"{what} {text!r} is not finite")
    return result


def _example(table: dict[str, float]) -> str:
    return ", ".join(f"1{unit}" for unit in list(table)[:3])


def parse_duration_s(text: str) -> float:
    """``'1ms'`` -> 0.001; a bare number is seconds.  Must be > 0."""
    value = _split(text, "duration", _DURATION_S, "s")
    if value <= 0:
        raise UsageError(f"duration {text!r} must be greater than zero")
    return value


def parse_speed_mm_min(text: str) -> float:
    """``'10mm/s'`` -> 600.0; a bare number is mm/min.  Must be > 0."""
    value = _split(text, "speed", _SPEED_MM_MIN, "mm/min")
    if value <= 0:
        raise UsageError(f"speed {text!r} must be greater than zero")
    return value


def parse_length_mm(text: str, *, allow_zero: bool = False) -> float:
    """``'5um'`` -> 0.005; a bare number is mm.  Must be > 0 (or >= 0 with ``allow_zero``)."""
    value = _split(text, "length", _LENGTH_MM, "mm")
    if value < 0 or (value == 0 and not allow_zero):
        bound = "zero or more" if allow_zero else "greater than zero"
        raise UsageError(f"length {text!r} must be {bound}")
    return value


_ACCEL_MM_S2 = {"mm/s^2": 1.0, "mm/s2": 1.0, "m/s^2": 1000.0, "m/s2": 1000.0,
                "in/s^2": 25.4, "in/s2": 25.4}
_ACCEL = re.compile(rf"^\s*({_NUMBER})\s*([a-z/^0-9]*)\s*$")


def parse_accel_mm_s2(text: str) -> float:
    """``'500mm/s^2'`` -> 500.0, ``'0.5m/s^2'`` -> 500.0; a bare number is mm/s^2.  > 0."""
    match = _ACCEL.match(text)
    if match is None:
        raise UsageError(f"acceleration {text!r} is not a number with a unit (e.g. 500mm/s^2)")
    value, unit = float(match.group(1)), match.group(2) or "mm/s^2"
    if unit not in _ACCEL_MM_S2:
        raise UsageError(
            f"acceleration {text!r}: unknown unit {unit!r}; use one of {', '.join(_ACCEL_MM_S2)}"
        )
    result = value * _ACCEL_MM_S2[unit]
    if not (result > 0 and math.isfinite(result)):
        raise UsageError(f"acceleration {text!r} must be greater than zero and finite")
    return result


def parse_fraction(text: str) -> float:
    """``'10%'`` -> 0.1, ``'0.1'`` -> 0.1."""
    match = _QUANTITY.match(text)
    if match is None or match.group(2) not in ("", "%"):
        raise UsageError(f"fraction {text!r} must be a number or a percentage such as 10%")
    value = float(match.group(1))
    return value / 100.0 if match.group(2) == "%" else value


def plain(value: float, digits: int = 3) -> str:
    """``value`` to ``digits`` significant digits in fixed notation, never an exponent, with
    no trailing zeros: ``plain(3490.2) == '3490'``, ``plain(0.000123456) == '0.000123'``,
    ``plain(2.5) == '2.5'`` (for messages and headers; output numbers have fixed decimals)."""
    if not math.isfinite(value):
        return str(value)
    if value == 0.0:
        return "0"
    decimals = max(digits - 1 - math.floor(math.log10(abs(value))), 0)
    text = f"{round(value, decimals):.{decimals}f}"
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def plural(count: int, noun: str) -> str:
    """``count`` and ``noun``, plural but for one: ``plural(1, "run") == "1 run"``,
    ``plural(3, "run") == "3 runs"``."""
    return f"{count} {noun}" if count == 1 else f"{count} {noun}s"
