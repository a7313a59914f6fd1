"""The spool that keeps a program's items between its scan and its conversion."""

from __future__ import annotations

import io
import os

import numpy as np
import pytest

from subtraj.cli import spool as spool_module
from subtraj.cli.spool import Spool
from subtraj.core.toolpath import Run
from subtraj.gcode.reader import read_gcode


def program(runs: int) -> bytes:
    """``runs`` runs of three feed moves, each after a rapid and between spindle lines."""
    lines = ["G21 G90", "S1000 M3"]
    for k in range(runs):
        lines += [f"G0 X{k}.000 Y0 Z1", "G1 Z0 F300", f"G1 X{k}.500 Y0.250",
                  f"G1 X{k}.750 Y0.100", "G0 Z1"]
    return ("\n".join([*lines, "M5", "M2"]) + "\n").encode("ascii")


def same(a: object, b: object) -> bool:
    if isinstance(a, Run) and isinstance(b, Run):
        return (np.array_equal(a.points_mm, b.points_mm) and np.array_equal(a.lines, b.lines)
                and a.feed_mm_min == b.feed_mm_min)
    return repr(a) == repr(b)  # a Verbatim's NaN position is not equal to itself


@pytest.mark.parametrize("runs, pickled", [(20, False), (1500, True)])
def test_items_come_back_in_order_read_only(runs: int, pickled: bool) -> None:
    items = list(read_gcode(io.BytesIO(program(runs)), name="p.ngc"))
    assert len(items) > spool_module.BATCH_ITEMS or not pickled
    with Spool() as kept:
        for item in items:
            kept.keep(item)
        back = list(kept.items())
        on_disk = os.fstat(kept._file.fileno()).st_size
    assert len(back) == len(items) and all(same(a, b) for a, b in zip(items, back, strict=True))
    assert (on_disk > 0) is pickled  # one batch's items never go to disk
    for run in (item for item in back if isinstance(item, Run)):
        assert not run.points_mm.flags.writeable and not run.lines.flags.writeable
