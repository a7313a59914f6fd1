"""The language a program is read in: its code tables and which handler runs each code.

A :class:`Dialect` owns the modal group of every G and M code it knows (codes in tenths:
``G59.1`` is 591), the codes it refuses and why, and its handler registry: the name of the
:class:`~subtraj.gcode.machine.Machine` method that runs each motion code and each non-modal
code (``cmd_G1``, dispatched by table as klippy does).  :data:`RS274NGC` is LinuxCNC 2.9's.
A dialect that reads more (or less) is this one :meth:`~Dialect.extended` with its own codes
and handlers: a Machine subclass adds the ``cmd_*`` methods that they name.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from types import MappingProxyType

from subtraj.gcode.codes import CYCLES, G_GROUP, M_GROUP, REFUSED_G, REFUSED_M
from subtraj.gcode.nurbs import NURBS, NURBS_END

__all__ = ["Dialect", "RS274NGC"]


def _frozen(table: Mapping[int, object]) -> Mapping[int, object]:
    return MappingProxyType(dict(table))


@dataclass(frozen=True)
class Dialect:
    """A G-code language (see the module docstring).

    name : for messages.  g_groups, m_groups : code -> modal group (0: non-modal G codes).
    refused_g, refused_m : code -> why it is refused (any other unknown code is unknown).
    motion, nonmodal : code -> the name of the Machine method that runs it.
    """

    name: str
    g_groups: Mapping[int, int]
    m_groups: Mapping[int, int]
    refused_g: Mapping[int, str] = field(default_factory=dict)
    refused_m: Mapping[int, str] = field(default_factory=dict)
    motion: Mapping[int, str] = field(default_factory=dict)
    nonmodal: Mapping[int, str] = field(default_factory=dict)

    def extended(self, name: str, **tables: Mapping[int, object]) -> Dialect:
        """This dialect with the entries of ``tables`` (keyword: a field above) added to its
        own, e.g. ``extended("mine", g_groups={52: 1}, motion={52: "cmd_G5_2"})``; a code
        added to a group is no longer refused."""
        merged: dict[str, Mapping[int, object]] = {}
        for key, table in tables.items():
            merged[key] = _frozen({**getattr(self, key), **table})
        refused_g = {code: why for code, why in self.refused_g.items()
                     if code not in tables.get("g_groups", {})}
        refused_m = {code: why for code, why in self.refused_m.items()
                     if code not in tables.get("m_groups", {})}
        merged.setdefault("refused_g", _frozen(refused_g))
        merged.setdefault("refused_m", _frozen(refused_m))
        return replace(self, name=name, **merged)  # type: ignore[arg-type]


#: LinuxCNC 2.9's rs274ngc, as far as subtraj reads it (see :mod:`subtraj.gcode.codes`).
RS274NGC = Dialect(
    name="rs274ngc",
    g_groups=MappingProxyType(G_GROUP),
    m_groups=MappingProxyType(M_GROUP),
    refused_g=MappingProxyType(REFUSED_G),
    refused_m=MappingProxyType(REFUSED_M),
    motion=MappingProxyType({
        0: "cmd_G0", 10: "cmd_G1", 20: "cmd_G2", 30: "cmd_G3",
        382: "cmd_G38", 383: "cmd_G38", 384: "cmd_G38", 385: "cmd_G38",
        800: "cmd_G80", **{code: "cmd_cycle" for code in CYCLES},
        NURBS: "cmd_G5_2",
    }),
    nonmodal=MappingProxyType({
        40: "cmd_G4", 100: "cmd_G10", 280: "cmd_G28", 300: "cmd_G28",
        281: "cmd_nothing", 301: "cmd_nothing", 520: "cmd_G52", 530: "cmd_nothing",
        920: "cmd_G92", 921: "cmd_forget", 922: "cmd_forget", 923: "cmd_forget",
        NURBS_END: "cmd_G5_3",
    }),
)
