"""The runner's watch over its LinuxCNC session, without LinuxCNC.

The runner polls the display's status.json every 0.2 s.  A read while the display rewrites
it (truncated, not yet written) must not look like "no stage yet": past the start-up limit
that would stop a healthy session, every later program "not run" and no error anywhere.
A session that is stopped says why, and signals ignored by the caller stay ignored."""

from __future__ import annotations

import json
import signal
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks" / "machine"))

import lcnc_runner  # noqa: E402


class FakeLinuxcnc:
    """A ``Popen`` stand-in that runs for ``polls`` polls, then ends with status 0."""

    def __init__(self, polls: int) -> None:
        self.left = polls

    def poll(self) -> int | None:
        self.left -= 1
        return None if self.left >= 0 else 0


def test_display_stage(tmp_path: Path) -> None:
    assert lcnc_runner._display_stage(tmp_path) == "start"  # nothing written yet
    status = tmp_path / "status.json"
    status.write_text("")  # the display is rewriting it
    assert lcnc_runner._display_stage(tmp_path) is None
    status.write_text('{"stage": "ran a.ngc"')
    assert lcnc_runner._display_stage(tmp_path) is None
    status.write_text('{"stage": "ran a.ngc"}')
    assert lcnc_runner._display_stage(tmp_path) == "ran a.ngc"


def test_a_half_written_status_does_not_stop_the_session(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(lcnc_runner, "STARTUP_LIMIT_S", 0.0)
    (tmp_path / "status.json").write_text("")
    proc = FakeLinuxcnc(2)  # 0.4 s
    assert lcnc_runner._wait_session(tmp_path, proc, 36, 900.0) is None  # type: ignore[arg-type]
    assert proc.left < 0  # waited for linuxcnc to end


def test_a_display_that_never_reports_is_stopped(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(lcnc_runner, "STARTUP_LIMIT_S", 0.0)
    proc = FakeLinuxcnc(1000)
    why = lcnc_runner._wait_session(tmp_path, proc, 1, 900.0)  # type: ignore[arg-type]
    assert why == "the display was not ready after 0 s"
    assert proc.left == 999  # at the first poll


def test_a_stopped_session_names_the_programs_not_run(tmp_path: Path) -> None:
    session, out = tmp_path / "session", tmp_path / "out"
    (session / "runs" / "a").mkdir(parents=True)
    (session / "runs" / "b").mkdir(parents=True)
    out.mkdir()
    ran = {"status": "done", "errors": []}
    (session / "runs" / "a" / "run.json").write_text(json.dumps(ran))
    cfg = lcnc_runner.MachineConfig()
    a = lcnc_runner._collect(session, out, "a", Path("a.ngc"), cfg, "signal 15")
    b = lcnc_runner._collect(session, out, "b", Path("b.ngc"), cfg, "signal 15")
    assert a == {"name": "a", "program": "a.ngc", "status": "done", "errors": []}
    assert b == {"name": "b", "program": "b.ngc", "status": "not run",
                 "errors": ["session stopped: signal 15"]}
    assert json.loads((out / "b.json").read_text()) == b
    assert lcnc_runner._collect(session, out, "b", Path("b.ngc"), cfg) == {
        "name": "b", "program": "b.ngc", "status": "not run"}


def test_ignored_signals_stay_ignored(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Under nohup SIGHUP is ignored: the session must not take it over (and must put back
    the handlers it did take)."""
    seen: dict[signal.Signals, object] = {}

    def write_session(*args: object) -> dict[str, str]:
        seen.update({sig: signal.getsignal(sig)
                     for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP)})
        raise RuntimeError("no LinuxCNC here")

    monkeypatch.setattr(lcnc_runner, "LOCKFILE", tmp_path / "no.lock")
    monkeypatch.setattr(lcnc_runner.shutil, "which", lambda name: "/usr/bin/" + name)
    monkeypatch.setattr(lcnc_runner, "_write_session", write_session)
    term_before, int_before = signal.getsignal(signal.SIGTERM), signal.getsignal(signal.SIGINT)
    hup_before = signal.signal(signal.SIGHUP, signal.SIG_IGN)
    try:
        with pytest.raises(RuntimeError, match="no LinuxCNC here"):
            lcnc_runner.run_session([Path("a.ngc")], tmp_path / "out",
                                    lcnc_runner.MachineConfig(), 10.0)
        assert seen[signal.SIGHUP] == signal.SIG_IGN
        handler = seen[signal.SIGTERM]
        assert handler not in (term_before, signal.SIG_IGN, signal.SIG_DFL)
        # SIGINT too, unless this run already ignores it (a background job): then it stays so
        assert seen[signal.SIGINT] == (signal.SIG_IGN if int_before == signal.SIG_IGN
                                       else handler)
        with pytest.raises(lcnc_runner.Stop, match="signal 15"):
            handler(15, None)  # type: ignore[operator]
        assert signal.getsignal(signal.SIGHUP) == signal.SIG_IGN
        assert signal.getsignal(signal.SIGTERM) == term_before
        assert signal.getsignal(signal.SIGINT) == int_before
    finally:
        signal.signal(signal.SIGHUP, hup_before)
