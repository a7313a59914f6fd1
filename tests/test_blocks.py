"""G-code blocks at one feed: the longest chords of the curve's polyline within a distance."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from subtraj.core.geometry import point_segment_distance
from subtraj.core.walk.blocks import plan_blocks
from subtraj.core.walk.jit import compiled


def blocks(x: np.ndarray, delta: float, v0: int = 0, v1: int | None = None,
           kernel=plan_blocks) -> list[int]:  # type: ignore[no-untyped-def]
    last = len(x) - 1 if v1 is None else v1
    out = np.empty(last - v0 + 1, dtype=np.int64)
    return out[: kernel(x, v0, last, delta, out)].tolist()


def test_a_straight_polyline_is_one_block() -> None:
    x = np.column_stack([np.linspace(0.0, 10.0, 11), np.zeros(11)])
    assert blocks(x, 1e-9) == [0, 10]
    assert blocks(x, 1e-9, 3, 7) == [3, 7]


def test_a_zigzag_higher_than_delta_keeps_every_vertex() -> None:
    x = np.array([[0.0, 0.0], [1.0, 0.1], [2.0, 0.0], [3.0, 0.1], [4.0, 0.0]])
    assert blocks(x, 0.01) == [0, 1, 2, 3, 4]
    assert blocks(x, 0.2) == [0, 4]


def test_a_circle_gets_chords_of_its_sagitta() -> None:
    """On a circle of radius R a chord spanning vertices strays by R (1 - cos(phi / 2)); the
    blocks are the longest that stay within delta."""
    radius, count = 10.0, 3601
    angle = np.linspace(0.0, np.pi, count)
    x = radius * np.column_stack([np.cos(angle), np.sin(angle)])
    delta = 0.005
    ends = blocks(x, delta)
    span = np.diff(angle[ends])
    step = angle[1] - angle[0]
    # the vertex at the middle of a chord of angle phi is R (1 - cos(phi / 2)) from it
    assert np.all(radius * (1 - np.cos(span / 2)) <= delta * (1 + 1e-12))
    # and one vertex more would stray too far (every block but the last is maximal)
    assert np.all(radius * (1 - np.cos((span[:-1] + 2 * step) / 2)) > delta)


@settings(max_examples=80, deadline=None)
@given(st.lists(st.tuples(st.floats(-5, 5), st.floats(-5, 5), st.floats(-5, 5)),
                min_size=2, max_size=40),
       st.floats(1e-4, 1.0))
def test_every_vertex_lies_within_delta_of_its_block(points: list[tuple[float, float, float]],
                                                     delta: float) -> None:
    x = np.array(points)
    ends = blocks(x, delta)
    assert ends[0] == 0 and ends[-1] == len(x) - 1 and np.all(np.diff(ends) > 0)
    for a, b in zip(ends[:-1], ends[1:], strict=True):
        if b > a + 1:
            dist, _ = point_segment_distance(x[a + 1 : b], x[a], x[b])
            assert dist.max() <= delta * (1 + 1e-9)


def test_compiled_and_python_kernels_agree() -> None:
    fast = compiled(plan_blocks)
    assert fast is not None
    rng = np.random.default_rng(7)
    x = np.cumsum(rng.normal(size=(500, 3)) * 0.01 + [0.02, 0.0, 0.0], axis=0)
    for delta in (1e-4, 1e-3, 1e-2):
        assert blocks(x, delta, kernel=fast) == blocks(x, delta)
