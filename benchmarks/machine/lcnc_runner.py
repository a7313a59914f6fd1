#!/usr/bin/python3
"""Run G-code programs on LinuxCNC 2.9's real trajectory planner, headless, and record the
commanded position every servo period.

Usage (system python: it needs Debian's ``linuxcnc`` module and numpy)::

    /usr/bin/python3 benchmarks/machine/lcnc_runner.py PROG.ngc [PROG2.ngc ...] -o OUTDIR
        [--max-vel 100] [--max-accel 1000] [--servo-period 0.001] [--timeout 600] ...

All programs run in ONE LinuxCNC session, in the order given.  Per program it writes
``OUTDIR/NAME.json`` (the metrics below, the run's status and errors) and ``OUTDIR/NAME.npz``
(the recording: see ``lcnc_analysis.Recording``), and ``OUTDIR/session.json`` (machine and
session).  Exit status 0 if every program ran to its end, 1 if one failed, 3 if LinuxCNC is
already running (``/tmp/linuxcnc.lock`` exists: nothing is started), 2 for usage errors.

The machine: 3 axes XYZ, trivkins, mm; a loop-back servo (joint.N.motor-pos-cmd drives
joint.N.motor-pos-fb, so what is recorded is exactly what the planner commands); every axis
and [TRAJ] at --max-vel / --max-accel; SERVO_PERIOD --servo-period; [TASK] CYCLE_TIME
--task-cycle; [TRAJ] ARC_BLEND_* at the 2.9 defaults (options to change them); a fresh
parameter file (every work offset, G92 and the G28/G30 positions 0) and a tool table T1-T99
with length 0, so program coordinates are machine coordinates; homing declares the start
position (0, 0, 0) home.

Before every program the machine is reset by MDI: ``--startup-code`` (the interpreter's
RS274NGC_STARTUP_CODE too) plus ``G92.1``, then ``G53 G0 Z0`` and ``G53 G0 X0 Y0``: each
program starts at machine 0, 0, 0 with the same modal state (F stays modal; programs set it).
The HAL ``sampler`` in the servo thread (after the motion controller) records x y z, the
planner's velocity, the requested velocity, the program line and the motion type; it is
enabled from just before AUTO_RUN until the program is idle, and ``halsampler`` streams it
to a file.  While a program runs, the planner queue depth (``stat.queue``) is polled every
~2 ms: polls while task deliberately waits for motion to finish (M-codes, dwell, tool change,
program end: ``exec_state`` WAITING_FOR_MOTION/IO/DELAY/...) and until the queue has filled
again after such a wait (or after the start) do not count; ``queue_min`` is the smallest
depth of the counted polls and ``queue_empty_polls`` how many of them saw an empty queue
(the planner starved: milltask did not keep up).

Session hygiene: refuses to start if /tmp/linuxcnc.lock exists; the session (INI, HAL,
parameter and tool files, private HOME -- an ``rs274`` run elsewhere truncates
``$HOME/.tool.mmap`` and milltask dies with SIGBUS --, the rtapi FIFO folder, logs) lives in
a temporary folder that is removed at the end, also on errors, timeouts, SIGTERM, SIGINT and
SIGHUP (those not ignored when the runner started: under nohup SIGHUP stays ignored, in a
shell's background job SIGINT), which stop LinuxCNC first: the display is told to stop, then
the linuxcnc script;
failing both, its process group and every process carrying this session's mark (an
environment variable) are killed, and the lock file and LinuxCNC's shared memory removed.  If
the runner itself is killed (SIGKILL), the display notices, stops the machine, and leaves a
detached shell that removes the folder once linuxcnc has exited.  As root, rtapi_app runs
with RTAPI_UID=65534.  Only one LinuxCNC can run on a machine at a time: never start two
runners at once.  A session stopped early (by a signal, the runner's limits, or the display
finding the runner gone) says why: ``stopped`` in ``session.json`` (and in its ``display``
status), ``errors`` of the programs not run, and the logs in ``OUTDIR/session-logs/``.

Metrics per program (``lcnc_analysis.timing_metrics``): cycle_time_s (first to last servo
period in which the tool moved), cut_time_s, cut_length_mm, mean_cut_feed_mm_min,
below95_share, stops_in_cut, rapid_time_s, standstill_time_s; and from the run: status,
errors, wall_time_s, queue_min, queue_max, queue_polls, queue_counted_polls,
queue_empty_polls, sampler_overruns, start_position, end_position.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from lcnc_analysis import Recording, timing_metrics

LOCKFILE = Path("/tmp/linuxcnc.lock")
SYSTEM_PYTHON = "/usr/bin/python3"
#: halsampler columns after the tag (HAL sampler cfg letters: f float, s s32)
SAMPLER_CFG = "fffffss"
STARTUP_CODE = "G21 G17 G90 G91.1 G40 G49 G54 G80 G94 G97 G64"
EXIT_FAILED, EXIT_USAGE, EXIT_LOCKED = 1, 2, 3
#: environment variable that marks every process of a session (its value: the session folder)
SESSION_MARK = "SUBTRAJ_LCNC_SESSION"
#: the display must have the machine on and homed this long after linuxcnc starts (s)
STARTUP_LIMIT_S = 90.0
#: LinuxCNC's shared-memory keys (uspace HAL, RTAPI, UUID; NML buffers: linuxcnc.nml)
SHM_KEYS = (0x48414C32, 0x90280A48, 0x48484C34)
NML_FILE = Path("/usr/share/linuxcnc/linuxcnc.nml")


class LockHeld(RuntimeError):
    """Another LinuxCNC session runs (or crashed and left its lock)."""


class Stop(Exception):
    """SIGTERM/SIGINT/SIGHUP while the session runs."""


# =============================================================================== outer side
@dataclass
class MachineConfig:
    """The simulated machine (mm, s).  Z limits of None are the X/Y ones."""

    max_vel_mm_s: float = 100.0
    max_accel_mm_s2: float = 1000.0
    z_max_vel_mm_s: float | None = None
    z_max_accel_mm_s2: float | None = None
    servo_period_s: float = 0.001
    task_cycle_s: float = 0.001
    max_feed_override: float = 1.0
    #: [TRAJ] ARC_BLEND_<key> (LinuxCNC 2.9's defaults)
    arc_blend: dict[str, float] = field(default_factory=lambda: {
        "ENABLE": 1, "FALLBACK_ENABLE": 0, "OPTIMIZATION_DEPTH": 50, "GAP_CYCLES": 4,
        "RAMP_FREQ": 100, "KINK_RATIO": 0.1})
    startup_code: str = STARTUP_CODE


def _ini_text(cfg: MachineConfig, session: Path) -> str:
    xy_v, xy_a = cfg.max_vel_mm_s, cfg.max_accel_mm_s2
    z_v = cfg.z_max_vel_mm_s or xy_v
    z_a = cfg.z_max_accel_mm_s2 or xy_a
    traj_v, traj_a = max(xy_v, z_v), max(xy_a, z_a)
    sections: list[tuple[str, dict[str, object]]] = [
        ("EMC", {"VERSION": "1.1", "MACHINE": "subtraj-headless", "DEBUG": 0}),
        ("DISPLAY", {"DISPLAY": session / "display.sh", "CYCLE_TIME": 0.1,
                     "POSITION_OFFSET": "MACHINE", "POSITION_FEEDBACK": "COMMANDED",
                     "MAX_FEED_OVERRIDE": cfg.max_feed_override}),
        ("TASK", {"TASK": "milltask", "CYCLE_TIME": cfg.task_cycle_s}),
        ("RS274NGC", {"PARAMETER_FILE": "machine.var",
                      "RS274NGC_STARTUP_CODE": cfg.startup_code}),
        ("EMCMOT", {"EMCMOT": "motmod", "COMM_TIMEOUT": 1.0,
                    "SERVO_PERIOD": int(round(cfg.servo_period_s * 1e9))}),
        ("EMCIO", {"EMCIO": "io", "CYCLE_TIME": 0.1, "TOOL_TABLE": "machine.tbl"}),
        ("HAL", {"HALFILE": session / "machine.hal"}),
        ("TRAJ", {"COORDINATES": "X Y Z", "LINEAR_UNITS": "mm", "ANGULAR_UNITS": "degree",
                  "DEFAULT_LINEAR_VELOCITY": traj_v, "MAX_LINEAR_VELOCITY": traj_v,
                  "DEFAULT_LINEAR_ACCELERATION": traj_a, "MAX_LINEAR_ACCELERATION": traj_a,
                  **{f"ARC_BLEND_{k}": v for k, v in cfg.arc_blend.items()},
                  "POSITION_FILE": "position.txt"}),
        ("KINS", {"KINEMATICS": "trivkins coordinates=XYZ", "JOINTS": 3}),
    ]
    limits = {"MIN_LIMIT": -10000, "MAX_LIMIT": 10000}
    per_axis = [(xy_v, xy_a), (xy_v, xy_a), (z_v, z_a)]
    for axis, (v, a) in zip("XYZ", per_axis, strict=True):
        sections.append((f"AXIS_{axis}", {"MAX_VELOCITY": v, "MAX_ACCELERATION": a, **limits}))
    for joint, (v, a) in enumerate(per_axis):
        # search and latch velocity 0: "home" declares the current position home at once
        sections.append((f"JOINT_{joint}", {
            "TYPE": "LINEAR", "HOME": 0.0, "MAX_VELOCITY": v, "MAX_ACCELERATION": a, **limits,
            "FERROR": 1000, "MIN_FERROR": 1000, "HOME_SEARCH_VEL": 0, "HOME_LATCH_VEL": 0,
            "HOME_SEQUENCE": 0}))
    out = ["# written by subtraj benchmarks/machine/lcnc_runner.py for one session"]
    for name, items in sections:
        out.append(f"\n[{name}]")
        out.extend(f"{key} = {value}" for key, value in items.items())
    return "\n".join(out) + "\n"


def _hal_text(sampler_depth: int) -> str:
    return f"""\
# Motion controller with a perfect servo, and a sampler of what the planner commands.
loadrt [KINS]KINEMATICS
loadrt [EMCMOT]EMCMOT servo_period_nsec=[EMCMOT]SERVO_PERIOD num_joints=[KINS]JOINTS
loadrt sampler depth={sampler_depth} cfg={SAMPLER_CFG}
addf motion-command-handler servo-thread
addf motion-controller servo-thread
addf sampler.0 servo-thread
# loop-back servo: the commanded joint position is the feedback (trivkins: joint = axis)
net x-cmd joint.0.motor-pos-cmd => joint.0.motor-pos-fb sampler.0.pin.0
net y-cmd joint.1.motor-pos-cmd => joint.1.motor-pos-fb sampler.0.pin.1
net z-cmd joint.2.motor-pos-cmd => joint.2.motor-pos-fb sampler.0.pin.2
net tp-vel motion.current-vel => sampler.0.pin.3
net req-vel motion.requested-vel => sampler.0.pin.4
net prog-line motion.program-line => sampler.0.pin.5
net motion-type motion.motion-type => sampler.0.pin.6
setp sampler.0.enable 0
# no hardware: E-stop chain and tool changer answer at once
net estop-chain iocontrol.0.user-enable-out => iocontrol.0.emc-enable-in
net tool-prepare iocontrol.0.tool-prepare => iocontrol.0.tool-prepared
net tool-change iocontrol.0.tool-change => iocontrol.0.tool-changed
"""


def _unique_names(programs: list[Path]) -> list[str]:
    names: list[str] = []
    for prog in programs:
        base = "".join(c if c.isalnum() or c in "-_." else "_" for c in prog.name)
        name, k = base, 2
        while name in names:
            name, k = f"{base}_{k}", k + 1
        names.append(name)
    return names


def run_session(programs: list[Path], outdir: Path, cfg: MachineConfig,
                timeout_s: float, sampler_depth: int = 1 << 16) -> list[dict[str, object]]:
    """Run the programs in one LinuxCNC session; write OUTDIR/NAME.json and .npz per program.
    Returns the per-program results.  Raises LockHeld, or RuntimeError if the session could
    not run at all."""
    if LOCKFILE.exists():
        raise LockHeld(f"{LOCKFILE} exists: another LinuxCNC is running (or crashed and left "
                       "it); not starting (LinuxCNC's start-up would kill the other session)")
    if shutil.which("linuxcnc") is None:
        raise RuntimeError("linuxcnc is not on PATH (apt-get install linuxcnc-uspace)")
    outdir.mkdir(parents=True, exist_ok=True)
    names = _unique_names(programs)
    session = Path(tempfile.mkdtemp(prefix="subtraj-lcnc-"))
    started = time.time()
    proc: subprocess.Popen[bytes] | None = None
    logs_before: set[Path] = set()
    # a signal ignored when we started stays ignored (nohup: SIGHUP; a shell's background
    # job: SIGINT), as the caller asked
    previous = {sig: handler for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP)
                if (handler := signal.getsignal(sig)) != signal.SIG_IGN}

    def on_signal(signum: int, frame: object) -> None:
        raise Stop(f"signal {signum}")

    try:
        for sig in previous:
            signal.signal(sig, on_signal)
        env = _write_session(session, programs, names, cfg, timeout_s, sampler_depth)
        logs_before = set(Path("/tmp").glob("linuxcnc.*.*"))
        with open(session / "linuxcnc.out", "wb") as log:
            proc = subprocess.Popen(["linuxcnc", str(session / "machine.ini")], cwd=session,
                                    env=env, stdin=subprocess.DEVNULL, stdout=log,
                                    stderr=subprocess.STDOUT, start_new_session=True)
        stopped = _wait_session(session, proc, len(programs), timeout_s)
        if stopped:
            _stop(session, proc, logs_before)
        status = _read_json(session / "status.json")
        results = [_collect(session, outdir, name, prog, cfg, stopped or status.get("stopped"))
                   for name, prog in zip(names, programs, strict=True)]
        ok_display = (status.get("stage") == "done" and "exception" not in status
                      and "stopped" not in status and not stopped)
        if not ok_display:
            _save_logs(session, outdir)
            if not any(r["status"] != "not run" for r in results):
                why = f", {status['exception']}" if "exception" in status else ""
                raise RuntimeError(f"the LinuxCNC session failed (display stage "
                                   f"{status.get('stage')}{why}); logs in "
                                   f"{outdir / 'session-logs'}")
        session_info = {"machine": asdict(cfg), "programs": [str(p) for p in programs],
                        "names": names, "session_s": round(time.time() - started, 3),
                        "linuxcnc_rc": proc.returncode, "display": status}
        if stopped:
            session_info["stopped"] = stopped
        (outdir / "session.json").write_text(json.dumps(session_info, indent=1) + "\n")
        return results
    finally:
        for sig in previous:  # a second signal must not cut the clean-up short
            signal.signal(sig, signal.SIG_IGN)
        try:
            if proc is not None and proc.poll() is None:
                _stop(session, proc, logs_before)
        finally:
            for sig, handler in previous.items():
                signal.signal(sig, handler)
            shutil.rmtree(session, ignore_errors=True)


def _write_session(session: Path, programs: list[Path], names: list[str],
                   cfg: MachineConfig, timeout_s: float, sampler_depth: int
                   ) -> dict[str, str]:
    os.chmod(session, 0o755)  # rtapi_app runs as RTAPI_UID and needs its FIFO folder
    fifo = session / "rtapi"
    fifo.mkdir()
    os.chmod(fifo, 0o777)
    home = session / "home"
    home.mkdir()
    (session / "machine.ini").write_text(_ini_text(cfg, session))
    (session / "machine.hal").write_text(_hal_text(sampler_depth))
    (session / "machine.var").write_text("")
    (session / "machine.tbl").write_text(
        "".join(f"T{t} P{t} Z0 D3 ;length 0\n" for t in range(1, 100)))
    display = session / "display.sh"
    runner = Path(__file__).resolve()
    display.write_text(f'#!/bin/sh\nexec {SYSTEM_PYTHON} "{runner}" display "$@"\n')
    os.chmod(display, 0o755)
    job = {"session": str(session), "timeout_s": timeout_s, "runner_pid": os.getpid(),
           "reset": [cfg.startup_code + " G92.1", "G53 G0 Z0", "G53 G0 X0 Y0"],
           "programs": [{"name": n, "path": str(p.resolve())}
                        for n, p in zip(names, programs, strict=True)]}
    (session / "job.json").write_text(json.dumps(job, indent=1))
    for name in names:
        (session / "runs" / name).mkdir(parents=True)
    env = {k: v for k, v in os.environ.items()
           if k not in ("DISPLAY", "WAYLAND_DISPLAY", "PYTHONHOME", "PYTHONPATH",
                        "VIRTUAL_ENV")}
    env["HOME"] = str(home)
    env["PATH"] = "/usr/bin:/bin:/usr/sbin:/sbin:" + os.environ.get("PATH", "")
    env["RTAPI_FIFO_PATH"] = str(fifo / "rtapi_fifo")  # a socket path in a 0777 folder
    env[SESSION_MARK] = str(session)  # finds this session's processes if it must be killed
    if os.geteuid() == 0:
        env["RTAPI_UID"] = "65534"  # rtapi_app refuses to run as root without it
    return env


def _wait_session(session: Path, proc: subprocess.Popen[bytes], programs: int,
                  timeout_s: float) -> str | None:
    """Wait for linuxcnc to end; None, or why it must be stopped: not ready (machine on,
    homed) after STARTUP_LIMIT_S, or still running long after every program's time is up."""
    start = time.time()
    limit = STARTUP_LIMIT_S + programs * (timeout_s + 30.0) + 60.0
    while proc.poll() is None:
        now = time.time() - start
        if now > limit:
            return f"still running after {limit:.0f} s"
        if now > STARTUP_LIMIT_S and _display_stage(session) == "start":
            return f"the display was not ready after {STARTUP_LIMIT_S:.0f} s"
        time.sleep(0.2)
    return None


def _display_stage(session: Path) -> str | None:
    """The display's stage: "start" until it has written status.json; None if the file
    cannot be read (ask again: it is never taken for "start")."""
    path = session / "status.json"
    if not path.exists():
        return "start"
    stage = _read_json(path).get("stage")
    return stage if isinstance(stage, str) else None


def _stop(session: Path, proc: subprocess.Popen[bytes], logs_before: set[Path]) -> None:
    """Shut the session down: ask our display to stop (the linuxcnc script then cleans up),
    then the linuxcnc script itself; failing that, kill its process group and every process
    that carries this session's mark, and clean up after them as LinuxCNC would (its lock
    file, shared memory, log files).  Only processes this runner started are signalled."""
    steps: list[int] = []
    pid_file = session / "display.pid"
    if pid_file.exists():
        try:
            steps.append(int(pid_file.read_text().strip()))
        except ValueError:
            pass
    steps.append(proc.pid)
    for pid in steps:
        try:
            os.kill(pid, signal.SIGTERM)
        except ProcessLookupError:
            pass
        try:
            proc.wait(30.0)
            return
        except subprocess.TimeoutExpired:
            continue
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    proc.wait(30)
    for sig in (signal.SIGTERM, signal.SIGKILL):
        for pid in _marked_pids(session):
            try:
                os.kill(pid, sig)
            except ProcessLookupError:
                pass
        deadline = time.time() + 5.0
        while _marked_pids(session) and time.time() < deadline:
            time.sleep(0.1)
    for key in (*SHM_KEYS, *_nml_keys()):
        subprocess.run(["ipcrm", "-M", str(key)], stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL, check=False)
    LOCKFILE.unlink(missing_ok=True)  # ours: it did not exist when this session started
    for path in set(Path("/tmp").glob("linuxcnc.*.*")) - logs_before:
        shutil.move(path, session / path.name)  # its debug/print logs: kept with the session


def _marked_pids(session: Path) -> list[int]:
    """Processes whose environment carries this session's mark (not this one)."""
    mark = f"{SESSION_MARK}={session}".encode()
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit() or int(entry.name) == os.getpid():
            continue
        try:
            env = (entry / "environ").read_bytes().split(b"\0")
        except OSError:
            continue
        if mark in env:
            found.append(int(entry.name))
    return found


def _nml_keys() -> list[int]:
    """The shared-memory keys of LinuxCNC's NML buffers (column 10 of the B lines)."""
    keys = []
    try:
        for text in NML_FILE.read_text().splitlines():
            parts = text.split()
            if len(parts) > 9 and parts[0] == "B" and parts[2] == "SHMEM":
                keys.append(int(parts[9]))
    except (OSError, ValueError):
        pass
    return keys


def _read_json(path: Path) -> dict[str, object]:
    try:
        data = json.loads(path.read_text())
        return data if isinstance(data, dict) else {}
    except (OSError, ValueError):
        return {}


def _save_logs(session: Path, outdir: Path) -> None:
    dest = outdir / "session-logs"
    dest.mkdir(exist_ok=True)
    for src in [session / "linuxcnc.out", session / "display.log",
                session / "home" / "linuxcnc_debug.txt", session / "home" / "linuxcnc_print.txt",
                session / "status.json", session / "machine.ini",
                *session.glob("linuxcnc.debug.*"), *session.glob("linuxcnc.print.*")]:
        if src.exists():
            shutil.copy(src, dest / src.name)


def _collect(session: Path, outdir: Path, name: str, prog: Path, cfg: MachineConfig,
             stopped: object = None) -> dict[str, object]:
    run_dir = session / "runs" / name
    result: dict[str, object] = {"name": name, "program": str(prog), "status": "not run"}
    if stopped:
        result["errors"] = [f"session stopped: {stopped}"]
    result.update(_read_json(run_dir / "run.json"))
    raw = run_dir / "samples.txt"
    if raw.exists() and raw.stat().st_size:
        rec = Recording.from_halsampler(raw, cfg.servo_period_s)
        rec.save(outdir / f"{name}.npz")
        result["recording"] = f"{name}.npz"
        result.update(timing_metrics(rec, cfg.max_vel_mm_s))
    (outdir / f"{name}.json").write_text(json.dumps(result, indent=1) + "\n")
    return result


# ============================================================================= display side
def display_main(argv: list[str]) -> int:
    """LinuxCNC's "display": runs ``<display.sh> -ini INI``; drives the machine through the
    programs of job.json next to the INI, then returns (linuxcnc then shuts down)."""
    ini = Path(argv[argv.index("-ini") + 1]) if "-ini" in argv else None
    if ini is None:
        print("lcnc_runner display: no -ini argument", file=sys.stderr)
        return 2
    session = ini.parent
    job = json.loads((session / "job.json").read_text())
    (session / "display.pid").write_text(str(os.getpid()))
    log = open(session / "display.log", "a", buffering=1)
    stop: dict[str, object] = {"now": False}

    def on_signal(signum: int, frame: object) -> None:
        stop["now"] = True
        stop.setdefault("why", f"signal {signum}")

    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGINT, on_signal)
    status: dict[str, object] = {"stage": "start"}

    def save(stage: str) -> None:
        # whole or not at all: the runner polls this file, and a half-written one read as
        # "not started yet" makes it stop the session
        status["stage"] = stage
        partial = session / "status.json.part"
        partial.write_text(json.dumps(status, indent=1))
        os.replace(partial, session / "status.json")

    try:
        import linuxcnc  # Debian's module, /usr/lib/python3/dist-packages

        _Display(linuxcnc, job, session, log, stop, save).run()
    except Exception as exc:  # reported to the outer side; LinuxCNC then shuts down
        import traceback

        log.write(traceback.format_exc())
        status["exception"] = repr(exc)
    if stop["now"]:
        status["stopped"] = stop.get("why", "stopped")
    save("done")
    log.close()
    if not _alive(int(job["runner_pid"])):
        # the runner was killed: nobody will remove the session folder once linuxcnc (our
        # parent) has shut down, so leave a small detached shell to do it
        subprocess.Popen(["sh", "-c", 'while [ -e "/proc/$0" ]; do sleep 0.5; done; rm -rf "$1"',
                          str(os.getppid()), str(session)], start_new_session=True,
                         stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL)
    return 0


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class _Display:
    """The display's work: machine on, home, then every program (reset, record, run)."""

    def __init__(self, lc: Any, job: dict[str, Any], session: Path, log: Any,
                 stop: dict[str, object], save: Callable[[str], None]) -> None:
        self.lc = lc
        self.job = job
        self.session = session
        self.log = log
        self.stop = stop
        self.save = save
        self.stat = lc.stat()
        self.cmd = lc.command()
        self.errors_channel = lc.error_channel()
        self.errors: list[str] = []
        names = ("EXEC_WAITING_FOR_MOTION", "EXEC_WAITING_FOR_IO", "EXEC_WAITING_FOR_DELAY",
                 "EXEC_WAITING_FOR_MOTION_AND_IO", "EXEC_WAITING_FOR_SPINDLE_ORIENTED",
                 "EXEC_WAITING_FOR_SYSTEM_CMD")
        self.sync_states = {getattr(lc, n) for n in names if hasattr(lc, n)}

    def note(self, *words: object) -> None:
        self.log.write(f"{time.time():.3f} {' '.join(str(w) for w in words)}\n")

    def drain_errors(self) -> None:
        while True:
            message = self.errors_channel.poll()
            if not message:
                return
            self.errors.append(str(message[1]))
            self.note("error:", message[1])

    def idle(self) -> bool:
        s, lc = self.stat, self.lc
        return s.interp_state == lc.INTERP_IDLE and s.queue == 0 and s.state != lc.RCS_EXEC

    def stopping(self) -> bool:
        """Told to stop (SIGTERM/SIGINT), or the runner that started us is gone."""
        if not self.stop["now"] and not _alive(int(self.job["runner_pid"])):
            self.note("the runner is gone: stopping")
            self.stop["now"] = True
            self.stop.setdefault("why", "the runner is gone")
        return bool(self.stop["now"])

    def wait_idle(self, limit_s: float) -> bool:
        end = time.time() + limit_s
        while time.time() < end and not self.stopping():
            self.stat.poll()
            if self.idle():
                return True
            time.sleep(0.005)
        return False

    def run(self) -> None:
        lc, s, c = self.lc, self.stat, self.cmd
        end = time.time() + 30
        while True:
            try:
                s.poll()
                break
            except lc.error:
                if time.time() > end:
                    raise RuntimeError("no status from task after 30 s") from None
                time.sleep(0.1)
        c.state(lc.STATE_ESTOP_RESET)
        c.wait_complete(10)
        c.state(lc.STATE_ON)
        c.wait_complete(10)
        s.poll()
        if s.task_state != lc.STATE_ON:
            raise RuntimeError(f"the machine did not turn on (task_state {s.task_state})")
        c.mode(lc.MODE_MANUAL)
        c.wait_complete(10)
        c.home(-1)
        c.wait_complete(10)
        end = time.time() + 20
        while not all(s.homed[j] for j in range(s.joints)):
            if time.time() > end:
                raise RuntimeError("homing did not finish")
            time.sleep(0.05)
            s.poll()
        self.drain_errors()
        self.save("ready")
        for prog in self.job["programs"]:
            if self.stopping():
                break
            self.run_program(prog)
            self.save("ran " + prog["name"])
        c.state(lc.STATE_ESTOP)
        c.wait_complete(5)

    def mdi(self, line: str) -> None:
        lc, c = self.lc, self.cmd
        c.mode(lc.MODE_MDI)
        c.wait_complete(5)
        c.mdi(line)
        c.wait_complete(30)
        if not self.wait_idle(120):
            raise RuntimeError(f"MDI {line!r} did not finish")

    def run_program(self, prog: dict[str, str]) -> None:
        """Reset the machine, open the program, record it while it runs, save run.json."""
        lc, s, c = self.lc, self.stat, self.cmd
        run_dir = self.session / "runs" / prog["name"]
        info: dict[str, object] = {"status": "started"}
        self.errors.clear()
        for line in self.job["reset"]:
            self.mdi(line)
        self.drain_errors()
        reset_errors = list(self.errors)
        self.errors.clear()
        c.mode(lc.MODE_AUTO)
        c.wait_complete(5)
        c.program_open(prog["path"])
        c.wait_complete(10)
        s.poll()
        info["start_position"] = [round(v, 9) for v in s.actual_position[:3]]
        with open(run_dir / "samples.txt", "wb") as raw:
            reader = subprocess.Popen(["halsampler", "-c", "0", "-t"], stdout=raw,
                                      stderr=subprocess.DEVNULL)
            try:
                time.sleep(0.3)  # let halsampler attach to the FIFO
                _halcmd("setp", "sampler.0.enable", "1")
                info.update(self.auto_run(float(self.job["timeout_s"])))
                time.sleep(0.05)
                _halcmd("setp", "sampler.0.enable", "0")
                end = time.time() + 30
                while time.time() < end and _halcmd("getp", "sampler.0.curr-depth") != "0":
                    time.sleep(0.05)
                time.sleep(0.1)
                overruns = _halcmd("getp", "sampler.0.overruns")
                info["sampler_overruns"] = int(overruns) if overruns.isdigit() else overruns
            finally:
                reader.send_signal(signal.SIGINT)
                try:
                    reader.wait(10)
                except subprocess.TimeoutExpired:
                    reader.kill()
                    reader.wait()
        self.drain_errors()
        info["errors"] = reset_errors + list(self.errors)
        if info["status"] == "ok" and self.errors:
            info["status"] = "error"
        s.poll()
        info["end_position"] = [round(v, 9) for v in s.actual_position[:3]]
        (run_dir / "run.json").write_text(json.dumps(info, indent=1))
        self.note("program", prog["name"], info["status"], info.get("wall_time_s"))

    def auto_run(self, timeout_s: float) -> dict[str, object]:
        """AUTO_RUN the open program and poll the queue until it is idle again."""
        lc, s, c = self.lc, self.stat, self.cmd
        polls = counted = empty = 0
        qmin: int | None = None
        qmax = 0
        armed = False  # the queue has filled since the start or the last deliberate wait
        started = time.time()
        c.auto(lc.AUTO_RUN, 0)
        # (wait_complete would block until the program ends: poll instead)
        seen_busy = False
        status = "ok"
        while True:
            s.poll()
            self.drain_errors()
            now = time.time() - started
            busy = not self.idle()
            if busy:
                seen_busy = True
                polls += 1
                q = int(s.queue)
                qmax = max(qmax, q)
                if s.exec_state in self.sync_states:
                    armed = False
                elif q > 0 and not armed:
                    armed = True
                elif armed:
                    counted += 1
                    qmin = q if qmin is None else min(qmin, q)
                    empty += q == 0
            elif seen_busy or now > 5.0:
                break
            if now > timeout_s or (polls % 50 == 0 and self.stopping()) or self.stop["now"]:
                status = "timeout" if now > timeout_s else "stopped"
                c.abort()
                c.wait_complete(5)
                self.wait_idle(10)
                break
            time.sleep(0.002)
        return {"status": status, "wall_time_s": round(time.time() - started, 3),
                "queue_min": qmin, "queue_max": qmax, "queue_polls": polls,
                "queue_counted_polls": counted, "queue_empty_polls": empty}


def _halcmd(*args: str) -> str:
    done = subprocess.run(["halcmd", *args], capture_output=True, text=True, timeout=20)
    return done.stdout.strip()


# ===================================================================================== CLI
def parse_args(argv: list[str]) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    p.add_argument("programs", nargs="+", type=Path, help="G-code programs, run in this order")
    p.add_argument("-o", "--outdir", type=Path, required=True)
    p.add_argument("--max-vel", type=float, default=100.0, help="mm/s, X/Y and [TRAJ]")
    p.add_argument("--max-accel", type=float, default=1000.0, help="mm/s^2, X/Y and [TRAJ]")
    p.add_argument("--z-max-vel", type=float, default=None, help="mm/s [= --max-vel]")
    p.add_argument("--z-max-accel", type=float, default=None, help="mm/s^2 [= --max-accel]")
    p.add_argument("--servo-period", type=float, default=0.001, help="s (sampling period too)")
    p.add_argument("--task-cycle", type=float, default=0.001, help="s, [TASK] CYCLE_TIME")
    p.add_argument("--max-feed-override", type=float, default=1.0)
    p.add_argument("--arc-blend-enable", type=int, default=1)
    p.add_argument("--arc-blend-fallback", type=int, default=0)
    p.add_argument("--arc-blend-depth", type=int, default=50)
    p.add_argument("--arc-blend-gap-cycles", type=float, default=4)
    p.add_argument("--arc-blend-ramp-freq", type=float, default=100)
    p.add_argument("--arc-blend-kink-ratio", type=float, default=0.1)
    p.add_argument("--startup-code", default=STARTUP_CODE)
    p.add_argument("--timeout", type=float, default=600.0, help="s of wall clock per program")
    return p.parse_args(argv)


def machine_config(args: argparse.Namespace) -> MachineConfig:
    return MachineConfig(
        max_vel_mm_s=args.max_vel, max_accel_mm_s2=args.max_accel,
        z_max_vel_mm_s=args.z_max_vel, z_max_accel_mm_s2=args.z_max_accel,
        servo_period_s=args.servo_period, task_cycle_s=args.task_cycle,
        max_feed_override=args.max_feed_override,
        arc_blend={"ENABLE": args.arc_blend_enable, "FALLBACK_ENABLE": args.arc_blend_fallback,
                   "OPTIMIZATION_DEPTH": args.arc_blend_depth,
                   "GAP_CYCLES": args.arc_blend_gap_cycles,
                   "RAMP_FREQ": args.arc_blend_ramp_freq,
                   "KINK_RATIO": args.arc_blend_kink_ratio},
        startup_code=args.startup_code)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["display"]:
        return display_main(argv[1:])
    args = parse_args(argv)
    missing = [str(p) for p in args.programs if not p.is_file()]
    if missing:
        print("lcnc_runner: no such program: " + ", ".join(missing), file=sys.stderr)
        return EXIT_USAGE
    try:
        results = run_session(args.programs, args.outdir, machine_config(args), args.timeout)
    except LockHeld as exc:
        print(f"lcnc_runner: {exc}", file=sys.stderr)
        return EXIT_LOCKED
    except (RuntimeError, Stop) as exc:
        print(f"lcnc_runner: {exc}", file=sys.stderr)
        return EXIT_FAILED
    for r in results:
        print(f"{r['name']:<32} {r['status']:<8} cycle {r.get('cycle_time_s')} s  cut "
              f"{r.get('cut_time_s')} s  q_min {r.get('queue_min')}  empty polls "
              f"{r.get('queue_empty_polls')}", file=sys.stderr)
    return 0 if all(r["status"] == "ok" for r in results) else EXIT_FAILED


if __name__ == "__main__":
    sys.exit(main())
