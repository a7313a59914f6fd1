"""End to end through the CLI: uneven point lists of known curves in, servo tables out (one
chord F Ts a period but where the stream ramps from rest and back to it, within the
linuxcnc profile's axis limits), at 60 mm/min x 2.5 ms and 600 mm/min x 1 ms."""

from __future__ import annotations

import io

import numpy as np
import pytest
from click.testing import CliRunner

from subtraj.cli.main import cli
from subtraj.core.motion import axis_limits, limit_ratios

from curves import (
    dense,
    distance_to,
    ellipse,
    open_wave,
    trefoil_like,
    uneven_samples,
)


def narrow_hairpin(t: np.ndarray) -> np.ndarray:
    """Two 2 mm legs 8 µm apart joined by a semicircle (t in [0, 1])."""
    width, leg = 0.008, 2.0
    arc = np.pi * width / 2
    s = t * (2 * leg + arc)
    r = width / 2
    x = np.where(s < leg, s, np.where(s < leg + arc, leg + r * np.sin((s - leg) / r),
                                      2 * leg + arc - s))
    y = np.where(s < leg, 0.0, np.where(s < leg + arc, r - r * np.cos((s - leg) / r), width))
    return np.column_stack([x, y])


CASES = {
    "closed-ellipse": (ellipse, 0.0, 2 * np.pi, True),
    "self-crossing": (trefoil_like, 0.0, 2 * np.pi, True),
    "open-wave": (open_wave, 0.0, 1.0, False),
    "hairpin": (narrow_hairpin, 0.0, 1.0, False),
}


@pytest.mark.parametrize("feed_mm_min,period_s", [(60.0, 0.0025), (600.0, 0.001)])
@pytest.mark.parametrize("case", sorted(CASES))
def test_convert_follows_the_true_curve(case: str, feed_mm_min: float, period_s: float,
                                     tmp_path) -> None:  # type: ignore[no-untyped-def]
    curve, t0, t1, closed = CASES[case]
    q = uneven_samples(curve, t0, t1, spacing_mm=0.1, jitter=0.15, seed=11)
    if closed:
        q[-1] = q[0]
    source = tmp_path / "in.xy"
    np.savetxt(source, q, fmt="%.9f")
    q = np.loadtxt(source)  # exactly what the command reads
    out = tmp_path / "out.csv"
    result = CliRunner().invoke(cli, [
        "convert", str(source), "-o", str(out), "--feed", f"{feed_mm_min}mm/min",
        "--period", f"{period_s}s", "--decimals", "9",
    ])
    assert result.exit_code == 0, result.output
    table = np.loadtxt(io.StringIO(out.read_text()), delimiter=",", skiprows=1, usecols=range(8))
    pts = table[:, 1:3]
    chord = feed_mm_min / 60.0 * period_s
    lengths = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    rounding = 2 * np.sqrt(2) * 0.5e-9
    assert lengths.max() <= chord * (1 + 1e-6) + rounding  # never faster than the feed
    cruise = np.abs(table[1:, 7] - feed_mm_min) <= 1e-6 * feed_mm_min  # at the feed
    assert cruise.mean() > 0.5
    assert np.abs(lengths[cruise] - chord).max() <= 1e-6 * chord + rounding
    assert not cruise[0] and not cruise[-1]  # it leaves rest and comes back to it
    assert limit_ratios(pts, period_s, axis_limits(100.0, 1000.0, axes=2)).within
    reference = dense(curve, t0, t1)
    assert distance_to(reference, pts).max() < 0.010  # within 10 µm of the true curve
    assert np.allclose(pts[0], q[0], atol=1e-9) and np.allclose(pts[-1], q[-1], atol=1e-9)
    assert table[-1, 0] == pytest.approx((len(table) - 1) * period_s)
