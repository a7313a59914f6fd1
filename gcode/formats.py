"""The output formats, registered in one table: :data:`FORMATS`.

Each format is one small object (:class:`~subtraj.gcode.output_format.Format`) that lives in
its writer's module (:mod:`.gcode_writer`, :mod:`.csv_writer`); adding one is its module and
its line here.
"""

from __future__ import annotations

import os

from subtraj.core.errors import UsageError
from subtraj.gcode.csv_writer import CSV
from subtraj.gcode.gcode_writer import GCODE
from subtraj.gcode.output_format import Format

__all__ = ["FORMATS", "DEFAULT_FORMAT", "format_named", "format_for"]

#: Every output format, the default first.
FORMATS: tuple[Format, ...] = (GCODE, CSV)
DEFAULT_FORMAT = FORMATS[0]


def format_named(name: str) -> Format:
    """The format called ``name`` ('gcode', 'csv')."""
    for fmt in FORMATS:
        if fmt.name == name:
            return fmt
    raise UsageError(f"unknown output format {name!r}: use one of "
                     f"{', '.join(f.name for f in FORMATS)}")


def format_for(to: str | None, output: str | None) -> Format:
    """``--to`` if given, else the format whose suffix OUTPUT has, else the default."""
    if to:
        return format_named(to)
    if output and output != "-":
        suffix = os.path.splitext(output)[1].lower()
        for fmt in FORMATS:
            if suffix in fmt.suffixes:
                return fmt
    return DEFAULT_FORMAT
