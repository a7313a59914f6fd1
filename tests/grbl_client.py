"""Grbl 1.1h as a test client: its own, unmodified parser, planner and stepper, run on the host
by the driver in ``tests/grbl/`` (see its README), deterministically, event by event.

* :func:`build_driver` -- make the driver from the vendored sources into a cache folder
  (raises :class:`GrblUnavailable`, with the reason, where it cannot be built);
* :func:`run` -- stream one program to Grbl (character counting or send-and-wait over
  115200 baud 8N1, optionally an AVR time per planned block): Grbl's reply to every line, the
  cycle time, the planned blocks and the machine position after every step (:class:`GrblRun`);
* :func:`path_deviation` -- how far one planned path strays from another;
* :func:`grbl_valid`, :func:`scale_feeds` -- a CAM program made acceptable to stock Grbl 1.1h,
  and its cutting feeds scaled.

The machine (:data:`MACHINE`): 250 steps/mm, 6000 mm/min and 500 mm/s^2 on X, Y and Z,
junction deviation ($11) 0.01 mm, arc tolerance ($12) 0.002 mm.  It starts at machine
0, 0, 0 with Grbl's power-up state (G21 G90 G17 G94 G54, no offsets).
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
DRIVER_DIR = HERE / "grbl" / "driver"
GRBL_DIR = HERE / "grbl" / "vendor" / "grbl-1.1h" / "grbl"
sys.path.insert(0, str(HERE.parent / "benchmarks" / "machine"))

from lcnc_analysis import nearest_distances  # noqa: E402

#: The settings sent before every program: the machine of the Grbl tests and benchmarks.
MACHINE: tuple[str, ...] = (
    "$100=250", "$101=250", "$102=250",    # steps/mm
    "$110=6000", "$111=6000", "$112=6000",  # max rate, mm/min
    "$120=500", "$121=500", "$122=500",     # acceleration, mm/s^2
    "$11=0.01",                             # junction deviation, mm
    "$12=0.002",                            # arc tolerance, mm
)
#: Grbl's own chords of G2/G3 stay within this of the arc ($12).
ARC_TOLERANCE_MM = 0.002
#: Grbl 1.1h's receive buffer less one: the character-counting window of its stream.py.
WINDOW = 127
#: Record fields of the driver's block log and step trace.
BLOCK_FIELDS = ("t_s", "line", "x", "y", "z", "feed", "rapid")
TRACE_FIELDS = ("t_s", "x", "y", "z")


class GrblUnavailable(Exception):
    """The driver cannot be built here; the message says why."""


def _sources() -> list[Path]:
    return sorted(p for folder in (DRIVER_DIR, GRBL_DIR) for p in folder.rglob("*")
                  if p.is_file() and p.suffix in (".c", ".h", "") and "build" not in p.parts)


def build_driver(cache: Path) -> Path:
    """The driver built from the sources in ``tests/grbl/`` (into ``cache/<digest>/``, reused
    while the sources do not change).  Needs make and a C compiler (``cc``, or ``$CC``)."""
    compiler = os.environ.get("CC", "cc")
    missing = [tool for tool in ("make", compiler) if shutil.which(tool) is None]
    if missing:
        raise GrblUnavailable(f"building Grbl's driver needs {' and '.join(missing)}")
    digest = hashlib.sha256()
    for path in _sources():
        digest.update(str(path.relative_to(HERE)).encode() + b"\0" + path.read_bytes())
    target = Path(cache) / digest.hexdigest()[:16]
    binary = target / "grbl_driver"
    if binary.exists():
        return binary
    work = Path(tempfile.mkdtemp(prefix="build-", dir=cache))
    done = subprocess.run(["make", "-s", "-C", str(DRIVER_DIR), f"BUILD={work}", f"CC={compiler}"],
                          capture_output=True, text=True)
    if done.returncode != 0:
        shutil.rmtree(work, ignore_errors=True)
        tail = (done.stderr or done.stdout).strip().splitlines()[-5:]
        raise GrblUnavailable("building Grbl's driver failed: " + " | ".join(tail))
    try:
        work.rename(target)
    except OSError:  # built meanwhile by another process: keep theirs
        shutil.rmtree(work, ignore_errors=True)
    return binary


@dataclass(frozen=True)
class GrblRun:
    """One program as Grbl ran it.

    summary : the driver's report (cycle_time_s, motion_time_s, lines_sent, bytes_sent, blocks,
        errors, alarms, rx_overflows, stepper_starts, ...).
    replies : (source line, reply) for every line sent, in order ('ok', 'error:20').
    blocks : (B, 7) the planned blocks (:data:`BLOCK_FIELDS`: time planned, source line, the
        target in machine mm, the feed in mm/min, 1.0 for a rapid).
    trace : (T, 4) the machine position after every step (:data:`TRACE_FIELDS`), or (0, 4).
    """

    summary: dict[str, object]
    replies: list[tuple[int, str]]
    blocks: np.ndarray
    trace: np.ndarray

    @property
    def cycle_time_s(self) -> float:
        return float(self.summary["cycle_time_s"])  # type: ignore[arg-type]

    @property
    def errors(self) -> list[tuple[int, str]]:
        """(source line, reply) of every line Grbl refused."""
        return [(line, reply) for line, reply in self.replies if reply != "ok"]

    @property
    def planned_path(self) -> np.ndarray:
        """(B + 1, 3) the path Grbl planned, machine mm: the start (0, 0, 0), then every
        block's target (arcs as Grbl's own chords)."""
        return np.vstack([np.zeros((1, 3)), self.blocks[:, 2:5]])

    @property
    def feed_segments(self) -> np.ndarray:
        """(B,) whether segment i of :attr:`planned_path` is a feed move (not a rapid)."""
        return self.blocks[:, 6] == 0.0


def run(driver: Path, program: Path | str, *, settings: tuple[str, ...] = MACHINE,
        baud: float = 115200.0, window: int = WINDOW, cpu_ms: float = 0.0,
        latency_ms: float = 0.0, trace: bool = True, timeout_s: float = 600.0) -> GrblRun:
    """Stream ``program`` (a path, or the program's text) to Grbl after ``settings``.

    window : the character-counting window in bytes (0: send one line and wait for its
    reply).  cpu_ms : AVR time per planned block (a 328P parses and plans about 400 lines a
    second: 2.5 ms).  Raises RuntimeError if the driver fails (it names the reason)."""
    with tempfile.TemporaryDirectory(prefix="grbl-run-") as folder:
        work = Path(folder)
        if isinstance(program, str):
            path = work / "program.nc"
            path.write_text(program, encoding="latin-1")
        else:
            path = Path(program)
        command = [str(driver), "-b", f"{baud}", "-w", f"{window}", "-c", f"{cpu_ms}",
                   "-l", f"{latency_ms}", "-r", str(work / "replies.txt"),
                   "-k", str(work / "blocks.bin")]
        if trace:
            command += ["-t", str(work / "trace.bin")]
        for line in settings:
            command += ["-s", line]
        done = subprocess.run([*command, str(path)], capture_output=True, text=True,
                              timeout=timeout_s)
        if done.returncode != 0 or not done.stdout.strip():
            raise RuntimeError(f"grbl_driver failed on {path.name} (exit {done.returncode}): "
                               f"{done.stderr.strip()}")
        summary = json.loads(done.stdout)
        replies = []
        for row in (work / "replies.txt").read_text(encoding="latin-1").splitlines():
            source, _, reply = row.partition("\t")
            if source.isdigit():
                replies.append((int(source), reply))
        blocks = np.fromfile(work / "blocks.bin", dtype=np.float64).reshape(-1, 7)
        steps = (np.fromfile(work / "trace.bin", dtype=np.float64).reshape(-1, 4) if trace
                 else np.zeros((0, 4)))
    return GrblRun(summary=summary, replies=replies, blocks=blocks, trace=steps)


def path_deviation(path: np.ndarray, reference: np.ndarray | tuple[np.ndarray, np.ndarray],
                   spacing_mm: float = 0.00025, segments: np.ndarray | None = None) -> float:
    """The largest distance (mm) of the polyline ``path`` (P, 3), or of its ``segments``
    ((P - 1,) bool), from ``reference``: a polyline (R, 3), or segments (a (R, 3), b (R, 3)):
    sampled every ``spacing_mm`` along the segments (so the true largest distance is at most
    ``spacing_mm / 2`` more), each sample's exact distance to the nearest reference
    segment."""
    ref_a, ref_b = ((reference[:-1], reference[1:]) if isinstance(reference, np.ndarray)
                    else reference)
    a, b = path[:-1], path[1:]
    if segments is not None:
        a, b = a[segments], b[segments]
    length = np.sqrt(((b - a) ** 2).sum(axis=1))
    count = np.maximum(1, np.ceil(length / spacing_mm).astype(np.int64))
    owner = np.repeat(np.arange(len(a)), count)
    step = np.arange(len(owner)) - np.repeat(np.cumsum(count) - count, count)
    samples = a[owner] + (b - a)[owner] * (step / count[owner])[:, None]
    samples = np.vstack([samples, b[-1:]])
    return float(nearest_distances(samples, ref_a, ref_b).max())


#: What stock Grbl 1.1h refuses of a LinuxCNC/CAM program, and :func:`grbl_valid` removes:
#: the tool change M6, G43 with its H word (Grbl has only G43.1), G64 with P/Q (Grbl plans
#: one path mode), mist coolant M7 (a compile-time option, off in stock Grbl).
_NOT_GRBL = re.compile(r"(?i)\bM0*6(?![\d.])|\bG0*43(?![\d.])|\bH\d+|\bG0*64(\s*[PQ][-+\d.]+)*"
                       r"|\bM0*7(?![\d.])")


_WORD = re.compile(r"(?i)([A-Z])\s*([-+]?(?:\d+\.?\d*|\.\d+))")


def _words(line: str) -> list[tuple[str, float]]:
    code = re.sub(r"\(.*?\)|;.*", "", line)
    return [(letter.upper(), float(value)) for letter, value in _WORD.findall(code)]


def grbl_valid(text: str) -> str:
    """``text`` with what stock Grbl 1.1h refuses taken out (``_NOT_GRBL``; a ``%`` line,
    error:1 for Grbl, goes too), and a LinuxCNC helix of P turns (a G2/G3 back to its start
    in X and Y with P > 1; error:36 for Grbl) written as that many one-turn arcs.  A line
    left without words is dropped."""
    out: list[str] = []
    position = {"X": 0.0, "Y": 0.0, "Z": 0.0}
    absolute = True
    for line in text.splitlines():
        if line.strip() == "%":
            continue
        new = _NOT_GRBL.sub("", line)
        if not new.strip() and line.strip():
            continue
        words = _words(new)
        codes = {value for letter, value in words if letter == "G"}
        absolute = (absolute or 90 in codes) and 91 not in codes
        end = dict(position)
        for letter, value in words:
            if letter in end:
                end[letter] = value if absolute else end[letter] + value
        turns = [value for letter, value in words if letter == "P"]
        if (absolute and codes & {2, 3} and turns and turns[0] >= 2
                and (end["X"], end["Y"]) == (position["X"], position["Y"])):
            count = round(turns[0])
            one = re.sub(r"(?i)\s*P\s*[-+\d.]+", "", new).rstrip()
            for k in range(1, count + 1):
                z = position["Z"] + (end["Z"] - position["Z"]) * k / count
                arc = re.sub(r"(?i)Z\s*[-+\d.]+", f"Z{z:.4f}", one)
                out.append(arc if k == 1 else re.sub(r"(?i)^\s*N\d+\s*", "", arc))
        else:
            out.append(new.rstrip())
        position = end
    return "\n".join(out) + "\n"


_F_WORD = re.compile(r"(?i)F\s*([-+]?(?:\d+\.?\d*|\.\d+))")
_UNITS = re.compile(r"(?i)\bG\s*0*2([01])(?![\d.])")


def scale_feeds(text: str, fastest_mm_min: float) -> str:
    """``text`` with every F word scaled by one factor, so that the fastest feed becomes
    ``fastest_mm_min`` (G20 feeds count in inches per minute).  Comments are left alone."""
    inch = False
    fastest = 0.0
    for line in text.splitlines():
        code = re.sub(r"\(.*?\)|;.*", "", line)
        for match in _UNITS.finditer(code):
            inch = match.group(1) == "0"
        for match in _F_WORD.finditer(code):
            fastest = max(fastest, float(match.group(1)) * (25.4 if inch else 1.0))
    if fastest <= 0.0:
        return text
    factor = fastest_mm_min / fastest

    def scaled(line: str) -> str:
        parts = re.split(r"(\(.*?\)|;.*)", line)
        for k in range(0, len(parts), 2):
            parts[k] = _F_WORD.sub(lambda m: f"F{float(m.group(1)) * factor:.3f}", parts[k])
        return "".join(parts)

    return "\n".join(scaled(line) for line in text.splitlines()) + "\n"
