"""One line as rs274ngc reads it: outside comments, blanks and CRs dropped and ASCII letters
lower-cased (LinuxCNC's ``close_and_downcase``), each kept character remembering its column in
the line as written, so that errors point at what the user wrote."""

from __future__ import annotations

from subtraj.core.errors import InputError, quote

__all__ = ["LineText"]

#: Blanks and CRs dropped, ASCII letters lower-cased (outside comments).
_REDUCE = str.maketrans({**{chr(c): chr(c + 32) for c in range(65, 91)}, " ": None,
                         "\t": None, "\r": None})


class LineText:
    """The reduced form of one line.

    raw : the line as written (no line ending); text : the reduced line; :meth:`col` the
    1-based column in ``raw`` of a character of ``text`` (the end of the line past the
    last).  Comments are kept whole (case and blanks as written); a ``;`` comment runs to the
    end of the line.  Raises InputError for an unclosed or nested ``(`` comment.
    """

    __slots__ = ("raw", "text", "_cols", "name", "line")

    def __init__(self, raw: str, *, name: str, line: int) -> None:
        self.raw = raw
        self.name = name
        self.line = line
        self._cols: list[int] | None = None
        if "(" not in raw and ";" not in raw:  # the common line: blanks out, lower case
            self.text = raw.translate(_REDUCE)
            return
        kept: list[str] = []
        cols: list[int] = []
        self._cols = cols
        opened = -1  # index of the '(' of an open comment
        for index, char in enumerate(raw):
            if opened >= 0:
                if char == "(":
                    raise InputError(f"nested comment: {quote(raw[opened:].strip())}",
                                     file=name, line=line, col=index + 1)
                if char == ")":
                    opened = -1
            elif char == ";":
                kept.extend(raw[index:])
                cols.extend(range(index + 1, len(raw) + 1))
                break
            elif char in " \t\r":
                continue
            elif char == "(":
                opened = index
            elif "A" <= char <= "Z":
                char = char.lower()
            kept.append(char)
            cols.append(index + 1)
        if opened >= 0:
            raise InputError(f"unclosed comment: {quote(raw[opened:])}", file=name,
                             line=line, col=opened + 1)
        self.text = "".join(kept)
        cols.append(len(raw) + 1)

    def col(self, index: int) -> int:
        """The column (1-based, in the line as written) of reduced character ``index``."""
        cols = self._cols
        if cols is None:
            cols = self._cols = [at + 1 for at, char in enumerate(self.raw)
                                 if char not in " \t\r"] + [len(self.raw) + 1]
        return cols[min(index, len(cols) - 1)]

    def written(self, start: int, stop: int) -> str:
        """The text as written of reduced characters ``start:stop``."""
        if stop <= start:
            return ""
        first = self.col(start) - 1
        last = self.col(stop - 1)
        return self.raw[first:last]

    def error(self, index: int, message: str) -> InputError:
        """An InputError at reduced character ``index``."""
        return InputError(message, file=self.name, line=self.line, col=self.col(index))
