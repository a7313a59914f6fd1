"""The batch path (``interpret_batched`` + the reader) gives exactly what the line-by-line
path gives: the same events (a FeedLines batch expands to the Feed events it stands for), the
same errors at the same line and column, the same runs."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from subtraj.core.errors import SubtrajError
from subtraj.core.toolpath import Run
from subtraj.gcode import fastpath, reader
from subtraj.gcode.events import Feed, FeedLines, Passthrough
from subtraj.gcode.interpreter import interpret, interpret_batched

SAMPLES = Path(__file__).resolve().parent.parent / "samples"
PROGRAMS = sorted(p for p in SAMPLES.iterdir() if p.suffix in (".nc", ".ngc", ".tap"))
CASES = settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _expanded(lines: list[str]) -> list[Feed | Passthrough]:
    out: list[Feed | Passthrough] = []
    for event in interpret_batched(lines, name="b.nc"):
        out.extend(event.events() if isinstance(event, FeedLines) else [event])
    return out


def _same_value(a: object, b: object) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return (a is None) == (b is None) and np.array_equal(a, b, equal_nan=True)
    if isinstance(a, tuple) and isinstance(b, tuple):  # an arc: (centre, clockwise, turns)
        return len(a) == len(b) and all(_same_value(x, y) for x, y in zip(a, b, strict=True))
    return a == b


def _assert_same_events(lines: list[str], min_lines: int = 1) -> None:
    with pytest.MonkeyPatch.context() as patch:  # batches of any length (default: 8 and more)
        patch.setattr(fastpath, "BATCH_MIN_LINES", min_lines)
        _compare_events(lines)


def _compare_events(lines: list[str]) -> None:
    try:
        expected = list(interpret(lines, name="b.nc"))
    except SubtrajError as error:
        with pytest.raises(SubtrajError) as caught:
            _expanded(lines)
        assert str(caught.value) == str(error)
        return
    got = _expanded(lines)
    assert len(got) == len(expected)
    for one, two in zip(got, expected, strict=True):
        assert type(one) is type(two)
        for field in dataclasses.fields(one):
            assert _same_value(getattr(one, field.name), getattr(two, field.name)), field.name


def _runs(events: object) -> list[tuple[object, ...]]:
    out: list[tuple[object, ...]] = []
    for item in reader.runs_of(events, name="b.nc"):  # type: ignore[arg-type]
        if isinstance(item, Run):
            arcs = item.arcs
            out.append((item.points_mm.tobytes(), item.lines.tobytes(), item.continues,
                         item.feed_mm_min, item.unit_mm, item.incremental, item.skip_axes,
                         None if arcs is None else (arcs.direction.tobytes(),
                                                    arcs.centre_mm.tobytes(), arcs.plane)))
        else:
            out.append((item.text, item.line))
    return out


@pytest.mark.parametrize("path", PROGRAMS, ids=lambda p: p.name)
def test_samples_same_events_and_runs(path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    lines = path.read_text(encoding="latin-1").splitlines()
    _assert_same_events(lines, fastpath.BATCH_MIN_LINES)
    assert _runs(interpret_batched(lines, name="b.nc")) == _runs(interpret(lines, name="b.nc"))
    monkeypatch.setattr(fastpath, "BATCH_LINES", 7)  # batches cut at chunk ends too
    monkeypatch.setattr(fastpath, "BATCH_MIN_LINES", 1)
    _assert_same_events(lines)
    assert _runs(interpret_batched(lines, name="b.nc")) == _runs(interpret(lines, name="b.nc"))


def test_batches_do_form_on_cam_style_lines() -> None:
    lines = ["G21 G90 G17", "G0 X0 Y0 Z1", "G1 Z0 F300",
             *[f"X{i * 0.1:.3f} Y{(i % 3) * 0.01:.3f}" for i in range(1, 50)], "M2"]
    events = list(interpret_batched(lines, name="b.nc"))
    assert any(isinstance(e, FeedLines) and len(e.texts) == 49 for e in events)
    _assert_same_events(lines, fastpath.BATCH_MIN_LINES)
    short = [*lines[:6], "F450", *lines[6:9], "M5"]  # 3 plain lines: line by line
    assert not any(isinstance(e, FeedLines) for e in interpret_batched(short, name="b.nc"))


def test_long_chain_emits_at_the_same_points(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(reader, "PART_MOVES", 300)  # cut a long chain into parts, as 32768
    lines = ["G21 G90", "G0 X0 Y0 Z0", "G1 F600"]
    for i in range(1, 1500):  # a gentle wave with a few repeated (zero-length) moves
        lines.append(f"X{i * 0.05:.3f} Y{np.sin(i * 0.01):.4f}" if i % 97 else "Y" +
                     f"{np.sin((i - 1) * 0.01):.4f}")
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(fastpath, "BATCH_MIN_LINES", 1)
        batched = _runs(interpret_batched(lines, name="b.nc"))
    assert batched == _runs(interpret(lines, name="b.nc"))
    assert batched == _runs(interpret_batched(lines, name="b.nc"))
    assert sum(1 for item in batched if len(item) > 2) >= 5


_NUMBER = st.one_of(
    st.integers(-200, 200).map(str),
    st.floats(-100, 100, allow_nan=False).map(lambda v: f"{v:.4f}"),
    st.sampled_from([".5", "-.25", "3.", "+1.5", "0", "-0", "1..2", "", "1e3", "9" * 25]),
)
_PLAIN = st.builds(
    lambda n, g, axes, f, s, extra: f"{n}{g}{' '.join(axes)}{f}{s}{extra}",
    st.sampled_from(["", "N10 ", "n7"]),
    st.sampled_from(["", "G1 ", "G01 ", "g1", "G001 "]),
    st.lists(st.tuples(st.sampled_from("XYZxyz"), _NUMBER).map("".join), max_size=3),
    st.sampled_from(["", " F600", " F600.0", " F300", "F0", " F-5"]),
    st.sampled_from(["", "", "", " S255", "s0", " S-3", " S-0", " S1.5", " S12 S13"]),
    st.sampled_from(["", "", "", "", " A0", " A0.0", " A1.5", " a1.5 C0", " B-0", " U1",
                     " W0", " A0 A1", " C90"]),
)
_OTHER = st.sampled_from([
    "G0 X0 Y0 Z0", "G0 Z5", "G1 F600", "F450", "G91", "G90", "G20", "G21", "M3 S1000",
    "G2 X1 Y0 I.5 J0", "G28", "(comment)", "", "X1 (MSG, hi)", "G17", "G18", "G80", "M2",
    "%", "G1 X1 Y1 ; tail", "/G1 X2", "G1 X3 I1", "G4 P1", "T1 M6", "G43 H1",
    "G2 X1 Y0 I.5 J0 S100", "G0 X2 S3", "S200", "X1 Y2 S40 F100",
    "G0 X1 A0", "G0 A1.5", "G1 A2", "G2 X1 Y0 I.5 J0 A3", "G0 Z1 B0 C0 U0 V0 W0",
])


@CASES
@given(st.lists(st.one_of(_PLAIN, _PLAIN, _PLAIN, _OTHER), min_size=1, max_size=40))
def test_random_programs_same_events(lines: list[str]) -> None:
    _assert_same_events(["G21 G90 G0 X0 Y0 Z0 F600", "G1", *lines])


@CASES
@given(st.lists(st.one_of(_PLAIN, _OTHER), min_size=1, max_size=30),
       st.integers(1, 9))
def test_random_programs_same_events_small_chunks(lines: list[str], chunk: int) -> None:
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(fastpath, "BATCH_LINES", chunk)
        _assert_same_events(lines, min(chunk, 3))


_UNKNOWN_START = st.sampled_from(["G28", "G92.1", "T1 M6", "G54", "G0 X1 Y1", "G0 Z2"])


@CASES
@given(st.lists(st.one_of(_PLAIN, _OTHER, _UNKNOWN_START), min_size=1, max_size=30))
def test_unknown_axes_same_events_and_runs(lines: list[str]) -> None:
    program = ["G21 G90 G1 F600", *lines]  # starts with the position unknown
    _assert_same_events(program)
    try:
        expected = _runs(interpret(program, name="b.nc"))
    except SubtrajError:
        return
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(fastpath, "BATCH_MIN_LINES", 1)
        assert _runs(interpret_batched(program, name="b.nc")) == expected


def test_two_d_program_is_smoothed_without_z() -> None:
    lines = ["G21 G90 G17", "G0 X0 Y0", "M3", "G1 F1200",
             *[f"X{i * 0.2:.3f} Y{(i % 2) * 0.001:.4f}" for i in range(1, 40)],
             "G2 X8 Y-2 I0 J-1", "M5", "M2"]
    items = list(reader.runs_of(interpret_batched(lines, name="b.nc")))
    found = [item for item in items if isinstance(item, Run)]
    assert found and all(item.skip_axes == (2,) for item in found)
    assert all((item.points_mm[:, 2] == 0.0).all() for item in found)
    assert sum(len(item.points_mm) for item in found) >= 40


def test_laser_sample_converts_without_z(tmp_path: Path) -> None:
    from click.testing import CliRunner

    from subtraj.cli.main import cli

    out = tmp_path / "laser.ngc"
    result = CliRunner().invoke(cli, ["convert", str(SAMPLES / "sheetcam_laser.ngc"),
                                      "-o", str(out)])
    assert result.exit_code == 0, result.output
    blocks = [line for line in out.read_text().splitlines() if line.startswith("G1 ")]
    source = (SAMPLES / "sheetcam_laser.ngc").read_text().splitlines()
    moves = [line for line in source if line.startswith(("G1 ", "G01 ", "X"))]
    assert " 1 run " not in result.stderr and " 0 runs" not in result.stderr
    # smoothed, not passed through: generated blocks (5 decimals) in place of the moves
    assert len(blocks) > 100 and not set(blocks) & set(moves)
    assert not any("Z" in line for line in blocks)


def test_the_fast_paths_take_the_cam_lines(monkeypatch: pytest.MonkeyPatch) -> None:
    """Plain G1 runs, single G1 lines, G17 arcs (IJ or R), rapids, G1 lines with S (a
    laser raster's) and G0/G1 lines with rotary or UVW words (moving them or not) never
    need a block."""
    from subtraj.gcode.machine import Machine

    head = ["G21 G90 G17", "G0 X0 Y0 Z0", "G1 F600"]
    moves = [*(f"X{i * 0.1:.3f} Y{i % 3 * 0.01:.3f}" for i in range(1, 30)),
             "G2 X3.9 Y-0.98 I0 J-1 (arc)", "N7 G3 X4.9 Y0.02 R1", "G1 X5.4 F300",
             "G1 X5.9 Y0.2 F600", "G01 Z-0.1", "x6.5 y0.3 ; tail", "G0 Z2", "X7 Y1",
             "G1 Z-0.1 S0", "X7.5 S120", "G1 X8 Y1.5 S255 F900", "G0 X9 S0",
             "G0 X9 A0", *(f"G1 X{9 + i * 0.1:.1f} A0" for i in range(1, 12)), "X10.5 A7",
             "X10.6 A7 B0", "G91 X0.1 A0", "X0.1 A1", "G90"]
    general = Machine.step
    stepped: list[int] = []

    def step(machine: Machine, block: object) -> object:
        stepped.append(block.line)  # type: ignore[attr-defined]
        return general(machine, block)  # type: ignore[arg-type]

    monkeypatch.setattr(Machine, "step", step)
    list(interpret_batched([*head, *moves], name="b.nc"))
    assert stepped == [1, 3, len(head) + len(moves) - 2, len(head) + len(moves)]  # G91, G90
    _assert_same_events([*head, *moves])
    events = list(interpret_batched([*head, *moves], name="b.nc"))
    assert any(isinstance(e, FeedLines) and "A0" in e.texts[0] for e in events)
