"""The batch stage (core/batch: windows in groups of flat arrays, one compiled call a stage)
writes exactly what the per-window path writes: the same bytes, the same summary, the same
errors at the same line; and its kernels give the same numbers as plain Python."""

from __future__ import annotations

import io
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from subtraj.core import jit, pipeline
from subtraj.core.batch import group, stage
from subtraj.core.batch.prepare_kernel import prepare_windows
from subtraj.core.errors import SubtrajError
from subtraj.core.stream import Piece
from subtraj.core.toolpath import Run
from subtraj.gcode import piece_tables
from subtraj.gcode.program import Source, read_program
from subtraj.gcode.settings import make_settings

SAMPLES = Path(__file__).resolve().parent.parent / "samples"
PROGRAMS = sorted(p for p in SAMPLES.iterdir() if p.suffix in (".nc", ".ngc", ".tap"))
CASES = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])

built = pytest.mark.skipif(not jit.ahead_of_time(),
                           reason="the batch stage runs where the kernels were built ahead of "
                                  "time")


def _convert(text: str, batched: bool, **options: object) -> tuple[str, pipeline.Summary]:
    """``text`` converted by the pipeline into a G-code writer, batched or window by
    window; returns (output, summary)."""
    return _convert_any(text, batched, check=True, **options)


def _convert_any(text: str, batched: bool = True, check: bool = False,
                 **options: object) -> tuple[str, pipeline.Summary]:
    """:func:`_convert`, ``check``: that the job is one the batch stage takes."""
    chosen = make_settings("gcode", **options)  # type: ignore[arg-type]
    data = text.encode("latin-1")
    program = read_program(Source("p.ngc", "gcode", binary=io.BytesIO(data), size=len(data)),
                           chosen)
    out = io.StringIO()
    writer = chosen.format.writer(out, chosen, source_name="p.ngc")
    # else both ways would be the per-window one
    assert stage.batchable(chosen.job, writer) or not check
    summary = pipeline.convert(program.items, chosen.job, writer, batched=batched)
    writer.close()
    return out.getvalue(), summary


def _assert_same(text: str, **options: object) -> str:
    """Both ways give the same bytes and summary, or the same error; returns the output."""
    try:
        alone, counted = _convert(text, False, **options)
    except SubtrajError as error:
        with pytest.raises(SubtrajError) as caught:
            _convert(text, True, **options)
        assert str(caught.value) == str(error)
        return ""
    batched, summary = _convert(text, True, **options)
    assert batched == alone
    assert summary == counted
    return batched


@st.composite
def cam_programs(draw: st.DrawFn) -> str:
    """A CAM-like program: runs of short moves with corners, arcs, feed changes, rapids and
    other lines between them, in mm or inches, absolute or (a run) incremental."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    inch = draw(st.booleans())
    unit = 25.4 if inch else 1.0
    lines = ["G20" if inch else "G21", "G90 G17", draw(st.sampled_from(["", "G64 P0.02",
                                                                          "G61"]))]
    x = y = 0.0
    for _ in range(draw(st.integers(1, 6))):
        x += float(rng.uniform(-5, 5))
        y += float(rng.uniform(-5, 5))
        lines += [f"G0 X{x / unit:.4f} Y{y / unit:.4f} Z{1 / unit:.4f}",
                  f"G1 Z{-0.5 / unit:.4f} F{rng.choice([300, 600, 1200]) / unit:.1f}"]
        heading = float(rng.uniform(0, 2 * math.pi))
        incremental = draw(st.booleans()) and draw(st.booleans())
        if incremental:
            lines.append("G91")
        for _ in range(draw(st.integers(2, 60))):
            kind = rng.uniform()
            if kind < 0.15:
                heading += float(rng.choice([-1, 1]) * rng.uniform(0.6, 2.5))  # a corner
            else:
                heading += float(rng.normal(0, 0.15))
            step = float(rng.choice([0.02, 0.1, 0.5, 2.0]) * rng.uniform(0.5, 1.5))
            dx, dy = step * math.cos(heading), step * math.sin(heading)
            if kind > 0.9 and not incremental:  # an arc ending where the line would
                r = float(rng.uniform(0.6, 3.0)) * step
                lines.append(f"G{rng.choice([2, 3])} X{(x + dx) / unit:.4f} "
                             f"Y{(y + dy) / unit:.4f} R{r / unit:.4f}")
            elif incremental:
                lines.append(f"G1 X{dx / unit:.4f} Y{dy / unit:.4f}")
            else:
                lines.append(f"G1 X{(x + dx) / unit:.4f} Y{(y + dy) / unit:.4f}")
            x, y = x + dx, y + dy
            if kind > 0.97:
                lines.append(f"F{rng.choice([250, 800]) / unit:.1f}")
            if kind < 0.02:
                lines.append("M8")
        if incremental:
            lines.append("G90")
        lines.append(f"G0 Z{5 / unit:.4f}")
    lines.append("M2")
    return "\n".join(line for line in lines if line) + "\n"


@built
@CASES
@given(cam_programs(), st.sampled_from([0.005, 0.01, 0.05]),
       st.sampled_from(["linuxcnc", "generic"]))
def test_batched_and_per_window_write_the_same_program(text: str, tolerance: float,
                                                       profile: str) -> None:
    _assert_same(text, tolerance_mm=tolerance, profile=profile)


@built
@pytest.mark.parametrize("path", PROGRAMS, ids=lambda p: p.name)
def test_the_samples_are_the_same_both_ways(path: Path) -> None:
    _assert_same(path.read_text("latin-1"), tolerance_mm=0.01)


def _zigzag(moves: int) -> str:
    """A zig-zag with a corner every third move (each leg three slightly bent moves)."""
    lines = ["G21 G90 G17", "G0 X0 Y0 Z1", "G1 Z0 F1200"]
    for i in range(1, moves + 1):
        leg, k = divmod(i, 3)
        y = (k if leg % 2 == 0 else 3 - k) * 0.6 + 0.01 * math.sin(0.37 * i)
        lines.append(f"X{i * 0.2:.3f} Y{y:.3f} Z{-0.1 + 0.02 * math.sin(0.01 * i):.3f}")
    return "\n".join([*lines, "G0 Z5", "M2", ""])


@built
def test_a_long_run_of_many_corners_spans_groups(monkeypatch: pytest.MonkeyPatch) -> None:
    """A run longer than a part (the reader gives it in parts, the Preparer carries its
    tail) and than a group (its windows spread over several) converts the same."""
    monkeypatch.setattr(group, "GROUP_POINTS", 512)
    monkeypatch.setattr("subtraj.gcode.reader.PART_MOVES", 700)
    assert "G1" in _assert_same(_zigzag(3000), tolerance_mm=0.01)


@built
def test_long_smooth_runs_with_context_windows() -> None:
    """Runs long enough for several windows of context each, with arcs among them."""
    lines = ["G21 G90 G17", "G0 X0 Y0 Z1", "G1 Z0 F900"]
    for i in range(1, 9000):
        t = i * 0.004
        lines.append(f"X{10 * math.cos(t) * (1 + 0.1 * t):.4f} "
                     f"Y{10 * math.sin(t) * (1 + 0.1 * t):.4f}")
        if i % 3000 == 0:
            lines.append(f"G2 X{10 * math.cos(t) * (1 + 0.1 * t) + 2:.4f} "
                         f"Y{10 * math.sin(t) * (1 + 0.1 * t):.4f} I1 J0")
            lines.append(f"G1 X{10 * math.cos(t) * (1 + 0.1 * t):.4f} "
                         f"Y{10 * math.sin(t) * (1 + 0.1 * t):.4f}")
    _assert_same("\n".join([*lines, "M2", ""]), tolerance_mm=0.01)


@built
@pytest.mark.parametrize(("text", "options"), [
    # a run that comes back to its start, and a repeated point
    ("G21 G90\nG0 X0 Y0\nG1 X1 Y0 F600\nX1 Y0\nX1 Y1\nX0 Y1\nX0 Y0\nM2\n", {}),
    # too few decimals for the tolerance: refused at the first window, as window by window
    ("G21 G90\nG0 X0 Y0\nM8\nG1 X1 Y0.1 F600\nX2 Y0.3\nX3 Y0.4\nM2\n", {"decimals": 1}),
    # a feed beyond what the F word may hold (the profile's digits): refused when written
    ("G21 G90\nG0 X0 Y0\nG1 X1 Y0.1 F600\nX2 Y0.3\nM2\n", {"feed_mm_min": 1e12}),
], ids=["repeats", "decimals", "feed"])
def test_refusals_and_odd_windows_are_the_same(text: str, options: dict[str, object]) -> None:
    _assert_same(text, tolerance_mm=0.01, **options)


@built
def test_coordinates_beyond_the_formatter_are_written_piece_by_piece() -> None:
    """Numbers the table kernel does not write (|v| 10^d past 2^51) go through the writer's
    own calls, with the same text."""
    text = ("G21 G90\nG0 X4e10 Y0\nG1 X40000000001 Y0.5 F600\nX40000000002 Y1.2\n"
            "X40000000003 Y2.1\nM2\n")
    _assert_same(text, tolerance_mm=0.5, decimals=6)


def _items(text: str, tolerance: float = 0.01) -> tuple[list[object], object]:
    chosen = make_settings("gcode", tolerance_mm=tolerance)
    data = text.encode("latin-1")
    program = read_program(Source("p.ngc", "gcode", binary=io.BytesIO(data), size=len(data)),
                           chosen)
    return list(program.items), chosen.job


@built
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(cam_programs())
def test_the_kernels_give_plain_pythons_numbers(text: str) -> None:
    """prepare_windows and certify_windows, compiled and as the plain Python they are
    written in: the same windows and records, bit for bit."""
    items, job = _items(text)
    for ready in stage._groups(items, job):  # type: ignore[arg-type]
        if not ready.group.count:
            continue
        windows = ready.windows
        plain = stage._prepared(ready.group, job, prepare_windows)  # type: ignore[arg-type]
        for field in ("points", "lines", "starts", "own", "source"):
            assert np.array_equal(getattr(plain, field), getattr(windows, field)), field
        task = ready.task()
        assert task is not None
        fast = stage.certify_arrays(*task)
        with pytest.MonkeyPatch.context() as patch:
            patch.setattr(stage, "compiled", lambda function, check=True: function)
            slow = stage.certify_arrays(*task)
        for field in ("status", "points", "starts", "window", "low", "high", "bound", "blend",
                      "end_blend"):
            assert np.array_equal(getattr(fast, field), getattr(slow, field),
                                  equal_nan=getattr(fast, field).dtype.kind == "f"), field


@built
def test_the_table_kernel_as_plain_python_writes_the_same(
        monkeypatch: pytest.MonkeyPatch) -> None:
    text = (SAMPLES / "fusion_flower.nc").read_text("latin-1")
    compiled_form, _ = _convert(text, True, tolerance_mm=0.01)
    monkeypatch.setattr(piece_tables, "compiled", lambda function, check=True: function)
    plain_form, _ = _convert(text, True, tolerance_mm=0.01)
    assert plain_form == compiled_form


@built
def test_a_window_the_kernel_leaves_goes_the_per_window_way(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """Every window marked for the per-window path (as the kernel marks those it does not
    take) still gives the same program."""
    text = (SAMPLES / "vectric_pocket.tap").read_text("latin-1")
    expected, _ = _convert(text, False, tolerance_mm=0.01)
    certify = stage.certify_arrays

    def every_other(points, starts, own, params, fallback):  # type: ignore[no-untyped-def]
        marked = fallback.copy()
        marked[::2] = True
        return certify(points, starts, own, params, marked)

    monkeypatch.setattr(stage, "certify_arrays", every_other)
    assert _convert(text, True, tolerance_mm=0.01)[0] == expected


def test_a_piece_with_end_blends_of_three_blocks_is_written() -> None:
    """A four-point piece whose end joins may be rounded more is written as its three
    blocks, each with its own path mode (its middle block's feed included)."""
    chosen = make_settings("gcode", tolerance_mm=0.01)
    out = io.StringIO()
    writer = chosen.format.writer(out, chosen, source_name="p.ngc")
    run = Run.from_points(np.zeros((4, 3)), feed_mm_min=600.0)
    writer.run_start(run)
    points = np.array([[0, 0, 0], [1, 0.1, 0], [2, 0.3, 0], [3, 0.6, 0]], dtype=float)
    writer.piece(Piece(points_mm=points, feed_mm_min=np.full(3, 600.0), bound_mm=0.001,
                       decimals=4, run=run, stream=None, blend_mm=0.002,
                       end_blend_mm=(0.004, 0.003)))
    lines = out.getvalue().splitlines()
    assert [line for line in lines if line.startswith(("G1", "G64"))] == [
        "G64 P0.004 Q0", "G1 X1.0000 Y0.1000 F600.0", "G64 P0.002 Q0", "G1 X2.0000 Y0.3000",
        "G64 P0.003 Q0", "G1 X3.0000 Y0.6000"]



def test_a_tolerance_no_coordinate_resolves_goes_window_by_window() -> None:
    """Refused by the first window (located there), before an arc is sampled that finely:
    the batch stage, which samples a run's arcs first, leaves such a job alone."""
    text = (SAMPLES / "fusion_flower.nc").read_text("latin-1")
    chosen = make_settings("gcode", tolerance_mm=1e-30)
    writer = chosen.format.writer(io.StringIO(), chosen, source_name="p.ngc")
    assert not stage.batchable(chosen.job, writer)
    with pytest.raises(SubtrajError, match="below what float64 arithmetic resolves") as caught:
        _convert_any(text, tolerance_mm=1e-30)
    assert caught.value.line == 17
