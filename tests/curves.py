"""Analytic test curves and helpers shared by the tests (not shipped in the package)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from hypothesis import assume
from hypothesis import strategies as st
from scipy.interpolate import BSpline
from scipy.spatial import cKDTree

Curve = Callable[[np.ndarray], np.ndarray]


def ellipse(t: np.ndarray) -> np.ndarray:
    return np.column_stack([3.0 * np.cos(t), 2.0 * np.sin(t)])


def trefoil_like(t: np.ndarray) -> np.ndarray:
    """A closed self-crossing curve (three loops)."""
    r = 1.5 + 0.9 * np.cos(3.0 * t)
    return np.column_stack([r * np.cos(2.0 * t), r * np.sin(2.0 * t)])


def hairpin(t: np.ndarray) -> np.ndarray:
    """Open U-turn whose legs are 0.02 mm apart (t in [0, 1])."""
    a = np.pi * np.clip((t - 0.45) / 0.1, 0.0, 1.0)
    leg = np.where(t < 0.45, t / 0.45, np.where(t > 0.55, (1.0 - t) / 0.45, 1.0))
    x = 2.0 * leg + 0.01 * np.sin(a)
    y = 0.01 - 0.01 * np.cos(a)
    return np.column_stack([x, y])


def open_wave(t: np.ndarray) -> np.ndarray:
    return np.column_stack([4.0 * t, 0.4 * np.sin(5.0 * t) + 0.1 * np.cos(11.0 * t)])


def uneven_samples(
    curve: Curve, t0: float, t1: float, spacing_mm: float, jitter: float, seed: int
) -> np.ndarray:
    """Points about ``spacing_mm`` apart by arc length, each moved by +-``jitter`` spacings."""
    rng = np.random.default_rng(seed)
    t = np.linspace(t0, t1, 100_001)
    xy = curve(t)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(xy, axis=0), axis=1))])
    count = max(3, int(round(arc[-1] / spacing_mm)))
    targets = np.linspace(0.0, arc[-1], count + 1)
    targets[1:-1] += rng.uniform(-jitter, jitter, count - 1) * spacing_mm
    return np.asarray(curve(np.interp(targets, arc, t)))


def dense(curve: Curve, t0: float, t1: float, count: int = 400_001) -> np.ndarray:
    return np.asarray(curve(np.linspace(t0, t1, count)))


def distance_to(reference: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Distance from each point to the dense reference polyline (nearest vertex, refined)."""
    tree = cKDTree(reference)
    _, index = tree.query(points)
    best = np.full(len(points), np.inf)
    for shift in (-1, 0):
        i0 = np.clip(index + shift, 0, len(reference) - 2)
        a, b = reference[i0], reference[i0 + 1]
        d = b - a
        u = np.clip(((points - a) * d).sum(axis=1) / np.maximum((d * d).sum(axis=1), 1e-300), 0, 1)
        best = np.minimum(best, np.linalg.norm(a + u[:, None] * d - points, axis=1))
    return best


def uniform_bspline(control: np.ndarray, closed: bool) -> tuple[BSpline, float, float]:
    """The uniform cubic B-spline of ``control`` (open: phantom-reflected ends).

    Returns (spline, t_start, t_end); control point i has its limit point at parameter i.
    """
    if closed:
        c = np.vstack([control[-1:], control, control[:2]])
        m = len(control)
        knots = np.arange(-3, m + 4, dtype=float)
        return BSpline(knots, c, 3), 0.0, float(m)
    c = np.vstack([2 * control[:1] - control[1:2], control, 2 * control[-1:] - control[-2:-1]])
    m = len(control)
    knots = np.arange(-3, m + 3, dtype=float)
    return BSpline(knots, c, 3), 0.0, float(m - 1)


def pipeline_stream(points: np.ndarray, *, closed: bool = False, feed_mm_min: float = 600.0,
                    **job: object):  # type: ignore[no-untyped-def]
    """The stream the pipeline walks for a point list (one window), as the CLI does."""
    from subtraj.core.toolpath import Run

    return stream_of(Run.from_points(points, closed=closed), feed_mm_min=feed_mm_min, **job)


def curve_options(paper_rule: bool = True, **changes: object):  # type: ignore[no-untyped-def]
    """Curve options for :func:`~subtraj.core.curves.build_curve` in a test: one level for all
    intervals of the non-uniform curve unless ``changes`` say otherwise, and the paper's level
    rule (every segment shorter than the chord) unless ``paper_rule`` is False; the tolerance
    and the chord are the call's."""
    from subtraj.core.job import CurveOptions

    changes.setdefault("adaptive", False)
    changes.setdefault("interp", "paper" if paper_rule else "exact")
    return CurveOptions(tolerance_mm=1.0, corner_angle_deg=180.0, **changes)  # type: ignore[arg-type]


def stream_of(run, source: str = "points", **job: object):  # type: ignore[no-untyped-def]
    """The one stream the pipeline walks for a run that fits in one window."""
    return stream_and_job(run, source, **job)[0]


def stream_and_job(run, source: str = "points", **options: object):  # type: ignore[no-untyped-def]
    """(stream, job): the one stream the pipeline walks for a run, and the job it used (the
    servo stream of a CSV table unless ``blocks`` says otherwise)."""
    from subtraj.core.job import make_job
    from subtraj.core.pipeline import Recorder, convert

    recorder = Recorder()
    options.setdefault("blocks", False)
    job = make_job(source, **options)  # type: ignore[arg-type]
    convert([run], job, recorder)
    assert len(recorder.streams) == 1
    return recorder.streams[0], job


_COEFF = st.floats(min_value=-0.4, max_value=0.4, allow_nan=False)


@st.composite
def smooth_points(draw: st.DrawFn, closed: bool | None = None) -> tuple[np.ndarray, bool]:
    """(points (N, 2), closed): a smooth curve (an ellipse-like base plus up to three drawn
    harmonics) sampled at drawn, unevenly spaced parameters.  Everything is drawn by
    hypothesis, so a failure shrinks to a simple curve."""
    is_closed = draw(st.booleans()) if closed is None else closed
    a = draw(st.floats(min_value=0.5, max_value=3.0))
    b = draw(st.floats(min_value=0.5, max_value=3.0))
    harmonics = draw(st.lists(st.tuples(st.integers(2, 5), _COEFF, _COEFF), max_size=3))
    count = draw(st.integers(min_value=6, max_value=60))
    jitter = draw(st.lists(st.floats(min_value=-0.3, max_value=0.3), min_size=count,
                           max_size=count))
    span = 2.0 * np.pi if is_closed else draw(st.floats(min_value=1.0, max_value=5.0))
    steps = count if is_closed else count - 1
    t = (np.arange(count) + np.asarray(jitter) * (np.arange(count) > 0)) * span / steps
    if not is_closed:
        t[-1] = span
    x, y = a * np.cos(t), b * np.sin(t)
    for k, cx, cy in harmonics:
        x = x + cx * np.cos(k * t)
        y = y + cy * np.sin(k * t)
    points = np.column_stack([x, y])
    ring = np.vstack([points, points[:1]]) if is_closed else points
    assume(np.linalg.norm(np.diff(ring, axis=0), axis=1).min() > 1e-3)
    return points, is_closed


class PieceCollector:
    """A pipeline sink that keeps the pieces (tests look at what a writer would get)."""

    def __init__(self) -> None:
        self.pieces: list = []
        self.runs = 0

    def verbatim(self, block) -> None:  # type: ignore[no-untyped-def]
        pass

    def run_start(self, run) -> None:  # type: ignore[no-untyped-def]
        self.runs += 1

    def piece(self, piece) -> None:  # type: ignore[no-untyped-def]
        """Chunks of one certified piece (one stream, joining end to start) are kept as one."""
        import dataclasses

        last = self.pieces[-1] if self.pieces else None
        if last is not None and last.stream is piece.stream and last.bound_mm == piece.bound_mm \
                and np.array_equal(last.points_mm[-1], piece.points_mm[0]):
            piece = dataclasses.replace(
                last, points_mm=np.vstack([last.points_mm, piece.points_mm[1:]]),
                feed_mm_min=np.concatenate([last.feed_mm_min, piece.feed_mm_min]))
            self.pieces[-1] = piece
            return
        self.pieces.append(piece)

    def run_end(self, run) -> None:  # type: ignore[no-untyped-def]
        pass


def pieces_of(run, source: str = "gcode", **job: object) -> list:  # type: ignore[no-untyped-def]
    """The certified pieces the pipeline gives for one run."""
    from subtraj.core.job import make_job
    from subtraj.core.pipeline import convert

    sink = PieceCollector()
    convert([run], make_job(source, **job), sink)  # type: ignore[arg-type]
    return sink.pieces


def windows_of(run, source: str = "points", **job: object) -> list:  # type: ignore[no-untyped-def]
    """The windows the prepare stage cuts one run into."""
    from subtraj.core.job import make_job
    from subtraj.core.prepare import Preparer, Window

    found = Preparer(make_job(source, **job)).windows([run])  # type: ignore[arg-type]
    return [w for w in found if isinstance(w, Window)]
