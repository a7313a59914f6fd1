"""Pure numerics of subtraj: numpy arrays in, numpy arrays out; no files, no terminals.

The product path is one pipeline (:mod:`subtraj.core.pipeline`), one stage per folder:
``prepare`` (arcs, corners, spacing, windows), ``curves`` (fit and subdivide), ``feed`` (the
feed limit), ``walk`` (fixed-chord sampling) and ``certify`` (the band proof); ``job`` holds
the one description of a conversion.  The paper's reproduction (``paper``: metrics, the
simulated machine, sweeps, the tensor M) and the NURBS baseline (``baseline``) sit on top.

The names below are loaded on first access (PEP 562), so that importing one submodule does not
import the whole pipeline.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from subtraj.core.curves import SubdividedCurve, build_curve
    from subtraj.core.errors import GeometryError, InputError, SubtrajError, UsageError
    from subtraj.core.job import Job, make_job
    from subtraj.core.pipeline import Sink, Summary, convert, curve_of
    from subtraj.core.stream import Piece, Stream
    from subtraj.core.toolpath import Run, Verbatim
    from subtraj.core.walk import Samples, StepSampler, sample_fixed_chord

_HOME = {
    "SubdividedCurve": "curves", "build_curve": "curves",
    "GeometryError": "errors", "InputError": "errors", "SubtrajError": "errors",
    "UsageError": "errors",
    "Job": "job", "make_job": "job",
    "Sink": "pipeline", "Summary": "pipeline", "convert": "pipeline", "curve_of": "pipeline",
    "Piece": "stream", "Stream": "stream",
    "Run": "toolpath", "Verbatim": "toolpath",
    "Samples": "walk", "StepSampler": "walk", "sample_fixed_chord": "walk",
}


def __getattr__(name: str) -> Any:
    home = _HOME.get(name)
    if home is None:
        raise AttributeError(f"module 'subtraj.core' has no attribute {name!r}")
    return getattr(importlib.import_module(f"subtraj.core.{home}"), name)


__all__ = [
    "GeometryError",
    "InputError",
    "Job",
    "Piece",
    "Run",
    "Samples",
    "Sink",
    "StepSampler",
    "Stream",
    "SubdividedCurve",
    "SubtrajError",
    "Summary",
    "UsageError",
    "Verbatim",
    "build_curve",
    "convert",
    "curve_of",
    "make_job",
    "sample_fixed_chord",
]
