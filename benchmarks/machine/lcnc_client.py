"""The project side of the LinuxCNC runner: run it from the venv, and prepare programs for it.

* :func:`unavailable` -- why the runner cannot run here (None if it can).
* :func:`run_programs` -- run programs in one session through ``/usr/bin/python3
  lcnc_runner.py`` and return the per-program results (stops the runner with SIGTERM on a
  timeout, so that it can stop LinuxCNC and clean up).
* :func:`with_path_mode` -- a program with its path-control mode (``G64 P...``) set right
  after its units line, and its own G61/G64 lines commented out.
* :func:`convert` -- ``subtraj convert`` through the installed command.
"""

from __future__ import annotations

import json
import math
import re
import shutil
import signal
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
RUNNER = HERE / "lcnc_runner.py"
SYSTEM_PYTHON = Path("/usr/bin/python3")
LOCKFILE = Path("/tmp/linuxcnc.lock")
MM_PER_INCH = 25.4

_UNITS = re.compile(r"G0*2[01](?![0-9.])", re.IGNORECASE)
_PATH_MODE = re.compile(r"G0*6[14](?:\.1)?(?![0-9])", re.IGNORECASE)
_COMMENT = re.compile(r"\([^)]*\)|;.*$")
_WORD = re.compile(r"([A-Z])\s*([-+]?(?:\d+\.?\d*|\.\d+))", re.IGNORECASE)


class MachineBusy(RuntimeError):
    """Another LinuxCNC session started first (the runner found its lock file)."""


def unavailable() -> str | None:
    """The reason the runner cannot run on this machine, or None."""
    if shutil.which("linuxcnc") is None:
        return "LinuxCNC is not installed (apt-get install linuxcnc-uspace; .ci/run does)"
    if shutil.which("halsampler") is None:
        return "halsampler is not installed (part of linuxcnc-uspace)"
    if not SYSTEM_PYTHON.exists():
        return f"{SYSTEM_PYTHON} is missing (the runner needs Debian's python3)"
    probe = subprocess.run([str(SYSTEM_PYTHON), "-c", "import linuxcnc, numpy"],
                           capture_output=True, text=True, timeout=60)
    if probe.returncode != 0:
        last = (probe.stderr.strip().splitlines() or ["?"])[-1]
        return (f"{SYSTEM_PYTHON} cannot import linuxcnc and numpy ({last}; "
                "apt-get install linuxcnc-uspace python3-numpy)")
    if LOCKFILE.exists():
        return f"{LOCKFILE} exists: another LinuxCNC session is running"
    return None


def run_programs(programs: list[Path], outdir: Path, *, timeout_s: float = 600.0,
                 runner_args: list[str] | None = None) -> list[dict[str, object]]:
    """Run ``programs`` in one LinuxCNC session; the per-program results (``NAME.json``), in
    order.  Raises MachineBusy if another LinuxCNC holds the lock, RuntimeError if the
    runner fails as a whole."""
    command = [str(SYSTEM_PYTHON), str(RUNNER), *map(str, programs), "-o", str(outdir),
               "--timeout", str(timeout_s), *(runner_args or [])]
    limit = 120.0 + len(programs) * (timeout_s + 40.0)
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        out, err = proc.communicate(timeout=limit)
    except BaseException:
        # timeout or interrupt: let the runner stop LinuxCNC and remove its session first
        proc.send_signal(signal.SIGTERM)
        try:
            proc.communicate(timeout=120)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.communicate()
        raise
    if proc.returncode == 3:
        raise MachineBusy(err.strip())
    if proc.returncode not in (0, 1):
        raise RuntimeError(f"lcnc_runner failed (exit {proc.returncode}):\n{err[-3000:]}")
    session = json.loads((outdir / "session.json").read_text())
    return [json.loads((outdir / f"{name}.json").read_text()) for name in session["names"]]


def program_units_inch(text: str) -> bool:
    """The program's first units word is G20."""
    for line in text.splitlines():
        match = _UNITS.search(_COMMENT.sub("", line))
        if match:
            return match.group().endswith("0")
    return False


def band_word(band_mm: float, inch: bool) -> str:
    """``band_mm`` in program units, rounded down (never a wider band), as a P value."""
    if inch:
        return f"{math.floor(band_mm / MM_PER_INCH * 1e7) / 1e7:.7f}"
    return f"{math.floor(band_mm * 1e6 + 1e-6) / 1e6:.6f}".rstrip("0").rstrip(".")


def with_path_mode(text: str, mode: str) -> str:
    """``text`` with the line ``mode`` (e.g. ``G64 P0.01``; '' for none) right after the first
    line naming G20/G21 (after a leading '%' line, or first, without one), and every G61,
    G61.1 or G64 line of its own commented out (line count + 1).  Raises ValueError for a
    G61/G64 that shares its line with other codes."""
    lines = text.splitlines()
    out: list[str] = []
    at = None
    for index, line in enumerate(lines):
        code = _COMMENT.sub("", line)
        if _PATH_MODE.search(code):
            for letter, number in _WORD.findall(code):
                if letter.upper() in "PQN" or (letter.upper() == "G" and re.fullmatch(
                        r"0*6[14]\.?0*|0*61\.10*", number)):
                    continue
                raise ValueError(f"line {index + 1}: G61/G64 mixed with other words: {line!r}")
            line = "(path mode removed: " + line.replace("(", "[").replace(")", "]") + ")"
        out.append(line)
        if at is None and _UNITS.search(code):
            at = len(out)
    if at is None:
        at = 1 if lines and lines[0].strip() == "%" else 0
    if mode:
        out.insert(at, mode)
    return "\n".join(out) + "\n"


def convert(program: Path, output: Path, tolerance_mm: float,
            extra: list[str] | None = None) -> subprocess.CompletedProcess[str]:
    """``subtraj convert PROGRAM --tolerance <mm>mm -o OUTPUT`` by the installed command (the
    one beside this Python), captured."""
    script = Path(sys.executable).with_name("subtraj")
    command = [str(script)] if script.exists() else [sys.executable, "-m", "subtraj.cli.main"]
    return subprocess.run([*command, "convert", str(program), "--tolerance",
                           f"{tolerance_mm:g}mm", "-o", str(output), *(extra or [])],
                          capture_output=True, text=True, timeout=900)


def number(result: dict[str, object], key: str) -> float:
    """A numeric field of a result, NaN where it is missing or not a number."""
    value = result.get(key)
    return float(value) if isinstance(value, (int, float)) else math.nan
