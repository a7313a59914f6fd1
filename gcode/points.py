"""Point-list reader: one point a row, ``x y [z]`` in mm.

Cells are separated by commas, tabs or spaces; ``#`` starts a comment; the first non-comment
row may be a header (``x,y[,z]``).  Every error names the file, line and column.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable

import numpy as np

from subtraj.core.errors import InputError, quote
from subtraj.core.toolpath import Run

__all__ = ["read_points", "looks_like_points", "POINT_SUFFIXES"]

POINT_SUFFIXES = (".csv", ".txt", ".xy", ".xyz")
_SEPARATOR = re.compile(r"[,\t ]+")
_HEADER_WORDS = {"x", "y", "z", "x_mm", "y_mm", "z_mm", "x(mm)", "y(mm)", "z(mm)"}


def _cells(line: str) -> list[tuple[str, int]]:
    """Split a row into (cell, 1-based column) pairs, comment removed."""
    text = line.split("#", 1)[0].rstrip("\r\n")
    out: list[tuple[str, int]] = []
    pos = 0
    for match in _SEPARATOR.finditer(text + " "):
        if match.start() > pos:
            out.append((text[pos : match.start()], pos + 1))
        pos = match.end()
    return out


def _is_header(cells: list[tuple[str, int]]) -> bool:
    return all(cell.strip().strip("\"'").lower() in _HEADER_WORDS for cell, _ in cells)


def read_points(
    lines: Iterable[str], *, name: str = "<stdin>", closed: bool | None = None
) -> list[Run]:
    """Read a point list: its items, one run (no feed: point lists have none).

    ``closed`` None: closed when the last point equals the first.  Raises InputError with
    file:line:col for a bad cell, a row of the wrong width, or fewer than two distinct points.
    """
    lines = list(lines)
    fast = _read_fast(lines)
    if fast is not None:
        points, numbers = fast
    else:
        points, numbers = _read_checked(lines, name)
    if not (points != points[0]).any():
        raise InputError(
            "need at least two distinct points, got 1", file=name, line=numbers[-1]
        )
    is_closed = bool(np.array_equal(points[0], points[-1])) if closed is None else closed
    run = Run.from_points(points, closed=is_closed, lines=numbers, label=name)
    if is_closed and len(run) < 3:
        raise InputError("a closed contour needs at least 3 distinct points", file=name)
    return [run]


def _read_fast(lines: list[str]) -> tuple[np.ndarray, list[int]] | None:
    """Unchecked fast path for the common file: no comments, one width, all numbers finite.

    Returns None whenever anything is unusual; the checked reader then finds and names it.
    """
    start = 0
    while start < len(lines) and not lines[start].strip():
        start += 1
    if start < len(lines) and _is_header(_cells(lines[start])):
        start += 1
    body = lines[start:]
    if any("#" in line for line in body):
        return None
    numbers: list[int] = []
    width = 0
    tokens: list[str] = []
    for offset, line in enumerate(body):
        cells = line.replace(",", " ").replace("\t", " ").split()
        if not cells:
            continue
        if width == 0:
            width = len(cells)
        if len(cells) != width:
            return None
        tokens.extend(cells)
        numbers.append(start + offset + 1)
    if width not in (2, 3):
        return None
    try:
        values = np.array(tokens, dtype=np.float64)
    except ValueError:
        return None
    if not np.isfinite(values).all():
        return None
    return values.reshape(-1, width), numbers


def _read_checked(lines: list[str], name: str) -> tuple[np.ndarray, list[int]]:
    """The checked reader: every bad cell is an InputError with its line and column."""
    rows: list[list[float]] = []
    numbers: list[int] = []
    width = 0
    seen_data = False
    for lineno, line in enumerate(lines, start=1):
        cells = _cells(line)
        if not cells:
            continue
        if not seen_data and not rows and _is_header(cells):
            seen_data = True
            continue
        seen_data = True
        values = [_number(cell, name, lineno, col) for cell, col in cells]
        if width == 0:
            if len(values) not in (2, 3):
                raise InputError(
                    f"a point has 2 or 3 coordinates (x y [z]), this row has {len(values)}",
                    file=name, line=lineno, col=1,
                )
            width = len(values)
        elif len(values) != width:
            raise InputError(
                f"row has {len(values)} coordinates, earlier rows have {width}",
                file=name, line=lineno, col=cells[0][1],
            )
        rows.append(values)
        numbers.append(lineno)
    if not rows:
        raise InputError("no points: the file is empty or holds only comments", file=name)
    return np.asarray(rows, dtype=np.float64), numbers


def _number(cell: str, name: str, lineno: int, col: int) -> float:
    try:
        value = float(cell)
    except ValueError:
        raise InputError(f"{quote(cell)} is not a number", file=name, line=lineno,
                         col=col) from None
    if not math.isfinite(value):
        raise InputError(f"{quote(cell)} is not a finite number", file=name, line=lineno, col=col)
    return value


def looks_like_points(head: str) -> bool:
    """True when the first meaningful rows of ``head`` are numbers (after an optional header)."""
    checked = 0
    for line in head.splitlines():
        cells = _cells(line)
        if not cells:
            continue
        if checked == 0 and _is_header(cells):
            checked = 1
            continue
        try:
            [float(cell) for cell, _ in cells]
        except ValueError:
            return False
        if len(cells) not in (2, 3):
            return False
        checked += 1
        if checked >= 5:
            break
    return checked > 0
