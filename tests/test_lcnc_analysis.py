"""The real-machine analysis without a machine: ``lcnc_analysis.program_path`` of small
programs against hand-computed geometry, and ``deviation`` of synthetic recordings.

LinuxCNC's ``nc_files/3dtest.ngc`` writes its arcs as ``n104<TAB>g17 g02 i.5 j.5``: a plane
word on the arc's line.  subtraj's interpreter hands such a line out as a verbatim line (not
a feed event); a feed path without those arcs puts every sample on the circles up to a
diameter (12.5 mm) away, where LinuxCNC's blends keep within 8 µm.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks" / "machine"))

import lcnc_analysis  # noqa: E402

IN = 25.4
#: the arcs' chords are within this of the arc (lcnc_analysis.ARC_SAMPLING_MM)
SAG = lcnc_analysis.ARC_SAMPLING_MM

# G20, lowercase words, N numbers followed by a TAB, the plane word on the arc's line
PROGRAM = "\n".join([
    "n1\t(3dtest style)",
    "n2\tg20",
    "n3\tg0 x0 y0 z0 f30",
    "n4\tx1 z1 (start xz circle)",
    "n5\tg18 g02 i.5 k.5",        # full circle in XZ, centre X1.5 Z1.5
    "n6\tg0 x0 y1 z1",
    "n7\tg19 g03 j.5 k.5",        # full circle in YZ, centre Y1.5 Z1.5
    "n8\tg17 g1 x1 y1 z0",        # a line with a plane word
    "n9\tg18 g2 x2 z0 r.5",       # half circle in XZ from X1 to X2 (Z0), centre X1.5 Z0
    "n10\tg28",                   # home, with G2 the motion mode: a rapid, not an arc
    "n11\tm2",
]) + "\n"


def feed_path(tmp_path: Path, text: str, name: str) -> lcnc_analysis.FeedPath:
    program = tmp_path / name
    program.write_text(text)
    return lcnc_analysis.program_path(program)


@pytest.fixture()
def path(tmp_path: Path) -> lcnc_analysis.FeedPath:
    return feed_path(tmp_path, PROGRAM, "p.ngc")


def chain(path: lcnc_analysis.FeedPath, line: int) -> np.ndarray:
    """The vertices of line ``line``'s chords (contiguous), (K + 1, 3) mm."""
    mask = path.line == line
    a, b = path.a[mask], path.b[mask]
    assert len(a), f"line {line} is not in the path"
    np.testing.assert_array_equal(a[1:], b[:-1])
    return np.vstack([a[:1], b])


def check_arc(points: np.ndarray, centre: tuple[float, float, float], axes: tuple[int, int],
              radius: float) -> float:
    """Every vertex on the circle, the normal coordinate constant, every chord within SAG of
    the arc; returns the signed angle swept in the (axes[0], axes[1]) plane."""
    u, v = axes
    (normal,) = {0, 1, 2} - {u, v}
    du, dv = points[:, u] - centre[u], points[:, v] - centre[v]
    np.testing.assert_allclose(np.hypot(du, dv), radius, rtol=0, atol=1e-9)
    np.testing.assert_allclose(points[:, normal], centre[normal], rtol=0, atol=1e-12)
    angle = np.arctan2(dv, du)
    step = np.angle(np.exp(1j * np.diff(angle)))
    assert (radius * (1 - np.cos(np.abs(step) / 2))).max() <= SAG
    return float(step.sum())


def test_full_circles_on_lines_with_plane_words(path: lcnc_analysis.FeedPath) -> None:
    assert path.unmodelled == []
    r = 0.5 * math.sqrt(2) * IN
    # G18 G2 I.5 K.5 from X1 Z1: the XZ plane's axes are (Z, X); clockwise = negative
    xz = chain(path, 5)
    np.testing.assert_allclose(xz[0], [IN, 0, IN], atol=1e-12)
    np.testing.assert_allclose(xz[-1], [IN, 0, IN], atol=1e-12)
    swept = check_arc(xz, (1.5 * IN, 0.0, 1.5 * IN), (2, 0), r)
    assert swept == pytest.approx(-2 * math.pi, abs=1e-9)
    # G19 G3 J.5 K.5 from Y1 Z1 (X0): the YZ plane's axes are (Y, Z); counter-clockwise
    yz = chain(path, 7)
    np.testing.assert_allclose(yz[0], [0, IN, IN], atol=1e-12)
    np.testing.assert_allclose(yz[-1], [0, IN, IN], atol=1e-12)
    swept = check_arc(yz, (0.0, 1.5 * IN, 1.5 * IN), (1, 2), r)
    assert swept == pytest.approx(2 * math.pi, abs=1e-9)


def test_line_and_half_circle(path: lcnc_analysis.FeedPath) -> None:
    np.testing.assert_allclose(chain(path, 8), [[0, IN, IN], [IN, IN, 0]], atol=1e-12)
    half = chain(path, 9)
    np.testing.assert_allclose(half[0], [IN, IN, 0], atol=1e-12)
    np.testing.assert_allclose(half[-1], [2 * IN, IN, 0], atol=1e-12)
    # clockwise in (Z, X), seen from +Y: from X1 round through Z-0.5 (not Z+0.5) to X2
    swept = check_arc(half, (1.5 * IN, IN, 0.0), (2, 0), 0.5 * IN)
    assert swept == pytest.approx(-math.pi, abs=1e-9)
    assert half[:, 2].min() == pytest.approx(-0.5 * IN, abs=SAG)
    assert half[:, 2].max() == pytest.approx(0.0, abs=1e-12)
    # the G28 moves by rapid: nothing of lines 10 and later in the path
    assert set(path.line.tolist()) == {5, 7, 8, 9}


def recording(pos: np.ndarray, line: int) -> lcnc_analysis.Recording:
    n = len(pos)
    return lcnc_analysis.Recording(
        0.001, pos, np.zeros(n), np.zeros(n), np.full(n, line, dtype=np.int32),
        np.full(n, 3, dtype=np.int8), np.arange(n, dtype=np.int64))


def test_deviation_of_a_recording_on_the_xz_circle(path: lcnc_analysis.FeedPath) -> None:
    r = 0.5 * math.sqrt(2) * IN
    n = 400
    theta = -0.75 * math.pi - np.linspace(0.0, 2 * math.pi, n)  # from X1 Z1, clockwise
    off = 2e-3 * np.sin(3 * theta)  # up to 2 µm off the circle, in and out
    worst = 137
    off[worst] = 4e-3
    pos = np.zeros((n, 3))
    pos[:, 2] = 1.5 * IN + (r + off) * np.cos(theta)
    pos[:, 0] = 1.5 * IN + (r + off) * np.sin(theta)
    result = lcnc_analysis.deviation(recording(pos, 5), path)
    assert result["samples"] == n - 1  # the first sample has not moved
    assert result["dev_max_mm"] == pytest.approx(4e-3, abs=SAG)
    assert result["dev_max_at"] == {"sample": worst, "line": 5,
                                    "pos": [round(float(c), 6) for c in pos[worst]]}


def test_deviation_of_a_recording_on_the_yz_circle(path: lcnc_analysis.FeedPath) -> None:
    """Exactly on the circle: only the chords' sagitta (≤ 0.05 µm) is left."""
    r = 0.5 * math.sqrt(2) * IN
    theta = -0.75 * math.pi + np.linspace(0.0, 2 * math.pi, 500)
    pos = np.zeros((len(theta), 3))
    pos[:, 1] = 1.5 * IN + r * np.cos(theta)
    pos[:, 2] = 1.5 * IN + r * np.sin(theta)
    result = lcnc_analysis.deviation(recording(pos, 7), path)
    assert result["samples"] == len(theta) - 1
    dev = result["dev_max_mm"]
    assert isinstance(dev, float) and dev <= SAG


# G21; arcs on lines with N, M and G90.1/G91 words; one whose centre rs274ngc refuses
OTHER_WORDS = "\n".join([
    "G21 G0 X0 Y0 Z0 F100",
    "T1 M6",                             # position unknown to the interpreter
    "G2 X10 Y0 R1 M8",                   # from the resolved 0,0: R1 cannot reach X10
    "G0 X0 Y0 Z0",
    "N20 G90.1 G2 X10 Y0 I5 J0 P2 M8",   # absolute centre X5 Y0, one and a half turns
    "G91 G3 X-10 Z2 R5 M9",              # a helix back to X0, 2 mm up
    "M2",
]) + "\n"


@pytest.fixture()
def other(tmp_path: Path) -> lcnc_analysis.FeedPath:
    return feed_path(tmp_path, OTHER_WORDS, "o.ngc")


def test_arcs_with_m_words_turns_and_a_refused_centre(other: lcnc_analysis.FeedPath) -> None:
    assert other.unmodelled == [3]
    assert set(other.line.tolist()) == {5, 6}
    assert other.arc_error_mm <= SAG
    turns = chain(other, 5)
    np.testing.assert_allclose(turns[0], [0, 0, 0], atol=1e-12)
    np.testing.assert_allclose(turns[-1], [10, 0, 0], atol=1e-12)
    # P2: one full turn more than the half circle, clockwise
    assert check_arc(turns, (5.0, 0.0, 0.0), (0, 1), 5.0) == pytest.approx(-3 * math.pi,
                                                                          abs=1e-9)


def test_helix_on_a_line_with_an_m_word(other: lcnc_analysis.FeedPath) -> None:
    helix = chain(other, 6)
    np.testing.assert_allclose(helix[0], [10, 0, 0], atol=1e-12)
    np.testing.assert_allclose(helix[-1], [0, 0, 2], atol=1e-12)
    # G3 R5 from X10 to X0 (incremental X-10): counter-clockwise through Y+5
    du, dv = helix[:, 0] - 5.0, helix[:, 1]
    np.testing.assert_allclose(np.hypot(du, dv), 5.0, rtol=0, atol=1e-9)
    angle = np.unwrap(np.arctan2(dv, du))
    assert angle[-1] - angle[0] == pytest.approx(math.pi, abs=1e-9)
    assert dv.max() == pytest.approx(5.0, abs=SAG)
    # Z rises in proportion to the angle swept
    np.testing.assert_allclose(helix[:, 2], 2.0 * (angle - angle[0]) / math.pi, rtol=0,
                               atol=1e-9)
