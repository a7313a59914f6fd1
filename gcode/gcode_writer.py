"""The G-code writer: a sink of the pipeline that writes a program to a text stream.

Verbatim blocks come back exactly as they came; each run becomes ``G1`` blocks, absolute, with
fixed decimals in the program's own units, ``F`` on the first block of a run and wherever the
written feed changes (F is modal; F words are exact to 1e-6), an axis that does not move within
a piece left out.  A settings
header of comments comes first (after a leading ``%``).  For a point list (``standalone``) the
writer makes the program around the runs: ``G21 G90``, a ``G0`` to each run's start where the
tool is not, and ``M2``.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

from subtraj.core.batch.pieces import PieceTable
from subtraj.core.errors import UsageError
from subtraj.core.job import Job
from subtraj.core.stream import Piece
from subtraj.core.toolpath import FloatArray, IntArray, Run, Verbatim
from subtraj.core.units import plain
from subtraj.gcode.codes import code_name
from subtraj.gcode.formatting import ROUNDED, Layout, format_table
from subtraj.gcode.lexer import tokenize
from subtraj.gcode.numbers import feed_text, fixed
from subtraj.gcode.output_format import Format, TextOut
from subtraj.gcode.profiles import Profile, Writing, check_line
from subtraj.gcode.safe_text import comment_safe

__all__ = ["GcodeWriter", "GcodeFormat", "GCODE", "BlockDigits", "header_lines",
           "header_parameters", "format_moves", "path_mode_line", "path_mode_text",
           "blend_step", "END_BLEND_GAIN"]

if TYPE_CHECKING:  # the settings name their format: imported for the annotations only
    from subtraj.gcode.settings import Settings

#: A piece's end joins get their own path mode only where it rounds them this much more.
END_BLEND_GAIN = 1.25

_AXES = "XYZ"
#: The codes of every converted program's blocks.
BLOCK_CODES = ("G1", "G90", "G91")
#: The codes of the program made around a point list's runs.
STANDALONE_CODES = ("G21", "G90", "G0", "M2")


@dataclass(frozen=True)
class BlockDigits:
    """What a generated ``G1`` block's numbers may hold under a profile's writing rules
    (the pipeline's :class:`~subtraj.core.job.Digits`): at most ``max_digits`` digits a
    number, and the block within ``max_line_length`` characters."""

    writing: Writing
    profile_name: str

    def fit(self, *, max_abs: float, axes: int, feed: float) -> int | None:
        digits = max(1, len(str(int(abs(max_abs)))))
        fit: int | None = None
        if self.writing.max_digits is not None:
            fit = self.writing.max_digits - digits
        if self.writing.max_line_length is not None:
            # "G1" + per axis " X-<digits>.<decimals>" + the longest F word " F<digits>.dddd"
            feed_chars = len(f" F{int(feed)}") + 4 if feed else 0
            room = self.writing.max_line_length - 2 - feed_chars - axes * (4 + digits)
            fit = room // axes if fit is None else min(fit, room // axes)
        return fit

    def limits(self) -> str:
        return (f"profile {self.profile_name!r} (max_digits {self.writing.max_digits}, "
                f"max_line_length {self.writing.max_line_length})")


class GcodeFormat(Format):
    """A G-code program: blocks for the controller's trajectory planner."""

    name = "gcode"
    help = "a G-code program for the controller's planner"
    blocks = True
    uses_profile = True
    step_chars = 30
    cheaper = "a wider --tolerance makes longer blocks"

    def writer(self, out: TextOut, settings: Settings, *, source_name: str,
               newline: str = "\n") -> GcodeWriter:
        return GcodeWriter(out, settings, source_name=source_name, newline=newline)

    def digits(self, profile: Profile) -> BlockDigits:
        return BlockDigits(profile.writing, profile.name)

    def check(self, settings: Settings) -> None:
        """The profile must accept every code the writer generates, and the F words of the
        feed asked for must fit."""
        profile = settings.profile
        writing = profile.writing
        needed = [*BLOCK_CODES, *(STANDALONE_CODES if not settings.job.source.programmed
                                  else ())]
        for mode in (writing.path_mode, writing.default_mode):
            if mode is not None:
                block = tokenize(mode.replace("{band}", "0"), name="profile")
                needed.extend(code_name("G", tenths) for tenths in block.g)
        for code in dict.fromkeys(needed):
            if not writing.accepts(code):
                raise UsageError(f"profile {profile.name!r} does not accept {code}, which the "
                                 "converted program needs")
        if settings.job.feed_mm_min is not None:
            self.check_feed(settings.job.feed_mm_min, settings)

    def check_feed(self, feed_mm_min: float, settings: Settings) -> None:
        """The F word of a feed (mm/min, as the job cuts it) must fit and not be zero."""
        feed_word(settings.job.run_feed_mm_min(feed_mm_min), settings.profile.writing.max_digits,
                  settings.profile.name)


GCODE = GcodeFormat()


def feed_word(feed: float, max_digits: int | None, profile_name: str) -> str:
    """The F value of ``feed`` (output units per minute) that a block carries
    (:func:`~subtraj.gcode.numbers.feed_text`); refused where its whole part has more than
    ``max_digits`` digits or it rounds to zero."""
    text = feed_text(feed, max_digits)
    whole = text.partition(".")[0].lstrip("-")
    if max_digits is not None and len(whole) > max_digits:
        raise UsageError(f"the feed F{text} has {len(whole)} digits; profile {profile_name!r} "
                         f"reads at most {max_digits} (max_digits)")
    if not float(text) > 0.0:
        raise UsageError(f"the feed F{feed:.3e} is written F{text}, which the "
                         "controller reads as zero: give a higher feed")
    return text


def header_parameters(settings: Settings, source_name: str) -> list[tuple[str, str]]:
    """The settings a program's header names, as (key, value) pairs."""
    job = settings.job
    curve = job.curve
    feed = "programmed" if job.feed_mm_min is None else f"{job.feed_mm_min:.3f} mm/min"
    method = curve.method if curve.nurbs else (
        f"subdivision {curve.scheme}" + (" adaptive" if curve.adaptive else "")
        + ("" if curve.interp == "exact" else f", {curve.interp} interpolation"))
    profile = settings.profile
    return [
        ("input", os.path.basename(source_name)),
        ("profile", f"{profile.name} [{os.path.basename(profile.source) or 'built in'}]"),
        ("period", f"{plain(job.period_s * 1000, 6)} ms"),
        ("blocks", _blocks(job)),
        ("feed", feed),
        ("tolerance", f"{plain(curve.tolerance_mm * 1000, 6)} um"),
        ("corner angle", f"{plain(curve.corner_angle_deg, 6)} deg"),
        ("curve", method),
        ("generated blocks", "G1, absolute, no N numbers"),
    ]


def _blocks(job: Job) -> str:
    """What the generated blocks are (the header's words)."""
    if not job.output.blocks:
        return "one per servo period (a chord of the servo stream), within the axis limits"
    if job.feed.chord_error_mm is None:
        return "as long as the band allows; the planner blends their joins"
    controller = job.output.controller
    if controller.block_periods == 1 and not controller.block_rate:
        return "one per period of the feed profile"
    return (f"of the feed profile, at least {controller.block_periods} periods, at most "
            f"{controller.block_rate or 'any'}/2 a second")


@lru_cache(maxsize=256)
def path_mode_line(template: str, blend_mm: float, unit_mm: float) -> str:
    """The profile's path mode line, its ``{band}`` filled in with ``blend_mm`` in program
    units, rounded down to 1e-6 mm or 1e-7 in (to float precision: 0.01 stays 0.01), so the
    planner never gets more."""
    step = blend_step(unit_mm)
    return path_mode_text(template, max(math.floor(blend_mm / unit_mm / step * (1.0 + 1e-12)),
                                        1) * step, unit_mm)


def blend_step(unit_mm: float) -> float:
    """The resolution of a path mode's ``{band}``: 1e-6 in mm programs, 1e-7 in inches."""
    return 1e-6 if unit_mm == 1.0 else 1e-7


def path_mode_text(template: str, value: float, unit_mm: float) -> str:
    """The path mode line of a ``{band}`` already rounded down to :func:`blend_step`."""
    text = fixed(value, 6 if unit_mm == 1.0 else 7)
    return template.replace("{band}", text.rstrip("0").rstrip("."))


def header_lines(version: str, parameters: Iterable[tuple[str, str]]) -> list[str]:
    """``(generated by subtraj VERSION)`` and one ``(key: value)`` comment per parameter,
    every text made safe for a comment of a latin-1 program (:func:`comment_safe`: no line
    break, parenthesis or unencodable character survives to end the comment or the run)."""
    lines = [f"(generated by subtraj {comment_safe(version)})"]
    for key, value in parameters:
        lines.append(f"({comment_safe(key)}: {comment_safe(value)})")
    return lines


def format_moves(
    points: FloatArray, axes: Sequence[int], decimals: int, newline: str = "\n",
    feeds: Sequence[str] = (), feed_of_row: IntArray | None = None,
) -> str:
    """``G1 X.. Y..`` blocks, one per row of ``points`` (K, >= max(axes) + 1), output units:
    the numbers rounded as ``np.round`` does, no ``-0`` (the hot loop of a conversion, by the
    formatting kernel: :mod:`subtraj.gcode.formatting`).  feeds : F values as written
    ('600.0'); feed_of_row : (K,) int64, the F word that ends each block (index into
    ``feeds``), -1 (or None): none."""
    layout = Layout("G1", tuple(f" {_AXES[a]}" for a in axes), (decimals,) * len(axes),
                    (ROUNDED,) * len(axes), newline)
    return format_table(points[:, list(axes)], layout, [f" F{feed}" for feed in feeds],
                        feed_of_row)


class GcodeWriter:
    """A G-code program (a :class:`~subtraj.core.pipeline.Sink`).

    out : text stream; settings : the conversion; source_name : the input (for the header and
    errors); newline : the input's line ending, written after every line.  A point list's
    program is written whole around its runs (``standalone``).  Every verbatim line is
    checked against the profile (length, codes).  Call :meth:`close` at the end.
    """

    def __init__(self, out: TextOut, settings: Settings, *, source_name: str,
                 newline: str = "\n") -> None:
        self.out = out
        self.settings = settings
        self.job = settings.job
        self.profile = settings.profile
        self.writing = settings.profile.writing
        self.name = source_name
        self.newline = newline
        self.standalone = not settings.job.source.programmed
        self.blocks = 0
        self._header_done = False
        self._feed: str | None = None  # the F word in force (as written)
        self._at: FloatArray | None = None  # where the tool is after the last block
        self._mode: str | None = None  # the path mode line we set (None: the program's own)
        self._restore: str | None = None  # the program's path mode, to write back before
        # its next line that does something

    def _line(self, text: str) -> None:
        self.out.write(text)
        self.out.write(self.newline)

    def _header(self) -> None:
        if self._header_done:
            return
        self._header_done = True
        limit = self.writing.max_line_length
        for text in header_lines(self.settings.version,
                                 header_parameters(self.settings, self.name)):
            if limit is not None and len(text) > limit:
                text = text[: limit - 1] + ")"
            self._line(text)
        if self.standalone:
            self._line("G21 G90")

    def verbatim(self, block: Verbatim) -> None:
        """A line exactly as it came (a leading ``%`` goes before the header)."""
        text = block.text[:-1] if block.text.endswith("\r") else block.text
        check_line(self.profile, text, file=self.name, line=block.line, codes=block.codes)
        if not self._header_done and text.strip() == "%":
            self._line(text)
            self._header()
            return
        self._header()
        if self._restore is not None and block.moves:
            self._line(self._restore)
            self._restore = self._mode = None
        self._line(text)

    def run_start(self, run: Run) -> None:
        """A converted program's run gets its F again (the lines before may have changed the
        feed); a standalone program's F carries on."""
        self._header()
        if not self.standalone:
            self._feed = None
        self._restore = None  # our mode may still be in force: each piece sets the one it needs
        if run.incremental:
            self._line("G90")

    def run_end(self, run: Run) -> None:
        """After a run: G91 back for an incremental program; the program's own path mode is
        written back before its next line that moves the tool."""
        if run.incremental:
            self._line("G91")
        if self._mode is not None:
            self._restore = run.path_mode or self.writing.default_mode

    def piece(self, piece: Piece) -> None:
        """The G1 blocks of one piece (its first point is where the tool is).  Where the
        planner may round the joins at the piece's ends by more than those inside it
        (``Piece.end_blend_mm``, by END_BLEND_GAIN at least) and the piece has three blocks or
        more, its first and last block get their own path mode: the planner rounds a join
        by the smaller tolerance of its two blocks."""
        ends = piece.end_blend_mm
        if (ends is not None and piece.blend_mm is not None and self.writing.path_mode
                and len(piece.points_mm) >= 4
                and max(ends) >= END_BLEND_GAIN * piece.blend_mm):
            inner = piece.blend_mm
            points, feeds = piece.points_mm, piece.feed_mm_min
            for rows, steps, blend in ((slice(0, 2), slice(0, 1), max(ends[0], inner)),
                                       (slice(1, -1), slice(1, -1), inner),
                                       (slice(-2, None), slice(-1, None), max(ends[1], inner))):
                self.piece(replace(piece, points_mm=points[rows], feed_mm_min=feeds[steps],
                                   blend_mm=blend, end_blend_mm=None))
            return
        run = piece.run
        scale = 1.0 / run.unit_mm
        template = self.writing.path_mode
        if template is not None and piece.blend_mm is not None:
            mode = path_mode_line(template, piece.blend_mm, run.unit_mm)
            if mode != self._mode:  # the planner may round this piece's joins so much
                self._line(mode)
                self._mode = mode
        if len(piece.points_mm) == 2 and not self.standalone:
            self._one_block(piece, scale)  # most pieces of a program of short runs
        else:
            self._blocks(piece, scale)

    def piece_table(self, table: PieceTable) -> None:
        """The runs of a table of pieces (:class:`~subtraj.core.batch.pieces.PieceTable`):
        what :meth:`run_start`, :meth:`piece` and :meth:`run_end` write for them, in one
        compiled call (:mod:`subtraj.gcode.piece_tables`)."""
        from subtraj.gcode.piece_tables import write_piece_table

        write_piece_table(self, table)

    def _blocks(self, piece: Piece, scale: float) -> None:
        """:meth:`piece` by arrays and the formatting kernel."""
        run = piece.run
        decimals = piece.decimals
        points = piece.points_mm * scale
        start, points = points[0], points[1:]
        if self.standalone and (self._at is None or not np.array_equal(self._at, start)):
            self._line("G0 " + " ".join(f"{_AXES[a]}{fixed(float(start[a]), decimals)}"
                                        for a in range(len(start))))
        step = 10.0 ** (-decimals)
        moved = np.abs(np.round((points - start) / step)).max(axis=0) > 0
        axes = [a for a in range(points.shape[1]) if moved[a] and a not in run.skip_axes]
        if not axes:  # the whole piece is shorter than the output resolution
            axes = [a for a in range(points.shape[1]) if a not in run.skip_axes]
            points = points[-1:]
        feeds = np.asarray(piece.feed_mm_min[-len(points):]) * scale
        if feeds.min() == feeds.max():  # one feed (most pieces): F on the first block or none
            word = self._feed_word(float(feeds[0]))
            tail = np.full(len(points), -1, dtype=np.int64)
            if word != self._feed:
                tail[0] = 0
            self._write_blocks(points, axes, decimals, [word], tail, piece)
            return
        distinct, which = np.unique(feeds, return_inverse=True)
        words = [self._feed_word(f) for f in distinct.tolist()]
        # F where the written feed changes (feeds that write the same word are one)
        first = {word: index for index, word in reversed(list(enumerate(words)))}
        word_of_row = np.array([first[word] for word in words])[which.ravel()]
        change = np.ones(len(points), dtype=bool)
        change[0] = words[word_of_row[0]] != self._feed
        change[1:] = word_of_row[1:] != word_of_row[:-1]
        self._write_blocks(points, axes, decimals, words, np.where(change, word_of_row, -1),
                           piece)

    def _one_block(self, piece: Piece, scale: float) -> None:
        """:meth:`piece` for a piece of one block, in Python floats: the same operations as
        the arrays' (``np.round`` is a multiply, ``rint`` and a divide; ``%`` writes what the
        formatting kernel writes), without their per-call cost."""
        run = piece.run
        decimals = piece.decimals
        start, end = (piece.points_mm * scale).tolist()
        step = 10.0 ** (-decimals)
        dims = range(len(end))
        axes = [a for a in dims if round((end[a] - start[a]) / step) != 0
                and a not in run.skip_axes]
        if not axes:  # shorter than the output resolution
            axes = [a for a in dims if a not in run.skip_axes]
        ten = 10.0 ** decimals  # round() to an int: rint, and no -0 (what + 0.0 does there)
        words = "".join(f" {_AXES[a]}{round(end[a] * ten) / ten:.{decimals}f}" for a in axes)
        word = self._feed_word(float(piece.feed_mm_min[-1]) * scale)
        tail = ""
        if word != self._feed:
            tail = f" F{word}"
            self._feed = word
        self.out.write(f"G1{words}{tail}{self.newline}")
        self.blocks += 1
        self._at = piece.points_mm[-1] * scale

    def _feed_word(self, feed: float) -> str:
        """The F value of ``feed`` (output units per minute), checked against the profile."""
        return feed_word(feed, self.writing.max_digits, self.profile.name)

    def _write_blocks(self, points: FloatArray, axes: list[int], decimals: int,
                      words: list[str], tail: IntArray, piece: Piece) -> None:
        """The blocks of ``points`` (output units), F ``words[tail[i]]`` on block i (-1:
        none); afterwards the last F written is in force and the tool at the piece's end."""
        self.out.write(format_moves(points, axes, decimals, self.newline, words, tail))
        written = tail[tail >= 0]
        if len(written):
            self._feed = words[int(written[-1])]
        self.blocks += len(points)
        self._at = piece.points_mm[-1] * (1.0 / piece.run.unit_mm)

    def close(self) -> None:
        """The end of the program: the header if nothing was written, ``M2`` if standalone."""
        self._header()
        if self.standalone:
            self._line("M2")
