"""What the curve stages give and what the writers get: a window's :class:`Stream` (its curve
and the chords to walk it with) and the certified :class:`Piece` objects cut from its walk."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from subtraj.core.curves.polyline import SubdividedCurve
from subtraj.core.feed.limit import FeedProfile
from subtraj.core.toolpath import FloatArray, IntArray, Run
from subtraj.core.walk.sampler import Interp, Samples, sample_fixed_chord, walk_chunks

if TYPE_CHECKING:  # the NURBS baseline (scipy.interpolate) is imported only when used
    from subtraj.core.baseline.nurbs_fit import NurbsCurve

__all__ = ["Stream", "Piece"]


@dataclass(frozen=True)
class Stream:
    """One fitted curve (a window of a run, context included) and how to walk it.

    data_mm : the fitted data points (M, D); closed : fitted as a closed curve.
    curve : the subdivided curve walked (with the NURBS baseline: the subdivision curve
        through the same points, for reference; ``nurbs`` is the curve walked).
    chord_mm : (P,) the chord wanted at each polyline vertex; feed_mm_min_v : (P,) the feed
    commanded there (a servo table: chord = f T; G-code blocks may be shorter than f T on
    tight bends, at the same feed).  step_s : the time one step lasts T at that feed (the
    servo period, or a G-code block).  profile : the feed profile of Eq. (1) when the feed
    limit is on.  lines : (M,) input line of each data point.  run : the run it comes from.
    nurbs_samples : the baseline's whole walk.
    """

    data_mm: FloatArray
    closed: bool
    curve: SubdividedCurve
    chord_mm: FloatArray
    feed_mm_min_v: FloatArray
    step_s: float
    interp: Interp
    lines: IntArray
    run: Run
    profile: FeedProfile | None = None
    nurbs: NurbsCurve | None = None
    nurbs_samples: Samples | None = field(default=None, repr=False)

    def chunks(self) -> Iterator[Samples]:
        """The walk in bounded chunks (each starts where the previous one ended)."""
        if self.nurbs_samples is not None:
            yield self.nurbs_samples
            return
        yield from walk_chunks(self.curve, self.chord_mm, interp=self.interp)

    @cached_property
    def samples(self) -> Samples:
        """The whole walk at once (the metrics want it; memory grows with the steps)."""
        if self.nurbs_samples is not None:
            return self.nurbs_samples
        return sample_fixed_chord(self.curve, self.chord_mm, interp=self.interp)

    def feeds_of(self, samples: Samples) -> FloatArray:
        """(steps,) the commanded feed (mm/min) of each step of ``samples``."""
        return self.feed_at(samples.arc_mm[:-1])

    def feed_at(self, arc_mm: FloatArray) -> FloatArray:
        """The commanded feed (mm/min) at polyline arc lengths ``arc_mm``."""
        if self.nurbs_samples is not None:
            return np.full(len(arc_mm), float(self.feed_mm_min_v[0]))
        return np.asarray(np.interp(arc_mm, self.curve.arc_mm, self.feed_mm_min_v))

    @property
    def points_mm(self) -> FloatArray:
        """(steps + 1, D) the whole walk's points."""
        return self.samples.points_mm

    @property
    def feed_mm_min(self) -> FloatArray:
        """(steps,) the whole walk's feeds."""
        return self.feeds_of(self.samples)

    @property
    def steps(self) -> int:
        return self.samples.steps


@dataclass(frozen=True)
class Piece:
    """A certified part of a run's output, ready to write.

    points_mm : (K, D) float64; points_mm[0] is where the tool is, the rest one per output
    step.  feed_mm_min : (K - 1,) feed of each step.  bound_mm : the proven distance to what
    the input describes (G-code: the programmed moves; points: the curve), rounding
    excluded.  decimals : digits after the point to write (output units of the run).
    run : the run it belongs to (units, axes written).  stream : the stream it was cut from
    (curve, level, ...), for the metrics (None where a worker process certified it for a
    writer alone, see :func:`subtraj.core.pipeline.certify_window`).  blend_mm : how far
    the controller's planner may round the piece's joins and stay inside the band (the
    ``{band}`` of the profile's path mode; None: the profile sets no path mode).
    lines : (K,) int64 the input line of the move each point is on (a table's ``line``
    column; None: not kept).  end_blend_mm : (first, last) how far the planner may round
    the joins at the piece's two ends, where its first and its last block meet the
    neighbouring pieces' (each block's own distance from the input is known), or None:
    ``blend_mm`` there too.  verbatim : the rows of a block's own motion (a rapid, a move
    left alone, a dwell) in a stream of every motion, not of a run.
    """

    points_mm: FloatArray
    feed_mm_min: FloatArray
    bound_mm: float
    decimals: int
    run: Run
    stream: Stream | None
    blend_mm: float | None = None
    lines: IntArray | None = None
    end_blend_mm: tuple[float, float] | None = None
    verbatim: bool = False

    @property
    def steps(self) -> int:
        return len(self.points_mm) - 1
