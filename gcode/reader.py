"""The G-code reader: program lines -> runs of feed moves and verbatim blocks, streaming.

The interpreter (:mod:`subtraj.gcode.interpreter`) gives one event per line.  A *chain*
collects consecutive :class:`~subtraj.gcode.events.Feed` events that share one
:class:`~subtraj.gcode.events.Modal` state (feed, plane, units, distance modes) and start
where the chain ends; any :class:`~subtraj.gcode.events.Passthrough` line, a modal change or a
move from elsewhere closes it.  A chain becomes a :class:`~subtraj.core.toolpath.Run` with its
arcs as exact geometry (the pipeline samples them); a chain longer than :data:`PART_MOVES`
moves is given out in parts (``Run.continues``), so memory stays flat however long it is.
"""

from __future__ import annotations

import math
from array import array
from collections.abc import Iterable, Iterator

import numpy as np

from subtraj.core.errors import InputError, quote
from subtraj.core.toolpath import Arcs, Item, Maker, Move, Run, Verbatim, frozen
from subtraj.gcode.events import BatchedEvent, Feed, FeedLines, Modal, Passthrough, Step, Vec3, vec
from subtraj.gcode.interpreter import interpret_chunks
from subtraj.gcode.source import ByteStream, lexed_chunks

__all__ = ["read_gcode", "runs_of", "PLANE_AXES", "PART_MOVES"]

#: A chain is given out in parts of this many moves.
PART_MOVES = 32768
#: A chain keeps the mode words of its moves in groups of equal words, in order, up to this
#: many groups (then each goes with an earlier group of the same words).
MODE_GROUPS_KEPT = 256
MM_PER_INCH = 25.4
NAN = float("nan")

#: (u, v, normal) axis indices of each arc plane; G18's first axis is Z (LinuxCNC's ZX).
PLANE_AXES: dict[str, tuple[int, int, int]] = {
    "G17": (0, 1, 2),
    "G18": (2, 0, 1),
    "G19": (1, 2, 0),
}
_KNOWN = (False, False, False)
_ZERO = (0.0, 0.0, 0.0)
#: The kind of Move each motion mode (tenths) makes.
_KINDS = {0: "rapid", 280: "rapid", 300: "rapid", 10: "line", 20: "arc", 30: "arc"}
# a verbatim block and its move, one of each per line passed through (see Maker)
_verbatim = Maker(Verbatim)
_new_move = Maker(Move)


class _Chain:
    """The moves collected so far, as flat arrays (compact, fast to append to)."""

    __slots__ = ("modal", "xyz", "lines", "direction", "centres", "turns", "end", "unknown",
                 "modes")

    def __init__(self, modal: Modal, start: list[float], line: int,
                 unknown: tuple[bool, ...]) -> None:
        self.modal = modal
        self.unknown = unknown  # axes unknown all along (stored as 0)
        self.xyz = array("d", start)  # x0 y0 z0 x1 y1 z1 ...
        self.lines = array("q", [line])
        self.direction = array("b")  # per move: 0 line, +1 G3, -1 G2
        self.centres = array("d")  # per arc move: cx cy cz
        self.turns = array("q")  # per arc move
        self.end = start
        # the mode words of its moves after the first (which set nothing new): written
        # after the run, as [words, first line, lines] groups
        self.modes: list[list[object]] = []

    @property
    def moves(self) -> int:
        return len(self.lines) - 1


class _Reader:
    def __init__(self, name: str) -> None:
        self.name = name
        self.chain: _Chain | None = None

    def feed(self, event: Feed) -> list[Item] | None:
        """Add one move; returns the items it completes (None, the common case: nothing)."""
        start, end = event.start_mm.tolist(), event.end_mm.tolist()
        unknown = _KNOWN
        if not math.isfinite(start[0] + start[1] + start[2] + end[0] + end[1] + end[2]):
            unknown = tuple(value != value for value in start)
            plane = PLANE_AXES[event.modal.plane][:2] if event.kind == "arc" else ()
            if (unknown != tuple(value != value for value in end) or all(unknown)
                    or any(unknown[axis] for axis in plane)):
                # the move starts or ends where the controller decides (after G28, ...):
                # nothing to smooth, keep the line
                move = _move(10 if event.kind == "line" else (20 if event.clockwise else 30),
                             _machine(event.start_mm, event.modal), event.end_mm, event.modal,
                             (event.centre_mm, event.clockwise, event.turns)
                             if event.centre_mm is not None else None)
                return [*self.flush(), Verbatim(text=event.text, line=event.line, moves=True,
                                                position_mm=(end[0], end[1], end[2]),
                                                move=move)]
            # axes unknown at both ends are not moved by the line: 0 here, never written
            start = [0.0 if gone else value for gone, value in zip(unknown, start, strict=True)]
            end = [0.0 if gone else value for gone, value in zip(unknown, end, strict=True)]
        out, chain = self._chain_for(event.modal, start, unknown, event.line, event.text)
        if event.modes:
            out = self._modes(chain, event, out)
        if event.kind == "arc":
            if event.centre_mm is None:
                raise InputError("arc without a centre", file=self.name, line=event.line, col=1)
            centre = event.centre_mm.tolist()
            if any(unknown):
                centre = [0.0 if gone else v for gone, v in zip(unknown, centre, strict=True)]
            chain.direction.append(-1 if event.clockwise else 1)
            chain.centres.extend(centre)
            chain.turns.append(event.turns)
        elif start == end:  # a zero-length move changes nothing
            return out
        else:
            chain.direction.append(0)
        chain.xyz.extend(end)
        chain.lines.append(event.line)
        chain.end = end
        if chain.moves >= PART_MOVES:
            out = [*(out or []), self._part(chain, continues=True)]
        return out

    def _chain_for(
        self, modal: Modal, start: list[float], unknown: tuple[bool, ...], line: int,
        text: str | None
    ) -> tuple[list[Item] | None, _Chain]:
        """The chain a move from ``start`` joins: the open one if it continues it (same modal
        state, same unknown axes, starts where it ended), else a new one after flushing
        (``text``: the move's line, quoted where it is refused; None: not quoted)."""
        out: list[Item] | None = None
        chain = self.chain
        if chain is not None and (
            (chain.modal is not modal and chain.modal != modal) or chain.end != start
            or chain.unknown != unknown
        ):
            out = list(self.flush())
            chain = None
        if chain is None:
            feed = modal.feed_mm_min
            if feed is None or not feed > 0:
                said = "" if text is None else f": {quote(text.strip())}"
                raise InputError(f"feed move with no feed rate (F) in force{said}",
                                 file=self.name, line=line, col=1)
            chain = self.chain = _Chain(modal, start, line, unknown)
        return out, chain

    def _modes(self, chain: _Chain, event: Feed, out: list[Item] | None) -> list[Item] | None:
        """The plane, distance and units words of a smoothed move, written back as a line of
        their own: before the run for its first move (they may set its state), after the
        run for the others (they set what is already set), so that the controller sets the
        same modes as often as the program does."""
        if chain.moves == 0:
            line = Verbatim(text=" ".join(event.modes), line=event.line, codes=event.modes)
            return [*(out or []), line]
        groups = chain.modes
        same = groups[-1] if groups and groups[-1][0] == event.modes else None
        if same is None and len(groups) >= MODE_GROUPS_KEPT:  # (they all set nothing new)
            same = next((group for group in groups if group[0] == event.modes), None)
        if same is None:
            groups.append([event.modes, event.line, 1])
        else:
            same[2] = int(same[2]) + 1  # type: ignore[call-overload]
        return out

    def feed_lines(self, batch: FeedLines) -> list[Item] | None:
        """Add a batch of line moves: the same chains and runs as :meth:`feed` line by line.

        The interpreter names no unknown axis in a batch: those are unknown all along."""
        ends = batch.ends_mm
        first = batch.start_mm
        unknown = tuple(bool(gone) for gone in np.isnan(first))
        if any(unknown):
            first = np.where(np.isnan(first), 0.0, first)
            ends = np.where(np.isnan(ends), 0.0, ends)
        out, chain = self._chain_for(batch.modal, first.tolist(), unknown, batch.first_line,
                                     None)
        before = np.vstack([first[None, :], ends[:-1]])
        moving = np.flatnonzero((ends != before).any(axis=1))  # zero-length moves add nothing
        done = 0
        while done < len(moving):
            take = moving[done : done + max(1, PART_MOVES - chain.moves)]
            chain.xyz.frombytes(np.ascontiguousarray(ends[take]).tobytes())
            chain.lines.frombytes((take + batch.first_line).astype(np.int64).tobytes())
            chain.direction.frombytes(bytes(len(take)))
            chain.end = ends[take[-1]].tolist()
            done += len(take)
            if chain.moves >= PART_MOVES:
                out = [*(out or []), self._part(chain, continues=True)]
        return out

    def flush(self) -> Iterator[Item]:
        chain, self.chain = self.chain, None
        if chain is not None:
            yield from self._flush_chain(chain)

    def _flush_chain(self, chain: _Chain) -> Iterator[Item]:
        """The chain's last part, then the mode lines of its moves."""
        if chain.moves > 0:
            yield self._part(chain, continues=False)
        for words, line, count in chain.modes:
            assert isinstance(words, tuple) and isinstance(line, int)
            for _ in range(int(count)):  # type: ignore[call-overload]
                yield Verbatim(text=" ".join(words), line=line, codes=words)

    def _part(self, chain: _Chain, *, continues: bool) -> Run:
        """The chain's moves so far as a run; with ``continues`` the chain goes on from its
        last point (kept as the start of the next part)."""
        points = np.frombuffer(chain.xyz, dtype=np.float64).reshape(-1, 3).copy()
        lines = np.frombuffer(chain.lines, dtype=np.int64).copy()
        direction = np.frombuffer(chain.direction, dtype=np.int8).copy()
        arcs = None
        if direction.any():
            centres = np.zeros((len(direction), 3))
            turns = np.ones(len(direction), dtype=np.int64)
            is_arc = direction != 0
            centres[is_arc] = np.frombuffer(chain.centres, dtype=np.float64).reshape(-1, 3)
            turns[is_arc] = np.frombuffer(chain.turns, dtype=np.int64)
            arcs = Arcs(direction=frozen(direction), centre_mm=frozen(centres),
                        turns=frozen(turns), plane=PLANE_AXES[chain.modal.plane])
        modal = chain.modal
        run = Run(
            points_mm=frozen(points),
            lines=frozen(lines),
            arcs=arcs,
            feed_mm_min=modal.feed_mm_min,
            dims=3,
            skip_axes=tuple(axis for axis, gone in enumerate(chain.unknown) if gone),
            unit_mm=MM_PER_INCH if modal.units == "G20" else 1.0,
            incremental=modal.distance == "G91",
            path_mode=modal.path_mode,
            continues=continues,
            label=f"{self.name}:{int(lines[1]) if len(lines) > 1 else int(lines[0])}",
            offset_mm=modal.offset_mm,
        )
        if continues:  # the next part starts at this part's end
            chain.xyz = array("d", points[-1].tolist())
            chain.lines = array("q", [int(lines[-1])])
            chain.direction = array("b")
            chain.centres = array("d")
            chain.turns = array("q")
        return run


def runs_of(events: Iterable[BatchedEvent], *, name: str = "<input>") -> Iterator[Item]:
    """Runs and verbatim blocks, in program order, from the interpreter's events."""
    reader = _Reader(name)
    feed = reader.feed
    at = vec(NAN, NAN, NAN)  # where the tool is, machine coordinates (NaN: not known)
    for event in events:
        if type(event) is Feed:
            done = feed(event)
            if done:
                yield from done
        elif type(event) is FeedLines:
            done = reader.feed_lines(event)
            if done:
                yield from done
        elif isinstance(event, Passthrough):
            if reader.chain is not None:
                yield from reader.flush()
            x, y, z = event.position_mm.tolist()
            move = path = None
            if event.motion and event.motion_code is not None:
                if event.steps is not None:
                    path = _path(event.steps, at, event.modal)
                else:
                    move = _move(event.motion_code, at, event.position_mm, event.modal,
                                 event.arc, event.via_mm, why=event.why)
            yield _verbatim(text=event.text, line=event.line, moves=event.motion,
                            codes=event.codes, reason=event.reason, position_mm=(x, y, z),
                            move=move, dwell_s=event.dwell_s, path=path, acts=event.acts,
                            again=event.again, feed_only=event.feed_only)
            at = _machine(event.position_mm, event.modal)
            continue
        else:
            continue
        at = _machine(event.end_mm if isinstance(event, Feed) else event.ends_mm[-1],
                      event.modal)
    yield from reader.flush()


def _move(code: int, start: Vec3, end: Vec3, modal: Modal,
          arc: tuple[Vec3, bool, int] | None, via: Vec3 | None = None, why: str = "") -> Move:
    """The :class:`~subtraj.core.toolpath.Move` of a line moved by motion mode ``code``
    from ``start`` (machine coordinates) to ``end`` (program coordinates, in ``modal``);
    ``why``: what it is where a stream cannot follow it."""
    kind = _KINDS.get(code, "other")
    if (kind == "arc" and arc is None) or why:
        kind = "other"
    offset = modal.offset_mm
    x0, y0, z0 = start.tolist()
    x, y, z = end.tolist()
    if offset == _ZERO and arc is None and via is None:  # the common line
        return _new_move(kind=kind, start_mm=(x0, y0, z0), end_mm=(x + 0.0, y + 0.0, z + 0.0),
                         feed_mm_min=None if kind == "rapid" else modal.feed_mm_min,
                         plane=PLANE_AXES[modal.plane], why=why)

    def machine(point: Vec3 | None) -> tuple[float, float, float] | None:
        if point is None:
            return None
        x, y, z = point.tolist()
        return (x + offset[0], y + offset[1], z + offset[2])

    centre, clockwise, turns = (None, False, 1) if arc is None else (arc[0], arc[1], arc[2])
    end_mm = machine(end)
    assert end_mm is not None
    return _new_move(kind=kind, start_mm=(x0, y0, z0), end_mm=end_mm,
                     feed_mm_min=None if kind == "rapid" else modal.feed_mm_min,
                     centre_mm=machine(centre), clockwise=clockwise, turns=turns,
                     plane=PLANE_AXES[modal.plane], via_mm=machine(via), why=why)


def _path(steps: tuple[Step, ...], start: Vec3, modal: Modal) -> tuple[Move, ...]:
    """The moves of a line that makes several (:class:`~subtraj.gcode.events.Step`s in
    program coordinates of ``modal``), the first from ``start`` (machine coordinates)."""
    offset = modal.offset_mm
    moves = []
    here = tuple(start.tolist())
    for step in steps:
        end = (step.end_mm[0] + offset[0], step.end_mm[1] + offset[1],
               step.end_mm[2] + offset[2])
        centre = None if step.centre_mm is None else (
            step.centre_mm[0] + offset[0], step.centre_mm[1] + offset[1],
            step.centre_mm[2] + offset[2])
        moves.append(Move(step.kind, (here[0], here[1], here[2]), end,
                          feed_mm_min=modal.feed_mm_min if step.kind in ("line", "arc")
                          else None, centre_mm=centre, clockwise=step.clockwise,
                          plane=PLANE_AXES["G17"], dwell_s=step.dwell_s))
        here = end
    return tuple(moves)


def _machine(point: Vec3, modal: Modal) -> Vec3:
    """``point`` (program coordinates in ``modal``) in machine coordinates."""
    offset = modal.offset_mm
    if offset == (0.0, 0.0, 0.0):
        return point
    return vec(float(point[0]) + offset[0], float(point[1]) + offset[1],
               float(point[2]) + offset[2])


def read_gcode(stream: ByteStream, *, name: str = "<input>", size: int = 0) -> Iterator[Item]:
    """The items of a G-code program read from a byte stream a buffer at a time (``size``:
    its bytes, 0 = unknown: see :mod:`subtraj.gcode.source` for the line ends and the
    lexer kernel)."""
    return runs_of(interpret_chunks(lexed_chunks(stream, size=size), name=name), name=name)
