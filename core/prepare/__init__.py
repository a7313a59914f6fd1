"""Prepare: a run's moves become windows of points to fit (arcs sampled, corners pinned,
spacing graded, long runs cut into overlapping windows); see :mod:`.windows`."""

from subtraj.core.prepare.windows import OVERLAP_POINTS, WINDOW_POINTS, Preparer, RunEnd, Window

__all__ = ["Preparer", "RunEnd", "Window", "WINDOW_POINTS", "OVERLAP_POINTS"]
