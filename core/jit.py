"""Compiled forms of the plain-Python kernels (numba), loaded on first use: the one place that
decides whether a kernel runs compiled.

The kernels (the walk, the NURBS walks, the G-code lexer and formatter) are plain Python loops
that numba compiles unchanged (``numba.njit(cache=True, nogil=True)``; the machine code is
cached next to the installed module).  Importing numba and loading cached machine code cost
about 0.5 s and 100 MiB, most of a small conversion, so small jobs run the kernels as the plain
Python they are written in and big ones compiled: the rule is :func:`use_compiled`, in servo
steps (or the lines / rows of about one step each).  Once numba is loaded (a big input loads
the kernels ahead in a thread: :func:`preload`), every kernel runs compiled.
``SUBTRAJ_JIT=1`` forces the compiled kernels, ``SUBTRAJ_JIT=0`` the Python ones.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable
from functools import lru_cache
from typing import Any

__all__ = ["use_compiled", "compiled", "kernel_for", "preload", "loaded", "JIT_MIN_STEPS"]

#: A job of at least this many steps runs compiled (the Python walk takes about 7 us a step,
#: the Python lexer 6-7 us a line: 20,000 pay for loading numba).
JIT_MIN_STEPS = 20_000

# one loader at a time: a kernel needed while preload() runs waits for it (re-entrant: a
# warm-up run by preload() takes it again through compiled())
_LOADING = threading.RLock()


def use_compiled(steps: int) -> bool:
    """Whether a job of about ``steps`` steps should run compiled (the one rule)."""
    choice = os.environ.get("SUBTRAJ_JIT", "")
    if choice in ("0", "1"):
        return choice == "1"
    return steps >= JIT_MIN_STEPS or loaded()


def loaded() -> bool:
    """True once numba and a compiled kernel are loaded in this process."""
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


def kernel_for(function: Callable[..., Any], steps: int) -> Callable[..., Any]:
    """``function`` compiled for a job of about ``steps`` steps by :func:`use_compiled`, else
    as it is (plain Python)."""
    if use_compiled(steps):
        fast = compiled(function)
        if fast is not None:
            return fast
    return function


def preload(*warm_ups: Callable[[], None]) -> None:
    """Import numba and load the compiled kernels now, in the order given: each warm-up calls
    its kernel's compiled form once with the argument types conversions use (the CLI runs this
    in a thread while it reads a big input).  A kernel asked for meanwhile waits for its
    warm-up."""
    for warm_up in warm_ups:
        with _LOADING:
            warm_up()
