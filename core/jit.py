"""Compiled forms of the plain-Python kernels: the one place that decides whether a kernel runs
compiled, and in which form.

The kernels (the walk, the block planner, the band proof's nearest-segment search, the banded
elimination, the G-code lexer and formatter; :mod:`subtraj.core.kernel_table`) are plain
Python loops that numba compiles unchanged.  They come compiled in one of two forms:

* **ahead of time**: the package's build compiles them into the extension module
  ``subtraj.core._kernels`` (numba's ``pycc``; it needs neither numba nor LLVM at run time).
  Importing it takes about a millisecond, so every job runs compiled, small ones included.
  Each call's arguments are checked against the kernel's signature (:func:`checked`): a wrong
  dtype, rank or layout is a ``TypeError`` that names the parameter, never a wrong answer.
* **at run time**, where the build could not compile them (no C compiler):
  ``numba.njit(cache=True, nogil=True)``, with the machine code cached next to the installed
  module.  Importing numba and loading cached machine code cost about 0.5 s and 100 MiB, so
  small jobs then run the kernels as the plain Python they are written in and big ones
  compiled: the rule is :func:`use_compiled`, in servo steps (or the lines / rows of about
  one step each).  Once numba is loaded (a big input loads the kernels ahead in a thread:
  :func:`preload`), every kernel runs compiled.

Both forms and the plain Python give the same numbers (the same operations in the same order).
``SUBTRAJ_JIT=1`` forces the compiled kernels, ``SUBTRAJ_JIT=0`` the Python ones;
``SUBTRAJ_AOT=0`` ignores the ahead-of-time build (numba at run time).  :func:`kernel_form`
names the form a big job runs in (``subtraj --version`` shows it).
"""

from __future__ import annotations

import importlib
import os
import threading
from collections.abc import Callable
from functools import lru_cache
from typing import Any, Literal

import numpy as np

from subtraj.core.kernel_table import EXTENSION, KERNELS, export_name, with_helpers

__all__ = ["use_compiled", "compiled", "kernel_for", "preload", "loaded", "ahead_of_time",
           "checked", "kernel_form", "KernelForm", "JIT_MIN_STEPS"]

#: The forms the kernels run in: built ahead of time, compiled by numba at run time, or the
#: plain Python they are written in.
KernelForm = Literal["built", "jit", "python"]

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
    """True once compiled kernels are at hand in this process without a wait: built ahead of
    time, or numba and a kernel loaded."""
    return ahead_of_time() or _compile.cache_info().currsize > 0


def ahead_of_time() -> bool:
    """True where the kernels were built ahead of time (and ``SUBTRAJ_AOT`` is not ``0``)."""
    return bool(_built())


def kernel_form() -> KernelForm:
    """The form the kernels of a big job run in: 'built' (ahead of time, at the install),
    'jit' (numba compiles them at run time; small jobs run them as plain Python) or 'python'
    (``SUBTRAJ_JIT=0``, or numba cannot be imported).  Imports numba where not built."""
    if os.environ.get("SUBTRAJ_JIT", "") == "0":
        return "python"
    if ahead_of_time():
        return "built"
    try:
        import numba  # noqa: F401
    except Exception:  # noqa: BLE001 - missing, or broken (a numpy it does not support)
        return "python"
    return "jit"


def compiled(function: Callable[..., Any], *,
             check: bool = True) -> Callable[..., Any] | None:
    """The compiled form of a plain-Python kernel: built ahead of time, else numba's (loaded
    on first use), or None without numba.

    check : every call's arguments checked against the signature (:func:`checked`).  False
    gives the built function itself, for a hot caller that passes arrays it has just made
    with the dtype and layout the signature wants (numba's own form checks its types)."""
    built = _built().get((function.__module__, function.__name__))
    if built is not None:
        return built if check else built.__wrapped__  # type: ignore[attr-defined]
    with _LOADING:
        return _compile(function)


@lru_cache(maxsize=1)
def _built() -> dict[tuple[str, str], Callable[..., Any]]:
    """The ahead-of-time kernels by (module, function), checked (the built function itself
    is the wrapper's ``__wrapped__``); empty without the build."""
    if os.environ.get("SUBTRAJ_AOT", "") == "0":
        return {}
    try:
        extension = importlib.import_module(EXTENSION)
    except (ImportError, OSError):  # not built, or built for another numpy or machine
        return {}
    return {(module, function): checked(getattr(extension, export_name(module, function)),
                                         f"{module}.{function}", params)
            for module, function, _, params in KERNELS}


_DTYPES = {"f8": np.dtype(np.float64), "i8": np.dtype(np.int64), "u1": np.dtype(np.uint8)}
# (accepted types, refused subtypes) of each scalar parameter: an int takes no bool, a float
# takes an int
_SCALARS: dict[str, tuple[tuple[type, ...], tuple[type, ...]]] = {
    "b1": ((bool, np.bool_), ()),
    "i8": ((int, np.integer), (bool, np.bool_)),
    "f8": ((int, float, np.integer, np.floating), (bool, np.bool_)),
}
_SCALAR_NAMES = {"b1": "a bool", "i8": "an int", "f8": "a float"}


def checked(kernel: Callable[..., Any], name: str,
            params: tuple[str, ...]) -> Callable[..., Any]:
    """``kernel`` (a compiled function of fixed signature ``params``, in the notation of
    :mod:`subtraj.core.kernel_table`) behind a check of every argument: arrays of the dtype,
    rank and C layout it was built for, writable unless only read; ints, floats and bools for
    the scalars.  A compiled signature reads an array's memory as the layout it was built for,
    so a mismatch must stop here."""
    arrays = []
    scalars = []
    for index, param in enumerate(params):
        if "[" in param:
            dtype, rank = param.split("[")
            arrays.append((index, _DTYPES[dtype], int(rank[0]), not rank.endswith("r")))
        else:
            scalars.append((index, *_SCALARS[param], _SCALAR_NAMES[param]))

    ndarray = np.ndarray

    def run(*args: Any) -> Any:
        if len(args) != len(params):
            raise TypeError(f"{name} takes {len(params)} arguments, got {len(args)}")
        for index, dtype, rank, writes in arrays:
            value = args[index]
            if not (type(value) is ndarray or isinstance(value, ndarray)) or not (
                    value.dtype == dtype and value.ndim == rank
                    and ((flags := value.flags).c_contiguous
                         and (not writes or flags.writeable))):
                raise TypeError(f"{name}: argument {index} must be a C-contiguous "
                                f"{'writable ' if writes else ''}{rank}-D {dtype} array, got "
                                f"{_describe(value)}")
        for index, wanted, refused, kind in scalars:
            value = args[index]
            if not isinstance(value, wanted) or isinstance(value, refused):
                raise TypeError(f"{name}: argument {index} must be {kind}, "
                                f"got {type(value).__name__}")
        return kernel(*args)

    run.__wrapped__ = kernel  # type: ignore[attr-defined]
    run.__name__ = name.rsplit(".", 1)[-1]
    run.__qualname__ = name
    run.__doc__ = f"{name}, built ahead of time (arguments checked)."
    return run


def _describe(value: Any) -> str:
    if not isinstance(value, np.ndarray):
        return type(value).__name__
    layout = "C-contiguous" if value.flags.c_contiguous else "strided"
    access = "" if value.flags.writeable else "read-only "
    return f"a {layout} {access}{value.ndim}-D {value.dtype} array"


@lru_cache(maxsize=16)
def _compile(function: Callable[..., Any]) -> Callable[..., Any] | None:
    try:
        import numba
    except Exception:  # noqa: BLE001 - a dependency, but missing or broken: plain Python
        return None
    helper = numba.njit(cache=True, nogil=True)
    result: Callable[..., Any] = numba.njit(cache=True, nogil=True)(
        with_helpers(function, helper))  # type: ignore[arg-type]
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
