"""rs274ngc's operators and functions, with LinuxCNC 2.9's precedence, results and errors.

A value is a float, or None: a value only the machine knows (a probe result, a HAL pin, an
offset set at run time).  None spreads through every operation (``[0 AND x]`` and
``[1 OR x]`` excepted, whose result is known); an error that depends on such a value (a
division by it) is not raised.  Errors raise :class:`Refusal` with LinuxCNC's message; the
line reader adds the line and column.

Precedence, lowest first: ``]``; ``AND OR XOR``; ``EQ NE GT GE LT LE``; ``+ -``;
``* / MOD``; ``**``.  Operators of one level are applied left to right.  Logic results are
1.0 or 0.0 (any non-zero value is true); ``EQ`` and ``NE`` compare within 0.0001; ``MOD``
is never negative; angles are in degrees, converted (and SIN, COS, TAN computed) in long
double as LinuxCNC computes them.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

__all__ = ["Value", "Refusal", "BINARY", "UNARY", "PRECEDENCE", "binary", "unary", "atan",
           "TOLERANCE_EQUAL", "checked"]

Value = float | None

#: Two values are equal when they differ by less than this (LinuxCNC's TOLERANCE_EQUAL).
TOLERANCE_EQUAL = 0.0001
#: LinuxCNC's M_PIl: pi in long double (its angle conversions are long double).
_PI_L = np.longdouble("3.14159265358979323846264338327950288")
_180 = np.longdouble(180.0)


class Refusal(Exception):
    """A value LinuxCNC refuses to compute (division by zero, ...): its message."""


def _divide(left: float, right: float) -> float:
    if right == 0.0:
        raise Refusal("attempt to divide by zero")
    return left / right


def _modulo(left: float, right: float) -> float:
    if right == 0.0 or math.isinf(left) or left != left or right != right:
        return math.nan  # C's fmod: 'not a number' where the value is read
    result = math.fmod(left, right)
    return result + abs(right) if result < 0.0 else result


def _power(left: float, right: float) -> float:
    """C's pow (Python's raises where C gives an infinity)."""
    if left < 0.0 and math.floor(right) != right:
        raise Refusal("attempt to raise negative to non integer power")
    try:
        return math.pow(left, right)
    except (ValueError, ZeroDivisionError, OverflowError):  # 0 ** -n, overflow
        odd = math.isfinite(right) and right % 2 == 1
        return math.copysign(math.inf, left) if odd else math.inf


def _times(left: float, right: float) -> float:
    return left * right


def _plus(left: float, right: float) -> float:
    return left + right


def _minus(left: float, right: float) -> float:
    return left - right


def _truth(value: float) -> bool:
    return value != 0.0


def _and(left: float, right: float) -> float:
    return 1.0 if _truth(left) and _truth(right) else 0.0


def _or(left: float, right: float) -> float:
    return 1.0 if _truth(left) or _truth(right) else 0.0


def _xor(left: float, right: float) -> float:
    return 1.0 if _truth(left) != _truth(right) else 0.0


def _eq(left: float, right: float) -> float:
    return 1.0 if abs(left - right) < TOLERANCE_EQUAL else 0.0


def _ne(left: float, right: float) -> float:
    return 1.0 if abs(left - right) >= TOLERANCE_EQUAL else 0.0


#: name -> (precedence, operation); ']' ends an expression (precedence 1).
BINARY: dict[str, tuple[int, Callable[[float, float], float]]] = {
    "**": (6, _power), "*": (5, _times), "/": (5, _divide), "mod": (5, _modulo),
    "+": (4, _plus), "-": (4, _minus),
    "eq": (3, _eq), "ne": (3, _ne), "gt": (3, lambda a, b: float(a > b)),
    "ge": (3, lambda a, b: float(a >= b)), "lt": (3, lambda a, b: float(a < b)),
    "le": (3, lambda a, b: float(a <= b)),
    "and": (2, _and), "or": (2, _or), "xor": (2, _xor),
}
PRECEDENCE = {name: level for name, (level, _) in BINARY.items()} | {"]": 1}


def binary(name: str, left: Value, right: Value) -> Value:
    """``left name right``; raises Refusal."""
    if left is None or right is None:
        known = right if left is None else left
        if known is not None:
            if name == "and" and known == 0.0:
                return 0.0
            if name == "or" and known != 0.0:
                return 1.0
            if name == "/" and left is None and right == 0.0:
                raise Refusal("attempt to divide by zero")
        return None
    return BINARY[name][1](left, right)


def _degrees(radians: float) -> float:
    """LinuxCNC's ``radians * 180.0 / M_PIl``: in long double, then a double."""
    return float(np.longdouble(radians) * _180 / _PI_L)


def _trig(function: Callable[[np.longdouble], np.longdouble]) -> Callable[[float], float]:
    """``function`` of degrees as LinuxCNC computes it: ``(degrees * M_PIl) / 180.0``, and
    the function itself, in long double (so ``TAN[90]`` is -3.99e19, ``COS[90]`` -2.5e-20)."""
    def apply(value: float) -> float:
        if not math.isfinite(value):
            return math.nan
        return float(function(np.longdouble(value) * _PI_L / _180))
    return apply


def _acos(value: float) -> float:
    if not -1.0 <= value <= 1.0:
        raise Refusal("argument to acos out of range")
    return _degrees(math.acos(value))


def _asin(value: float) -> float:
    if not -1.0 <= value <= 1.0:
        raise Refusal("argument to asin out of range")
    return _degrees(math.asin(value))


def _ln(value: float) -> float:
    if value <= 0.0:
        raise Refusal("zero or negative argument to ln")
    return math.log(value)


def _sqrt(value: float) -> float:
    if value < 0.0:
        raise Refusal("negative argument to sqrt")
    return math.sqrt(value)


def _exp(value: float) -> float:
    try:
        return math.exp(value)
    except OverflowError:
        return math.inf


def _round(value: float) -> float:
    """C's ``(int)(x + 0.5)`` (away from zero at .5), as LinuxCNC rounds."""
    if not math.isfinite(value):
        return value
    return float(math.trunc(value + (-0.5 if value < 0.0 else 0.5)))


#: Functions of one bracketed argument (ATAN takes two: :func:`atan`; EXISTS reads a
#: parameter name, in the line reader).
UNARY: dict[str, Callable[[float], float]] = {
    "abs": abs, "acos": _acos, "asin": _asin, "cos": _trig(np.cos), "exp": _exp,
    "fix": lambda v: float(math.floor(v)) if math.isfinite(v) else v,
    "fup": lambda v: float(math.ceil(v)) if math.isfinite(v) else v,
    "ln": _ln, "round": _round, "sin": _trig(np.sin), "sqrt": _sqrt, "tan": _trig(np.tan),
}


def unary(name: str, value: Value) -> Value:
    """``NAME[value]``; raises Refusal."""
    return None if value is None else UNARY[name](value)


def atan(y: Value, x: Value) -> Value:
    """``ATAN[y]/[x]``: the four-quadrant inverse tangent, degrees in -180..180."""
    if y is None or x is None:
        return None
    return _degrees(math.atan2(y, x))


def checked(value: Value) -> Value:
    """``value`` as read: a known value must be a finite number (raises Refusal)."""
    if value is not None and not math.isfinite(value):
        raise Refusal("calculation resulted in 'not a number'" if math.isnan(value)
                      else "calculation resulted in 'infinity'")
    return value
