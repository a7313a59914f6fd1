"""G-code blocks at one feed: the longest chords of the curve's polyline within a distance."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from subtraj.core.geometry import point_segment_distance
from subtraj.core.walk.blocks import NO_RULE, plan_blocks
from subtraj.core.walk.jit import compiled


def blocks(x: np.ndarray, delta: float, v0: int = 0, v1: int | None = None,
           kernel=plan_blocks) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # type: ignore[no-untyped-def]
    """(end points (B, D), their segments, their arc lengths)."""
    last = len(x) - 1 if v1 is None else v1
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(x, axis=0), axis=1))])
    size = last - v0 + 2
    out_p, out_seg, out_arc = np.empty((size, x.shape[1])), np.empty(size, np.int64), np.empty(size)
    count = kernel(x, s, v0, last, delta, np.zeros(0), np.full(len(x), NO_RULE), 0.0,
                   out_p, out_seg, out_arc)
    return out_p[:count], out_seg[:count], out_arc[:count]


def check_blocks(x: np.ndarray, delta: float, points: np.ndarray, segment: np.ndarray) -> None:
    """Every block end lies on its segment, in order, and every vertex inside a block is
    within delta of its chord."""
    for p, j in zip(points, segment, strict=True):
        if j < len(x) - 1:
            dist, _ = point_segment_distance(p[None, :], x[j], x[j + 1])
            assert dist[0] <= 1e-9
    assert np.all(np.diff(segment) >= 0)
    for a in range(len(points) - 1):
        inside = x[segment[a] + 1 : segment[a + 1] + 1]
        if len(inside):
            dist, _ = point_segment_distance(inside, points[a], points[a + 1])
            assert dist.max() <= delta * (1 + 1e-9)


def test_a_straight_polyline_is_one_block() -> None:
    x = np.column_stack([np.linspace(0.0, 10.0, 11), np.zeros(11)])
    points, segment, arc = blocks(x, 1e-9)
    assert segment.tolist() == [0, 10] and arc.tolist() == [0.0, 10.0]
    np.testing.assert_array_equal(points, x[[0, 10]])
    assert blocks(x, 1e-9, 3, 7)[1].tolist() == [3, 7]


def test_a_zigzag_higher_than_delta_ends_blocks_just_past_each_peak() -> None:
    x = np.array([[0.0, 0.0], [1.0, 0.1], [2.0, 0.0], [3.0, 0.1], [4.0, 0.0]])
    points, segment, _ = blocks(x, 0.01)
    check_blocks(x, 0.01, points, segment)
    # every block holds one vertex and ends a little way into the next segment
    assert segment.tolist() == [0, 1, 2, 3, 4]
    assert np.all(points[1:-1, 0] > x[1:-1, 0]) and np.all(points[1:-1, 0] < x[1:-1, 0] + 0.5)
    assert blocks(x, 0.2)[1].tolist() == [0, 4]


def test_a_circle_gets_chords_of_its_sagitta() -> None:
    """On a circle of radius R, a chord of angle phi passes R (1 - cos(phi / 2)) inside the
    vertex at its middle; the blocks are as long as delta allows, to a vertex spacing."""
    radius, count = 10.0, 3601
    angle = np.linspace(0.0, np.pi, count)
    x = radius * np.column_stack([np.cos(angle), np.sin(angle)])
    delta = 0.005
    points, segment, _ = blocks(x, delta)
    check_blocks(x, delta, points, segment)
    span = np.abs(np.diff(np.arctan2(points[:, 1], points[:, 0])))[:-1]  # but the last
    step = angle[1] - angle[0]
    # the deviation is bounded at the vertices: between two of them the circle may be
    # farther off by the sagitta of one vertex step
    assert np.all(radius * (1 - np.cos(span / 2)) <= delta + radius * step**2 / 8 + 1e-12)
    assert np.all(radius * (1 - np.cos((span + 2 * step) / 2)) > delta)


@settings(max_examples=80, deadline=None)
@given(st.lists(st.tuples(st.floats(-5, 5), st.floats(-5, 5), st.floats(-5, 5)),
                min_size=2, max_size=40),
       st.floats(1e-4, 1.0))
def test_every_vertex_lies_within_delta_of_its_block(points: list[tuple[float, float, float]],
                                                     delta: float) -> None:
    x = np.array(points)
    ends, segment, arc = blocks(x, delta)
    np.testing.assert_array_equal(ends[0], x[0])
    np.testing.assert_array_equal(ends[-1], x[-1])
    assert segment[0] == 0 and segment[-1] == len(x) - 1 and np.all(np.diff(arc) >= 0)
    check_blocks(x, delta, ends, segment)


def test_compiled_and_python_kernels_agree() -> None:
    fast = compiled(plan_blocks)
    assert fast is not None
    rng = np.random.default_rng(7)
    x = np.cumsum(rng.normal(size=(500, 3)) * 0.01 + [0.02, 0.0, 0.0], axis=0)
    for delta in (1e-4, 1e-3, 1e-2):
        for mine, theirs in zip(blocks(x, delta, kernel=fast), blocks(x, delta), strict=True):
            np.testing.assert_array_equal(mine, theirs)


def test_parts_end_blocks_on_their_cuts_and_equal_one_plan_without_them() -> None:
    """plan_parts gives plan_blocks' blocks where there is no cut, and ends a block on
    each cut vertex, each part planned within delta as a whole plan is."""
    from subtraj.core.walk.blocks_kernel import plan_parts

    angles = np.linspace(0.0, np.pi, 200)
    x = np.column_stack([np.cos(angles), np.sin(angles)])
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(x, axis=0), axis=1))])

    def parts(cut0: int, cut1: int, kernel=plan_parts):  # type: ignore[no-untyped-def]
        size = len(x) + 4
        out_p, out_seg = np.empty((size, 2)), np.empty(size, np.int64)
        out_arc, at = np.empty(size), np.empty(2, np.int64)
        count = kernel(x, s, 0, len(x) - 1, cut0, cut1, 1e-3, np.zeros(0),
                       np.full(len(x), NO_RULE), 0.0, out_p, out_seg, out_arc, at)
        return out_p[:count], out_seg[:count], out_arc[:count], at

    whole = blocks(x, 1e-3)
    p, seg, arc, at = parts(-1, -1)
    for mine, theirs in zip((p, seg, arc), whole, strict=True):
        np.testing.assert_array_equal(mine, theirs)
    assert list(at) == [-1, -1]
    p, seg, arc, at = parts(3, 197)
    assert at[0] == 1 and at[1] == len(p) - 2  # the first and the last block: one segment each
    np.testing.assert_array_equal(p[1], x[3])
    np.testing.assert_array_equal(p[-2], x[197])
    assert len(whole[0]) <= len(p) <= len(whole[0]) + 4  # a cut costs a block or two
    check_blocks(x, 1e-3, p, seg)
    fast = compiled(plan_parts)
    assert fast is not None
    for mine, theirs in zip(parts(3, 197, kernel=fast), parts(3, 197), strict=True):
        np.testing.assert_array_equal(mine, theirs)
