"""LinuxCNC's tool table, for the tool length offsets of a program streamed in machine
coordinates (``--tool-table FILE``).

One tool a line, words separated by blanks, ``;`` starts a comment: ``T1 P1 D6.000 Z+0.000
;6 mm end mill``.  ``T`` is the tool number and ``Z`` its length offset (mm); the other words
(pocket, diameter, X, orientation ...) are read past.  A tool the table does not list, and
every tool where no table is given, has a length of 0 (as LinuxCNC's simulated machines).
"""

from __future__ import annotations

import re

from subtraj.core.errors import InputError

__all__ = ["read_tool_table", "MAX_TOOL_TABLE_BYTES"]

#: A tool table is a few kB; anything bigger is not one.
MAX_TOOL_TABLE_BYTES = 1 << 20

_WORD = re.compile(r"([A-Za-z])\s*([-+]?(?:\d+\.?\d*|\.\d+))")


def read_tool_table(text: str, *, source: str) -> dict[int, float]:
    """Tool number -> length offset (mm) of a tool table's text; InputError names the
    file, line and column of a line it cannot read."""
    lengths: dict[int, float] = {}
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split(";", 1)[0]
        if not line.strip():
            continue
        words: dict[str, float] = {}
        position = 0
        for match in _WORD.finditer(line):
            if line[position:match.start()].strip():
                break
            words[match.group(1).upper()] = float(match.group(2))
            position = match.end()
        rest = line[position:].strip()
        if rest or "T" not in words:
            col = len(line) - len(line.lstrip()) + 1 if "T" not in words else position + 1
            what = "a tool line starts with T<number>" if "T" not in words else \
                f"{rest[:20]!r} is not a word of a tool line"
            raise InputError(what, file=source, line=number, col=col)
        tool = words["T"]
        if tool != int(tool) or tool < 0:
            raise InputError(f"T{tool}: a tool number is a whole number", file=source,
                             line=number, col=1)
        lengths[int(tool)] = words.get("Z", 0.0)
    return lengths
