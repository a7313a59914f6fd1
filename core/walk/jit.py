"""Compiled forms of the plain-Python kernels (numba), loaded on first use: the one place that
decides whether a walk runs compiled.

Importing numba and loading cached machine code cost about 0.5 s and 100 MiB, most of a small
conversion, so small walks run the kernels as the plain Python they are written in, and long
walks compiled (``numba.njit(cache=True, nogil=True)``; the machine code is cached next to the
installed module).  Once the compiled kernels are loaded (a big input may load them ahead in
a thread: :func:`preload`), every walk uses them.  ``SUBTRAJ_JIT=1`` forces the compiled
kernels, ``SUBTRAJ_JIT=0`` the Python ones.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable
from functools import lru_cache
from typing import Any

import numpy as np

from subtraj.core.walk import kernel

__all__ = ["use_compiled", "compiled", "walk_function", "preload", "loaded", "JIT_MIN_STEPS"]

#: A walk of at least this many steps runs compiled (the Python kernel takes about 7 us a
#: step: 20,000 steps pay for loading the compiled one).
JIT_MIN_STEPS = 20_000

# one loader at a time: a walk that needs a kernel while preload() runs waits for it
_LOADING = threading.Lock()


def use_compiled(steps: int) -> bool:
    """Whether a walk of about ``steps`` steps should run compiled (the one rule)."""
    choice = os.environ.get("SUBTRAJ_JIT", "")
    if choice in ("0", "1"):
        return choice == "1"
    return steps >= JIT_MIN_STEPS or loaded()


def loaded() -> bool:
    """True once numba and the compiled walk are loaded in this process."""
    return _compile.cache_info().currsize > 0


def compiled(function: Callable[..., Any]) -> Callable[..., Any] | None:
    """The numba-compiled form of a plain-Python kernel, or None without numba."""
    with _LOADING:
        return _compile(function)


@lru_cache(maxsize=16)
def _compile(function: Callable[..., Any]) -> Callable[..., Any] | None:
    try:
        import numba
    except ImportError:  # pragma: no cover - numba is a dependency, but stay usable without
        return None
    result: Callable[..., Any] = numba.njit(cache=True, nogil=True)(function)
    return result


def walk_function(steps: int) -> Callable[..., Any]:
    """The walk kernel for a walk of about ``steps`` steps (compiled or plain Python)."""
    if use_compiled(steps):
        fast = compiled(kernel.walk)
        if fast is not None:
            return fast
    return kernel.walk


def preload() -> None:
    """Import numba and load the compiled walk's machine code now, with a walk of one step
    in two and three dimensions (the signatures conversions use)."""
    fast = compiled(kernel.walk)
    if fast is None:  # pragma: no cover - without numba
        return
    with _LOADING:
        for dim in (2, 3):
            x = np.zeros((2, dim))
            x[1, 0] = 1.0
            fast(x, np.array([0.0, 1.0]), np.full(2, 0.5), True, 0, 0.0, x[0].copy(),
                 kernel.empty_offsets(dim), False, 4, np.empty((4, dim)),
                 np.empty(4, dtype=np.int64), np.empty(4))
