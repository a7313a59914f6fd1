"""Every file of a run is an input or an output (cli/files.py): which descriptor a path names,
when two files are the same, what an output must be to be written, the temporary folder
named in its errors (cli/scratch.py), and the number of window workers asked for."""

from __future__ import annotations

import errno
import os
import tempfile
from pathlib import Path

import pytest

from subtraj.cli import scratch, workers
from subtraj.cli.files import check_files, descriptor_of, run_inputs
from subtraj.core.errors import UsageError


@pytest.mark.skipif(not os.path.isdir("/proc/self/fd"), reason="needs Linux's /proc")
def test_the_descriptor_a_path_names(tmp_path: Path) -> None:
    (tmp_path / "out").symlink_to("/dev/stderr")
    (tmp_path / "fds").symlink_to("/dev/fd")
    (tmp_path / "plain").write_text("")
    cases = {
        "/dev/stdin": 0, "/dev/stdout": 1, "/dev/stderr": 2, "/dev/fd/7": 7,
        "/proc/self/fd/1": 1, f"/proc/{os.getpid()}/fd/3": 3, "/proc/thread-self/fd/2": 2,
        f"/proc/{os.getpid()}/task/{os.getpid()}/fd/4": 4,
        str(tmp_path / "out"): 2, str(tmp_path / "fds" / "5"): 5,
        "/proc/1/fd/1": None, str(tmp_path / "plain"): None, str(tmp_path / "none"): None,
        "-": None, "/dev/null": None,
    }
    assert {path: descriptor_of(path) for path in cases} == cases


def refusal(inputs: list[tuple[str, str]], outputs: list[tuple[str, str]]) -> str:
    with pytest.raises(UsageError) as refused:
        check_files(inputs, outputs)
    return str(refused.value)


def test_an_output_that_is_an_input_by_any_name(tmp_path: Path) -> None:
    source = tmp_path / "p.csv"
    source.write_text("0,0\n1,1\n")
    (tmp_path / "link.csv").symlink_to(source)
    os.link(source, tmp_path / "hard.csv")
    profile = tmp_path / "m.yaml"
    profile.write_text("name: m\n")
    inputs = run_inputs([str(source)], str(profile))
    assert inputs == [("input", str(source)), ("profile", str(profile))]
    for name in (source, tmp_path / "link.csv", tmp_path / "hard.csv"):
        assert refusal(inputs, [("output", str(name))]) == (
            f"the output {name} is the input {source}: refusing to write over it (the inputs "
            "are never modified)")
    assert refusal(inputs, [("metrics report", str(tmp_path / "." / "m.yaml"))]).startswith(
        f"the metrics report {tmp_path / '.' / 'm.yaml'} is the profile {profile}")
    assert run_inputs(["a.nc"], "linuxcnc") == [("input", "a.nc")]  # a shipped profile


def test_two_outputs_that_are_one_file(tmp_path: Path) -> None:
    target = tmp_path / "o.ngc"
    (tmp_path / "dangling.ngc").symlink_to(target)  # not made yet: the same path all the same
    assert refusal([], [("output", str(target)), ("metrics report", str(target))]) == (
        f"the output and the metrics report both go to {target}: one would be lost in the "
        "other; give each a file of its own")
    assert "go to the same file" in refusal(
        [], [("output", str(target)), ("metrics report", str(tmp_path / "dangling.ngc"))])
    assert "both go to stdout" in refusal([], [("output", "-"), ("metrics report", "-")])
    check_files([], [("output", "/dev/null"), ("metrics report", "/dev/null")])  # a device
    check_files([("input", "-")], [("output", "-")])  # stdin and stdout: two streams


def test_an_output_that_cannot_be_written(tmp_path: Path) -> None:
    locked = tmp_path / "locked.ngc"
    locked.write_text("old\n")
    locked.chmod(0o444)
    assert refusal([], [("output", str(locked))]).startswith(
        f"{locked}: permission denied: the file is read-only")
    with pytest.raises(IsADirectoryError):
        check_files([], [("output", str(tmp_path))])
    with pytest.raises(FileNotFoundError) as missing:
        check_files([], [("output", str(tmp_path / "no" / "o.ngc"))])
    assert missing.value.filename == str(tmp_path / "no" / "o.ngc")
    closed = os.open(os.devnull, os.O_RDONLY)
    os.close(closed)  # a descriptor that is not open now
    with pytest.raises(OSError) as refused:
        check_files([], [("output", f"/dev/fd/{closed}")])
    assert refused.value.errno == errno.EBADF
    reading = os.open(os.devnull, os.O_RDONLY)
    try:
        assert refusal([], [("output", f"/dev/fd/{reading}")]) == (
            f"/dev/fd/{reading}: the descriptor {reading} is open for reading only")
    finally:
        os.close(reading)


def test_a_scratch_file_that_cannot_be_made_names_the_folder(
        monkeypatch: pytest.MonkeyPatch) -> None:
    def full(*_args: object, **_kwargs: object) -> None:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(tempfile, "mkstemp", full)
    with pytest.raises(UsageError) as refused:
        scratch.scratch_file()
    assert str(refused.value) == (
        f"cannot make a temporary file in {tempfile.gettempdir()}: no space left on the device "
        "(the disk is full) (set TMPDIR to a folder with room)")


def test_a_scratch_file_has_no_name_and_reads_back() -> None:
    with scratch.scratch_file() as spool:
        spool.write(b"abc" * 50_000)
        spool.seek(0)
        assert spool.read() == b"abc" * 50_000
        assert os.fstat(spool.fileno()).st_nlink == 0


@pytest.mark.parametrize(("value", "asked", "said"), [
    (None, None, False), ("", None, False), ("4", 4, False), (" 2 ", 2, False), ("0", 0, False),
    ("abc", None, True), ("-3", None, True), ("2.5", None, True), ("٣", None, True),
])
def test_the_workers_asked_for(value: str | None, asked: int | None, said: bool,
                               capsys: pytest.CaptureFixture[str]) -> None:
    assert workers.asked_workers(value) == asked
    error = capsys.readouterr().err
    assert (f"SUBTRAJ_WORKERS={value!r} is not a number of worker processes" in error) == said


def test_the_workers_asked_for_are_capped_at_the_cpus(monkeypatch: pytest.MonkeyPatch) -> None:
    from subtraj.core import jit

    if not jit.ahead_of_time():
        pytest.skip("workers fork only with the kernels built ahead of time")
    monkeypatch.setattr(workers, "usable_cpus", lambda: 2)
    monkeypatch.setenv("SUBTRAJ_WORKERS", "10000")
    assert workers.worker_count(10) == 2
