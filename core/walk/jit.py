"""The walk's kernel, compiled or plain Python by the one rule of :mod:`subtraj.core.jit`.

:func:`walk_function` picks the kernel of a walk; :func:`warm_up` loads the compiled walk's
machine code (the program API preloads it with the G-code kernels, in a thread:
:func:`subtraj.core.jit.preload`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from subtraj.core import jit
from subtraj.core.jit import JIT_MIN_STEPS, ahead_of_time, compiled, loaded, use_compiled
from subtraj.core.walk import kernel

__all__ = ["use_compiled", "compiled", "walk_function", "warm_up", "loaded", "ahead_of_time",
           "JIT_MIN_STEPS"]


def walk_function(steps: int) -> Callable[..., Any]:
    """The walk kernel for a walk of about ``steps`` steps (compiled or plain Python)."""
    return jit.kernel_for(kernel.walk, steps)


def warm_up() -> None:
    """Load the compiled walk's machine code with a walk of one step in two and three
    dimensions (the signatures conversions use)."""
    fast = compiled(kernel.walk)
    if fast is None:  # pragma: no cover - without numba
        return
    for dim in (2, 3):
        x = np.zeros((2, dim))
        x[1, 0] = 1.0
        fast(x, np.array([0.0, 1.0]), np.full(2, 0.5), True, 0, 0.0, x[0].copy(),
             kernel.empty_offsets(dim), False, 4, np.empty((4, dim)),
             np.empty(4, dtype=np.int64), np.empty(4))
