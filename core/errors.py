"""The one error family of subtraj.

Every error that a user can cause derives from :class:`SubtrajError` and carries where it
happened (file, line, column, all optional).  ``str(err)`` is the message the CLI prints:
``FILE:LINE:COL: what is wrong``.
"""

from __future__ import annotations

#: A message quotes at most this many characters of the offending text.
QUOTE_CHARS = 80


def quote(text: str, limit: int = QUOTE_CHARS) -> str:
    """``repr(text)``, cut to its first ``limit`` characters (then ``...``) so that one
    huge line cannot flood a terminal."""
    if len(text) <= limit:
        return repr(text)
    return repr(text[:limit]) + f"... ({len(text)} characters)"


class SubtrajError(Exception):
    """Base of all errors that subtraj reports to the user (exit status 2)."""

    def __init__(
        self,
        message: str,
        *,
        file: str | None = None,
        line: int | None = None,
        col: int | None = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.file = file
        self.line = line
        self.col = col

    def located(
        self, *, file: str | None = None, line: int | None = None, col: int | None = None
    ) -> SubtrajError:
        """Fill in the location fields that are still unknown; returns ``self``."""
        if self.file is None:
            self.file = file
        if self.line is None:
            self.line = line
        if self.col is None:
            self.col = col
        return self

    def __str__(self) -> str:
        where = [str(part) for part in (self.file, self.line, self.col) if part is not None]
        return ":".join([*where, " " + self.message]) if where else self.message


class InputError(SubtrajError):
    """The input file is malformed or asks for something subtraj refuses."""


class UsageError(SubtrajError):
    """An option value is out of range or inconsistent with the input."""


class GeometryError(SubtrajError):
    """The geometry cannot be processed (e.g. fewer than two distinct points)."""


class BatchError(SubtrajError):
    """Some inputs of a batch failed (each one was reported on its own).  ``internal``: every
    failure was an internal error (exit status 1), not one the user can fix (2)."""

    def __init__(self, message: str, *, internal: bool = False) -> None:
        super().__init__(message)
        self.internal = internal
