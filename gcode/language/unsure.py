"""An ``if`` whose condition only the machine knows (``o100 if [#5070 EQ 0]`` after a probe):
which of its branches runs is the controller's to decide, so none is run here, and what any of
them could change becomes unknown when the block ends.

:class:`Unsure` looks at the lines of the branches as they are skipped: a move, a G or M code
that moves or sets offsets, makes the position unknown; a motion or retract code the motion
mode or the retract mode; a parameter a branch sets, that parameter.  What subtraj cannot make
unknown is refused at its line with the reason: a change of plane, units, distance modes, path
mode or feed, a call, a parameter whose number is computed, and a ``break``, ``continue`` or
``return`` that leaves the block.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from subtraj.core.errors import InputError
from subtraj.gcode import lex_kernel as k
from subtraj.gcode.codes import G_GROUP
from subtraj.gcode.language.items import Compiled, Setting, Word
from subtraj.gcode.lexer import Chunk

__all__ = ["Unsure"]

#: Modal groups a branch may not change here (plane, distance, arc distance, feed mode,
#: units, path mode): the runs after the block depend on them.
_STATE_GROUPS = frozenset({2, 3, 4, 5, 6, 13})
_AXES = frozenset("XYZABCUVW@^")
_OPENS = frozenset({"if", "while", "do", "repeat"})
_CLOSES = {"endif": "if", "endwhile": "while", "endrepeat": "repeat"}


@dataclass
class Unsure:
    """The effects of the branches of one ``if`` on an unknown condition (``name``: its
    label, ``line``: its line, ``file``: the input): whether they may move the tool, set the
    motion mode or the retract mode, and the parameters they set."""

    name: str
    line: int
    file: str
    moves: bool = False
    motion: bool = False
    retract: bool = False
    numbered: set[int] = field(default_factory=set)
    named: set[str] = field(default_factory=set)
    _open: list[tuple[str, str]] = field(default_factory=list)  # blocks opened inside them

    def _refuse(self, line: int, col: int, what: str) -> InputError:
        return InputError(f"{what} in a branch of the if in line {self.line}, whose condition "
                          "only the machine knows: subtraj cannot follow the program there",
                          file=self.file, line=line, col=col)

    def _codes(self, letters: list[tuple[str, float | None, int]], line: int) -> None:
        for letter, value, col in letters:
            if letter in _AXES or letter in "IJKR":
                self.moves = True
            elif letter == "F":
                raise self._refuse(line, col, "a feed (F)")
            elif letter == "G" and value is not None:
                code = round(value * 10)
                group = G_GROUP.get(code)
                if group in _STATE_GROUPS:
                    raise self._refuse(line, col, f"G{value:g} (a modal state the runs after "
                                       "the block depend on)")
                self.moves = True  # motion, offsets, tool length: the position may change
                self.motion = self.motion or group == 1
                self.retract = self.retract or group == 10
            elif letter == "M" and value is not None and round(value) == 6:
                self.moves = True

    def plain(self, chunk: Chunk, index: int) -> None:
        """A skipped line the lexer read."""
        row = chunk.lines[index]
        first, count = int(row[k.L_FIRST_WORD]), int(row[k.L_WORDS])
        words = chunk.words[first:first + count].tolist()
        values = chunk.values[first:first + count].tolist()
        self._codes([(chr(word[k.W_LETTER]), value if value == value else None,
                      word[k.W_COL]) for word, value in zip(words, values, strict=True)],
                    chunk.first_line + index)

    def language(self, compiled: Compiled, line: int, keyword: str | None = None,
                 label: str | None = None, col: int = 1) -> None:
        """A skipped line of the language (``keyword``, ``label``: its O-word, if any)."""
        if keyword is not None:
            self._oword(keyword, label or "", line, col)
            return
        letters: list[tuple[str, float | None, int]] = []
        for item in compiled.items:
            if isinstance(item, Word):
                value = item.value if isinstance(item.value, float) else None
                if item.letter in "GM" and value is None:
                    raise self._refuse(line, item.col, f"{item.text!r} (a computed code)")
                letters.append((item.letter, value, item.col))
            elif isinstance(item, Setting):
                if isinstance(item.target, int):
                    self.numbered.add(item.target)
                elif isinstance(item.target, str):
                    self.named.add(item.target)
                else:
                    raise self._refuse(line, item.col, "a parameter whose number is computed")
        self._codes(letters, line)

    def _oword(self, keyword: str, label: str, line: int, col: int) -> None:
        if keyword in _OPENS:
            self._open.append((keyword, label))
        elif keyword in _CLOSES or (keyword == "while" and ("do", label) in self._open):
            opened = "do" if keyword == "while" else _CLOSES[keyword]
            if (opened, label) in self._open:
                self._open.remove((opened, label))
        elif keyword in ("else", "elseif"):
            return
        elif keyword in ("call", "break", "continue", "return", "endsub", "sub"):
            if keyword in ("break", "continue") and (("while", label) in self._open
                                                     or ("do", label) in self._open):
                return
            raise self._refuse(line, col, f"o{label} {keyword}")
