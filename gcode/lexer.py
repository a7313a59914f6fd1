"""G-code lexing: the kernel's tables (:mod:`subtraj.gcode.lex_kernel`, the one recogniser of
the line grammar) as :class:`Block` objects and :class:`~subtraj.core.errors.InputError`\\ s.

:func:`tokenize` reads one line of text; :func:`lex_buffer` the lines of a byte buffer, a
:class:`Chunk` of tables at a time, which the interpreter reads directly (its fast paths) or as
blocks (:meth:`Chunk.block`).  Every word keeps its 1-based column, so that errors point at it.
The grammar and what is refused are in :mod:`~subtraj.gcode.lex_kernel`'s docstring; refused
here too: malformed or infinite numbers, unclosed or nested comments, control bytes and any
other character that is not G-code.  A line of the language (``#`` parameters, ``[ ]``
expressions, O-words, polar ``@ ^`` words) carries its own error code: the language stage
(:mod:`subtraj.gcode.language`) reads it; :func:`tokenize` of such a line raises that error.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np

from subtraj.core.errors import InputError, quote
from subtraj.core.jit import compiled
from subtraj.gcode import lex_kernel as k
from subtraj.gcode.lex_kernel import ACTIVE_COMMENTS, lex

__all__ = ["Block", "Chunk", "apply_dialect", "tokenize", "lex_text", "lex_buffer", "warm_up",
           "ACTIVE_COMMENTS", "CHUNK_LINES"]

#: Lines per chunk of :func:`lex_buffer` (its tables: about 110 bytes a line, 56 a word).
CHUNK_LINES = 8192

_LANGUAGE = "a line of the language, read by its reader, not as plain G-code"
_REFUSED = {
    k.ERR_PARAMETER: f"'#' parameter: {_LANGUAGE}",
    k.ERR_EXPRESSION: f"'[ ]' expression: {_LANGUAGE}",
    k.ERR_POLAR_DISTANCE: f"polar '@' distance: {_LANGUAGE}",
    k.ERR_POLAR_ANGLE: f"polar '^' angle: {_LANGUAGE}",
}
# The message of each error code.  {q}: the quoted text; {qs}: from there to the line end,
# stripped; {qr}: the quoted text, trailing blanks dropped; {line}: the line stripped; {aux}:
# the kernel's L_ERROR_AUX; {char}, {code}: the character at the error and its code; {letter}.
_MESSAGES: dict[int, str] = {
    k.ERR_PERCENT_TEXT: "text after the '%' tape marker: {q}",
    k.ERR_UNCLOSED_COMMENT: "unclosed comment: {q}",
    k.ERR_NESTED_COMMENT: "nested comment: {q}",
    k.ERR_COMMENT_CONTROL: "control character {code:#04x} in a comment (binary data?)",
    k.ERR_CHECKSUM_FORMAT: "bad checksum (want '*NN' at the end): {q}",
    k.ERR_CHECKSUM_MISMATCH:
        "checksum {q} does not match the line (XOR of its characters is {aux})",
    k.ERR_O_WORD: f"O-word: {_LANGUAGE}: {{qs}}",
    **{code: text + ": {qs}" for code, text in _REFUSED.items()},
    k.ERR_BAD_NUMBER: "bad number in {qr}",
    k.ERR_OUT_OF_RANGE: "number out of range in {q}",
    k.ERR_BAD_CODE: "unknown {letter} code {q}",
    k.ERR_REPEATED: "{q}: more than one {letter} word on the line",
    k.ERR_N_NOT_FIRST: "{q}: the N line number must come first",
    k.ERR_N_NEGATIVE: "{q}: negative line number",
    k.ERR_BLOCK_DELETE_POSITION: "'/' block delete must be the first character of the line",
    k.ERR_PERCENT_POSITION: "'%' tape marker must stand alone on its line",
    k.ERR_CONTROL: "control character {code:#04x} (binary data?)",
    k.ERR_NON_ASCII: "character {char!r} ({code:#04x}) outside a comment (only ASCII there)",
    k.ERR_BAD_CHARACTER: "bad character {char!r}",
    k.ERR_PROGRAM_LINE: "a program number line ('O{aux}') holds nothing else: {line}",
    k.ERR_CHECKSUM_REFUSED: "bad character '*' used: a '*NN' checksum, which this "
                            "controller does not read",
    k.ERR_LINE_TOO_LONG: "line too long: more than {aux} characters",
}


class Block:
    """One line's words.

    line : 1-based line number; text : the line without its ending.
    g, m : G and M codes as integer tenths (``G59.1`` is 591, ``G1`` 10), in line order.
    words : every other word, upper-case letter -> value (as written, program units).
    comments : comment texts (without the brackets / semicolon), in line order.
    active : the line holds an active comment (MSG, DEBUG, PRINT, LOG..., PROBE...).
    block_delete : the line starts with '/'.  percent : the line is a '%' tape marker.
    number : the N word (None without).  program : a bare ``O1001`` program number line.
    holes : the (x, y) of each repeat of an incremental canned cycle with polar words
    (program units; they turn about the origin, :mod:`subtraj.gcode.language.polar`), None
    for every other line.  Columns: :meth:`where` (the line lexed again, on demand: errors
    only).
    """

    __slots__ = ("line", "text", "name", "g", "m", "words", "comments", "active",
                 "block_delete", "percent", "number", "program", "holes", "_spans")

    def __init__(self, line: int, text: str, name: str) -> None:
        self.line = line
        self.text = text
        self.name = name
        self.g: list[int] = []
        self.m: list[int] = []
        self.words: dict[str, float] = {}
        self.comments: list[str] = []
        self.active = False
        self.block_delete = False
        self.percent = False
        self.number: int | None = None
        self.program: int | None = None
        self.holes: list[tuple[float, float]] | None = None
        self._spans: dict[str, tuple[int, str]] | None = None

    @property
    def empty(self) -> bool:
        """No words at all (blank, comment-only or tape-marker line)."""
        return not (self.g or self.m or self.words)

    def where(self, key: str) -> tuple[int, str]:
        """(1-based column, text as written) of the word ``key``: 'X', 'G10' (G1), 'M3'."""
        if self._spans is None:
            self._spans = _one_line(self.text, self.line).spans(0)
        return self._spans.get(key, (1, self.text.strip()))

    def set_spans(self, spans: dict[str, tuple[int, str]]) -> None:
        """The columns and texts :meth:`where` gives, for a block not lexed from its text
        (a line of the language stage, :mod:`subtraj.gcode.language`)."""
        self._spans = spans

    def error(self, key: str, message: str) -> InputError:
        """An InputError at word ``key``, quoting it: ``'G41': cutter compensation ...``."""
        col, text = self.where(key)
        return InputError(f"{quote(text)}: {message}", file=self.name, line=self.line, col=col)

    def whole(self, letter: str) -> int:
        """The word ``letter`` as an integer (rs274ngc allows 1e-4 off); InputError if not."""
        value = self.words[letter]
        nearest = round(value)
        if abs(value - nearest) > 1e-4:
            raise self.error(letter, f"{letter} needs an integer value")
        return nearest


class Chunk:
    """Lexed lines ``first_line ..`` (1-based) of a buffer: the kernel's tables.

    source : the buffer as text (latin-1: one character a byte, so the tables' offsets are
    its indices).  lines (L, LINE_COLUMNS), words (W, WORD_COLUMNS), comments (C,
    COMMENT_COLUMNS) : int64 tables; values (W,) float64 (see :mod:`~subtraj.gcode.lex_kernel`).
    """

    __slots__ = ("source", "first_line", "lines", "words", "values", "comments", "_texts")

    def __init__(self, source: str, first_line: int, tables: tuple[np.ndarray, ...]) -> None:
        self.source = source
        self.first_line = first_line
        self.lines, self.words, self.values, self.comments = tables
        self._texts: list[str] | None = None

    def __len__(self) -> int:
        return len(self.lines)

    def texts(self) -> list[str]:
        """(L,) every line's text, without its ending."""
        if self._texts is None:
            start, end = int(self.lines[0, k.L_START]), int(self.lines[-1, k.L_END])
            if len(self.lines) == 1:  # maybe one line holding an LF (tokenize)
                self._texts = [self.source[start:end]]
            else:  # consecutive lines: the text between two is the line end, CRs and LF
                self._texts = self.source[start:end].split("\n")
                if "\r" in self.source[start:end]:
                    self._texts = [text.rstrip("\r") for text in self._texts]
        return self._texts

    def _words(self, row: list[int]) -> tuple[list[list[int]], list[float]]:
        """The word rows and values of the line whose row of ``lines`` is ``row``."""
        first, last = row[k.L_FIRST_WORD], row[k.L_FIRST_WORD] + row[k.L_WORDS]
        return self.words[first:last].tolist(), self.values[first:last].tolist()

    def block(self, index: int, name: str) -> Block:
        """Line ``index`` as a :class:`Block`; raises its InputError if it has one."""
        row = self.lines[index].tolist()
        if row[k.L_ERROR] or row[k.L_FLAGS] & k.LF_SLOW:
            error = self.error(index, name)
            if error is not None:
                raise error
        source = self.source
        block = Block(self.first_line + index, source[row[k.L_START]:row[k.L_END]], name)
        words = block.words
        rows, values = self._words(row)
        for word, value in zip(rows, values, strict=True):
            letter = chr(word[k.W_LETTER])
            if letter == "G":
                block.g.append(round(value * 10))
            elif letter == "M":
                block.m.append(round(value * 10))
            elif letter == "N":
                block.number = int(value)
            else:
                words[letter] = value
        if row[k.L_COMMENTS]:
            first = row[k.L_FIRST_COMMENT]
            block.comments = [source[start:end] for _, start, end
                              in self.comments[first : first + row[k.L_COMMENTS]].tolist()]
        flags = row[k.L_FLAGS]
        block.active = bool(flags & k.LF_ACTIVE)
        block.block_delete = bool(flags & k.LF_BLOCK_DELETE)
        block.percent = bool(flags & k.LF_PERCENT)
        if flags & k.LF_PROGRAM:
            block.program = row[k.L_PROGRAM]
        return block

    def spans(self, index: int) -> dict[str, tuple[int, str]]:
        """{'X' | 'G10' | 'N': (1-based column, text as written)} of line ``index``'s words
        (a G or M code: its first)."""
        self.error(index, "")  # converts the slow words
        spans: dict[str, tuple[int, str]] = {}
        for word, value in zip(*self._words(self.lines[index].tolist()), strict=True):
            letter = chr(word[k.W_LETTER])
            span = (word[k.W_COL], self.source[word[k.W_START]:word[k.W_END]])
            if letter in "GM":
                spans.setdefault(f"{letter}{round(value * 10)}", span)
            else:
                spans[letter] = span
        return spans

    def error(self, index: int, name: str) -> InputError | None:
        """Line ``index``'s first error (None: none), its slow words converted.

        The kernel leaves to Python the numbers it cannot convert exactly (``WF_SLOW``) and
        the checks that depend on their value: out of range (``float()`` gives inf), G/M codes
        that are not multiples of 0.1 and negative line numbers.  Those words come before the
        kernel's own error on the line (it stops there), so they are reported first."""
        row = self.lines[index]
        flags = int(row[k.L_FLAGS])
        if flags & k.LF_SLOW:
            first = int(row[k.L_FIRST_WORD])
            for w in range(first, first + int(row[k.L_WORDS])):
                start, end, col, letter, slow = (
                    int(v) for v in self.words[w, [k.W_START, k.W_END, k.W_COL, k.W_LETTER,
                                                   k.W_FLAGS]])
                if not slow & k.WF_SLOW:
                    continue
                value = float(self._number(start, end))
                if math.isinf(value):
                    return self._error(index, name, k.ERR_OUT_OF_RANGE, col, (start, end))
                if letter in (71, 77):
                    tenths = value * 10  # inf beyond 1.8e307: an unknown code too
                    if math.isinf(tenths) or abs(tenths - round(tenths)) > 1e-6:
                        return self._error(index, name, k.ERR_BAD_CODE, col, (start, end))
                elif letter == 78 and value < 0:
                    return self._error(index, name, k.ERR_N_NEGATIVE, col, (start, end))
                self.values[w] = value
        if row[k.L_ERROR] == k.ERR_NONE:
            return None
        start, end = int(row[k.L_ERROR_START]), int(row[k.L_ERROR_END])
        if flags & k.LF_ERROR_AT_SLOW and math.isinf(float(self._number(start, end))):
            # out of range comes before the kernel's word error
            return self._error(index, name, k.ERR_OUT_OF_RANGE, int(row[k.L_ERROR_COL]),
                               (start, end))
        return self._error(index, name, int(row[k.L_ERROR]), int(row[k.L_ERROR_COL]),
                           (start, end))

    def _number(self, start: int, end: int) -> str:
        """The number of the word at ``start:end``, blanks dropped (``float()`` reads it)."""
        return self.source[start + 1:end].replace(" ", "").replace("\t", "")

    def _error(self, index: int, name: str, code: int, col: int, span: tuple[int, int]
               ) -> InputError:
        """Error ``code`` of line ``index`` at ``col``, quoting ``span``."""
        row = self.lines[index]
        line_start = int(row[k.L_START])
        text = self.source[line_start:int(row[k.L_END])]
        a, b = span[0] - line_start, span[1] - line_start
        quoted = text[a:b]
        char = text[col - 1] if 0 < col <= len(text) else ""
        message = _MESSAGES[code].format(
            q=quote(quoted), qs=quote(text[a:].strip()), qr=quote(quoted.rstrip(" \t")),
            line=quote(text.strip()), aux=int(row[k.L_ERROR_AUX]), char=char,
            code=ord(char) if char else 0, letter=text[a:a + 1].upper(),
        )
        return InputError(message, file=name, line=self.first_line + index, col=col)


def apply_dialect(chunk: Chunk, *, max_line: int | None, checksums: bool) -> Chunk:
    """Mark in ``chunk``'s table (as the first error of their line) the lines longer than
    ``max_line`` characters (None: any length) and, without ``checksums``, the lines that
    end in a ``*NN`` checksum; returns ``chunk``."""
    lines = chunk.lines
    clean = lines[:, k.L_ERROR] == k.ERR_NONE
    if max_line is not None:
        long = np.flatnonzero(lines[:, k.L_END] - lines[:, k.L_START] > max_line)
        for row in long.tolist():  # over any other error: the controller stops reading there
            start = int(lines[row, k.L_START])
            lines[row, [k.L_ERROR, k.L_ERROR_COL, k.L_ERROR_START, k.L_ERROR_END,
                        k.L_ERROR_AUX]] = (k.ERR_LINE_TOO_LONG, max_line + 1,
                                           start + max_line, start + max_line, max_line)
            lines[row, k.L_FLAGS] &= ~(k.LF_SLOW | k.LF_ERROR_AT_SLOW)
            clean[row] = False
    if not checksums:
        marked = np.flatnonzero(clean & (lines[:, k.L_FLAGS] & k.LF_CHECKSUM != 0))
        for row in marked.tolist():
            start = int(lines[row, k.L_START])
            star = start + _checksum_at(chunk.source[start:int(lines[row, k.L_END])])
            lines[row, [k.L_ERROR, k.L_ERROR_COL, k.L_ERROR_START, k.L_ERROR_END]] = (
                k.ERR_CHECKSUM_REFUSED, star - start + 1, star, star + 1)
            lines[row, k.L_FLAGS] &= ~k.LF_ERROR_AT_SLOW
    return chunk


def _checksum_at(text: str) -> int:
    """The index of the ``*`` of a line's checksum (outside its comments)."""
    depth = 0
    for index, char in enumerate(text):
        if char == "(":
            depth = 1
        elif char == ")":
            depth = 0
        elif char == "*" and not depth:
            return index
    raise AssertionError("a line flagged LF_CHECKSUM has a '*'")


def tokenize(text: str, *, name: str = "<input>", line: int = 1) -> Block:
    """Tokenize one line (no line ending; trailing CRs are allowed).  Raises InputError."""
    return _one_line(text, line).block(0, name)


def _one_line(text: str, line: int) -> Chunk:
    """``text`` lexed as one line (an LF in it is a control character) by the plain-Python
    kernel."""
    data = _bytes(text)
    bound = len(data) // 2 + 1  # every word and comment takes two bytes, but one ';'
    lines, words, values, comments = k.new_tables(1, bound, bound)
    _, n_words, n_comments, _ = lex(data, 0, len(data), True, lines, words, values, comments)
    return Chunk(text, line, (lines, words[:n_words], values[:n_words], comments[:n_comments]))


def lex_text(lines: list[str], first_line: int) -> Iterator[Chunk]:
    """Lines of text (without their endings) lexed by the plain-Python kernel: one chunk,
    but a line holding an LF is lexed alone (the LF is a control character in it)."""
    if any("\n" in text for text in lines):
        for index, text in enumerate(lines):
            yield _one_line(text, first_line + index)
        return
    text = "\n".join(lines) + "\n"  # the last line may be empty
    yield from lex_buffer(_bytes(text), first_line, lines=len(lines), source=text)


def _bytes(text: str) -> bytes:
    try:
        return text.encode("latin-1")
    except UnicodeEncodeError:  # not G-code, but say where: 0x80 is refused as non-ASCII
        return bytes(min(ord(char), 0x80) for char in text)


def lex_buffer(data: bytes, first_line: int, kernel: Callable[..., Any] = lex,
               lines: int = CHUNK_LINES, source: str | None = None) -> Iterator[Chunk]:
    """The lines of ``data`` (whole lines: the last one ends at its end), ``lines`` at a time.

    kernel : :func:`~subtraj.gcode.lex_kernel.lex` (plain Python, reads ``bytes``) or its
    compiled form (reads a read-only np.uint8 view, no copy).  source : ``data`` as text
    (default: decoded as latin-1).  Each chunk has tables of its own, grown for lines with
    many words or comments."""
    buf: Any = data if kernel is lex else np.frombuffer(data, dtype=np.uint8)
    if source is None:
        source = data.decode("latin-1")
    pos, size = 0, len(data)
    words_per_line, comments_per_line = 4, 1
    while pos < size:
        tables = k.new_tables(lines, lines * words_per_line, lines * comments_per_line)
        n_lines, n_words, n_comments, after = kernel(buf, pos, size, False, *tables)
        if n_lines == 0:  # one line with more words or comments than the tables hold
            words_per_line *= 4
            comments_per_line *= 4
            continue
        table, words, values, comments = tables
        yield Chunk(source, first_line,
                    (table[:n_lines], words[:n_words], values[:n_words], comments[:n_comments]))
        first_line += n_lines
        pos = after


def warm_up() -> None:
    """Load the compiled lexer's machine code (:func:`subtraj.core.jit.preload`)."""
    fast = compiled(lex)
    if fast is not None:
        data = np.frombuffer(b"G1 X1\n", dtype=np.uint8)  # read-only, as lex_buffer passes it
        fast(data, 0, len(data), False, *k.new_tables(1, 4, 1))
