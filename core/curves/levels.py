"""Choice of the subdivision level, for every scheme.

Two rules, and the level used is the smallest that satisfies both:

* the paper's rule (section 3.2): every segment of the subdivided curve is shorter than the
  smallest chord, so each step passes at least one vertex;
* the tolerance rule: the walked polyline stays within ``tolerance_mm`` of the limit curve.
  Each scheme bounds that distance from its second differences or second derivatives (see
  :mod:`~subtraj.core.curves.uniform` and :mod:`~subtraj.core.curves.spline`); the bound at
  least quarters per level, so the tolerance level is predicted from the level-0 bound.

:func:`refine_to_level` is the one level-by-level loop that every fixed-level scheme runs.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Generic, TypeVar

import numpy as np

from subtraj.core.geometry import cumulative_length
from subtraj.core.job import MAX_LEVEL
from subtraj.core.toolpath import FloatArray

__all__ = [
    "LevelRules",
    "LevelChoice",
    "Refined",
    "refine_to_level",
    "predicted_level",
    "size_cap",
    "MAX_VERTICES",
]

S = TypeVar("S")

#: Largest polyline a single curve may grow to (vertices); a level is capped to stay below it.
MAX_VERTICES = 50_000_000


@dataclass(frozen=True)
class LevelRules:
    """What a curve's level must meet: min_chord_mm, the smallest chord the walk will take
    (the paper's rule; inf: none), and tolerance_mm, the walked polyline's distance from the
    curve; or the forced ``level`` (None: the rules choose)."""

    min_chord_mm: float
    tolerance_mm: float
    level: int | None = None


@dataclass(frozen=True)
class LevelChoice:
    """The level used and why.

    level : the level used; paper_level / tolerance_level : smallest levels each rule allows.
    bound_mm : guaranteed distance between the walked polyline and the limit curve.
    max_segment_mm : the longest polyline segment at ``level``.
    scheme : 'uniform' (Catmull-Clark) or 'nonuniform' (chord-length knots).
    min_level / max_level : the range of levels over the intervals (adaptive levels); both
        equal ``level`` for a fixed level (-1 given = fill in ``level``).
    capped : the size cap stopped the refinement before the rules were met.
    """

    level: int
    paper_level: int
    tolerance_level: int
    bound_mm: float
    max_segment_mm: float
    scheme: str = "uniform"
    min_level: int = -1
    max_level: int = -1
    capped: bool = False

    def __post_init__(self) -> None:
        if self.min_level < 0:
            object.__setattr__(self, "min_level", self.level)
        if self.max_level < 0:
            object.__setattr__(self, "max_level", self.level)

    @property
    def adaptive(self) -> bool:
        """True when the intervals use different levels."""
        return self.min_level != self.max_level


def predicted_level(bound0_mm: float, tolerance_mm: float) -> int:
    """Smallest k with ``bound0 / 4^k <= tolerance`` (the bound at least quarters per level)."""
    if bound0_mm <= tolerance_mm:
        return 0
    return min(MAX_LEVEL, math.ceil(math.log(bound0_mm / tolerance_mm) / math.log(4.0) - 1e-12))


def size_cap(segments: int) -> int:
    """The deepest level at which ``segments`` polyline segments stay within MAX_VERTICES."""
    level = 0
    while level < MAX_LEVEL and segments * 2 ** (level + 1) + 1 <= MAX_VERTICES:
        level += 1
    return level


@dataclass(frozen=True)
class Refined(Generic[S]):
    """What :func:`refine_to_level` stopped at: the refined state and its walked polyline."""

    state: S
    level: int
    paper_level: int
    vertices_mm: FloatArray
    arc_mm: FloatArray
    longest_mm: float
    capped: bool


def refine_to_level(
    state: S,
    vertices: Callable[[S], FloatArray],
    refine: Callable[[S], S],
    closed: bool,
    *,
    min_chord_mm: float,
    tolerance_level: int,
    level: int | None,
    cap: int,
) -> Refined[S]:
    """Refine a curve (any scheme) level by level until both level rules hold.

    ``vertices(state)`` gives the polyline vertices of a level, ``refine(state)`` the next
    level.  Stops at ``level`` if given, else at the smallest level that meets the paper's
    rule (every segment shorter than min_chord_mm) and is at least ``tolerance_level``; never
    past ``cap`` (then ``capped``; ``paper_level`` is the level reached if the rule never held).
    """
    paper_level = -1
    k = 0
    while True:
        points = vertices(state)
        walked = np.vstack([points, points[:1]]) if closed else np.ascontiguousarray(points)
        arc = cumulative_length(walked)
        longest = float(np.diff(arc).max())
        if paper_level < 0 and longest < min_chord_mm:
            paper_level = k
        target = level if level is not None else max(tolerance_level, paper_level)
        reached = paper_level if paper_level >= 0 else k
        if (paper_level >= 0 or level is not None) and k >= target:
            return Refined(state, k, reached, walked, arc, longest, False)
        if k >= cap:
            return Refined(state, k, reached, walked, arc, longest, True)
        state = refine(state)
        k += 1
