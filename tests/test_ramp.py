"""A long segment among short ones: ramp vertices on it, and chords that are short only near
the bends at its ends (a long line is not walked at the speed of its corners)."""

from __future__ import annotations

import io

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from subtraj.core.curves.levels import LevelChoice
from subtraj.core.curves.polyline import (
    RAMP_CHORDS,
    SubdividedCurve,
    polyline_from_vertices,
    with_ramp_vertices,
)
from subtraj.core.feed.limit import block_chords
from subtraj.core.job import make_job
from subtraj.core.toolpath import Run
from subtraj.gcode.profiles import load_profile
from subtraj.gcode.reader import read_gcode

from curves import pieces_of


def _curve(vertices: list[list[float]], closed: bool = False) -> SubdividedCurve:
    x, s = polyline_from_vertices(np.array(vertices, dtype=float), closed)
    count = len(vertices)
    choice = LevelChoice(level=0, paper_level=0, tolerance_level=0, bound_mm=0.0,
                         max_segment_mm=0.0)
    return SubdividedCurve(vertices_mm=x, arc_mm=s, control_mm=x[:count],
                           data_index=np.arange(count, dtype=np.int64),
                           kept=np.arange(count, dtype=np.int64), closed=closed, choice=choice)


def test_vertices_double_their_distance_from_both_ends() -> None:
    curve = _curve([[0.0, 0.0], [0.1, 0.0], [10.1, 0.0], [10.2, 0.0]])
    ramped = with_ramp_vertices(curve, 0.4)
    # the neighbours (0.1 mm) are finer than the chord: the ramp starts at their length
    inside = [0.1, 0.2, 0.4, 0.8, 1.6, 3.2]
    expected = [0.0, 0.1, *(0.1 + d for d in inside), *(10.1 - d for d in reversed(inside)),
                10.1, 10.2]
    np.testing.assert_allclose(ramped.vertices_mm[:, 0], expected, atol=1e-12)
    np.testing.assert_allclose(ramped.arc_mm, expected, atol=1e-12)
    assert ramped.data_index.tolist() == [0, 1, 14, 15]
    assert not ramped.vertices_mm.flags.writeable


def test_short_segments_are_left_alone() -> None:
    curve = _curve([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    assert with_ramp_vertices(curve, 1.0 / RAMP_CHORDS) is curve


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.floats(-50, 50), st.floats(-50, 50)), min_size=3, max_size=12),
       st.floats(0.01, 2.0), st.booleans())
def test_same_polyline_and_data_points(points: list[tuple[float, float]], chord: float,
                                       closed: bool) -> None:
    vertices = np.array(points)
    keep = np.r_[True, np.linalg.norm(np.diff(vertices, axis=0), axis=1) > 1e-6]
    vertices = vertices[keep]
    if len(vertices) < 3 or (closed and np.linalg.norm(vertices[-1] - vertices[0]) <= 1e-6):
        return
    curve = _curve(vertices.tolist(), closed)
    ramped = with_ramp_vertices(curve, chord)
    assert ramped.arc_mm[-1] == curve.arc_mm[-1]
    assert np.all(np.diff(ramped.arc_mm) > 0)
    np.testing.assert_array_equal(ramped.vertices_mm[ramped.data_index], curve.vertices_mm[
        curve.data_index])
    # every new vertex lies on the segment of the old polyline it was put on
    owner = np.searchsorted(curve.arc_mm, ramped.arc_mm, side="right") - 1
    owner = np.clip(owner, 0, len(curve.arc_mm) - 2)
    a, b = curve.vertices_mm[owner], curve.vertices_mm[owner + 1]
    t = (ramped.arc_mm - curve.arc_mm[owner]) / (curve.arc_mm[owner + 1] - curve.arc_mm[owner])
    np.testing.assert_allclose(a + t[:, None] * (b - a), ramped.vertices_mm, atol=1e-9)


#: A pad outline from pcb2gcode (inch, F360): small arcs of about 0.6 mm radius at both ends
#: of a 39 mm line.
PAD = """G20 G90
G0 X-5.40572 Y-4.20040
G1 Z-0.04 F180
G1 F360
X-5.42551 Y-4.20226
X-5.42583 Y-4.20423
X-5.42657 Y-4.20733
X-5.42735 Y-4.20960
X-5.42820 Y-4.21140
X-5.42924 Y-4.21311
X-5.43108 Y-4.21572
X-5.43270 Y-4.21749
X-5.43451 Y-4.21905
X-5.43712 Y-4.22089
X-5.43883 Y-4.22191
X-5.44064 Y-4.22276
X-5.44292 Y-4.22352
X-5.44603 Y-4.22420
X-5.44800 Y-4.22450
X-5.45000 Y-4.22461
X-7.00000 Y-4.22461
X-7.00318 Y-4.22435
X-7.00748 Y-4.22344
X-7.01044 Y-4.22224
X-7.01389 Y-4.22025
X-7.01613 Y-4.21858
X-7.01811 Y-4.21661
X-7.02076 Y-4.21311
X-7.02216 Y-4.21069
X-7.02332 Y-4.20772
X-7.02432 Y-4.20345
X-7.02460 Y-4.20027
X-7.02437 Y-4.19708
X-7.02350 Y-4.19278
X-7.02238 Y-4.18979
X-7.02144 Y-4.18803
X-7.01970 Y-4.18536
X-7.01768 Y-4.18289
M2
"""


def _blocks_on_the_line(**options: object) -> tuple[np.ndarray, float]:
    """(lengths of the blocks along the pad's line, the full block f Tb)."""
    runs = [i for i in read_gcode(io.BytesIO(PAD.encode())) if isinstance(i, Run)]
    feed = 360.0 * 25.4
    options = {"tolerance_mm": 0.01, "controller": load_profile("linuxcnc").controller,
               **options}
    job = make_job("gcode", **options)  # type: ignore[arg-type]
    pieces = pieces_of(runs[-1], **options)
    points = np.vstack([pieces[0].points_mm] + [p.points_mm[1:] for p in pieces[1:]])
    block = np.linalg.norm(np.diff(points, axis=0), axis=1)
    y_mm = -4.22461 * 25.4
    on_line = (np.abs(points[:-1, 1] - y_mm) < 1e-9) & (np.abs(points[1:, 1] - y_mm) < 1e-9)
    return block[on_line], feed / 60.0 * job.step_s(feed)


def test_long_line_between_small_bends_is_one_block() -> None:
    """At one feed the blocks are as long as the band allows: one block spans the line."""
    runs = [i for i in read_gcode(io.BytesIO(PAD.encode())) if isinstance(i, Run)]
    pieces = pieces_of(runs[-1], tolerance_mm=0.01,
                       controller=load_profile("linuxcnc").controller)
    points = np.vstack([p.points_mm for p in pieces])
    block = np.linalg.norm(np.diff(points, axis=0), axis=1)
    assert block.max() > (7.0 - 5.45) * 25.4 - 0.5


def test_long_line_between_small_bends_gets_full_blocks() -> None:
    """With a feed profile the blocks are f Tb long on the line but for a few mm at its ends
    (the chord window of a vertex reaches its neighbours, not whole segment lengths)."""
    blocks, full = _blocks_on_the_line(chord_error_mm=0.005)
    assert blocks.max() <= full * (1 + 1e-9)
    assert np.isclose(blocks, full, rtol=1e-6).sum() * full > 30.0  # of 39.4 mm


def test_ramp_lets_the_chord_grow_along_a_long_segment() -> None:
    """A 40 mm segment between two bends: without ramp vertices the walk interpolates the
    bends' short chords along all of it; with them the chord is full from a few mm in."""
    curve = _curve([[-0.2, 0.06], [-0.1, 0.01], [0.0, 0.0], [40.0, 0.0], [40.1, 0.01],
                    [40.2, 0.06]])
    chord = 0.5

    def chords(c: SubdividedCurve) -> np.ndarray:
        full = np.full(len(c.arc_mm), chord)
        return block_chords(c, full, np.full_like(full, 3000.0), delta_mm=0.005, accel_mm_s2=None,
                            block_rate=None)

    plain = chords(curve)
    assert plain[2] < 0.3 * chord and plain[3] < 0.3 * chord  # both ends of the long segment
    ramped = with_ramp_vertices(curve, chord)
    got = chords(ramped)
    middle = (ramped.arc_mm > curve.arc_mm[2] + 5.0) & (ramped.arc_mm < curve.arc_mm[3] - 5.0)
    assert middle.sum() >= 2 and np.all(got[middle] == chord)
