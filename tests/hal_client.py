"""LinuxCNC's HAL as a real client of servo tables: play rows through ``limit3`` and record.

One ``halrun`` session, headless, threads at the table's period:

* ``halstreamer`` fills the ``streamer`` FIFO with the whole table before the stream is
  enabled (the FIFO holds every row, so a busy host cannot starve it);
* each row drives one ``limit3`` per axis (``maxv``, ``maxa`` set);
* ``sampler`` records, in the same thread and period, the row's index, the streamer's
  ``underruns``, the rows going in and ``limit3``'s output; ``halsampler -n N`` ends the
  session once it has read the N rows of the table.

Before the table two rows with ``limit3.N.load`` set put every limiter on the first row at
rest (``load`` copies ``in`` to ``out``; a second period makes its velocity zero too); after
it, a row with recording off.  A repeated index would be a period the streamer had no row
for (its pins hold their values), and ``underruns`` counts them; both are checked.

As root, ``rtapi_app`` runs as RTAPI_UID (nobody) and makes its FIFO in RTAPI_FIFO_PATH,
here a private folder it can write.  Only one realtime session can run on a machine: the
client waits for another to end (and never stops it), serialises its own sessions with a
lock file, and cleans up with ``halrun -U`` where its session did not end by itself.
"""

from __future__ import annotations

import fcntl
import os
import shutil
import signal
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

HALRUN = shutil.which("halrun")
REALTIME = "/usr/lib/linuxcnc/realtime"
LOCK = Path(tempfile.gettempdir()) / "subtraj-hal.lock"
#: How long to wait for another realtime session (LinuxCNC's own lock, rtapi_app) to end.
BUSY_WAIT_S = 120.0
#: The SysV shared-memory keys of streamer 0 and sampler 0 (streamer.h).
FIFO_KEYS = (0x48535430, 0x48534130)


class HalUnavailable(RuntimeError):
    """The HAL cannot be used here (not installed, or another session holds it)."""


@dataclass(frozen=True)
class Playback:
    """What the HAL saw of a table.

    commanded, limited : (N, D) the rows as the streamer put them on its pins and what
    ``limit3`` made of them (halsampler prints 6 decimals).  index : (N,) the row number of
    each sample; underruns : (N,) the streamer's underrun count at each sample.
    """

    commanded: np.ndarray
    limited: np.ndarray
    index: np.ndarray
    underruns: np.ndarray

    @property
    def moved_mm(self) -> float:
        """How far ``limit3`` moved any row on any axis."""
        return float(np.abs(self.limited - self.commanded).max())

    @property
    def complete(self) -> bool:
        """Every row was played once, in order, and the streamer never ran dry."""
        return bool(np.array_equal(self.index, np.arange(len(self.index)))
                    and not self.underruns.any())


def unavailable() -> str | None:
    """Why a HAL session cannot be run here, or None."""
    if HALRUN is None:
        return ("LinuxCNC's halrun is not installed (apt-get install linuxcnc-uspace; "
                ".ci/run does)")
    if not os.access(REALTIME, os.X_OK):
        return f"LinuxCNC's realtime script {REALTIME} is missing"
    return None


def _realtime_busy() -> bool:
    """Another realtime session runs (rtapi_app is up, or a LinuxCNC holds its lock)."""
    running = subprocess.run([REALTIME, "status"], capture_output=True).returncode == 0
    return running or Path("/tmp/linuxcnc.lock").exists()


def _remove_stale_fifos() -> None:
    """Remove streamer 0's and sampler 0's shared memory where no process holds it (a session
    that was killed leaves it behind, and the next one cannot make its own): call only while
    no realtime session runs."""
    listing = subprocess.run(["ipcs", "-m"], capture_output=True, text=True).stdout
    for line in listing.splitlines():
        cells = line.split()
        if len(cells) >= 6 and cells[0].startswith("0x") and cells[5] == "0" and \
                int(cells[0], 16) in FIFO_KEYS:
            subprocess.run(["ipcrm", "-m", cells[1]], capture_output=True)


def _session_text(folder: Path, rows: int, axes: int, period_s: float,
                  max_velocity_mm_s: float, max_accel_mm_s2: float) -> str:
    depth = rows + 16
    lines = [
        f"loadrt threads name1=servo period1={round(period_s * 1e9)}",
        f"loadrt streamer depth={depth} cfg=bbu{'f' * axes}",
        f"loadrt sampler depth={depth} cfg=us{'f' * (2 * axes)}",
        f"loadrt limit3 count={axes}",
        "setp streamer.0.enable 0",
        "addf streamer.0 servo",
        *[f"addf limit3.{a} servo" for a in range(axes)],
        "addf sampler.0 servo",
        "net load streamer.0.pin.0 => " + " ".join(f"limit3.{a}.load" for a in range(axes)),
        "net rec streamer.0.pin.1 => sampler.0.enable",
        "net row streamer.0.pin.2 => sampler.0.pin.0",
        "net underruns streamer.0.underruns => sampler.0.pin.1",
    ]
    for a in range(axes):
        lines += [f"net in{a} streamer.0.pin.{3 + a} => limit3.{a}.in sampler.0.pin.{2 + a}",
                  f"net out{a} limit3.{a}.out => sampler.0.pin.{2 + axes + a}",
                  f"setp limit3.{a}.maxv {max_velocity_mm_s!r}",
                  f"setp limit3.{a}.maxa {max_accel_mm_s2!r}"]
    lines += ["start", f"loadusr -w {folder / 'feed.sh'}", "setp streamer.0.enable 1",
              f"loadusr -w {folder / 'record.sh'}", ""]
    return "\n".join(lines)


def _stream_text(rows_mm: np.ndarray) -> str:
    """halstreamer's input: load, record, index, then the axes (mm, 9 decimals)."""
    first, last = rows_mm[0], rows_mm[-1]

    def line(load: int, rec: int, index: int, at: np.ndarray) -> str:
        return f"{load} {rec} {index} " + " ".join(f"{v:.9f}" for v in at)

    out = [line(1, 0, 0, first), line(1, 0, 0, first)]
    out += [line(0, 1, n, row) for n, row in enumerate(rows_mm)]
    out.append(line(0, 0, len(rows_mm), last))
    return "\n".join(out) + "\n"


def play(rows_mm: np.ndarray, *, period_s: float, max_velocity_mm_s: float,
         max_accel_mm_s2: float, timeout_s: float | None = None) -> Playback:
    """Play ``rows_mm`` (N, D), one row per ``period_s``, through one ``limit3`` per axis.

    Raises HalUnavailable where the HAL cannot be used here, RuntimeError where the session
    failed (its output quoted)."""
    reason = unavailable()
    if reason is not None:
        raise HalUnavailable(reason)
    rows = np.ascontiguousarray(rows_mm, dtype=np.float64)
    count, axes = rows.shape
    limit = timeout_s if timeout_s is not None else 60.0 + 5.0 * count * period_s
    with open(LOCK, "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        waited = time.monotonic()
        while _realtime_busy():
            if time.monotonic() - waited > BUSY_WAIT_S:
                raise HalUnavailable("another realtime (LinuxCNC/HAL) session kept running")
            time.sleep(1.0)
        _remove_stale_fifos()
        with tempfile.TemporaryDirectory(prefix="subtraj-hal-") as name:
            folder = Path(name)
            folder.chmod(0o777)  # rtapi_app, as RTAPI_UID, makes its FIFO here
            (folder / "rows.txt").write_text(_stream_text(rows))
            samples = folder / "samples.txt"
            for script, body in (("feed.sh", f"exec halstreamer < {folder / 'rows.txt'}"),
                                 ("record.sh", f"exec halsampler -n {count} > {samples}")):
                (folder / script).write_text(f"#!/bin/sh\n{body}\n")
                (folder / script).chmod(0o755)
            hal = folder / "session.hal"
            hal.write_text(_session_text(folder, count, axes, period_s, max_velocity_mm_s,
                                         max_accel_mm_s2))
            env = dict(os.environ, RTAPI_FIFO_PATH=str(folder / "rtapi_fifo"))
            if os.geteuid() == 0:
                env.setdefault("RTAPI_UID", "65534")
            log = folder / "halrun.log"
            with open(log, "w") as out:
                proc = subprocess.Popen([str(HALRUN), "-f", str(hal)], stdin=subprocess.DEVNULL,
                                        stdout=out, stderr=subprocess.STDOUT, env=env,
                                        cwd=folder, start_new_session=True)
                try:
                    code = proc.wait(limit)
                except subprocess.TimeoutExpired:
                    os.killpg(proc.pid, signal.SIGTERM)
                    proc.wait(10)
                    code = None
            if code != 0 or _realtime_busy():  # a session that did not end by itself
                subprocess.run([str(HALRUN), "-U"], env=env, capture_output=True, timeout=60)
                _remove_stale_fifos()
            text = log.read_text(errors="replace")
            if code != 0:
                raise RuntimeError(f"halrun {'timed out' if code is None else f'exited {code}'}"
                                   f": {text[-2000:]}")
            lines = samples.read_text().splitlines()
            if any(line.strip() == "overrun" for line in lines):
                raise RuntimeError("halsampler lost samples (overrun)")
    data = np.loadtxt(lines, ndmin=2)
    if data.shape != (count, 2 + 2 * axes):
        raise RuntimeError(f"halsampler gave {data.shape} samples, wanted {count} rows of "
                           f"{2 + 2 * axes}: {text[-2000:]}")
    return Playback(commanded=data[:, 2:2 + axes], limited=data[:, 2 + axes:],
                    index=data[:, 0].astype(np.int64), underruns=data[:, 1].astype(np.int64))
