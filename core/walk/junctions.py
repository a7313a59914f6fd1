"""How far a join of G-code blocks may turn, for a planner that slows down at its joins the
way Grbl's does, so that the blocks let the machine go as fast as that planner can.

Grbl 1.1 (``planner.c``) takes the join of two blocks at most at

    v^2 = a * delta * sin(theta/2) / (1 - sin(theta/2))

theta the angle between them (180 degrees: straight on), delta its junction deviation ($11),
a the acceleration ($120...).  With the turn phi = 180 degrees - theta, sin(theta/2) is
cos(phi/2), so a join that must allow the speed v may turn by at most phi with

    cos(phi/2) >= v^2 / (a * delta + v^2).

The planner also plans over a buffer of N blocks, at most N - 1 of them queued, and must be
able to stop at the end of the last one; and its blocks arrive no faster than one per T
seconds (the serial line's bytes and the AVR's parsing).  On a curve of curvature k, blocks of
length L turn by 2 asin(k L / 2) at each join, so there they allow the speed

    min( F,  v_junction(L),  sqrt(2 a (N - 2) L),  L / T )

(N - 2: the block being run and the slot the ring keeps free).  Grbl plans from the block
ends rounded to whole steps, so a join turns by more or less than the curve does: each end
moves by up to half a step per axis, and the turn of a join by about ``QUANTIZATION * step /
L`` more (the spread of that rounding).  The junction limit falls with L and the other
two grow with it: the best blocks are where they meet (where the feed is the limit: the
longest whose joins allow it), or the longest chord the band allows.  :func:`best_blocks`
finds that speed and length per vertex.  After the acceleration passes (the machine cannot go
faster than its ramps from the slowest places allow anyway), :func:`junction_rule` turns the
speed into the half turn each block may make at its ends, the rule the block planner keeps
to (:func:`subtraj.core.walk.blocks.plan`, which takes the rounding's turn off each join by
the lengths of its two blocks).  Lengths mm, speeds mm/s,
accelerations mm/s^2, times s.
"""

from __future__ import annotations

import math

import numpy as np

from subtraj.core.feed.curvature import vertex_curvature
from subtraj.core.feed.limit import accel_passes
from subtraj.core.toolpath import FloatArray

__all__ = ["junction_speed_mm_s", "least_cos_for", "best_blocks", "junction_rule",
           "step_decimals", "QUANTIZATION", "POLYLINE_SHARE", "STEP_ROUNDING"]

#: Bisection steps for the best block length (each halves the bracket).
LENGTH_STEPS = 60
#: The curve's polyline gets this share of the band when its blocks keep to a junction rule
#: (instead of the usual quarter): the rule measures turns against the polyline's direction,
#: which must then turn by much less than a join may between its vertices (a tolerance t
#: gives segments turning by about sqrt(8 t k) on a curvature k: 1.5 degrees at 0.1 um and a
#: radius of 1.2 mm), and the blocks need vertices closer than their own length.
POLYLINE_SHARE = 0.03
#: Written coordinates are rounded to at most this share of the planner's step: a coarser
#: rounding moves block ends across step boundaries and adds its own turn to the joins.
STEP_ROUNDING = 0.0625
#: The extra turn of a join from rounding its ends to whole steps, in steps per block length:
#: its spread (the second difference of three roundings of a step's width, each uniform:
#: sqrt(6) / sqrt(12) = 0.71 step over L).  Measured on Grbl itself (circles of radius 0.5 to
#: 4 mm at 2400 to 6000 mm/min), the block lengths this gives are the fastest ones.
QUANTIZATION = 0.71


def step_decimals(steps_per_mm: float | None, unit_mm: float) -> int:
    """The fewest decimals (in output units of ``unit_mm`` mm) whose rounding, half a unit of
    the last digit, stays within STEP_ROUNDING of a step (0: no steps to keep to)."""
    if not steps_per_mm:
        return 0
    step = STEP_ROUNDING / steps_per_mm / unit_mm
    return max(0, math.ceil(math.log10(0.5 / step) - 1e-9))


def junction_speed_mm_s(turn_rad: FloatArray, *, accel_mm_s2: float,
                        deviation_mm: float) -> FloatArray:
    """(N,) Grbl's largest speed through a join that turns by ``turn_rad`` (N,): 0 for a
    reversal, inf straight on."""
    c = np.cos(np.minimum(np.abs(np.asarray(turn_rad, dtype=np.float64)), np.pi) / 2.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        v2 = accel_mm_s2 * deviation_mm * c / (1.0 - c)
    return np.sqrt(np.where(c >= 1.0, np.inf, v2))


def least_cos_for(speed_mm_s: FloatArray, *, accel_mm_s2: float,
                  deviation_mm: float) -> FloatArray:
    """(N,) the least cos(phi/2) of a join that Grbl takes at ``speed_mm_s`` (N,)."""
    v2 = np.asarray(speed_mm_s, dtype=np.float64) ** 2
    with np.errstate(invalid="ignore"):
        out = v2 / (accel_mm_s2 * deviation_mm + v2)
    return np.where(np.isinf(v2), 1.0, out)


def best_blocks(curvature: FloatArray, feed_mm_s: FloatArray, *, accel_mm_s2: float,
                deviation_mm: float, buffer_blocks: int | None, block_s: float,
                band_mm: float | FloatArray, step_mm: float = 0.0
                ) -> tuple[FloatArray, FloatArray]:
    """((P,) speed, (P,) block length) of the best blocks where the curve's curvature is
    ``curvature`` (P,) (1/mm) and the feed ``feed_mm_s`` (P,): the block length L up to the
    longest chord within ``band_mm`` (or (P,)) with the largest min(feed, junction speed
    (with the turn that rounding to ``step_mm`` adds), look-ahead over ``buffer_blocks``
    (None: no limit), one block per ``block_s`` (0: no limit)); inf where the curve is
    straight."""
    kappa = np.asarray(curvature, dtype=np.float64)
    feed = np.broadcast_to(np.asarray(feed_mm_s, dtype=np.float64), kappa.shape)
    radius = np.divide(1.0, kappa, out=np.full_like(kappa, np.inf), where=kappa > 0.0)
    band = np.broadcast_to(np.asarray(band_mm, dtype=np.float64), kappa.shape)
    with np.errstate(invalid="ignore"):
        longest = np.where(radius > band,
                           2.0 * np.sqrt(band * np.maximum(2.0 * radius - band, 0.0)),
                           2.0 * radius)
    queued = None if buffer_blocks is None else max(buffer_blocks - 2, 1)

    def rising(length: FloatArray) -> FloatArray:  # look-ahead and stream limits
        out = np.full_like(length, np.inf)
        if queued is not None:
            out = np.minimum(out, np.sqrt(2.0 * accel_mm_s2 * queued * length))
        if block_s > 0.0:
            out = np.minimum(out, length / block_s)
        return out

    finite = np.isfinite(longest)
    bend = kappa[finite]

    def junction(length: FloatArray) -> FloatArray:
        turn = 2.0 * np.arcsin(np.minimum(length * bend / 2.0, 1.0))
        turn = turn + QUANTIZATION * step_mm / np.maximum(length, 1e-300)
        return junction_speed_mm_s(turn, accel_mm_s2=accel_mm_s2, deviation_mm=deviation_mm)

    best = feed.copy()
    chosen = np.full_like(kappa, np.inf)
    if np.any(finite):
        top = longest[finite]
        fast = junction(top) >= rising(top)  # the band decides: the longest chord
        low, high = np.zeros_like(top), top.copy()
        for _ in range(LENGTH_STEPS):
            middle = 0.5 * (low + high)
            meets = junction(middle) >= rising(middle)
            low = np.where(meets, middle, low)
            high = np.where(meets, high, middle)
        length = np.where(fast, top, low)
        reached = np.minimum(junction(length), rising(length))
        # where the feed is the limit, the longest blocks whose joins still allow it
        capped = reached >= feed[finite]
        low, high = length.copy(), top.copy()
        for _ in range(LENGTH_STEPS):
            middle = 0.5 * (low + high)
            meets = junction(middle) >= feed[finite]
            low = np.where(meets, middle, low)
            high = np.where(meets, high, middle)
        length = np.where(capped & ~fast, low, length)
        best[finite] = np.minimum(feed[finite], reached)
        chosen[finite] = length
    return best, chosen


def junction_rule(vertices_mm: FloatArray, arc_mm: FloatArray, closed: bool,
                  feed_mm_s: FloatArray, *, accel_mm_s2: float, deviation_mm: float,
                  buffer_blocks: int | None, block_s: float, band_mm: float | FloatArray,
                  step_mm: float = 0.0) -> FloatArray:
    """(P,) per vertex of a curve's polyline (P, D) with arc lengths ``arc_mm`` (P,): the least
    cosine allowed between a block and the polyline's direction there (the half turn of a
    join), so that every join allows the best speed (:func:`best_blocks`, with the turn
    rounding to ``step_mm`` adds) after the acceleration passes over the curve.  The block
    planner takes that rounding off each join by the blocks' own lengths
    (``noise_mm = QUANTIZATION * step_mm``)."""
    kappa = vertex_curvature(vertices_mm, closed)
    best, _ = best_blocks(kappa, feed_mm_s, accel_mm_s2=accel_mm_s2,
                               deviation_mm=deviation_mm, buffer_blocks=buffer_blocks,
                               block_s=block_s, band_mm=band_mm, step_mm=step_mm)
    need = accel_passes(best, arc_mm, accel_mm_s2, closed)
    return np.ascontiguousarray(least_cos_for(need, accel_mm_s2=accel_mm_s2,
                                              deviation_mm=deviation_mm))
