"""A long signal kept for a figure in bounded memory, without losing a peak: :class:`MinMaxBins`.

Samples of ``C`` channels come in order, any number at a time.  They are kept as bins of
``width`` consecutive samples, each holding the exact minimum and maximum of its samples;
whenever ``most`` bins are full, neighbouring pairs merge (the minimum of the two minima, the
maximum of the two maxima) and the width doubles.  So memory stays ``most`` bins however long
the signal is, and every sample is inside its bin's [min, max]: a single sample far above
the rest is the maximum of its bin, at every width.  :func:`coarsen` merges bins the same way
(to one bin per pixel column of a figure).
"""

from __future__ import annotations

import numpy as np

from subtraj.core.errors import GeometryError
from subtraj.core.toolpath import FloatArray

__all__ = ["MinMaxBins", "coarsen", "BINS"]

#: Bins a :class:`MinMaxBins` keeps by default (more than a figure has pixel columns).
BINS = 4096


class MinMaxBins:
    """Min/max bins of a signal of ``channels`` channels (see the module docstring).

    most : the bins kept before pairs merge (even, >= 2).  After ``add``: ``count`` samples
    seen; ``width`` samples a bin; :meth:`bins` the bins' minima and maxima.
    """

    def __init__(self, channels: int, most: int = BINS) -> None:
        if channels < 1 or most < 2 or most % 2:
            raise GeometryError(f"min/max bins need channels >= 1 and an even most >= 2, got "
                                f"{channels} channels, most {most}")
        self.channels = channels
        self.most = most
        self.width = 1
        self.count = 0
        self._lo = np.empty((most, channels))
        self._hi = np.empty((most, channels))
        self._full = 0  # bins complete
        self._part_lo = np.full(channels, np.inf)  # the bin being filled
        self._part_hi = np.full(channels, -np.inf)
        self._part = 0  # samples in it

    def add(self, values: FloatArray) -> None:
        """The next samples, (K, C) float64 (K may be 0)."""
        values = np.asarray(values, dtype=np.float64)
        if values.ndim != 2 or values.shape[1] != self.channels:
            raise GeometryError(f"samples must be (K, {self.channels}), got shape "
                                f"{values.shape}")
        self.count += len(values)
        at = 0
        while at < len(values):
            left = len(values) - at
            if self._part or left < self.width:
                take = min(self.width - self._part, left)
                chunk = values[at:at + take]
                np.minimum(self._part_lo, chunk.min(axis=0), out=self._part_lo)
                np.maximum(self._part_hi, chunk.max(axis=0), out=self._part_hi)
                self._part += take
                at += take
                if self._part == self.width:
                    self._push(self._part_lo, self._part_hi)
                    self._part_lo.fill(np.inf)
                    self._part_hi.fill(-np.inf)
                    self._part = 0
                continue
            whole = min(left // self.width, self.most - self._full)
            block = values[at:at + whole * self.width].reshape(whole, self.width, self.channels)
            self._lo[self._full:self._full + whole] = block.min(axis=1)
            self._hi[self._full:self._full + whole] = block.max(axis=1)
            self._full += whole
            at += whole * self.width
            if self._full == self.most:
                self._merge()

    def bins(self) -> tuple[FloatArray, FloatArray]:
        """(lo, hi), each (B, C): the minimum and maximum of each bin, in order; bin b holds
        samples ``b * width`` up to ``(b + 1) * width`` (the last bin may hold fewer)."""
        lo, hi = self._lo[:self._full], self._hi[:self._full]
        if self._part:
            lo = np.vstack([lo, self._part_lo[None, :]])
            hi = np.vstack([hi, self._part_hi[None, :]])
        return lo.copy(), hi.copy()

    def _push(self, lo: FloatArray, hi: FloatArray) -> None:
        self._lo[self._full] = lo
        self._hi[self._full] = hi
        self._full += 1
        if self._full == self.most:
            self._merge()

    def _merge(self) -> None:
        half = self.most // 2
        self._lo[:half] = np.minimum(self._lo[0::2], self._lo[1::2])
        self._hi[:half] = np.maximum(self._hi[0::2], self._hi[1::2])
        self._full = half
        self.width *= 2


def coarsen(lo: FloatArray, hi: FloatArray, factor: int) -> tuple[FloatArray, FloatArray]:
    """Bins ``lo``, ``hi`` ((B, C) each) merged ``factor`` at a time: (ceil(B / factor), C)
    each, every group's minimum of minima and maximum of maxima (the last group may be
    shorter)."""
    if factor < 1:
        raise GeometryError(f"a coarsening factor must be >= 1, got {factor}")
    if factor == 1 or len(lo) == 0:
        return lo, hi
    groups = -(-len(lo) // factor)
    pad = groups * factor - len(lo)
    lo = np.vstack([lo, np.full((pad, lo.shape[1]), np.inf)])
    hi = np.vstack([hi, np.full((pad, hi.shape[1]), -np.inf)])
    return (lo.reshape(groups, factor, -1).min(axis=1),
            hi.reshape(groups, factor, -1).max(axis=1))
