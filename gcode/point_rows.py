"""One row of a point list: its cells, its numbers and the header, read strictly.

A row holds 2 or 3 plain decimal numbers (``-1.5``, ``.5``, ``2.``, ``1e-3``), separated by
commas (blanks around them allowed), else by tabs (spaces around them allowed), else by spaces.
Refused, each with its line and column: an empty field (``1,,2``, ``1,2,``, two tabs in a row
between cells), a number that is not plain
decimal (``1_0``, ``0x10``, ``inf``, ``nan``, ``1e999``), a row whose width is not the header's
or the first row's.  The optional header names the columns ``x, y[, z]`` in that order (units
may follow: ``x_mm``, ``x(mm)``); columns named in another order are refused, not swapped.

:func:`looks_like_points` and :func:`looks_like_gcode` tell an input's kind by its first lines
where its name does not (stdin, no suffix, ``.txt``).
"""

from __future__ import annotations

import math
import re

from subtraj.core.errors import InputError, quote

__all__ = ["cells", "header_width", "number", "plain_value", "plain_block", "block_delimiter",
           "looks_like_points", "looks_like_gcode", "HEADER_AXES"]

#: The columns a header may name, in this order.
HEADER_AXES = ("x", "y", "z")
#: A header cell: an axis, optionally with its unit.
_HEADER_CELL = re.compile(r"([xyz])(?:_mm|\(mm\)|\[mm\])?")
#: A plain decimal number, the only kind a point list holds (ASCII digits only: Python's float
#: reads other scripts' digits too).
_PLAIN = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?", re.ASCII)
#: Cells of a row without commas.
_SPACED = re.compile(r"[^ \t]+")
#: The bytes a block of rows on the fast path may hold: digits, signs, points, exponents, the
#: separators and line ends (anything else, a comment or a letter, goes to the checked reader).
_PLAIN_BYTES = b"0123456789eE+-., \t\r\n"
#: A G-code line's start: a program delimiter, a comment, or a word (a letter and a number).
_GCODE_START = re.compile(r"[%(;]|[A-Za-z][ \t]*[-+.\d]", re.ASCII)


def cells(line: str) -> list[tuple[str, int]]:
    """A row's (cell, 1-based column) pairs, comment removed; an empty field is the cell ''
    (at the column where it is missing).  A blank row has none.  A row with a comma is split
    at its commas (blanks around a cell allowed), else one with a tab between its cells at its
    tabs (spaces around a cell allowed: two tabs in a row are an empty field, as a
    spreadsheet writes one), else at its runs of spaces."""
    text = line.split("#", 1)[0].rstrip("\r\n")
    inner = text.strip(" \t")
    if not inner:
        return []
    if "," in text:
        return _split(text, 0, ",", " \t")
    if "\t" in inner:
        start = len(text) - len(text.lstrip(" \t"))
        return _split(inner, start, "\t", " ")
    return [(m.group(), m.start() + 1) for m in _SPACED.finditer(text)]


def _split(text: str, offset: int, separator: str, blanks: str) -> list[tuple[str, int]]:
    """``text`` (at 0-based ``offset`` in its row) split at ``separator``, each cell without
    the ``blanks`` around it."""
    out: list[tuple[str, int]] = []
    start = offset
    for piece in text.split(separator):
        stripped = piece.lstrip(blanks)
        out.append((stripped.rstrip(blanks), start + len(piece) - len(stripped) + 1))
        start += len(piece) + 1
    return out


def header_width(row: list[tuple[str, int]], *, name: str, line: int) -> int | None:
    """The number of columns a header row names, or None if ``row`` is not a header (a cell
    that names no axis); an InputError for axes in another order than x, y[, z]."""
    axes = []
    for cell, _ in row:
        found = _HEADER_CELL.fullmatch(cell.strip("\"'").lower())
        if found is None:
            return None
        axes.append(found.group(1))
    if tuple(axes) not in (HEADER_AXES[:2], HEADER_AXES):
        raise InputError(f"the header names the columns {', '.join(axes)}: a point list's "
                         "columns are x, y[, z], in this order", file=name, line=line,
                         col=row[0][1])
    return len(axes)


def plain_value(cell: str) -> float | None:
    """The value of a plain decimal ``cell``, or None (not plain, or not finite)."""
    if _PLAIN.fullmatch(cell) is None:
        return None
    value = float(cell)
    return value if math.isfinite(value) else None


def number(cell: str, *, name: str, line: int, col: int) -> float:
    """The value of ``cell``; an InputError naming it where it is not a plain decimal."""
    if not cell:
        raise InputError("an empty field (nothing between two separators)", file=name,
                         line=line, col=col)
    if _PLAIN.fullmatch(cell) is None:
        if not _lenient(cell):
            what = f"a number{_hint(cell)}"
        elif math.isfinite(float(cell)):  # Python's own forms: 1_0, 0x.., full-width digits
            what = "a plain decimal number (1.5, -2, 1e-3), as a point list holds"
        else:
            what = "a finite number"
        raise InputError(f"{quote(cell)} is not {what}", file=name, line=line, col=col)
    value = float(cell)
    if not math.isfinite(value):
        raise InputError(f"{quote(cell)} is not a finite number", file=name, line=line,
                         col=col)
    return value


def _hint(cell: str) -> str:
    """What may have been meant by a cell that is not a number."""
    if _GCODE_START.match(cell):
        return " (if the input is a G-code program, give --from gcode)"
    if any(blank in cell for blank in " \t"):
        return " (a row with commas has one number between two commas)"
    return ""


def plain_block(text: str) -> bool:
    """Whether a block of rows holds only what plain rows hold (:data:`_PLAIN_BYTES`), so
    that numpy's parser, splitting at :func:`block_delimiter`, reads it as the checked reader
    does or refuses it (an empty field, two cells in one: numpy's strict delimited mode)."""
    try:
        data = text.encode("latin-1")
    except UnicodeEncodeError:
        return False
    return not data.translate(None, _PLAIN_BYTES)


def block_delimiter(text: str) -> str | None:
    """What a plain block's cells are split at for numpy's parser: ',' where it has a comma,
    else a tab where it has one, else None (runs of blanks)."""
    if "," in text:
        return ","
    return "\t" if "\t" in text else None


def _lenient(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def looks_like_points(head: str) -> bool:
    """True when the first meaningful rows of ``head`` are numbers (after an optional
    header).  Lenient: a row with an empty field or a number the reader will refuse still
    looks like a point list, so that the reader names what is wrong with it."""
    checked = 0
    for line in head.splitlines():
        row = [(cell, col) for cell, col in cells(line) if cell]
        if not row:
            continue
        if checked == 0 and all(_HEADER_CELL.fullmatch(c.strip("\"'").lower()) for c, _ in row):
            checked = 1
            continue
        if len(row) not in (2, 3) or not all(_lenient(cell) for cell, _ in row):
            return False
        checked += 1
        if checked >= 5:
            break
    return checked > 0


def looks_like_gcode(head: str) -> bool:
    """True when the first line of ``head`` that is not blank reads as G-code: ``%``, a
    comment, or a word (``G21``, ``N10``, ``X1.5``)."""
    for line in head.splitlines():
        text = line.strip()
        if text:
            return _GCODE_START.match(text) is not None
    return False
