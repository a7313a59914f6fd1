"""The compiled kernels: which plain-Python functions are built ahead of time into the extension
module ``subtraj.core._kernels`` (by ``setup.py``, with numba's ahead-of-time compiler), with
what signature each.  :mod:`subtraj.core.jit` checks every call's arguments against the same
table.  This module imports nothing, and every kernel's module imports only ``math``,
``typing`` and numpy, so that the build compiles them from the source tree.

A parameter is a scalar (``"i8"`` int64, ``"f8"`` float64, ``"b1"`` bool) or an array
``"<dtype>[<ndim>]"`` (``f8``, ``i8``, ``u1``), C-contiguous; a trailing ``r`` marks one the
kernel only reads (it may be read-only, as ``np.frombuffer`` of ``bytes`` is).
"""

from __future__ import annotations

__all__ = ["KERNELS", "EXTENSION", "export_name"]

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
     ("f8[2]r", "f8[1]r", "i8", "i8", "f8", "f8[2]", "i8[1]", "f8[1]")),
    ("subtraj.core.nearest_kernel", "nearest_loop", "none",
     ("f8[2]r", "f8[2]r", "i8[1]r", "i8", "f8[1]", "f8[1]")),
    ("subtraj.core.curves.blossom_kernel", "blossom_loop", "none",
     ("f8[1]r", "f8[2]r", "i8", "i8", "i8[2]", "f8[2]")),
    ("subtraj.core.curves.band_kernel", "band_eliminate", "boolean",
     ("i8", "i8", "f8[2]r", "f8[2]")),
    ("subtraj.gcode.format_kernel", "format_rows", "UniTuple(int64, 3)",
     ("f8[2]r", "i8[1]r", "i8[1]r", "u1[1]r", "i8[1]r", "u1[1]r", "i8[1]r", "i8[1]r", "u1[1]",
      "i8", "i8")),
)


def export_name(module: str, function: str) -> str:
    """The name of ``module.function``'s compiled form in the extension module."""
    return f"{module.rsplit('.', 1)[-1]}_{function}"
