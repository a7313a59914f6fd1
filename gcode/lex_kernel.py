"""The G-code lexer's kernel: byte lines -> word, line and comment tables; the one recogniser
of the line grammar (:mod:`subtraj.gcode.lexer` builds blocks and errors from its tables).

:func:`lex` is plain Python that numba compiles unchanged (:mod:`subtraj.core.jit`); it uses
only numpy arrays, ints, floats and loops.  The grammar is LinuxCNC's (rs274ngc):

* a word is a letter (either case) and a real number; spaces and tabs may stand anywhere between
  and inside words (``G 1 X 1 . 5`` is ``G1 X1.5``, ``N210G1X.796Y.6845`` needs none);
* ``( ... )`` comments (not nested), a ``;`` comment to the end of the line; active comments
  (``MSG,`` ``DEBUG,`` ... :data:`ACTIVE_COMMENTS`) are flagged;
* an ``N`` number first, ``/`` block delete first, ``%`` tape marker alone on its line (a comment
  may follow it), a bare ``O1001`` program-number line, and, beyond rs274ngc, a RepRap-style
  ``*NN`` checksum at the end (the XOR of every byte before the ``*``);
* refused with an error code and a column: control bytes, bytes > 127 outside comments,
  malformed numbers, repeated letters, G/M codes that are not multiples of 0.1; and, with codes
  of their own, the language (``# [ ] @ ^``, O-words), whose lines the language stage reads.

Lines end at LF; the CRs right before it (CRLF, CR CR LF) belong to the line ending.  Bytes are
latin-1 characters, so byte offsets are columns.

Tables (preallocated by the caller, filled from row 0; offsets are absolute in ``buf``):
``lines`` (L, LINE_COLUMNS) int64, one row per line, columns ``L_*``; ``words`` (W,
WORD_COLUMNS) int64, one row per word in line order, columns ``W_*``; ``values`` (W,) float64,
each word's number (NaN where ``WF_SLOW``); ``comments`` (C, COMMENT_COLUMNS) int64, one row per
comment body, columns ``C_*``.

Numbers are converted here only where that is exact: an integer mantissa m (trailing zeros held
back) of at most 18 digits and m <= 2**53, and a power of ten 10**k with k <= 22 (m / 10**k and
m * 10**k are then one correctly rounded operation: the double nearest the decimal, Python's
``float()``; m * 10**k for 22 < k <= 37 while m * 10**(k - 22) <= 2**53).  Any other number is
flagged ``WF_SLOW``, for ``float()`` in Python, with the checks that depend on its value.

Errors: the first error of a line sets ``L_ERROR`` (an ``ERR_*`` code), ``L_ERROR_COL``
(1-based), ``L_ERROR_START``/``L_ERROR_END`` (the text its message quotes) and ``L_ERROR_AUX``
(a byte, a checksum or a program number); the words before the error are kept, and lexing goes
on with the next line.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["lex", "new_tables", "ACTIVE_COMMENTS"]

# word table columns
W_LINE = 0  #: row of the word's line in the ``lines`` table of the same call
W_LETTER = 1  #: upper-case ASCII code of the letter
W_COL = 2  #: 1-based column of the letter
W_START = 3  #: byte offset of the letter
W_END = 4  #: byte offset after the word as written (trailing blanks not included)
W_FLAGS = 5  #: ``WF_*`` bits
WORD_COLUMNS = 6
WF_SLOW = 1  #: the number is not converted (value NaN): ``float()`` it in Python

# line table columns
L_START = 0  #: byte offset of the line
L_END = 1  #: byte offset of its end (before the CRs and the LF)
L_FIRST_WORD = 2  #: row of its first word in ``words``
L_WORDS = 3  #: number of words (G, M and N included; not the failing word of an error)
L_FIRST_COMMENT = 4  #: row of its first comment in ``comments``
L_COMMENTS = 5  #: number of comments
L_FLAGS = 6  #: ``LF_*`` bits
L_ERROR = 7  #: ``ERR_*`` code of the first error, 0 = none
L_ERROR_COL = 8  #: its 1-based column
L_ERROR_START = 9  #: start of the text its message quotes
L_ERROR_END = 10  #: end of that text
L_ERROR_AUX = 11  #: the offending byte, the checksum wanted, the program number
L_PROGRAM = 12  #: the ``O1001`` program number of the line, -1 = none
LINE_COLUMNS = 13
LF_ACTIVE = 1  #: an active comment (MSG, DEBUG, PRINT, LOG..., PROBE...)
LF_BLOCK_DELETE = 2  #: ``/`` first
LF_PERCENT = 4  #: a ``%`` tape-marker line
LF_PROGRAM = 8  #: a bare ``O1001`` program-number line
LF_SLOW = 16  #: a word has ``WF_SLOW``
LF_ERROR_AT_SLOW = 32  #: the error is at a word whose number is ``WF_SLOW``
LF_EMPTY = 64  #: no G, M or other word (``N`` alone does not count)
LF_CHECKSUM = 128  #: a ``*NN`` checksum that matches

# comment table columns
C_LINE = 0  #: row of the comment's line
C_START = 1  #: byte offset of the body (after ``(`` or ``;``)
C_END = 2  #: byte offset after the body (the ``)`` or the line end)
COMMENT_COLUMNS = 3

# error codes (messages: subtraj.gcode.lexer)
ERR_NONE = 0
ERR_PERCENT_TEXT = 1
ERR_UNCLOSED_COMMENT = 2
ERR_NESTED_COMMENT = 3
ERR_COMMENT_CONTROL = 4
ERR_CHECKSUM_FORMAT = 5
ERR_CHECKSUM_MISMATCH = 6
ERR_O_WORD = 7
ERR_PARAMETER = 8
ERR_EXPRESSION = 9
ERR_POLAR_DISTANCE = 10
ERR_POLAR_ANGLE = 11
ERR_BAD_NUMBER = 12
ERR_OUT_OF_RANGE = 13
ERR_BAD_CODE = 14
ERR_REPEATED = 15
ERR_N_NOT_FIRST = 16
ERR_N_NEGATIVE = 17
ERR_BLOCK_DELETE_POSITION = 18
ERR_PERCENT_POSITION = 19
ERR_CONTROL = 20
ERR_NON_ASCII = 21
ERR_BAD_CHARACTER = 22
ERR_PROGRAM_LINE = 23
# set after the kernel, by subtraj.gcode.lexer.apply_dialect
ERR_CHECKSUM_REFUSED = 24  #: a checksum where the dialect has none
ERR_LINE_TOO_LONG = 25  #: a line longer than the dialect reads (L_ERROR_AUX: the limit)

#: Active comments: LinuxCNC acts on these (messages, logs, probe files).
ACTIVE_COMMENTS = ("MSG,", "DEBUG,", "PRINT,", "LOG,", "LOGOPEN,", "LOGAPPEND,", "LOGCLOSE",
                   "PROBEOPEN", "PROBECLOSE")
# The same as one flat tuple of ints for the kernel: length, bytes, length, bytes, ... (an
# immutable global: numba freezes it into the compiled code).  A comment is active when, after
# leading blanks, with spaces dropped and ASCII letters upper-cased, it starts with one.
_ACTIVE_KEYS: tuple[int, ...] = tuple(
    code for key in ACTIVE_COMMENTS for code in (len(key), *key.encode("ascii"))
)
_MAX_EXACT = 9007199254740992  # 2**53: larger mantissas are not exact doubles
_TENS: tuple[int, ...] = tuple(10**k for k in range(19))  # mantissas stay below 10**18


def _byte_error(byte: int) -> int:
    """The error of ``byte`` where a word, a comment or a line end should stand."""
    special = {35: ERR_PARAMETER, 91: ERR_EXPRESSION, 93: ERR_EXPRESSION,
               64: ERR_POLAR_DISTANCE, 94: ERR_POLAR_ANGLE, 47: ERR_BLOCK_DELETE_POSITION,
               37: ERR_PERCENT_POSITION}
    if byte in special:
        return special[byte]
    if byte < 32 or byte == 127:
        return ERR_CONTROL
    return ERR_NON_ASCII if byte > 127 else ERR_BAD_CHARACTER


_BYTE_ERROR: tuple[int, ...] = tuple(_byte_error(byte) for byte in range(256))


def new_tables(
    n_lines: int, n_words: int, n_comments: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Empty output tables for :func:`lex`: (lines, words, values, comments)."""
    return (np.empty((n_lines, LINE_COLUMNS), dtype=np.int64),
            np.empty((n_words, WORD_COLUMNS), dtype=np.int64),
            np.empty(n_words, dtype=np.float64),
            np.empty((n_comments, COMMENT_COLUMNS), dtype=np.int64))


def lex(
    buf: Any,
    pos: int,
    stop: int,
    one_line: bool,
    lines: np.ndarray,
    words: np.ndarray,
    values: np.ndarray,
    comments: np.ndarray,
) -> tuple[int, int, int, int]:
    """Lex the lines of ``buf[pos:stop]`` into the tables, as many whole lines as fit.

    buf : the bytes, a (N,) np.uint8 array (compiled kernel; may be read-only) or ``bytes``
        (pure Python, where indexing bytes is faster).
    pos, stop : byte range; ``pos`` must be a line start, ``stop`` ends the last line.
    one_line : the range is one line (an LF in it is a control byte, as in a line of text).
    lines (L, LINE_COLUMNS) int64, words (W, WORD_COLUMNS) int64, values (W,) float64,
    comments (C, COMMENT_COLUMNS) int64 : output, filled from row 0 (see the module doc).
    Returns (n_lines, n_words, n_comments, next_pos): rows filled, and where the next call
    starts.  A line is written whole or not at all: ``n_lines == 0`` with ``next_pos < stop``
    means the tables are too small for the next line (grow words or comments).
    """
    line_cap = lines.shape[0]
    word_cap = words.shape[0]
    comment_cap = comments.shape[0]
    pow10 = np.empty(23)
    p = 1.0
    for k in range(23):  # exact: every power up to 1e22 is a double
        pow10[k] = p
        p *= 10.0
    n_keys = len(_ACTIVE_KEYS)
    nl = 0
    nw = 0
    nc = 0
    eol = -1 if one_line else 10
    while nl < line_cap and (pos < stop or (one_line and nl == 0)):  # one line, maybe empty
        e = pos
        while e < stop and buf[e] != eol:
            e += 1
        nxt = e + 1 if e < stop else e
        end = e
        while end > pos and buf[end - 1] == 13:  # CRs before the LF belong to the line end
            end -= 1
        flags = 0
        w0 = nw
        c0 = nc
        err = 0
        err_col = 0
        err_a = 0
        err_b = 0
        aux = 0
        program = -1
        o_col = 0
        seen = 0  # letters already given (bit 0 = 'A'), G, M and N apart
        has_n = False
        first = True
        codes = False  # a G, M or other word: the line is not 'empty'
        full = False
        i = pos
        while i < end and (buf[i] == 32 or buf[i] == 9):
            i += 1
        if i < end and buf[i] == 47:  # '/' block delete
            flags |= LF_BLOCK_DELETE
            i += 1
            while i < end and (buf[i] == 32 or buf[i] == 9):
                i += 1
        if i < end and (buf[i] == 79 or buf[i] == 111):  # 'O1001' alone: a program number
            j = i + 1
            num = 0
            while j < end and j - i <= 9 and 48 <= buf[j] <= 57:
                num = num * 10 + (buf[j] - 48)
                j += 1
            if j > i + 1 and not (j < end and 48 <= buf[j] <= 57):
                k = j
                while k < end and (buf[k] == 32 or buf[k] == 9):
                    k += 1
                if k == end or buf[k] == 40 or buf[k] == 59:
                    program = num
                    o_col = i - pos + 1
                    flags |= LF_PROGRAM
                    i = j
        if i < end and buf[i] == 37:  # '%' tape marker
            r = i + 1
            while r < end and (buf[r] == 32 or buf[r] == 9):
                r += 1
            if r < end and buf[r] != 40 and buf[r] != 59:
                err = ERR_PERCENT_TEXT
                err_col = r - pos + 1
                err_a = r
                err_b = end
            else:
                flags |= LF_PERCENT
                i = r
        while err == 0 and i < end:
            c = buf[i]
            if c == 32 or c == 9:
                i += 1
                continue
            if c == 40 or c == 59:  # '(' comment ')' or ';' comment to the end
                body = i + 1
                close = end
                nested = -1
                control = -1
                k = body
                while k < end:
                    ch = buf[k]
                    if c == 40 and ch == 41:
                        close = k
                        break
                    if c == 40 and ch == 40 and nested < 0:
                        nested = k
                    if ((ch < 32 and ch != 9) or ch == 127) and control < 0:
                        control = k
                    k += 1
                if c == 40 and close == end:
                    err = ERR_UNCLOSED_COMMENT
                    err_col = i - pos + 1
                    err_a = i
                    err_b = end
                    break
                if nested >= 0:
                    err = ERR_NESTED_COMMENT
                    err_col = nested - pos + 1
                    err_a = i
                    err_b = close + 1
                    break
                if control >= 0:
                    err = ERR_COMMENT_CONTROL
                    err_col = control - pos + 1
                    aux = buf[control]
                    break
                if nc >= comment_cap:
                    full = True
                    break
                comments[nc, C_LINE] = nl
                comments[nc, C_START] = body
                comments[nc, C_END] = close
                nc += 1
                # active comment: leading blanks off, spaces dropped, ASCII upper case
                q = body
                while q < close and (buf[q] == 32 or buf[q] == 9):
                    q += 1
                kp = 0
                while kp < n_keys and (flags & LF_ACTIVE) == 0:
                    klen = _ACTIVE_KEYS[kp]
                    r = q
                    m = 0
                    while m < klen:
                        while r < close and buf[r] == 32:
                            r += 1
                        if r >= close:
                            break
                        ch = buf[r]
                        if 97 <= ch <= 122:
                            ch -= 32
                        if ch != _ACTIVE_KEYS[kp + 1 + m]:
                            break
                        r += 1
                        m += 1
                    if m == klen:
                        flags |= LF_ACTIVE
                    kp += klen + 1
                i = close + 1 if c == 40 else end
                continue
            if c == 42:  # '*NN' checksum, then blanks and maybe a ';' tail (not a comment)
                j = i + 1
                while j < end and (buf[j] == 32 or buf[j] == 9):
                    j += 1
                d0 = j
                want = 0
                while j < end and 48 <= buf[j] <= 57:
                    if want < 1000:
                        want = want * 10 + (buf[j] - 48)
                    j += 1
                digits_end = j
                while j < end and (buf[j] == 32 or buf[j] == 9):
                    j += 1
                if digits_end == d0 or (j < end and buf[j] != 59):
                    err = ERR_CHECKSUM_FORMAT
                    err_col = i - pos + 1
                    err_a = i
                    err_b = end
                    break
                xor = 0
                for q in range(pos, i):
                    xor ^= buf[q]
                if want != xor:
                    err = ERR_CHECKSUM_MISMATCH
                    err_col = i - pos + 1
                    err_a = i
                    err_b = digits_end
                    aux = xor
                    break
                flags |= LF_CHECKSUM
                i = end
                continue
            if (65 <= c <= 90) or (97 <= c <= 122):  # a word
                up = c - 32 if c >= 97 else c
                if up == 79:
                    err = ERR_O_WORD
                    err_col = i - pos + 1
                    err_a = i
                    err_b = end
                    break
                # [blanks] [sign] [blanks] [digits, dots and blanks]
                j = i + 1
                while j < end and (buf[j] == 32 or buf[j] == 9):
                    j += 1
                negative = False
                if j < end and (buf[j] == 43 or buf[j] == 45):
                    negative = buf[j] == 45
                    j += 1
                    while j < end and (buf[j] == 32 or buf[j] == 9):
                        j += 1
                group = j < end and (48 <= buf[j] <= 57 or buf[j] == 46)
                n_digits = 0
                n_dots = 0
                mant = 0  # significant digits, trailing zeros held back in 'pending'
                n_sig = 0
                pending = 0
                exp10 = 0
                slow = False
                while group and j < end:
                    ch = buf[j]
                    if ch == 32 or ch == 9:
                        j += 1
                        continue
                    if 48 <= ch <= 57:
                        n_digits += 1
                        if n_dots > 0:
                            exp10 -= 1
                        if ch == 48:
                            if n_sig > 0:
                                pending += 1
                        elif not slow:
                            if n_sig + pending + 1 > 18:
                                slow = True
                            else:
                                mant = mant * _TENS[pending + 1] + (ch - 48)
                                n_sig += pending + 1
                                pending = 0
                    elif ch == 46:
                        n_dots += 1
                    else:
                        break
                    j += 1
                n_end = j
                if n_end < end and not group:  # 'X#1', 'X[1]', 'X@1', 'X^1'
                    refused = _BYTE_ERROR[buf[n_end]]
                    if ERR_PARAMETER <= refused <= ERR_POLAR_ANGLE:
                        err = refused
                        err_col = n_end - pos + 1
                        err_a = i
                        err_b = end
                        aux = buf[n_end]
                        break
                if not group or n_digits == 0 or n_dots > 1:
                    k = n_end
                    while k < end and (48 <= buf[k] <= 57 or buf[k] == 46 or buf[k] == 43
                                       or buf[k] == 45):
                        k += 1
                    err = ERR_BAD_NUMBER
                    err_col = i - pos + 1
                    err_a = i
                    err_b = k
                    break
                w_end = n_end
                while w_end > i and (buf[w_end - 1] == 32 or buf[w_end - 1] == 9):
                    w_end -= 1
                exp10 += pending
                value = math.nan
                if mant == 0:
                    value = 0.0
                elif slow or mant > _MAX_EXACT:
                    slow = True
                elif exp10 == 0:
                    value = float(mant)
                elif exp10 < 0:
                    if exp10 >= -22:
                        value = mant / pow10[-exp10]
                    else:
                        slow = True
                elif exp10 <= 22:
                    value = mant * pow10[exp10]
                elif exp10 <= 37 and mant <= _MAX_EXACT // int(pow10[exp10 - 22]):
                    value = float(mant * int(pow10[exp10 - 22])) * pow10[22]
                else:
                    slow = True
                if negative and not slow:
                    value = -value
                if up == 71 or up == 77:  # G, M: a multiple of 0.1
                    if not slow:
                        t = value * 10.0
                        if abs(t) < 4503599627370496.0:
                            dist = abs(t - float(int(t)))
                            if dist > 0.5:
                                dist = 1.0 - dist
                            if dist > 1e-6:
                                err = ERR_BAD_CODE
                elif up == 78:
                    if has_n:
                        err = ERR_REPEATED
                    elif not first:
                        err = ERR_N_NOT_FIRST
                    elif not slow and value < 0.0:
                        err = ERR_N_NEGATIVE
                elif (seen >> (up - 65)) & 1:
                    err = ERR_REPEATED
                if err != 0:
                    err_col = i - pos + 1
                    err_a = i
                    err_b = w_end
                    aux = up
                    if slow:  # (never for G, M: their slow values are checked in Python)
                        flags |= LF_ERROR_AT_SLOW
                    break
                if nw >= word_cap:
                    full = True
                    break
                if slow:
                    flags |= LF_SLOW
                words[nw, W_LINE] = nl
                words[nw, W_LETTER] = up
                words[nw, W_COL] = i - pos + 1
                words[nw, W_START] = i
                words[nw, W_END] = w_end
                words[nw, W_FLAGS] = WF_SLOW if slow else 0
                values[nw] = value
                nw += 1
                if up == 78:
                    has_n = True
                else:
                    codes = True
                    if up != 71 and up != 77:
                        seen |= 1 << (up - 65)
                first = False
                i = n_end
                continue
            err = _BYTE_ERROR[c]  # any other byte
            err_col = i - pos + 1
            err_a = i
            err_b = end
            aux = c
        if full:
            nw = w0
            nc = c0
            break
        if err == 0 and program >= 0 and codes:
            err = ERR_PROGRAM_LINE
            err_col = o_col
            err_a = pos
            err_b = end
            aux = program
        if not codes:
            flags |= LF_EMPTY
        lines[nl, L_START] = pos
        lines[nl, L_END] = end
        lines[nl, L_FIRST_WORD] = w0
        lines[nl, L_WORDS] = nw - w0
        lines[nl, L_FIRST_COMMENT] = c0
        lines[nl, L_COMMENTS] = nc - c0
        lines[nl, L_FLAGS] = flags
        lines[nl, L_ERROR] = err
        lines[nl, L_ERROR_COL] = err_col
        lines[nl, L_ERROR_START] = err_a
        lines[nl, L_ERROR_END] = err_b
        lines[nl, L_ERROR_AUX] = aux
        lines[nl, L_PROGRAM] = program
        nl += 1
        pos = nxt
    return nl, nw, nc, pos


