"""Stop signals through the installed command: a stopped run exits 128 + N, leaves no
temporary file and no new output, and an existing output is untouched; a batch's parent
takes its workers with it, and a worker that dies costs its own input only."""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pytest

SAMPLES = Path(__file__).resolve().parent.parent / "samples"
SUBTRAJ = Path(sys.executable).parent / "subtraj"

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not SUBTRAJ.exists(), reason="the subtraj command is not installed"),
    pytest.mark.skipif(not os.path.isdir("/proc/self/fd"), reason="needs Linux's /proc"),
]

#: Long enough to stop any process of these tests (they end within about a second).
PATIENCE_S = 60.0


@pytest.fixture(scope="module")
def big_program(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """200,000 short G1 moves: a conversion that runs for a second or so."""
    path = tmp_path_factory.mktemp("big") / "big.nc"
    lines = ["G21 G90", "G0 X0 Y0 Z0", "G1 F600"]
    lines += [f"X{i * 0.01:.3f} Y{math.sin(i * 0.001) * 5:.4f}" for i in range(1, 200_000)]
    path.write_text("\n".join([*lines, "M2", ""]))
    return path


def wait_for(condition: Callable[[], object], what: str) -> object:
    deadline = time.monotonic() + PATIENCE_S
    while time.monotonic() < deadline:
        found = condition()
        if found:
            return found
        time.sleep(0.005)
    raise AssertionError(f"timed out waiting for {what}")


def temporary_files(folder: Path) -> list[Path]:
    return list(folder.glob(".subtraj-*.part"))


def children(pid: int) -> list[int]:
    """The processes whose parent is ``pid``."""
    found = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as stat:
                    fields = stat.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                found.append(int(entry))
    return found


def alive(pid: int) -> bool:
    """Running (not gone, not a zombie waiting for its parent)."""
    try:
        with open(f"/proc/{pid}/stat") as stat:
            return stat.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def holding(pids: list[int], path: Path) -> int | None:
    """The one of ``pids`` that has ``path`` open."""
    target = str(path.resolve())
    for pid in pids:
        try:
            fds = os.listdir(f"/proc/{pid}/fd")
            if any(os.readlink(f"/proc/{pid}/fd/{fd}") == target for fd in fds):
                return pid
        except OSError:
            continue
    return None


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP,
                                    signal.SIGQUIT], ids=lambda s: signal.Signals(s).name)
def test_a_stopped_run_cleans_up(signum: int, big_program: Path, tmp_path: Path) -> None:
    output = tmp_path / "out.nc"
    output.write_text("old\n")
    with subprocess.Popen([str(SUBTRAJ), "convert", str(big_program), "-o", str(output)],
                          stderr=subprocess.PIPE, stdout=subprocess.DEVNULL) as process:
        wait_for(lambda: temporary_files(tmp_path), "the temporary file")
        process.send_signal(signum)
        _, error = process.communicate(timeout=PATIENCE_S)
    assert process.returncode == 128 + signum, error
    assert error.decode().count("\n") == 1 and b"Traceback" not in error
    assert temporary_files(tmp_path) == [] and output.read_text() == "old\n", error


def start_batch(big_program: Path, out: Path) -> tuple[subprocess.Popen[bytes], list[Path]]:
    """A batch of a small input, the big one and another small one, two workers at a time;
    returns once a worker is converting the big one."""
    inputs = [SAMPLES / "vectric_pocket.tap", big_program, SAMPLES / "pcb2gcode_iso.ngc"]
    out.mkdir()
    (out / big_program.name).write_text("old\n")
    process = subprocess.Popen(
        [str(SUBTRAJ), "convert", *map(str, inputs), "-o", f"{out}/", "--jobs", "2",
         "--period", "5ms"], stderr=subprocess.PIPE, stdout=subprocess.DEVNULL)
    wait_for(lambda: holding(children(process.pid), big_program), "a worker on the big input")
    return process, inputs


def test_a_stopped_batch_takes_its_workers_with_it(big_program: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    process, _ = start_batch(big_program, out)
    with process:
        workers = children(process.pid)
        assert workers
        process.send_signal(signal.SIGTERM)
        _, error = process.communicate(timeout=PATIENCE_S)
    assert process.returncode == 128 + signal.SIGTERM, error
    assert not [pid for pid in workers if alive(pid)]
    before = sorted(p.name for p in out.iterdir())
    time.sleep(2)  # nothing appears after the parent is gone
    assert sorted(p.name for p in out.iterdir()) == before
    assert temporary_files(out) == [] and (out / big_program.name).read_text() == "old\n"


def test_a_killed_parent_leaves_nothing_behind(big_program: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    process, _ = start_batch(big_program, out)
    with process:
        workers = children(process.pid)
        process.kill()  # no cleanup of its own: the workers see it and clean up after it
        process.communicate(timeout=PATIENCE_S)
    wait_for(lambda: not [pid for pid in workers if alive(pid)], "the workers to end")
    wait_for(lambda: not temporary_files(out), "the temporary files to go")
    assert (out / big_program.name).read_text() == "old\n"


def test_a_dead_worker_costs_its_own_input_only(big_program: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    process, inputs = start_batch(big_program, out)
    with process:
        worker = holding(children(process.pid), big_program)
        assert worker is not None
        os.kill(worker, signal.SIGKILL)  # as the kernel's out-of-memory killer would
        _, error = process.communicate(timeout=PATIENCE_S)
    text = error.decode()
    assert process.returncode == 2, text
    assert f"subtraj: {big_program}: worker died (signal 9" in text
    assert "1 of 3 inputs failed" in text
    assert sorted(p.name for p in out.iterdir()) == sorted(p.name for p in inputs)
    assert (out / big_program.name).read_text() == "old\n" and temporary_files(out) == []
    for path in inputs:
        if path != big_program:
            assert (out / path.name).read_bytes().startswith(b"(generated by subtraj")
