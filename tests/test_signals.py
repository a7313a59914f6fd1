"""Stop signals through the installed command: a stopped run exits 128 + N, leaves no
temporary file and no new output, and an existing output is untouched; a batch's parent
takes its workers with it, and a worker that dies costs its own input only.

The tests hold however they are started, and never race: a signal that this run ignores (and
so every process it starts: ``nohup`` and SIGHUP) is skipped with the reason, and the runs to
be stopped read an input that the test holds open, so that they cannot end before the signal
comes; each test waits for a marker that the run is where it should be (its temporary output
made, its input read, a worker holding the input), never for a while."""

from __future__ import annotations

import fcntl
import os
import signal
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
from stops import (
    PATIENCE_S,
    alive,
    children,
    holding,
    skip_if_ignored,
    temporary_files,
    unread_bytes,
    wait_for,
)

SAMPLES = Path(__file__).resolve().parent.parent / "samples"
SUBTRAJ = Path(sys.executable).parent / "subtraj"

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not SUBTRAJ.exists(), reason="the subtraj command is not installed"),
    pytest.mark.skipif(not os.path.isdir("/proc/self/fd"), reason="needs Linux's /proc"),
]

STOPS = [signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGQUIT]
#: What the runs to be stopped are given first (the rest never comes).
POINT_ROWS = "x,y\n" + "".join(f"{i * 0.1:.3f},{(i % 7) * 0.2:.3f}\n" for i in range(3000))
GCODE_LINES = "G21 G90\nG0 X0 Y0\nG1 F600\n" + "".join(
    f"X{i * 0.01:.3f} Y{(i % 13) * 0.01:.3f}\n" for i in range(1, 5000))


def stopped(process: subprocess.Popen[bytes], signum: int) -> str:
    """Send ``signum``, wait for the process to end (its input still open), its stderr."""
    process.send_signal(signum)
    process.wait(timeout=PATIENCE_S)
    assert process.stderr is not None
    return process.stderr.read().decode()


def held_run(tmp_path: Path, *args: str) -> tuple[subprocess.Popen[bytes], Path]:
    """A conversion of stdin into ``out.nc`` (which holds 'old'), stdin held open."""
    output = tmp_path / "out.nc"
    output.write_text("old\n")
    process = subprocess.Popen([str(SUBTRAJ), "convert", "-", *args, "-o", str(output)],
                               stdin=subprocess.PIPE, stderr=subprocess.PIPE,
                               stdout=subprocess.DEVNULL)
    return process, output


def assert_clean_stop(process: subprocess.Popen[bytes], signum: int, error: str,
                      output: Path) -> None:
    assert process.returncode == 128 + signum, error
    assert error.count("\n") == 1 and "Traceback" not in error, error
    assert temporary_files(output.parent) == [] and output.read_text() == "old\n", error


def writing(process: subprocess.Popen[bytes], tmp_path: Path) -> object:
    """The marker of a run that writes its output: its temporary file is there."""
    return temporary_files(tmp_path)


def reading(process: subprocess.Popen[bytes], tmp_path: Path) -> object:
    """The marker of a run in its scan: it has read every byte given, its handlers long set."""
    assert process.stdin is not None
    return unread_bytes(process.stdin.fileno()) == 0


#: (the options, what the run is given, the marker that it is where it is stopped).
HELD_RUNS = {
    "while it writes": (("--feed", "600mm/min"), POINT_ROWS, writing),
    "while it reads": (("--from", "gcode"), GCODE_LINES, reading),
}


@pytest.mark.parametrize("when", list(HELD_RUNS))
@pytest.mark.parametrize("signum", STOPS, ids=lambda s: signal.Signals(s).name)
def test_a_stopped_run_cleans_up(signum: int, when: str, tmp_path: Path) -> None:
    skip_if_ignored(signum)
    args, given, marker = HELD_RUNS[when]
    process, output = held_run(tmp_path, *args)
    assert process.stdin is not None
    with process:
        process.stdin.write(given.encode())
        process.stdin.flush()
        wait_for(lambda: marker(process, tmp_path), f"the run to be stopped {when}")
        error = stopped(process, signum)
    assert_clean_stop(process, signum, error, output)


@pytest.fixture
def held_fifo(tmp_path: Path) -> Iterator[tuple[Path, list[int]]]:
    """A FIFO input whose writing end the test opens once a reader is there (``opened``
    gets its descriptor) and holds open until the test ends: a run reading it never ends
    before the test lets it."""
    fifo = tmp_path / "big.nc"
    os.mkfifo(fifo)
    opened: list[int] = []
    yield fifo, opened
    for fd in opened:
        os.close(fd)


def open_writer(fifo: Path, opened: list[int]) -> None:
    """Open ``fifo`` for writing as soon as a reader has it open, and give it G-code."""
    def attempt() -> int | None:
        try:
            return os.open(fifo, os.O_WRONLY | os.O_NONBLOCK)
        except OSError:  # ENXIO: no reader yet
            return None

    fd = wait_for(attempt, "a reader of the FIFO")
    assert isinstance(fd, int)
    opened.append(fd)
    fcntl.fcntl(fd, fcntl.F_SETFL, fcntl.fcntl(fd, fcntl.F_GETFL) & ~os.O_NONBLOCK)
    os.write(fd, GCODE_LINES[:4000].encode())


def start_batch(fifo: Path, opened: list[int],
                out: Path) -> tuple[subprocess.Popen[bytes], list[Path], int]:
    """A batch of a small input, the held FIFO and another small one, two workers at a time;
    returns once a worker is reading the FIFO: (process, inputs, that worker)."""
    inputs = [SAMPLES / "vectric_pocket.tap", fifo, SAMPLES / "pcb2gcode_iso.ngc"]
    out.mkdir()
    (out / fifo.name).write_text("old\n")
    process = subprocess.Popen(
        [str(SUBTRAJ), "convert", *map(str, inputs), "-o", f"{out}/", "--jobs", "2",
         "--period", "5ms"], stderr=subprocess.PIPE, stdout=subprocess.DEVNULL)
    open_writer(fifo, opened)
    worker = wait_for(lambda: holding(children(process.pid), fifo), "a worker on the FIFO")
    assert isinstance(worker, int)
    return process, inputs, worker


def test_a_stopped_batch_takes_its_workers_with_it(held_fifo: tuple[Path, list[int]],
                                                    tmp_path: Path) -> None:
    skip_if_ignored(signal.SIGTERM)
    fifo, opened = held_fifo
    out = tmp_path / "out"
    process, _, _ = start_batch(fifo, opened, out)
    with process:
        workers = children(process.pid)
        assert workers
        error = stopped(process, signal.SIGTERM)
    assert process.returncode == 128 + signal.SIGTERM, error
    # the workers go with it, and with them any chance of a file appearing: only the parent
    # renames a finished output into place
    wait_for(lambda: not [pid for pid in workers if alive(pid)], "the workers to end")
    assert temporary_files(out) == [] and (out / fifo.name).read_text() == "old\n"


def test_a_killed_parent_leaves_nothing_behind(held_fifo: tuple[Path, list[int]],
                                               tmp_path: Path) -> None:
    fifo, opened = held_fifo
    out = tmp_path / "out"
    process, _, _ = start_batch(fifo, opened, out)
    with process:
        workers = children(process.pid)
        process.kill()  # no cleanup of its own: the workers see it and clean up after it
        process.communicate(timeout=PATIENCE_S)
    wait_for(lambda: not [pid for pid in workers if alive(pid)], "the workers to end")
    wait_for(lambda: not temporary_files(out), "the temporary files to go")
    assert (out / fifo.name).read_text() == "old\n"


def test_a_dead_worker_costs_its_own_input_only(held_fifo: tuple[Path, list[int]],
                                                tmp_path: Path) -> None:
    fifo, opened = held_fifo
    out = tmp_path / "out"
    process, inputs, worker = start_batch(fifo, opened, out)
    with process:
        os.kill(worker, signal.SIGKILL)  # as the kernel's out-of-memory killer would
        _, error = process.communicate(timeout=PATIENCE_S)
    text = error.decode()
    assert process.returncode == 2, text
    assert f"subtraj: {fifo}: worker died (signal 9" in text
    assert "1 of 3 inputs failed" in text
    assert sorted(p.name for p in out.iterdir()) == sorted(p.name for p in inputs)
    assert (out / fifo.name).read_text() == "old\n" and temporary_files(out) == []
    for path in inputs:
        if path != fifo:
            assert (out / path.name).read_bytes().startswith(b"(generated by subtraj")
