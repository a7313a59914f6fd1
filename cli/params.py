"""click parameter types for quantities with units (they wrap :mod:`subtraj.core.units`)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import click

from subtraj.core.errors import UsageError
from subtraj.core.units import (
    parse_accel_mm_s2,
    parse_duration_s,
    parse_fraction,
    parse_length_mm,
    parse_speed_mm_min,
)

__all__ = ["DURATION", "SPEED", "LENGTH", "LENGTH_OR_ZERO", "FRACTION", "ACCEL"]


class _Quantity(click.ParamType):
    def __init__(self, name: str, parse: Callable[[str], float]) -> None:
        self.name = name
        self._parse = parse

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> Any:
        if isinstance(value, float):
            return value
        try:
            return self._parse(str(value))
        except UsageError as err:
            self.fail(err.message, param, ctx)


DURATION = _Quantity("DURATION", parse_duration_s)
SPEED = _Quantity("SPEED", parse_speed_mm_min)
LENGTH = _Quantity("LENGTH", parse_length_mm)
LENGTH_OR_ZERO = _Quantity("LENGTH", lambda text: parse_length_mm(text, allow_zero=True))
ACCEL = _Quantity("ACCEL", parse_accel_mm_s2)
FRACTION = _Quantity("FRACTION", parse_fraction)
