"""Text that goes into a comment of the output (an input's file name, a profile's name): made
safe, never refused.

A comment ``( ... )`` ends at its first ``)`` and at the end of its line, so a file name with a
parenthesis or a line break in it would end the comment early and the rest would be read as
G-code (a name with a newline and ``G0 X500`` in it would move the machine).  And the program
is written in latin-1, which holds no ``€`` and no ``部``.  So every character that is a
control character (C0, DEL, C1, the Unicode line and paragraph separators), a parenthesis, or
not in the output's encoding (a name's undecodable bytes, which Python keeps as lone
surrogates, among them) is replaced: ``(`` and ``)`` by ``[`` and ``]``, the others by ``?``.
"""

from __future__ import annotations

import unicodedata

__all__ = ["comment_safe"]

#: Replacements kept readable.
_BRACKETS = {"(": "[", ")": "]"}


def comment_safe(text: str, encoding: str = "latin-1") -> str:
    """``text`` with every character that a comment of a program in ``encoding`` cannot
    carry replaced (``(`` ``)`` by ``[`` ``]``, anything else by ``?``); never raises."""
    out = []
    for char in str(text):
        if char in _BRACKETS:
            out.append(_BRACKETS[char])
        elif unicodedata.category(char) in ("Cc", "Cs", "Zl", "Zp") or not _encodable(char,
                                                                                   encoding):
            out.append("?")
        else:
            out.append(char)
    return "".join(out)


def _encodable(char: str, encoding: str) -> bool:
    try:
        char.encode(encoding)
    except (UnicodeEncodeError, LookupError):
        return False
    return True
