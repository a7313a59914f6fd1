"""A servo table's axes as the consumer reads them, in bounded memory (core/motion/bins.py,
core/motion/axis_trace.py): min/max bins that never lose a peak, the worst ratios equal to
limit_ratios of the whole table, and the events' marks."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from subtraj.cli.axes_plot import columns_for
from subtraj.core.errors import GeometryError
from subtraj.core.motion.axis_trace import AxisTrace
from subtraj.core.motion.bins import MinMaxBins, coarsen
from subtraj.core.motion.check import limit_ratios
from subtraj.core.motion.limits import axis_limits


def _brute(values: np.ndarray, width: int) -> tuple[np.ndarray, np.ndarray]:
    """Each bin's min and max, ``width`` samples a bin (the last one short)."""
    groups = [values[i:i + width] for i in range(0, len(values), width)]
    return (np.array([g.min(axis=0) for g in groups]),
            np.array([g.max(axis=0) for g in groups]))


def _feed(bins: MinMaxBins, values: np.ndarray, cuts: list[int]) -> None:
    start = 0
    for cut in sorted(cuts) + [len(values)]:
        bins.add(values[start:max(cut, start)])
        start = max(cut, start)


def test_a_single_row_spike_survives_every_merge() -> None:
    values = np.zeros((100_000, 2))
    values[54_321, 0] = 7.0
    values[777, 1] = -3.0
    bins = MinMaxBins(2, most=64)
    _feed(bins, values, [1, 2, 3, 1000, 54_321, 54_322, 99_999])
    lo, hi = bins.bins()
    assert bins.width == 2048 and len(lo) == 49  # 100000 / 2048: 48 full bins and a part
    assert hi[54_321 // 2048, 0] == 7.0 and lo[777 // 2048, 1] == -3.0
    assert np.count_nonzero(hi[:, 0]) == 1 and np.count_nonzero(lo[:, 1]) == 1
    # and the figure's columns: merged to 5 columns, the spike is still its column's max
    lo5, hi5, per_column = columns_for(lo, hi, bins.width, 5)
    assert per_column == 10 * 2048 and len(lo5) == 5
    assert hi5[:, 0].tolist() == [0.0, 0.0, 7.0, 0.0, 0.0]
    assert lo5[:, 1].tolist() == [-3.0, 0.0, 0.0, 0.0, 0.0]


@settings(max_examples=150, deadline=None)
@given(st.integers(1, 3000), st.sampled_from([2, 4, 6, 16]),
       st.lists(st.integers(0, 3000), max_size=8), st.integers(0, 2**31))
def test_every_bin_is_its_samples_min_and_max(count: int, most: int, cuts: list[int],
                                              seed: int) -> None:
    values = np.random.default_rng(seed).normal(size=(count, 3))
    bins = MinMaxBins(3, most=most)
    _feed(bins, values, cuts)
    lo, hi = bins.bins()
    want_lo, want_hi = _brute(values, bins.width)
    assert bins.count == count and len(lo) <= most + 1
    assert np.array_equal(lo, want_lo) and np.array_equal(hi, want_hi)
    factor = 1 + seed % 5
    c_lo, c_hi = coarsen(lo, hi, factor)
    g_lo, g_hi = _brute(values, bins.width * factor)
    assert np.array_equal(c_lo, g_lo) and np.array_equal(c_hi, g_hi)


def test_bins_refuse_what_they_cannot_hold() -> None:
    with pytest.raises(GeometryError, match="even most"):
        MinMaxBins(2, most=5)
    with pytest.raises(GeometryError, match=r"\(K, 2\)"):
        MinMaxBins(2).add(np.zeros((3, 3)))


LIMITS = axis_limits(np.array([100.0, 80.0, 50.0]), np.array([1000.0, 900.0, 700.0]), axes=3)


@settings(max_examples=150, deadline=None)
@given(st.integers(1, 400), st.lists(st.integers(0, 400), max_size=6), st.integers(0, 2**31))
def test_the_worst_ratios_are_limit_ratios_of_the_whole_table(count: int, cuts: list[int],
                                                              seed: int) -> None:
    rng = np.random.default_rng(seed)
    rows = np.round(np.cumsum(rng.normal(scale=0.05, size=(count, 3)), axis=0), 6)
    trace = AxisTrace(LIMITS, 0.001, bins=8)
    start = 0
    for cut in sorted(cuts) + [count]:
        trace.add(rows[start:max(cut, start)])
        start = max(cut, start)
    trace.finish()
    want = limit_ratios(rows, 0.001, LIMITS)
    got = trace.ratios()
    assert trace.rows == count
    assert np.array_equal(got.velocity, want.velocity)  # the same numbers, not close ones
    assert np.array_equal(got.accel, want.accel)
    assert np.array_equal(got.velocity_row, want.velocity_row)
    assert np.array_equal(got.accel_row, want.accel_row)
    assert trace.velocity.count == count + 1 and trace.accel.count == count


def test_a_one_row_spike_in_a_table_is_in_its_bins() -> None:
    rows = np.zeros((10_000, 3))
    rows[6_000, 1] = 0.002  # one row 2 um off: 2 mm/s there and back, 4000 mm/s^2
    trace = AxisTrace(LIMITS, 0.001, bins=16)
    for start in range(0, len(rows), 999):
        trace.add(rows[start:start + 999])
    trace.finish()
    v_lo, v_hi = trace.velocity.bins()
    a_lo, a_hi = trace.accel.bins()
    width = trace.velocity.width
    assert v_hi[6_000 // width, 1] == pytest.approx(2.0, rel=1e-12)
    assert v_lo[6_001 // width, 1] == pytest.approx(-2.0, rel=1e-12)
    assert a_lo[6_000 // trace.accel.width, 1] == pytest.approx(-4000.0, rel=1e-12)
    assert trace.ratios().accel[1] == pytest.approx(4000.0 / 900.0, rel=1e-12)
    assert trace.ratios().accel_row[1] == 6_000 and not trace.ratios().within


def test_memory_stays_the_bins_however_long_the_table() -> None:
    trace = AxisTrace(LIMITS, 0.001, bins=256)
    chunk = np.cumsum(np.full((65_536, 3), 1e-4), axis=0)
    for k in range(32):  # 2 million rows
        trace.add(chunk + k * chunk[-1])
    trace.finish()
    lo, hi = trace.velocity.bins()
    # 2**21 + 1 steps: the 256th bin of 8192 fills on the last but one, and pairs merge
    assert trace.rows == 2**21 and trace.velocity.width == 16_384 and len(lo) == 129
    assert lo[0].tolist() == [0.0] * 3 and lo[-1].tolist() == [0.0] * 3  # from rest, to rest
    assert hi.max() == pytest.approx(0.1) and lo[1:-1].min() == pytest.approx(0.1)


def test_marks_merge_onto_a_coarser_grid_and_keep_every_place() -> None:
    trace = AxisTrace(LIMITS, 0.001, most_marks=8)
    trace.add(np.zeros((1000, 3)))
    events = [3, 4, 100, 101, 102, 500, 900, 901, 950, 999]
    for row in events:
        trace.mark(row, "spindle")
    trace.mark(10, "dwell")
    marks = trace.marks()
    grid = trace.mark_grid
    assert grid > 1 and sum(len(m) for m in marks.values()) <= 8
    assert set(marks["spindle"].tolist()) == {row - row % grid for row in events}
    assert marks["dwell"].tolist() == [10 - 10 % grid]


def test_rows_after_the_end_are_refused() -> None:
    trace = AxisTrace(LIMITS, 0.001)
    trace.add(np.zeros((2, 3)))
    trace.finish()
    with pytest.raises(GeometryError, match="after the table's end"):
        trace.add(np.zeros((1, 3)))
