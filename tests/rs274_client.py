"""LinuxCNC's interpreter ``rs274`` as a real client: run it on a program, read its canonical
calls, and build the programmed path in machine coordinates.

* :func:`run` -- ``rs274 -t TOOLTABLE -g PROGRAM`` with a private HOME (rs274 keeps its tool
  table in ``$HOME/.tool.mmap``: parallel runs must not clobber each other's).
* :func:`numbered` -- a program with every line numbered ``N<its line>``: rs274 prints the
  N word of the line it is on beside every call, so each call is tied to its line.  A line
  number changes nothing else (``test_table_rs274`` checks that the calls are the same).
* :func:`calls` -- the canonical calls of rs274's output (name, arguments, line).
* :func:`machine_path` -- the motions (rapids, lines, arcs) in MACHINE coordinates (mm),
  as chords (arcs within a sagitta), each with its line and feed, and the calls.

What rs274's coordinates are (LinuxCNC's ``src/emc/sai/saicanon.cc`` prints them as the
interpreter passes them; ``src/emc/task/emccanon.cc`` turns them into machine coordinates):
STRAIGHT_TRAVERSE, STRAIGHT_FEED and ARC_FEED (end points and centre) are PROGRAM
coordinates in the program's units (inches after G20), before every offset.  The offsets
come as calls of their own, each in the program's units at the time of the call:
SET_G5X_OFFSET (the coordinate system in force, G54..G59.3 and its G10 L2/L20 values),
SET_G92_OFFSET (G92, G92.1/.2/.3, G52) and USE_TOOL_LENGTH_OFFSET (G43, G43.1, G43.2,
G49), and a machine position is ``rotate(program + G92, SET_XY_ROTATION) + G5X + tool``
(emccanon's ``rotate_and_offset_pos``).  So where the program sets no offset, program and
machine coordinates are the same; G53 and G28/G30 come out as program coordinates too (the
interpreter subtracts the offsets in force).

rs274 without an INI file (and, before LinuxCNC fixed its issue #1279 in October 2023, with
one too) takes the tool table's lengths in inches: ``length_mm / 25.4`` in the table it is
given (:func:`inch_tool_table`) makes it apply the lengths a metric machine applies.
"""

from __future__ import annotations

import math
import os
import re
import shutil
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
TOOLS = ROOT / "samples" / "tools.tbl"
RS274 = shutil.which("rs274")
MM_PER_INCH = 25.4

#: One line of rs274's output: its count, the line's N word (or dots), the call.
CANON = re.compile(r"^\s*\d+\s+N(\S*)\s+([A-Z_0-9]+)\((.*)\)\s*$")
#: SELECT_PLANE's argument -> the arc's (first, second, normal) axes.
PLANES = {"CANON_PLANE_XY": (0, 1, 2), "CANON_PLANE_XZ": (2, 0, 1), "CANON_PLANE_YZ": (1, 2, 0)}
MOTIONS = ("STRAIGHT_TRAVERSE", "STRAIGHT_FEED", "ARC_FEED")
#: Calls that are a servo table's events (what the machine does besides moving), by kind.
EVENT_CALLS = {
    "spindle": ("SET_SPINDLE_SPEED", "START_SPINDLE_CLOCKWISE",
                "START_SPINDLE_COUNTERCLOCKWISE", "STOP_SPINDLE_TURNING", "ORIENT_SPINDLE"),
    "coolant": ("FLOOD_ON", "FLOOD_OFF", "MIST_ON", "MIST_OFF"),
    "tool": ("SELECT_TOOL", "START_CHANGE", "CHANGE_TOOL", "CHANGE_TOOL_NUMBER"),
    "dwell": ("DWELL",),
    "stop": ("PROGRAM_STOP", "OPTIONAL_PROGRAM_STOP", "PROGRAM_END"),
    "message": ("COMMENT", "MESSAGE"),
}
EVENT_KIND = {name: kind for kind, names in EVENT_CALLS.items() for name in names}
#: What rs274ngc itself says about a line (not the program's comment).
INTERPRETER_NOTE = "interpreter:"
#: The largest line number rs274ngc takes.
MAX_LINE = 99999


def unavailable() -> str | None:
    """Why rs274 cannot be run here, or None."""
    if RS274 is None:
        return "LinuxCNC's rs274 is not installed (apt-get install linuxcnc-uspace; .ci/run does)"
    return None


def command(program: Path, tool_table: Path = TOOLS) -> list[str]:
    """The command that reads ``program`` with ``tool_table``."""
    assert RS274 is not None
    return [RS274, "-t", str(tool_table), "-g", str(program.resolve())]


def environment(home: Path) -> dict[str, str]:
    """rs274's environment: this one, with the private HOME ``home`` (made)."""
    home.mkdir(parents=True, exist_ok=True)
    return dict(os.environ, HOME=str(home))


def run(program: Path, home: Path, tool_table: Path = TOOLS) -> str:
    """rs274's output for ``program`` (its canonical calls, one a line); AssertionError with
    its output where it refuses the program."""
    done = subprocess.run(command(program, tool_table), capture_output=True, text=True,
                          encoding="latin-1", env=environment(home), timeout=300,
                          cwd=str(home))
    assert done.returncode == 0, f"rs274 rejected {program.name}:\n{done.stdout[-2000:]}"
    return done.stdout


def numbered(text: str) -> str:
    """``text`` with every line but a ``%`` one numbered ``N<line>`` (its own N word replaced;
    after a leading block-delete ``/``)."""
    lines = text.splitlines()
    if len(lines) > MAX_LINE:
        raise ValueError(f"{len(lines)} lines: rs274ngc numbers lines up to {MAX_LINE}")
    out = []
    for number, line in enumerate(lines, start=1):
        body = line.lstrip()
        if body.startswith("%"):
            out.append(line)
            continue
        lead = ""
        if body.startswith("/"):
            lead, body = "/", body[1:].lstrip()
        own = re.match(r"[nN]\s*\d+", body)
        if own:
            body = body[own.end():]
        out.append(f"{lead}N{number} {body}")
    return "\n".join(out) + "\n"


def inch_tool_table(lengths_mm: dict[int, float]) -> str:
    """A tool table for rs274 (see the module docstring): tool -> Z length (mm)."""
    return "".join(f"T{tool} P{tool} Z{length / MM_PER_INCH:+.10f} ;{length:.4f} mm\n"
                   for tool, length in sorted(lengths_mm.items()))


@dataclass(frozen=True)
class Call:
    """One canonical call: its name, its arguments as printed, the program line (None:
    before the first line)."""

    name: str
    args: str
    line: int | None

    def numbers(self) -> list[float]:
        return [float(a) for a in self.args.replace(",", " ").split()]


def calls(text: str) -> list[Call]:
    """The canonical calls of rs274's output, in order."""
    out = []
    for raw in text.splitlines():
        match = CANON.match(raw)
        if match is None:
            continue
        number, name, args = match.groups()
        out.append(Call(name, args, int(number) if number.isdigit() else None))
    return out


def arc_points(start: np.ndarray, args: list[float], axes: tuple[int, int, int],
               step_mm: float) -> np.ndarray:
    """ARC_FEED(e1, e2, c1, c2, rotation, axis_end, ...) from ``start`` (3,), sampled every
    ``step_mm`` or finer: (K + 1, 3), the start first and the end last."""
    u, v, w = axes
    end = start.copy()
    end[u], end[v], end[w] = args[0], args[1], args[5]
    if np.isnan(start).any():  # after a NURBS curve: the arc's end only
        return end[None, :]
    cu, cv, rotation = args[2], args[3], int(args[4])
    a0 = math.atan2(start[v] - cv, start[u] - cu)
    a1 = math.atan2(end[v] - cv, end[u] - cu)
    r0 = math.hypot(start[u] - cu, start[v] - cv)
    r1 = math.hypot(end[u] - cu, end[v] - cv)
    ccw = rotation > 0
    sweep = (a1 - a0) % (2 * math.pi) if ccw else (a0 - a1) % (2 * math.pi)
    if sweep < 1e-9:
        sweep = 2 * math.pi
    sweep += 2 * math.pi * (abs(rotation) - 1)
    length = sweep * max(r0, r1) + abs(end[w] - start[w])
    count = max(2, int(math.ceil(length / step_mm)))
    t = np.linspace(0.0, 1.0, count + 1)
    angle = a0 + (sweep if ccw else -sweep) * t
    radius = r0 + (r1 - r0) * t
    out = np.empty((count + 1, 3))
    out[:, u] = cu + radius * np.cos(angle)
    out[:, v] = cv + radius * np.sin(angle)
    out[:, w] = start[w] + (end[w] - start[w]) * t
    out[-1] = end
    return out


def line_points(start: np.ndarray, end: np.ndarray, step_mm: float) -> np.ndarray:
    """The straight move ``start`` -> ``end`` (3,) sampled every ``step_mm`` or finer."""
    if np.isnan(start).any():  # after a NURBS curve: its end only
        return end[None, :].copy()
    count = max(1, int(math.ceil(float(np.linalg.norm(end - start)) / step_mm)))
    t = np.linspace(0.0, 1.0, count + 1)[:, None]
    return start + t * (end - start)


@dataclass(frozen=True)
class Motion:
    """One motion call in machine coordinates: ``kind`` ('rapid', 'line', 'arc' or 'nurbs'),
    its program line, ``points_mm`` (K, 3) from its start to its end, its chords' ends (mm;
    none for a NURBS curve, whose points rs274 does not print, and its end only for a move
    that starts where such a curve ends), and its feed (mm/min; 0 for a rapid)."""

    kind: str
    line: int | None
    points_mm: np.ndarray
    feed_mm_min: float

    @property
    def moves(self) -> bool:
        if not len(self.points_mm):  # a NURBS curve: rs274 prints none of its points
            return True
        return bool(np.abs(self.points_mm[-1] - self.points_mm[0]).max() > 1e-9
                    or len(self.points_mm) > 2)

    @property
    def known(self) -> bool:
        """rs274 says where it goes: not a NURBS curve, nor a move starting where one ends."""
        return len(self.points_mm) > 1


@dataclass
class MachinePath:
    """A program as rs274 reads it: its motions in order (machine coordinates, mm), every call
    in order (``calls``), and whether it ran in inches (rs274 then prints to 1e-4 inch)."""

    motions: list[Motion] = field(default_factory=list)
    calls: list[Call] = field(default_factory=list)
    inch: bool = False

    def segments(self) -> tuple[np.ndarray, np.ndarray]:
        """The path as chords a[i] -> b[i] (M, 3) (arcs as :func:`machine_path` cut them)."""
        chains = [m.points_mm for m in self.motions if len(m.points_mm) > 1]
        if not chains:
            return np.zeros((0, 3)), np.zeros((0, 3))
        return (np.vstack([c[:-1] for c in chains]), np.vstack([c[1:] for c in chains]))

    def on_known_path(self, lines: np.ndarray) -> np.ndarray:
        """(N,) bool: which of the rows of program ``lines`` (N,) are on motions rs274 says
        where they go (:attr:`Motion.known`; not a NURBS curve's, nor the move's after it)."""
        unknown = [m.line for m in self.motions if not m.known and m.line is not None]
        return ~np.isin(lines, unknown)

    def printed_mm(self) -> float:
        """How far rs274's 4-decimal print may put a point (mm, the three axes)."""
        return math.sqrt(3.0) * 0.5e-4 * (MM_PER_INCH if self.inch else 1.0)


def machine_path(text: str, sagitta_mm: float = 1e-5,
                 start_mm: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> MachinePath:
    """rs274's output ``text`` as motions in machine coordinates (see the module docstring)
    from ``start_mm`` (where a fresh rs274 is: program 0, 0, 0 with every offset 0): a
    straight move as its two ends, an arc as chords within ``sagitta_mm`` of it.
    ValueError for an XY rotation (G10 L2 R)."""
    path = MachinePath(calls=calls(text))
    scale = 1.0
    g5x = np.zeros(3)
    g92 = np.zeros(3)
    tool = np.zeros(3)
    axes = PLANES["CANON_PLANE_XY"]
    feed = 0.0
    here = np.array(start_mm, dtype=np.float64)  # machine coordinates, mm

    def offset() -> np.ndarray:
        return g5x + g92 + tool

    for call in path.calls:
        name = call.name
        if name == "USE_LENGTH_UNITS":
            scale = MM_PER_INCH if "INCHES" in call.args else 1.0
            path.inch = path.inch or scale != 1.0
        elif name == "SELECT_PLANE":
            axes = PLANES[call.args.strip()]
        elif name == "SET_G5X_OFFSET":
            g5x = np.array(call.numbers()[1:4]) * scale
        elif name == "SET_G92_OFFSET":
            g92 = np.array(call.numbers()[:3]) * scale
        elif name == "USE_TOOL_LENGTH_OFFSET":
            tool = np.array(call.numbers()[:3]) * scale
        elif name == "SET_XY_ROTATION" and call.numbers()[0] != 0.0:
            raise ValueError(f"an XY rotation ({call.args}): not modelled")
        elif name == "SET_FEED_RATE":
            feed = call.numbers()[0] * scale
        elif name in ("STRAIGHT_TRAVERSE", "STRAIGHT_FEED"):
            end = np.array(call.numbers()[:3]) * scale + offset()
            points = line_points(here, end, math.inf)
            kind = "rapid" if name == "STRAIGHT_TRAVERSE" else "line"
            path.motions.append(Motion(kind, call.line, points,
                                       0.0 if kind == "rapid" else feed))
            here = end
        elif name == "NURBS_FEED":  # rs274 prints neither its points nor its end
            path.motions.append(Motion("nurbs", call.line, np.zeros((0, 3)), feed))
            here = np.full(3, np.nan)
        elif name == "ARC_FEED":
            args = call.numbers()
            u, v, w = axes
            shift = offset()
            machine = [args[0] * scale + shift[u], args[1] * scale + shift[v],
                       args[2] * scale + shift[u], args[3] * scale + shift[v], args[4],
                       args[5] * scale + shift[w]]
            radius = max(math.hypot(here[u] - machine[2], here[v] - machine[3]),
                         math.hypot(machine[0] - machine[2], machine[1] - machine[3]))
            step = math.sqrt(8.0 * max(radius, 1e-9) * sagitta_mm)  # a chord's sagitta
            points = arc_points(here, machine, axes, step)
            path.motions.append(Motion("arc", call.line, points, feed))
            here = points[-1].copy()
    return path


def events(path: MachinePath) -> list[Call]:
    """The calls of ``path`` that are a table's events (:data:`EVENT_CALLS`): on a line of
    the program (not rs274's own start), and not rs274's notes on a line's modes; a comment
    on a line that moves is no event (it does nothing), a message (MSG) is; a dwell on a
    line that moves (a canned cycle's, :func:`cycle_dwells`) is part of its motion."""
    moving = {m.line for m in path.motions}
    out = []
    for call in path.calls:
        kind = EVENT_KIND.get(call.name)
        if kind is None or call.line is None:
            continue
        if call.name == "COMMENT" and (call.args.strip('"').startswith(INTERPRETER_NOTE)
                                       or call.line in moving):
            continue
        if call.name == "DWELL" and call.line in moving:
            continue
        out.append(call)
    return out


def cycle_dwells(path: MachinePath) -> dict[int, list[float]]:
    """line -> the dwells (s) of a line that moves (a canned cycle's G82/G89 P), in order."""
    moving = {m.line for m in path.motions}
    out: dict[int, list[float]] = {}
    for call in path.calls:
        if call.name == "DWELL" and call.line is not None and call.line in moving:
            out.setdefault(call.line, []).append(call.numbers()[0])
    return out


def only_moving_lines(path: MachinePath) -> set[int]:
    """The lines that move and whose every call is a motion (or its feed rate): they do
    nothing else."""
    out: dict[int, bool] = {}
    for call in path.calls:
        if call.line is not None:
            out[call.line] = out.get(call.line, True) and (
                call.name in MOTIONS or call.name in ("NURBS_FEED", "SET_FEED_RATE"))
    moving = {m.line for m in path.motions}
    return {line for line, only in out.items() if only and line in moving}
