"""The compiled kernels: which plain-Python functions are built ahead of time into the extension
module ``subtraj.core._kernels`` (by ``setup.py``, with numba's ahead-of-time compiler), with
what signature each.  :mod:`subtraj.core.jit` checks every call's arguments against the same
table.  This module imports only the standard library, and every kernel's module imports only
``math``, ``typing``, numpy and other kernels' modules (relatively), so that the build
compiles them from the source tree.  A kernel may call plain functions of the kernels' modules
(helpers): :func:`with_helpers` has them compiled too.

A parameter is a scalar (``"i8"`` int64, ``"f8"`` float64, ``"b1"`` bool) or an array
``"<dtype>[<ndim>]"`` (``f8``, ``i8``, ``u1``), C-contiguous; a trailing ``r`` marks one the
kernel only reads (it may be read-only, as ``np.frombuffer`` of ``bytes`` is).
"""

from __future__ import annotations

import types
from collections.abc import Callable
from typing import Any

__all__ = ["KERNELS", "EXTENSION", "export_name", "with_helpers"]

#: The extension module the build writes.
EXTENSION = "subtraj.core._kernels"

#: (module, function, numba result type, parameters) of each kernel.
KERNELS: tuple[tuple[str, str, str, tuple[str, ...]], ...] = (
    ("subtraj.gcode.lex_kernel", "lex", "UniTuple(int64, 4)",
     ("u1[1]r", "i8", "i8", "b1", "i8[2]", "i8[2]", "f8[1]", "i8[2]")),
    ("subtraj.core.walk.kernel", "walk", "Tuple((int64, boolean))",
     ("f8[2]r", "f8[1]r", "f8[1]r", "b1", "i8", "f8", "f8[1]r", "f8[2]r", "b1", "i8", "f8[2]",
      "i8[1]", "f8[1]")),
    ("subtraj.core.walk.blocks_kernel", "plan_blocks", "int64",
     ("f8[2]r", "f8[1]r", "i8", "i8", "f8", "f8[1]r", "f8[1]r", "f8", "f8[2]", "i8[1]",
      "f8[1]")),
    ("subtraj.core.walk.blocks_kernel", "plan_parts", "int64",
     ("f8[2]r", "f8[1]r", "i8", "i8", "i8", "i8", "f8", "f8[1]r", "f8[1]r", "f8", "f8[2]",
      "i8[1]", "f8[1]", "i8[1]")),
    ("subtraj.core.nearest_kernel", "nearest_loop", "none",
     ("f8[2]r", "f8[2]r", "i8[1]r", "i8", "f8[1]", "f8[1]")),
    ("subtraj.core.nearest_kernel", "chord_deviation_loop", "none",
     ("f8[2]r", "f8[2]r", "i8[1]r", "f8", "f8[1]")),
    ("subtraj.core.certify.pairs_kernel", "pair_bound", "float64",
     ("f8[1]r", "f8[1]r", "f8[1]r", "f8[1]r", "f8[1]")),
    ("subtraj.core.curves.blossom_kernel", "blossom_loop", "none",
     ("f8[1]r", "f8[2]r", "i8", "i8", "i8[2]", "f8[2]")),
    ("subtraj.core.curves.band_kernel", "band_eliminate", "boolean",
     ("i8", "i8", "f8[2]r", "f8[2]")),
    ("subtraj.core.curves.adaptive_kernel", "adaptive_loop", "UniTuple(int64, 2)",
     ("f8[1]r", "f8[2]r", "b1", "f8", "f8", "i8", "i8", "f8[1]", "f8[2]", "i8[1]", "i8[1]",
      "i8[1]", "u1[1]", "f8[1]", "f8[1]", "f8[2]", "f8[1]")),
    ("subtraj.core.curves.fit_kernel", "fit_open", "int64", ("f8[1]r", "f8[2]r", "f8[2]")),
    ("subtraj.core.prepare.spacing_kernel", "graded_loop", "int64",
     ("f8[2]r", "i8[1]r", "f8", "f8[2]", "i8[1]", "i8[1]")),
    ("subtraj.core.motion.topp_kernel", "topp_passes", "int64",
     ("f8[1]r", "f8[2]r", "f8[2]r", "f8[1]r", "f8[2]r", "f8", "f8", "f8[1]")),
    ("subtraj.core.walk.servo_kernel", "stream_walk", "UniTuple(int64, 2)",
     ("f8[2]r", "f8[1]r", "f8[1]r", "f8[1]r", "f8[1]r", "f8[1]r", "f8", "b1", "b1", "i8",
      "f8", "f8[1]r", "i8", "f8[2]", "i8[1]", "f8[1]")),
    ("subtraj.gcode.format_kernel", "format_rows", "UniTuple(int64, 3)",
     ("f8[2]r", "i8[1]r", "i8[1]r", "u1[1]r", "i8[1]r", "u1[1]r", "i8[1]r", "i8[1]r", "u1[1]",
      "i8", "i8")),
    ("subtraj.core.batch.prepare_kernel", "prepare_windows", "int64",
     ("f8[2]r", "i8[1]r", "i8[2]r", "f8", "b1", "f8", "f8", "i8", "i8", "i8", "f8[2]", "i8[1]",
      "i8[2]", "i8[1]")),
    ("subtraj.core.batch.certify_kernel", "certify_windows", "int64",
     ("f8[2]r", "i8[1]r", "i8[2]r", "f8[2]r", "f8[1]r", "i8", "f8[2]", "i8[2]", "f8[2]",
      "i8[1]", "i8[1]")),
    ("subtraj.gcode.table_kernel", "write_table", "UniTuple(int64, 2)",
     ("f8[2]r", "i8[1]r", "i8[1]r", "i8[1]r", "f8[1]r", "i8[1]r", "f8[1]r", "u1[2]r", "i8[2]r",
      "i8[1]r", "i8[1]r", "i8[1]r", "i8[1]r", "u1[1]r", "u1[1]r", "i8[1]r", "i8[1]", "u1[1]")),
)


def export_name(module: str, function: str) -> str:
    """The name of ``module.function``'s compiled form in the extension module."""
    return f"{module.rsplit('.', 1)[-1]}_{function}"


def with_helpers(function: types.FunctionType,
                 compile_helper: Callable[[Any], Any]) -> types.FunctionType:
    """``function`` with every plain function it calls from a kernels' module (a global from
    subtraj, such as ``blossom_row``) replaced by ``compile_helper`` of it, helpers of
    helpers first: numba compiles a call only to a compiled function.  The module itself is
    left as it is (its plain-Python kernels keep calling the plain helpers)."""
    namespace = function.__globals__
    helpers = {}
    for name in function.__code__.co_names:
        helper = namespace.get(name)
        if (isinstance(helper, types.FunctionType) and helper is not function
                and "subtraj" in helper.__module__.split(".")):  # not numpy's own
            helpers[name] = compile_helper(with_helpers(helper, compile_helper))
    if not helpers:
        return function
    return types.FunctionType(function.__code__, {**namespace, **helpers}, function.__name__,
                              function.__defaults__, function.__closure__)
