"""Point lists in parts: the reader gives a long list as bounded parts that the windows join
into the one curve the whole list gives (rings included), and errors keep their place."""

from __future__ import annotations

import io
import os
import threading
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from subtraj.cli.inputs import Input, PointLines, open_input
from subtraj.core.errors import InputError
from subtraj.core.job import POLYGON_CORNER_ANGLE_DEG, make_job
from subtraj.core.pipeline import convert
from subtraj.core.toolpath import Run
from subtraj.gcode.points import RING_ROWS, read_point_run, read_points

from curves import PieceCollector, smooth_points

CHORD_MM = 0.01  # 600 mm/min at 1 ms


def rows(points: np.ndarray) -> list[str]:
    """One ``x,y`` line per point, exactly (repr round-trips)."""
    return [",".join(repr(float(v)) for v in p) + "\n" for p in points]


def flower(count: int) -> np.ndarray:
    """(count, 2) points around a wavy circle (radius 50 mm, 200 waves), the first once."""
    t = 2.0 * np.pi * np.arange(count) / count
    r = 50.0 * (1.0 + 0.005 * np.sin(200.0 * t))
    return np.column_stack([r * np.cos(t), r * np.sin(t)])


def walk(items: list[Run] | Iterator[Run], **options: object) -> np.ndarray:
    """(K, D) every point the pipeline gives a servo table for ``items``, in order."""
    options = {"feed_mm_min": 600.0, "period_s": 0.001, "blocks": False, **options}
    sink = PieceCollector()
    convert(items, make_job("points", **options), sink)  # type: ignore[arg-type]
    return np.vstack([sink.pieces[0].points_mm] + [p.points_mm[1:] for p in sink.pieces[1:]])


def joined(parts: list[Run]) -> tuple[np.ndarray, np.ndarray]:
    """The points and lines of parts that each start on the last point of the one before."""
    points = np.vstack([parts[0].points_mm] + [p.points_mm[1:] for p in parts[1:]])
    lines = np.concatenate([parts[0].lines] + [p.lines[1:] for p in parts[1:]])
    return points, lines


# -- the part reader -------------------------------------------------------------------------


def test_a_long_list_comes_in_parts_that_start_where_the_one_before_ends() -> None:
    data = np.column_stack([np.arange(10.0), np.arange(10.0) ** 2])
    parts = list(read_points(rows(data), name="p.csv", part_rows=4))
    assert [p.continues for p in parts] == [True, True, False]
    assert [p.lines.tolist() for p in parts] == [[1, 2, 3, 4], [4, 5, 6, 7, 8], [8, 9, 10]]
    for before, after in zip(parts[:-1], parts[1:], strict=True):
        assert np.array_equal(before.points_mm[-1], after.points_mm[0])
    points, _ = joined(parts)
    assert np.array_equal(points[:, :2], data) and not points[:, 2].any()
    assert {(p.dims, p.closed, p.context, p.label) for p in parts} == {(2, False, (0, 0), "p.csv")}
    whole = list(read_points(rows(data), name="p.csv", part_rows=10))  # one part: whole
    assert len(whole) == 1 and not whole[0].continues
    assert np.array_equal(whole[0].points_mm, points)


def test_header_comments_and_blank_lines_across_parts() -> None:
    text = ["# made by hand\n", "x,y\n", "0,0\n", "\n", "1,0 # a comment\n", "2\t1\r\n",
            "\n", "# note\n", "3 3\n", "4, 6\n"]
    for part_rows in (1, 2, 3, 4, 100):
        parts = list(read_points(text, name="p.csv", part_rows=part_rows))
        points, lines = joined(parts)
        assert lines.tolist() == [3, 5, 6, 9, 10], part_rows
        assert points[:, :2].tolist() == [[0, 0], [1, 0], [2, 1], [3, 3], [4, 6]]
    whole = read_point_run(text, name="p.csv")
    assert whole.lines.tolist() == [3, 5, 6, 9, 10]
    header_later = ["0,0\n", "1,1\n", "2,0\n", "x,y\n", "3,3\n"]
    with pytest.raises(InputError) as err:
        list(read_points(header_later, name="p.csv", part_rows=2))
    assert (err.value.line, err.value.col) == (4, 1) and "'x' is not a number" in str(err.value)


def test_cr_line_ends_split_rows_in_the_fast_path() -> None:
    (run,) = read_points(["0 0\r", "1 0\r", "1 1\r"], name="p.csv")
    assert run.lines.tolist() == [1, 2, 3] and run.points_mm[:, :2].tolist() == [
        [0, 0], [1, 0], [1, 1]]


@pytest.mark.parametrize(("bad", "col", "message"), [
    ("10, abc\n", 5, "'abc' is not a number"),
    ("10,inf\n", 4, "not a finite number"),
    ("10,1,1\n", 1, "row has 3 coordinates, the header (line 1) names 2"),
    ("  10\n", 3, "row has 1 coordinates"),
])
def test_a_bad_row_beyond_the_first_part_names_its_line_and_column(bad: str, col: int,
                                                                   message: str) -> None:
    text = ["x,y\n", *rows(np.column_stack([np.arange(9.0), np.ones(9)])), bad, "11,1\n"]
    parts = read_points(iter(text), name="p.csv", closed=False, part_rows=4)
    first = next(parts)  # the parts before the bad row are given out as they are read
    assert first.lines.tolist() == [2, 3, 4]
    with pytest.raises(InputError) as err:
        list(parts)
    assert (err.value.file, err.value.line, err.value.col) == ("p.csv", 11, col)
    assert message in str(err.value)


def test_one_distinct_point_in_parts_is_refused_at_the_last_row() -> None:
    with pytest.raises(InputError) as err:
        list(read_points(["1,1\n"] * 9, name="p.csv", part_rows=2))
    assert err.value.line == 9 and "at least two distinct points" in str(err.value)


def test_a_ring_in_parts_carries_its_ends_across_the_seam() -> None:
    ring = flower(300)
    text = ["x,y\n", *rows(ring), rows(ring[:1])[0], "# the end\n", "\n"]
    parts = list(read_points(text, name="r.csv", part_rows=50))
    assert all(p.closed for p in parts) and len(parts) == 7
    first, last = parts[0], parts[-1]
    assert first.context == (RING_ROWS, 0) and last.context == (0, RING_ROWS)
    assert all(p.context == (0, 0) for p in parts[1:-1])
    assert np.array_equal(first.points_mm[:RING_ROWS, :2], ring[-RING_ROWS:])  # its end first
    assert not first.lines[:RING_ROWS].any()  # (their lines are not known yet)
    assert np.array_equal(first.points_mm[RING_ROWS:, :2], ring[:49])
    assert np.array_equal(last.points_mm[-RING_ROWS - 1, :2], ring[0])  # the closing row
    assert last.lines[-RING_ROWS - 1] == 302
    assert np.array_equal(last.points_mm[-RING_ROWS:, :2], ring[1 : RING_ROWS + 1])
    assert last.lines[-RING_ROWS:].tolist() == list(range(3, RING_ROWS + 3))


def test_closed_and_open_say_what_a_long_list_is() -> None:
    ring = flower(300)
    forced = list(read_points(rows(ring), name="r.csv", closed=True, part_rows=50))
    assert forced[0].context == (RING_ROWS, 0) and forced[-1].context == (0, RING_ROWS)
    last = forced[-1]
    assert np.array_equal(last.points_mm[-RING_ROWS - 2 : -RING_ROWS, :2], ring[[-1, 0]])
    assert last.lines[-RING_ROWS - 1] == 1  # the first point again, its line
    opened = list(read_points([*rows(ring), *rows(ring[:1])], name="r.csv", closed=False,
                              part_rows=50))
    assert not any(p.closed or p.context != (0, 0) for p in opened)
    not_a_ring = list(read_points(rows(ring), name="r.csv", part_rows=50))
    assert not any(p.closed or p.context != (0, 0) for p in not_a_ring)


def test_a_long_list_whose_end_cannot_be_read_ahead_is_read_whole() -> None:
    ring = flower(300)
    text = [*rows(ring), *rows(ring[:1])]
    runs = list(read_points(iter(text), name="r.csv", part_rows=50))  # no end to look at
    assert len(runs) == 1 and runs[0].closed and len(runs[0]) == 300
    seen = []

    def ending(size: int) -> tuple[list[str], bool]:
        seen.append(size)
        return text[-200:], False

    parts = list(read_points(iter(text), name="r.csv", part_rows=50, ending=ending))
    assert seen == [1 << 16] and parts[0].context == (RING_ROWS, 0)
    short = list(read_points(iter(text), name="r.csv", part_rows=50,
                             ending=lambda size: (text[-20:], False)))
    assert len(short) == 1 and short[0].closed  # too few rows at any size: whole


# -- streamed = all at once ------------------------------------------------------------------


@st.composite
def point_files(draw: st.DrawFn) -> tuple[list[str], int, bool | None]:
    """(lines, part_rows, closed): a smooth list (a ring repeats its first row), with a
    header, comments and blank lines drawn in, read a drawn number of lines at a time."""
    points, is_ring = draw(smooth_points())
    text = rows(points) + (rows(points[:1]) if is_ring else [])
    for _ in range(draw(st.integers(0, 4))):
        at = draw(st.integers(0, len(text)))
        text.insert(at, draw(st.sampled_from(["\n", "# note\n", "  \t\n"])))
    if draw(st.booleans()):
        text.insert(0, "x,y\n")
    closed = draw(st.sampled_from([None, None, True, False]))
    return text, draw(st.integers(1, len(text) + 1)), closed


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(point_files())
def test_a_list_in_parts_converts_as_the_whole_list(case: tuple[list[str], int, bool | None]
                                                    ) -> None:
    text, part_rows, closed = case
    streamed = walk(read_points(text, name="p.csv", closed=closed, part_rows=part_rows))
    whole = walk([read_point_run(text, name="p.csv", closed=closed)])
    assert np.array_equal(streamed, whole)


@pytest.mark.parametrize(("count", "ring"), [(20481, False), (20480, True)])
def test_a_long_list_in_parts_is_the_whole_list_where_their_windows_meet(
        count: int, ring: bool) -> None:
    """5 windows of 4096 points: the whole list cuts its windows there too, so the curves
    and walks are the same, across the seam of a ring as well."""
    points = flower(count)
    text = rows(points) + (rows(points[:1]) if ring else [])
    whole = walk([read_point_run(text, name="p.csv")])
    for part_rows in (4096, 3000):
        streamed = walk(read_points(text, name="p.csv", part_rows=part_rows))
        assert np.array_equal(streamed, whole)
    assert np.array_equal(whole[0], points[0])
    assert np.array_equal(whole[-1], points[0] if ring else points[-1])


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(smooth_points(), st.integers(1, 40), st.sampled_from([4, 8, 12]))
def test_small_windows_in_parts_keep_the_ends_and_the_chords(
        case: tuple[np.ndarray, bool], part_rows: int, window: int) -> None:
    """Windows of a few points, 3 of context (part boundaries and window cuts everywhere):
    the walk starts
    and ends on the list's ends (a ring on its first point), no step is longer than the chord,
    and only the steps next to a window's ends are shorter (it starts and ends on a point)."""
    points, ring = case
    text = rows(points) + (rows(points[:1]) if ring else [])
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr("subtraj.core.prepare.windows.WINDOW_POINTS", window)
        patch.setattr("subtraj.core.prepare.windows.OVERLAP_POINTS", 3)
        out = walk(read_points(text, name="p.csv", part_rows=part_rows))
    assert np.array_equal(out[0], points[0])
    assert np.array_equal(out[-1], points[0] if ring else points[-1])
    step = np.linalg.norm(np.diff(out, axis=0), axis=1)
    assert step.max() <= CHORD_MM * (1 + 1e-9)
    windows = len(points) // window + 2
    assert np.count_nonzero(step < CHORD_MM * (1 - 1e-9)) <= 2 * windows


#: A point list whose window seam (4 points a window, 3 of context, parts of one row) falls on
#: the tip of a tight turn: the walk's first point after the tip is more than a chord away,
#: so the piece starts with a walk from the tip (found by the property test above).
HAIRPIN = np.array([
    (1.25000000, 0.00000000),
    (1.24271848, 0.10766161),
    (1.22114927, 0.21266779),
    (1.18610573, 0.31247989),
    (1.13890194, 0.40478739),
    (1.08129243, 0.48760861),
    (1.01539177, 0.55937633),
    (0.94357778, 0.61900399),
    (0.86838277, 0.66592973),
    (0.79237802, 0.70013610),
    (0.71805679, 0.72214454),
    (0.64772119, 0.73298490),
    (0.58337845, 0.73414148),
    (0.52665109, 0.72747812),
    (0.47870540, 0.71514580),
    (0.44020144, 0.69947708),
    (0.41126689, 0.68287237),
    (0.39149597, 0.66768322),
    (0.37997346, 0.65609827),
    (0.37532268, 0.65003694),
    (0.37577520, 0.65105605),
    (0.37925896, 0.66027362),
    (0.38350079, 0.67831334),
    (0.38613839, 0.70527250),
    (0.38483671, 0.74071470),
    (0.37740311, 0.78368781),
    (0.36189607, 0.83276622),
    (0.33672225, 0.88611558),
    (0.30071751, 0.94157690),
    (0.25320790, 0.99676612),
    (0.19404793, 1.04918458),
    (0.12363422, 1.09633514),
    (0.04289394, 1.13583864),
    (-0.04675153, 1.16554524),
    (-0.14344593, 1.18363543),
    (-0.24497777, 1.18870600),
    (-0.34887669, 1.17983710),
    (-0.45252184, 1.15663699),
])


def test_a_tight_turn_at_a_window_seam_keeps_every_step_within_the_chord() -> None:
    text = rows(HAIRPIN)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr("subtraj.core.prepare.windows.WINDOW_POINTS", 4)
        patch.setattr("subtraj.core.prepare.windows.OVERLAP_POINTS", 3)
        out = walk(read_points(text, name="p.csv", part_rows=1))
    step = np.linalg.norm(np.diff(out, axis=0), axis=1)
    assert step.max() <= CHORD_MM * (1 + 1e-9)
    assert np.array_equal(out[0], HAIRPIN[0]) and np.array_equal(out[-1], HAIRPIN[-1])


def test_a_ring_in_parts_reaches_its_corners_and_closes() -> None:
    """A long square (corners at its vertices, the first point mid-side): the walk starts and
    ends on the first point and passes every corner exactly."""
    side = 6000
    t = np.arange(side) / side * 20.0
    square = np.vstack([np.column_stack([t, np.zeros(side)]),
                        np.column_stack([np.full(side, 20.0), t]),
                        np.column_stack([20.0 - t, np.full(side, 20.0)]),
                        np.column_stack([np.zeros(side), 20.0 - t])])
    square = np.roll(square, -side // 2, axis=0)  # start mid-side
    text = rows(square) + rows(square[:1])
    out = walk(read_points(text, name="s.csv", part_rows=5000),
               corner_angle_deg=POLYGON_CORNER_ANGLE_DEG)
    assert np.array_equal(out[0], square[0]) and np.array_equal(out[-1], square[0])
    for corner in ([0.0, 0.0], [20.0, 0.0], [20.0, 20.0], [0.0, 20.0]):
        assert (out == corner).all(axis=1).sum() == 1, corner
    step = np.linalg.norm(np.diff(out, axis=0), axis=1)
    assert step.max() <= CHORD_MM * (1 + 1e-9)


# -- the input's end, from a file or a pipe ---------------------------------------------------


def test_a_files_end_is_read_where_it_is(tmp_path: Path) -> None:
    path = tmp_path / "p.csv"
    path.write_bytes(b"\xef\xbb\xbfx,y\r\n0,0\r\n1,0\r\n1,1\r\n")
    with open_input(str(path)) as source:
        lines = PointLines(source)
        assert lines.ending(11) == (["1,0", "1,1", ""], False)  # the cut line left out
        assert lines.ending(1000) == (["x,y", "0,0", "1,0", "1,1", ""], True)  # no mark
        assert list(lines) == ["x,y\r\n", "0,0\r\n", "1,0\r\n", "1,1\r\n"]  # where it was


def test_a_pipes_rest_is_spooled_for_its_end() -> None:
    data = "".join(f"{i},{i % 7}\n" for i in range(5000)).encode()
    read_fd, write_fd = os.pipe()
    writer = threading.Thread(target=lambda: (os.write(write_fd, data), os.close(write_fd)))
    writer.start()
    with open(read_fd, "rb") as raw:
        stream = io.TextIOWrapper(raw, encoding="latin-1", newline="")
        source = Input(name="<stdin>", kind="points", size=0, newline="\n", stream=stream,
                       binary=raw)  # type: ignore[arg-type]
        lines = PointLines(source)
        source_lines = iter(lines)
        head = [next(source_lines) for _ in range(10)]
        got = lines.ending(20)
        assert got is not None and got[1] is False and got[0][-2:] == ["4999,1", ""]
        rest = list(source_lines)
        stream.detach()
    writer.join()
    assert "".join(head + rest).encode() == data


def test_a_long_ring_from_a_pipe_and_from_a_file_converts_the_same(tmp_path: Path) -> None:
    import subprocess
    import sys

    exe = Path(sys.executable).parent / "subtraj"
    if not exe.exists():
        pytest.skip("the subtraj command is not installed")
    ring = flower(70000)  # more than one part of 65536 rows
    path = tmp_path / "ring.xy"
    path.write_text("".join(f"{x:.6f} {y:.6f}\n" for x, y in [*ring, ring[0]]))
    args = ["convert", "--feed", "60000mm/min", "--to", "csv"]
    by_file = subprocess.run([str(exe), *args, str(path)], capture_output=True, timeout=120)
    with open(path, "rb") as data:
        piped = subprocess.Popen(["cat"], stdin=data, stdout=subprocess.PIPE)
        by_pipe = subprocess.run([str(exe), *args, "--from", "points", "-"],
                                 stdin=piped.stdout, capture_output=True, timeout=120)
        piped.wait(30)
    assert by_file.returncode == 0 and by_pipe.returncode == 0, by_pipe.stderr
    assert by_file.stdout == by_pipe.stdout
    table = by_file.stdout.decode().splitlines()
    first, last = table[1].split(","), table[-1].split(",")
    assert first[1:3] == last[1:3]  # closed, on its first point
    assert [float(v) for v in first[1:3]] == [50.0, 0.0]
