"""What the walk gives and what the writers get: a window's :class:`Stream` and the certified
:class:`Piece` cut from it."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from subtraj.core.curves.polyline import SubdividedCurve
from subtraj.core.feed.limit import FeedProfile
from subtraj.core.toolpath import FloatArray, IntArray, Run
from subtraj.core.walk.sampler import Samples

if TYPE_CHECKING:  # the NURBS baseline (scipy.interpolate) is imported only when used
    from subtraj.core.baseline.nurbs_fit import NurbsCurve

__all__ = ["Stream", "Piece"]


@dataclass(frozen=True)
class Stream:
    """The servo stream of one fitted curve (a window of a run, context included).

    data_mm : the fitted data points (M, D); closed : fitted as a closed curve.
    curve : the subdivided curve walked (with the NURBS baseline: the subdivision curve
        through the same points, for reference; ``nurbs`` is the curve walked).
    samples : the walk (one point per servo period).  feed_mm_min : (steps,) commanded feed
    of each step.  profile : the feed profile of Eq. (1) when the feed limit is on.
    lines : (M,) input line of each data point.  run : the run it comes from.
    """

    data_mm: FloatArray
    closed: bool
    curve: SubdividedCurve
    samples: Samples
    feed_mm_min: FloatArray
    period_s: float
    lines: IntArray
    run: Run
    profile: FeedProfile | None = None
    nurbs: NurbsCurve | None = None

    @property
    def steps(self) -> int:
        return self.samples.steps

    @property
    def points_mm(self) -> FloatArray:
        """(steps + 1, D) the walk's points (the whole curve, context included)."""
        return self.samples.points_mm


@dataclass(frozen=True)
class Piece:
    """A certified part of a run's output, ready to write.

    points_mm : (K, D) float64; points_mm[0] is where the tool is (a data point), the rest
    one per servo period, points_mm[-1] exactly the piece's last data point.
    feed_mm_min : (K - 1,) feed of each step.  bound_mm : the proven distance to what the
    input describes (G-code: the programmed moves; points: the curve), rounding excluded.
    decimals : digits after the point to write (output units of the run).
    run : the run it belongs to (units, axes written).  stream : the stream it was cut from
    (curve, level, ...), for the metrics.
    """

    points_mm: FloatArray
    feed_mm_min: FloatArray
    bound_mm: float
    decimals: int
    run: Run
    stream: Stream

    @property
    def steps(self) -> int:
        return len(self.points_mm) - 1
