"""G-code tokenizer: one line of text into a :class:`Block` of words, one left-to-right scan.

The grammar is LinuxCNC's (rs274ngc): a word is a letter (either case) and a real number;
spaces and tabs may stand anywhere between and inside words (``G 1 X 1 . 5`` is ``G1 X1.5``,
``N210G1X.796Y.6845`` needs none); ``( ... )`` comments (not nested) and ``;`` comments to the
end of the line; ``(MSG, ...)``-style active comments; an ``N`` number first; ``/`` block delete
as the first character; a ``%`` tape marker alone on its line; and, beyond rs274ngc, a
RepRap-style ``*NN`` checksum at the end (checked).  Every word keeps its 1-based column, so
that errors can point at it.  Characters outside ASCII are allowed only inside comments.

Refused here, with file, line and column: ``#`` parameters, ``[ ]`` expressions, O-words
(subroutines, loops; a bare ``O1001`` program-number line is allowed, as in LinuxCNC),
polar ``@ ^`` words, malformed or infinite numbers, unclosed or nested comments, control
bytes and any other character that is not G-code.
"""

from __future__ import annotations

import math
import re

from subtraj.core.errors import InputError

__all__ = ["Block", "tokenize", "ACTIVE_COMMENTS"]

# Active comments: LinuxCNC acts on these (messages, logs, probe files).
ACTIVE_COMMENTS = ("MSG,", "DEBUG,", "PRINT,", "LOG,", "LOGOPEN,", "LOGAPPEND,", "LOGCLOSE",
                   "PROBEOPEN", "PROBECLOSE")

# Fast path: a line made only of letter+number words (no spaces inside a word) and comments
# without control bytes; one fullmatch to accept the line, one findall to cut it.
# (at most 30 digits a side: no number overflows; longer ones take the general scanner)
_WORD_RE = r"[A-NP-Za-np-z][-+]?(?:[0-9]{1,30}(?:\.[0-9]{0,30})?|\.[0-9]{1,30})"
_COMMENT_BODY = r"[^()\x00-\x08\x0a-\x1f\x7f]*"
_TAIL_BODY = r"[^\x00-\x08\x0a-\x1f\x7f]*"
_SIMPLE_LINE = re.compile(
    rf"(?:[ \t]*(?:{_WORD_RE}|\({_COMMENT_BODY}\)))*[ \t]*(?:;{_TAIL_BODY})?"
)
_SIMPLE_UPPER_WORD = re.compile(r"([A-Z])([-+]?[0-9.]+)")
_SIMPLE_TOKEN = re.compile(
    rf"([A-Za-z])([-+]?[0-9.]+)|\(({_COMMENT_BODY})\)|;({_TAIL_BODY})"
)
# Slow path pieces, matched at the scan position (never on a slice).
_BLANK = re.compile(r"[ \t]*")
_NUMBER = re.compile(r"[ \t]*([-+]?)[ \t]*([0-9.][0-9. \t]*)?")
_VALID_NUMBER = re.compile(r"[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)")
_PROGRAM_NUMBER = re.compile(r"[Oo]([0-9]{1,9})(?=[ \t]*(?:$|[(;]))")
_CHECKSUM = re.compile(r"\*[ \t]*([0-9]+)[ \t]*(?:;.*)?")
_WHITESPACE = str.maketrans("", "", " \t")
_REFUSED = {
    "#": "'#' parameters are not supported (subtraj reads plain G-code only)",
    "[": "'[ ]' expressions are not supported (subtraj reads plain G-code only)",
    "]": "'[ ]' expressions are not supported (subtraj reads plain G-code only)",
    "@": "polar coordinates ('@' distance) are not supported",
    "^": "polar coordinates ('^' angle) are not supported",
}


class Block:
    """One tokenized line.

    line : 1-based line number; text : the line without its ending.
    g, m : G and M codes as integer tenths (``G59.1`` is 591, ``G1`` 10), in line order.
    words : every other word, upper-case letter -> value (as written, program units).
    comments : comment texts (without the brackets / semicolon), in line order.
    active : the line holds an active comment (MSG, DEBUG, PRINT, LOG..., PROBE...).
    block_delete : the line starts with '/'.  percent : the line is a '%' tape marker.
    number : the N word (None without).  program : a bare ``O1001`` program number line.
    Columns: :meth:`where` (computed on demand).
    """

    __slots__ = ("line", "text", "name", "g", "m", "words", "comments", "active",
                 "block_delete", "percent", "number", "program", "_spans")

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
        # key ('X', 'G10', 'M3') -> (col, text); None until asked for (fast path)
        self._spans: dict[str, tuple[int, str]] | None = None

    @property
    def empty(self) -> bool:
        """No words at all (blank, comment-only or tape-marker line)."""
        return not (self.g or self.m or self.words)

    def where(self, key: str) -> tuple[int, str]:
        """(1-based column, text as written) of the word ``key``: 'X', 'G10' (G1), 'M3'."""
        if self._spans is None:
            self._spans = _scan(self.text, self.name, self.line, Block(0, "", "")).spans()
        return self._spans.get(key, (1, self.text.strip()))

    def error(self, key: str, message: str) -> InputError:
        """An InputError at word ``key``, quoting it: ``'G41': cutter compensation ...``."""
        col, text = self.where(key)
        return InputError(f"{text!r}: {message}", file=self.name, line=self.line, col=col)

    def whole(self, letter: str) -> int:
        """The word ``letter`` as an integer (rs274ngc allows 1e-4 off); InputError if not."""
        value = self.words[letter]
        nearest = round(value)
        if abs(value - nearest) > 1e-4:
            raise self.error(letter, f"{letter} needs an integer value")
        return nearest

    def spans(self) -> dict[str, tuple[int, str]]:
        return self._spans or {}


def tokenize(text: str, *, name: str = "<input>", line: int = 1) -> Block:
    """Tokenize one line (no line ending; a trailing CR is allowed).  Raises InputError."""
    if text.endswith("\r"):
        text = text[:-1]
    block = Block(line, text, name)
    if _SIMPLE_LINE.fullmatch(text) is None:
        return _scan(text, name, line, block)
    words = block.words
    first_word = True
    if "(" in text or ";" in text:
        tokens = _SIMPLE_TOKEN.findall(text)
    else:  # words only: upper-case the line once
        tokens = _SIMPLE_UPPER_WORD.findall(text.upper())
    for letter, number, *comment in tokens:
        if not letter:
            _note_comment(block, comment[0] or comment[1])
            continue
        up = letter.upper()
        value = float(number)
        if up == "N" and first_word and value >= 0:
            block.number = int(value)
        elif up == "G" or up == "M":
            code = round(value * 10)
            if abs(value * 10 - code) > 1e-6:
                return _scan(text, name, line, Block(line, text, name))
            (block.g if up == "G" else block.m).append(code)
        elif up in words or up == "N":
            # repeated word, misplaced line number: the scanner says where and why
            return _scan(text, name, line, Block(line, text, name))
        else:
            words[up] = value
        first_word = False
    return block


def _error(name: str, line: int, col: int, message: str) -> InputError:
    return InputError(message, file=name, line=line, col=col)


def _scan(text: str, name: str, line: int, block: Block) -> Block:
    """The general scanner: every construct, every column, every error."""
    spans: dict[str, tuple[int, str]] = {}
    block._spans = spans
    size = len(text)
    pos = _BLANK.match(text, 0).end()  # type: ignore[union-attr]
    first_word = True
    if pos < size and text[pos] == "/":
        block.block_delete = True
        pos = _BLANK.match(text, pos + 1).end()  # type: ignore[union-attr]
    program = _PROGRAM_NUMBER.match(text, pos)
    if program is not None:  # 'O1001' alone: a program number, as LinuxCNC allows
        block.program = int(program.group(1))
        pos = program.end()
    if pos < size and text[pos] == "%":
        rest = _BLANK.match(text, pos + 1).end()  # type: ignore[union-attr]
        if rest < size and text[rest] not in "(;":
            raise _error(name, line, rest + 1, f"text after the '%' tape marker: {text[rest:]!r}")
        block.percent = True
        pos = rest
    while pos < size:
        char = text[pos]
        if char == " " or char == "\t":
            pos += 1
            continue
        if char == "(":
            close = text.find(")", pos + 1)
            if close < 0:
                raise _error(name, line, pos + 1, f"unclosed comment: {text[pos:]!r}")
            nested = text.find("(", pos + 1, close)
            if nested >= 0:
                raise _error(name, line, nested + 1,
                             f"nested comment: {text[pos:close + 1]!r}")
            body = text[pos + 1:close]
            _check_comment(body, name, line, pos + 2)
            _note_comment(block, body)
            pos = close + 1
            continue
        if char == ";":
            body = text[pos + 1:]
            _check_comment(body, name, line, pos + 2)
            _note_comment(block, body)
            break
        if char == "*":
            pos = _checksum(text, pos, name, line)
            break
        if ("A" <= char <= "Z") or ("a" <= char <= "z"):
            pos = _word(text, pos, name, line, block, spans, first_word)
            first_word = False
            continue
        raise _bad_character(text, pos, name, line)
    if block.program is not None and not block.empty:
        raise _error(name, line, text.upper().index("O") + 1,
                     f"a program number line ('O{block.program}') holds nothing else: "
                     f"{text.strip()!r}")
    return block


def _word(text: str, pos: int, name: str, line: int, block: Block,
          spans: dict[str, tuple[int, str]], first_word: bool) -> int:
    """Read the word at ``pos`` into ``block``; returns the position after it."""
    letter = text[pos].upper()
    col = pos + 1
    if letter == "O":
        raise _error(name, line, col, f"O-words (subroutines, loops) are not supported: "
                                      f"{text[pos:].strip()!r}")
    match = _NUMBER.match(text, pos + 1)
    assert match is not None  # the pattern matches the empty string
    end = match.end()
    written = text[pos:end].rstrip(" \t")
    if end < len(text) and text[end] in _REFUSED and not match.group(2):
        raise _error(name, line, end + 1, f"{_REFUSED[text[end]]}: {text[pos:].strip()!r}")
    number = match.group(1) + (match.group(2) or "").translate(_WHITESPACE)
    if _VALID_NUMBER.fullmatch(number) is None:
        # show the whole malformed run: 'X1..2', 'X-', 'X'
        stop = end
        while stop < len(text) and text[stop] in "0123456789.+-":
            stop += 1
        shown = text[pos:stop].rstrip(" \t") or letter
        raise _error(name, line, col, f"bad number in {shown!r}")
    value = float(number)
    if math.isinf(value):
        raise _error(name, line, col, f"number out of range in {written!r}")
    if letter == "G" or letter == "M":
        code = round(value * 10)
        if abs(value * 10 - code) > 1e-6:
            raise _error(name, line, col, f"unknown {letter} code {written!r}")
        key = f"{letter}{code}"
        spans.setdefault(key, (col, written))
        (block.g if letter == "G" else block.m).append(code)
        return end
    if letter in block.words or (letter == "N" and block.number is not None):
        raise _error(name, line, col, f"{written!r}: more than one {letter} word on the line")
    if letter == "N":
        if not first_word:
            raise _error(name, line, col, f"{written!r}: the N line number must come first")
        if value < 0:
            raise _error(name, line, col, f"{written!r}: negative line number")
        block.number = int(value)
        spans["N"] = (col, written)
        return end
    block.words[letter] = value
    spans[letter] = (col, written)
    return end


def _note_comment(block: Block, body: str) -> None:
    block.comments.append(body)
    head = body.lstrip(" \t").upper().replace(" ", "")
    if head.startswith(ACTIVE_COMMENTS):
        block.active = True


def _check_comment(body: str, name: str, line: int, col: int) -> None:
    """Comments may hold any printable character, latin-1 included; no control bytes."""
    for offset, char in enumerate(body):
        code = ord(char)
        if (code < 32 and char != "\t") or code == 127:
            raise _error(name, line, col + offset,
                         f"control character {code:#04x} in a comment (binary data?)")


def _checksum(text: str, pos: int, name: str, line: int) -> int:
    """``*NN`` at the end: NN must be the XOR of every character before the '*'."""
    match = _CHECKSUM.fullmatch(text, pos)
    if match is None:
        raise _error(name, line, pos + 1, f"bad checksum (want '*NN' at the end): "
                                          f"{text[pos:]!r}")
    expected = 0
    for char in text[:pos]:
        expected ^= ord(char)
    if int(match.group(1)) != expected:
        raise _error(name, line, pos + 1,
                     f"checksum {text[pos:match.end(1)]!r} does not match the line "
                     f"(XOR of its characters is {expected})")
    return len(text)


def _bad_character(text: str, pos: int, name: str, line: int) -> InputError:
    char = text[pos]
    code = ord(char)
    col = pos + 1
    if char in _REFUSED:
        return _error(name, line, col, f"{_REFUSED[char]}: {text[pos:].strip()!r}")
    if char == "/":
        return _error(name, line, col, "'/' block delete must be the first character of the line")
    if char == "%":
        return _error(name, line, col, "'%' tape marker must stand alone on its line")
    if code < 32 or code == 127:
        return _error(name, line, col, f"control character {code:#04x} (binary data?)")
    if code > 127:
        return _error(name, line, col,
                      f"character {char!r} ({code:#04x}) outside a comment (only ASCII there)")
    return _error(name, line, col, f"bad character {char!r}")
