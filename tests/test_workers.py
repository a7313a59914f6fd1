"""Windows certified in worker processes: the same bytes as in one process, errors reported
the same way, and no process or file left behind when a conversion is stopped, killed, or
loses a worker (through the installed command)."""

from __future__ import annotations

import math
import multiprocessing
import os
import re
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from stops import PATIENCE_S, alive, children, skip_if_ignored, temporary_files, wait_for

from subtraj.cli import workers
from subtraj.core import jit

SUBTRAJ = Path(sys.executable).parent / "subtraj"

needs_workers = pytest.mark.skipif(
    not (SUBTRAJ.exists() and jit.ahead_of_time() and os.path.isdir("/proc/self/fd")),
    reason="needs the installed command, its built kernels (workers fork only then) and /proc")


def program(path: Path, runs: int, moves: int) -> Path:
    """``runs`` wavy contours of ``moves`` short G1 moves each, with a tool change, a rapid,
    an arc and a dwell between them (verbatim lines among the runs)."""
    lines = ["G21 G90 G17", "G64 P0.01"]
    for r in range(runs):
        y0 = 20.0 * r
        lines += [f"G0 X0 Y{y0:.3f}", "M3 S10000", "G1 Z-1 F300", "G1 F900"]
        lines += [f"X{i * 0.02:.4f} Y{y0 + 3.0 * math.sin(i * 0.004):.4f}"
                  for i in range(1, moves)]
        x_end = (moves - 1) * 0.02
        lines += [f"G2 X{x_end + 4:.4f} Y{y0 + 3.0 * math.sin((moves - 1) * 0.004):.4f} I2 J0",
                  "G4 P0.5", "G0 Z5", "M5"]
    path.write_text("\n".join([*lines, "M2", ""]))
    return path


def convert(source: Path, out: Path, count: int, *extra: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "SUBTRAJ_WORKERS": str(count)}
    return subprocess.run([str(SUBTRAJ), "convert", str(source), "-o", str(out), *extra],
                          capture_output=True, text=True, env=env, timeout=600, check=False)


@needs_workers
@pytest.mark.slow
@pytest.mark.parametrize("count", [2, 3])
def test_the_workers_write_the_same_bytes(tmp_path: Path, count: int) -> None:
    source = program(tmp_path / "p.ngc", runs=3, moves=12_000)
    alone, shared = convert(source, tmp_path / "a.ngc", 0), convert(source, tmp_path / "w.ngc",
                                                                    count)
    assert alone.returncode == 0 and shared.returncode == 0, shared.stderr
    assert (tmp_path / "w.ngc").read_bytes() == (tmp_path / "a.ngc").read_bytes()
    assert shared.stderr == alone.stderr.replace(str(tmp_path / "a.ngc"),
                                                 str(tmp_path / "w.ngc"))
    pieces = int(re.search(r"runs \((\d+) pieces\)", shared.stderr).group(1))  # type: ignore[union-attr]
    assert pieces > 2 * count  # every worker had windows to do, more than one each


@needs_workers
@pytest.mark.parametrize("failure", ["bad input", "a bug"])
@pytest.mark.parametrize("batched", [False, True], ids=["window by window", "batched"])
def test_a_window_error_is_reported_as_in_one_process(tmp_path: Path, failure: str,
                                                      batched: bool,
                                                      monkeypatch: pytest.MonkeyPatch) -> None:
    """A window that fails in a worker (the workers are forked from this process, the failure
    patched in) fails the conversion as it does in one process: the same exit status and
    message, located at the window's line, and no output.  Batched, a group's task fails in
    its worker (a bug); a refusal comes from the per-window path, in the parent."""
    from click.testing import CliRunner

    from subtraj.cli.main import cli
    from subtraj.core import pipeline
    from subtraj.core.batch import stage
    from subtraj.core.errors import GeometryError

    certified = pipeline._certified

    def failing(window, job, summary):  # type: ignore[no-untyped-def]
        if int(window.lines[window.own[1]]) > 9_000:
            if failure == "a bug":
                raise ZeroDivisionError("simulated bug")
            raise GeometryError("simulated refusal")
        return certified(window, job, summary)

    monkeypatch.setattr(pipeline, "_certified", failing)
    if batched:
        arrays = stage.certify_arrays

        def failing_arrays(points, starts, own, params, fallback):  # type: ignore[no-untyped-def]
            if failure == "a bug" and points[:, 1].max() > 15.0:  # the second run's group
                raise ZeroDivisionError("simulated bug")
            return arrays(points, starts, own, params, np.ones_like(fallback))

        monkeypatch.setattr(stage, "certify_arrays", failing_arrays)
    else:
        monkeypatch.setattr(stage, "batchable", lambda job, sink: False)
    source = program(tmp_path / "p.ngc", runs=2, moves=6_000)
    results = []
    for count in ("0", "2"):
        monkeypatch.setenv("SUBTRAJ_WORKERS", count)
        result = CliRunner().invoke(cli, ["convert", str(source), "-o", str(tmp_path / "o.ngc")])
        results.append((result.exit_code, result.stderr))
    assert results[0] == results[1]
    code, message = results[0]
    if failure == "bad input":
        assert code == 2 and f"{source}:" in message and "simulated refusal" in message
    else:
        assert code == 1 and "internal error: ZeroDivisionError: simulated bug" in message
    assert not (tmp_path / "o.ngc").exists() and temporary_files(tmp_path) == []


@pytest.fixture(scope="module")
def big(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A program that keeps two workers busy for a second or more."""
    return program(tmp_path_factory.mktemp("big") / "big.ngc", runs=2, moves=400_000)


def start(big: Path, output: Path) -> tuple[subprocess.Popen[bytes], list[int]]:
    """A conversion of ``big`` with two workers, once they are at work: (process, workers)."""
    output.write_text("old\n")
    process = subprocess.Popen([str(SUBTRAJ), "convert", str(big), "-o", str(output)],
                               stderr=subprocess.PIPE, stdout=subprocess.DEVNULL,
                               env={**os.environ, "SUBTRAJ_WORKERS": "2"})
    found = wait_for(lambda: len(children(process.pid)) >= 2 and children(process.pid),
                     "the window workers")
    assert isinstance(found, list)
    return process, found


@needs_workers
@pytest.mark.slow
@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM],
                         ids=lambda s: signal.Signals(s).name)
def test_a_stop_takes_the_workers_with_it(big: Path, tmp_path: Path, signum: int) -> None:
    skip_if_ignored(signum)
    output = tmp_path / "out.ngc"
    process, pids = start(big, output)
    with process:
        process.send_signal(signum)
        _, error = process.communicate(timeout=PATIENCE_S)
    assert process.returncode == 128 + signum, error
    assert error.decode().count("\n") == 1 and b"Traceback" not in error, error
    assert not [pid for pid in pids if alive(pid)]
    assert temporary_files(tmp_path) == [] and output.read_text() == "old\n"


@needs_workers
@pytest.mark.slow
def test_a_killed_conversion_leaves_no_worker(big: Path, tmp_path: Path) -> None:
    process, pids = start(big, tmp_path / "out.ngc")
    with process:
        process.kill()
        process.communicate(timeout=PATIENCE_S)
    wait_for(lambda: not [pid for pid in pids if alive(pid)], "the workers to end")


@needs_workers
@pytest.mark.slow
def test_a_dead_worker_fails_the_conversion(big: Path, tmp_path: Path) -> None:
    output = tmp_path / "out.ngc"
    process, pids = start(big, output)
    with process:
        os.kill(pids[0], signal.SIGKILL)  # as the out-of-memory killer would
        _, error = process.communicate(timeout=PATIENCE_S)
    text = error.decode()
    assert process.returncode == 2, text
    assert "worker died (signal 9, SIGKILL; out of memory?) while converting" in text
    assert text.count("\n") == 1 and "Traceback" not in text
    assert not [pid for pid in pids if alive(pid)]
    assert temporary_files(tmp_path) == [] and output.read_text() == "old\n"


def test_how_many_workers(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("SUBTRAJ_WORKERS", raising=False)
    monkeypatch.setattr(workers, "usable_cpus", lambda: 4)
    if not jit.ahead_of_time():
        assert workers.worker_count(10**9) == 0  # numba's threads must not be forked
        return
    per = workers.MIN_POINTS_PER_WORKER
    assert workers.worker_count(per) == 0  # one worker's worth: none
    assert workers.worker_count(2 * per) == 2
    assert workers.worker_count(3 * per + 1) == 3
    assert workers.worker_count(100 * per) == 4  # one per CPU
    monkeypatch.setenv("SUBTRAJ_WORKERS", "0")
    assert workers.worker_count(100 * per) == 0
    monkeypatch.setenv("SUBTRAJ_WORKERS", "1")
    assert workers.worker_count(100 * per) == 0
    monkeypatch.setenv("SUBTRAJ_WORKERS", "3")
    assert workers.worker_count(10) == 3
    monkeypatch.setenv("SUBTRAJ_AOT", "0")
    jit._built.cache_clear()
    try:
        assert workers.worker_count(100 * per) == 0
    finally:
        monkeypatch.delenv("SUBTRAJ_AOT")
        jit._built.cache_clear()


def _count_in_child(conn: object) -> None:
    conn.send(workers.worker_count(10**9))  # type: ignore[attr-defined]


def test_a_batch_worker_starts_no_workers_of_its_own(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("SUBTRAJ_WORKERS", "2")
    context = multiprocessing.get_context("fork")
    parent, child = context.Pipe()
    process = context.Process(target=_count_in_child, args=(child,))
    process.start()
    assert parent.recv() == 0
    process.join()


@needs_workers
@pytest.mark.slow
def test_many_small_windows_in_batches(tmp_path: Path) -> None:
    """Short stretches between long moves make small windows, sent a batch at a time: the
    same bytes as in one process, verbatim lines and runs in their places."""
    lines = ["G21 G90", "G0 X5 Y0", "G1 F900"]
    theta = 0.0
    for i in range(30_000):  # round a 5 mm circle, with a 10 mm chord every 400: corners
        theta += (10.0 if i % 400 == 399 else 0.05) / 5.0
        lines.append(f"X{5.0 * math.cos(theta):.4f} Y{5.0 * math.sin(theta):.4f}")
        if i % 3000 == 2999:  # a run ends: a dwell between two runs
            lines += ["G4 P0.1", "G1 F900"]
    source = tmp_path / "short.ngc"
    source.write_text("\n".join([*lines, "M2", ""]))
    alone, shared = convert(source, tmp_path / "a.ngc", 0), convert(source, tmp_path / "w.ngc", 2)
    assert alone.returncode == 0 and shared.returncode == 0, shared.stderr
    assert (tmp_path / "w.ngc").read_bytes() == (tmp_path / "a.ngc").read_bytes()
    pieces = int(re.search(r"runs \((\d+) pieces\)", shared.stderr).group(1))  # type: ignore[union-attr]
    assert pieces > 100  # many windows, many batches


@needs_workers
def test_verbatim_stretches_do_not_pile_up(tmp_path: Path,
                                           monkeypatch: pytest.MonkeyPatch) -> None:
    """Verbatim lines behind a window that is out wait only up to a bound (then the batch
    goes and they are written): the same bytes as in one process."""
    from click.testing import CliRunner

    from subtraj.cli.main import cli

    monkeypatch.setattr(workers, "MAX_WAITING", 8)
    lines = ["G21 G90", "G0 X0 Y0"]
    for run in range(6):
        lines += ["G1 F900"] + [f"X{i * 0.02:.4f} Y{run + 2.0 * math.sin(i * 0.01):.4f}"
                                for i in range(1, 3000)]
        lines += [f"M{7 + k % 2}" for k in range(50)]  # 50 verbatim lines between runs
        lines.append(f"G0 X0 Y{run + 1}")
    source = tmp_path / "p.ngc"
    source.write_text("\n".join([*lines, "M2", ""]))
    written = []
    for count in ("0", "2"):
        monkeypatch.setenv("SUBTRAJ_WORKERS", count)
        out = tmp_path / f"o{count}.ngc"
        result = CliRunner().invoke(cli, ["convert", str(source), "-o", str(out)])
        assert result.exit_code == 0, result.stderr
        written.append(out.read_bytes())
    assert written[0] == written[1]
