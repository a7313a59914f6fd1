"""The junction rule for planners that slow down at their joins (Grbl): the junction speed,
the best block length, and the block planner keeping every join to the rule."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from subtraj.core.walk import blocks
from subtraj.core.walk.blocks_kernel import NO_RULE, plan_blocks
from subtraj.core.walk.jit import compiled
from subtraj.core.walk.junctions import (
    QUANTIZATION,
    best_blocks,
    junction_rule,
    junction_speed_mm_s,
    least_cos_for,
    step_decimals,
)

GRBL = {"accel_mm_s2": 500.0, "deviation_mm": 0.01}


def test_junction_speed_is_grbls_formula() -> None:
    """planner.c: v^2 = a delta sin(theta/2) / (1 - sin(theta/2)), theta = 180 deg - turn."""
    turn = np.radians([0.0, 5.625, 90.0, 180.0])
    v = junction_speed_mm_s(turn, **GRBL)
    sin_half = np.sin((np.pi - turn[1:3]) / 2.0)
    expected = np.sqrt(500.0 * 0.01 * sin_half / (1.0 - sin_half))
    assert v[0] == math.inf and v[3] < 1e-6  # cos(90 degrees) is 6e-17 in floats
    np.testing.assert_allclose(v[1:3], expected, rtol=1e-12)
    assert v[2] == pytest.approx(3.4743, abs=1e-4)  # a right angle: 3.47 mm/s


def test_least_cos_is_the_half_turn_of_that_speed() -> None:
    speed = np.array([5.0, 20.0, 40.0, 66.7, 100.0])
    half = np.arccos(least_cos_for(speed, **GRBL))
    np.testing.assert_allclose(junction_speed_mm_s(2.0 * half, **GRBL), speed, rtol=1e-9)
    assert least_cos_for(np.array([math.inf]), **GRBL)[0] == 1.0


def _speed(kappa: float, length: float, feed: float, step: float) -> float:
    """min(feed, junction with rounding, look-ahead over 14 blocks, 2.5 ms a block)."""
    turn = 2.0 * math.asin(min(length * kappa / 2.0, 1.0)) + QUANTIZATION * step / length
    junction = float(junction_speed_mm_s(np.array([turn]), **GRBL)[0])
    return min(feed, junction, math.sqrt(2.0 * 500.0 * 14 * length), length / 0.0025)


@pytest.mark.parametrize(("radius", "feed"), [(0.5, 66.7), (1.2, 40.0), (1.2, 66.7),
                                              (2.0, 100.0), (10.0, 66.7)])
def test_the_best_blocks_are_the_fastest_lengths(radius: float, feed: float) -> None:
    speed, length = best_blocks(np.array([1.0 / radius]), np.array([feed]), **GRBL,
                                buffer_blocks=16, block_s=0.0025, band_mm=0.01,
                                step_mm=0.004)
    longest = 2.0 * math.sqrt(0.01 * (2.0 * radius - 0.01))
    grid = np.linspace(1e-3, longest, 4000)
    fastest = max(_speed(1.0 / radius, float(g), feed, 0.004) for g in grid)
    assert speed[0] == pytest.approx(fastest, rel=1e-3)
    assert 0.0 < length[0] <= longest * (1 + 1e-12)
    assert _speed(1.0 / radius, float(length[0]), feed, 0.004) == pytest.approx(speed[0],
                                                                                rel=1e-6)


def test_straight_on_the_feed_is_the_limit() -> None:
    speed, length = best_blocks(np.array([0.0, 0.0]), np.array([50.0, 80.0]), **GRBL,
                                buffer_blocks=16, block_s=0.0025, band_mm=0.01)
    assert speed.tolist() == [50.0, 80.0] and np.isinf(length).all()


def test_step_decimals_keep_within_a_sixteenth_of_a_step() -> None:
    assert step_decimals(250.0, 1.0) == 4  # 0.004 mm steps: 0.05 um of rounding
    assert step_decimals(250.0, 25.4) == 5  # the same machine, an inch program
    assert step_decimals(None, 1.0) == 0


def _circle(radius: float, count: int, turns: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    angle = np.linspace(0.0, 2.0 * np.pi * turns, count)
    x = radius * np.column_stack([np.cos(angle), np.sin(angle)])
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(x, axis=0), axis=1))])
    return x, s


def _plan(x: np.ndarray, s: np.ndarray, rule: np.ndarray, noise: float, delta: float = 0.01,
          kernel=plan_blocks) -> tuple[np.ndarray, np.ndarray]:  # type: ignore[no-untyped-def]
    size = 4 * len(x)
    out_p, out_seg, out_arc = np.empty((size, x.shape[1])), np.empty(size, np.int64), \
        np.empty(size)
    count = kernel(x, s, 0, len(x) - 1, delta, np.zeros(0), rule, noise, out_p, out_seg,
                   out_arc)
    assert count > 0
    return out_p[:count], out_seg[:count]


def _turns(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    d = np.diff(points, axis=0)
    length = np.linalg.norm(d, axis=1)
    u = d / length[:, None]
    return np.arccos(np.clip((u[1:] * u[:-1]).sum(axis=1), -1.0, 1.0)), length


@pytest.mark.parametrize("half_deg", [1.5, 3.0, 6.0])
def test_every_join_keeps_to_the_rule(half_deg: float) -> None:
    """On a fine polyline of a circle (R 5 mm, vertex turns 0.1 degrees), every join turns
    by at most twice the half angle, less the rounding's spread for its two blocks (a turn
    of L / R + 0.001 / L, which the rule allows from half angles of 0.8 degrees)."""
    x, s = _circle(5.0, 3601)
    rule = np.full(len(x), math.cos(math.radians(half_deg)))
    noise = 0.001
    points, _ = _plan(x, s, rule, noise)
    turn, length = _turns(points)
    a, b = 1.0 / length[:-1], 1.0 / length[1:]
    margin = noise * np.sqrt((a * a + (a + b) ** 2 + b * b) / 6.0)
    assert np.all(turn <= 2.0 * math.radians(half_deg) - margin + 1e-9)
    # and the blocks are as long as the rule or the band allows (a vertex turns 0.0017 rad)
    chord = 2.0 * math.sqrt(0.01 * (2.0 * 5.0 - 0.01))
    full = (turn > 2.0 * math.radians(half_deg) - margin - 0.004) | \
        (length[1:] > 0.99 * chord)
    assert np.mean(full) > 0.95


def test_without_a_rule_the_blocks_are_as_long_as_the_band_allows() -> None:
    x, s = _circle(1.2, 3601)
    free, _ = _plan(x, s, np.full(len(x), NO_RULE), 0.0)
    ruled, _ = _plan(x, s, np.full(len(x), math.cos(math.radians(1.0))), 0.0)
    assert len(free) < len(ruled)
    chord = 2.0 * math.sqrt(0.01 * (2.0 * 1.2 - 0.01))  # the band's longest chord
    assert np.median(_turns(free)[1]) == pytest.approx(chord, rel=0.01)


def test_the_rule_can_always_be_kept_or_the_next_vertex_taken() -> None:
    """A polyline coarser than the rule (a 16-gon, 22.5 degree turns, half angle 1 degree):
    the blocks are its own segments, never shorter."""
    x, s = _circle(0.6, 17)
    points, segment = _plan(x, s, np.full(len(x), math.cos(math.radians(1.0))), 0.003)
    assert segment.tolist() == list(range(17))
    np.testing.assert_array_equal(points, x)


@settings(max_examples=40, deadline=None)
@given(st.floats(0.3, 20.0), st.floats(0.5, 8.0), st.floats(0.0, 0.01))
def test_compiled_and_python_kernels_agree_with_a_rule(radius: float, half_deg: float,
                                                       noise: float) -> None:
    fast = compiled(plan_blocks)
    assert fast is not None
    x, s = _circle(radius, 997, turns=0.8)
    x = x + np.random.default_rng(3).normal(scale=1e-6, size=x.shape)
    rule = np.full(len(x), math.cos(math.radians(half_deg)))
    for mine, theirs in zip(_plan(x, s, rule, noise, kernel=fast), _plan(x, s, rule, noise),
                            strict=True):
        np.testing.assert_array_equal(mine, theirs)


def test_the_rule_of_a_curve_is_tighter_where_it_turns_faster() -> None:
    """A spiral from radius 4 mm down to 0.4 mm at 4000 mm/min: the allowed half turn grows
    as the curve tightens (the speed it can keep falls), and the planner's blocks shorten."""
    angle = np.linspace(0.0, 6.0 * np.pi, 6001)
    radius = 4.0 - 3.6 * angle / angle[-1]
    x = np.column_stack([radius * np.cos(angle), radius * np.sin(angle)])
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(x, axis=0), axis=1))])
    rule = junction_rule(x, s, False, np.full(len(x), 4000.0 / 60.0), **GRBL,
                         buffer_blocks=16, block_s=0.0025, band_mm=0.01, step_mm=0.004)
    half = np.degrees(np.arccos(rule))
    assert half[500] < half[3000] < half[5500]
    assert np.all(np.diff(half[100:-100]) >= -1e-9)

    class Curve:
        vertices_mm, arc_mm = x, s

    points, _, _ = blocks.plan(Curve, 0, len(x) - 1, 0.01,  # type: ignore[arg-type]
                               least_cos=rule, noise_mm=QUANTIZATION * 0.004)
    length = np.linalg.norm(np.diff(points, axis=0), axis=1)
    assert np.median(length[: len(length) // 4]) > 2.0 * np.median(length[-len(length) // 4:])
