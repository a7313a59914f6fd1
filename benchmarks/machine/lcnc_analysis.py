"""Recordings of LinuxCNC runs: what the machine did, and how far it strayed from a program.

A *recording* is one row per servo period of a run on LinuxCNC's real trajectory planner
(made by ``lcnc_runner.py``): the commanded position (x, y, z in mm, machine coordinates),
the planner's tangential velocity and the requested (programmed) velocity of the current
segment (mm/s), the program line and the motion type (1 rapid, 2 feed, 3 arc; a blend arc
carries the type of the segment it leaves).

* :class:`Recording` -- the samples, saved as a compressed ``.npz`` (numpy only).
* :func:`timing_metrics` -- cycle time, cutting time and feed, stops (numpy only; the runner
  calls it under /usr/bin/python3).
* :func:`program_path` -- a program's feed path (G1/G2/G3, arcs sampled to 0.05 µm), read
  with subtraj's own G-code interpreter (so: the project venv only).
* :func:`deviation` -- the largest distance of a cutting sample from the nearest point of a
  feed path (exact nearest-point search on a uniform grid, numpy only).

Usable from the project venv (``sys.path.insert(0, "benchmarks/machine")``) and from
/usr/bin/python3 (everything but :func:`program_path`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # subtraj is there in the venv only
    from subtraj.gcode.events import Plane
    from subtraj.gcode.lexer import Block
    from subtraj.gcode.machine import Machine

__all__ = ["Recording", "FeedPath", "timing_metrics", "program_path", "deviation",
           "STOP_SPEED_MM_S", "CUT_TYPES"]

#: Slower than this (mm/s = 60 mm/min), a cutting tool counts as stopped.
STOP_SPEED_MM_S = 1.0
#: A period in which the commanded position moves by more than this (mm) is "moving".
MOVE_EPS_MM = 1e-7
#: motion.motion-type values of cutting moves (2 feed, 3 arc; blend arcs inherit the type).
CUT_TYPES = (2, 3)
#: Arcs of the feed path are sampled to chords within this distance of the arc (mm).
ARC_SAMPLING_MM = 5e-5


@dataclass
class Recording:
    """One row per servo period: ``pos`` (N, 3) mm; ``tp_vel``, ``req_vel`` (N,) mm/s;
    ``line`` (N,) program line; ``mtype`` (N,) motion type; ``tag`` (N,) sample number
    (consecutive unless the sampler's FIFO overran)."""

    period_s: float
    pos: np.ndarray
    tp_vel: np.ndarray
    req_vel: np.ndarray
    line: np.ndarray
    mtype: np.ndarray
    tag: np.ndarray

    def save(self, path: str | Path) -> None:
        np.savez_compressed(
            str(path), period_s=np.array(self.period_s), pos=self.pos, tp_vel=self.tp_vel,
            req_vel=self.req_vel, line=self.line.astype(np.int32),
            mtype=self.mtype.astype(np.int8), tag=self.tag.astype(np.int64))

    @classmethod
    def load(cls, path: str | Path) -> Recording:
        with np.load(str(path)) as data:
            return cls(float(data["period_s"]), data["pos"], data["tp_vel"], data["req_vel"],
                       data["line"], data["mtype"], data["tag"])

    @classmethod
    def from_halsampler(cls, path: str | Path, period_s: float) -> Recording:
        """Rows of ``halsampler -t`` with the runner's columns: tag x y z tp_vel req_vel line
        mtype (a last, partial row is dropped)."""
        rows = []
        with open(path) as fh:
            for text in fh:
                parts = text.split()
                if len(parts) == 8:
                    rows.append(parts)
        table = np.array(rows, dtype=np.float64).reshape(-1, 8)
        return cls(period_s, table[:, 1:4].copy(), table[:, 4].copy(), table[:, 5].copy(),
                   table[:, 6].astype(np.int32), table[:, 7].astype(np.int8),
                   table[:, 0].astype(np.int64))

    # ------------------------------------------------------------ derived per sample
    def steps(self) -> np.ndarray:
        """(N,) distance moved in each period (0 for the first)."""
        out = np.zeros(len(self.pos))
        if len(self.pos) > 1:
            out[1:] = np.sqrt((np.diff(self.pos, axis=0) ** 2).sum(axis=1))
        return out

    def moving(self) -> np.ndarray:
        return self.steps() > MOVE_EPS_MM

    def cutting(self) -> np.ndarray:
        """(N,) bool: the tool moved in this period, on a feed or arc move."""
        return self.moving() & np.isin(self.mtype, CUT_TYPES)


def timing_metrics(rec: Recording, max_vel_mm_s: float) -> dict[str, object]:
    """What the run took: times in s, feeds in mm/min, shares in [0, 1].

    cycle_time_s : first to last period in which the tool moved.  standstill_time_s : the
        periods in between without motion (sync points: M-codes, G43, dwell, ...; their
        length depends on when task gets to the next command, +-1 ms from run to run).
    cut_time_s, cut_length_mm, mean_cut_feed_mm_min : periods moving on feed/arc moves.
    below95_share : share of the cutting periods slower than 95 % of the programmed feed
        (the segment's requested velocity, capped at the machine's max velocity); the
        acceleration ramps at the starts and ends of cuts count too.
    max_cut_feed_mm_min, programmed_feed_max_mm_min : the largest of each while cutting.
    stops_in_cut : runs of periods slower than STOP_SPEED_MM_S with cutting on both sides.
    """
    steps = rec.steps()
    period = rec.period_s
    speed = steps / period
    moving = steps > MOVE_EPS_MM
    cutting = moving & np.isin(rec.mtype, CUT_TYPES)
    out: dict[str, object] = {"samples": int(len(steps)), "servo_period_s": period}
    gaps = int(np.count_nonzero(np.diff(rec.tag) != 1)) if len(rec.tag) > 1 else 0
    out["sample_gaps"] = gaps
    index = np.flatnonzero(moving)
    if not len(index):
        out["cycle_time_s"] = 0.0
        return out
    first, last = int(index[0]), int(index[-1])
    out["cycle_time_s"] = round((last - first + 1) * period, 9)
    out["path_length_mm"] = float(steps[first:last + 1].sum())
    out["rapid_time_s"] = round(int(np.count_nonzero(moving & (rec.mtype == 1))) * period, 9)
    out["standstill_time_s"] = round(
        int(np.count_nonzero(~moving[first:last + 1])) * period, 9)
    cut_n = int(np.count_nonzero(cutting))
    out["cut_time_s"] = round(cut_n * period, 9)
    cut_length = float(steps[cutting].sum())
    out["cut_length_mm"] = cut_length
    if cut_n:
        out["mean_cut_feed_mm_min"] = cut_length / (cut_n * period) * 60.0
        # the requested-velocity pin changes one period before the line and type pins do at
        # a segment change: the smaller of this and the previous period's value is taken
        req = np.minimum(rec.req_vel, np.concatenate([rec.req_vel[:1], rec.req_vel[:-1]]))
        programmed = np.minimum(req[cutting], max_vel_mm_s)
        slow = speed[cutting] < 0.95 * programmed
        out["below95_share"] = float(np.count_nonzero(slow) / cut_n)
        out["max_cut_feed_mm_min"] = float(speed[cutting].max() * 60.0)
        out["programmed_feed_max_mm_min"] = float(programmed.max() * 60.0)
    out["stops_in_cut"] = _stops_in_cut(speed, cutting, first, last)
    return out


def _stops_in_cut(speed: np.ndarray, cutting: np.ndarray, first: int, last: int) -> int:
    slow = speed[first:last + 1] < STOP_SPEED_MM_S
    cut = cutting[first:last + 1]
    # runs of slow periods: starts where slow begins, ends where it ends
    edges = np.diff(np.concatenate([[0], slow.astype(np.int8), [0]]))
    starts = np.flatnonzero(edges == 1)
    ends = np.flatnonzero(edges == -1)  # one past the run
    inside = (starts > 0) & (ends < len(slow))
    starts, ends = starts[inside], ends[inside]
    return int(np.count_nonzero(cut[starts - 1] & cut[ends]))


# ------------------------------------------------------------------------ feed path
@dataclass
class FeedPath:
    """A program's feed moves as chords: segments ``a[i] -> b[i]`` (M, 3) mm, from program
    line ``line[i]``; ``unmodelled`` lines where program coordinates stop being machine
    coordinates (G92, G52, G10 L2/L20) or whose arc's centre rs274ngc would refuse."""

    a: np.ndarray
    b: np.ndarray
    line: np.ndarray
    unmodelled: list[int] = field(default_factory=list)
    arc_error_mm: float = 0.0


def program_path(program: str | Path, start_mm: tuple[float, float, float] = (0.0, 0.0, 0.0)
                 ) -> FeedPath:
    """The feed path (G1/G2/G3) of a G-code program as LinuxCNC runs it in the runner's
    machine: machine coordinates = program coordinates (fresh parameter file: every work
    offset, G92 and the G28/G30 positions are 0; tool table lengths 0), starting at
    ``start_mm``.

    The program is read by subtraj's interpreter (``subtraj.gcode.machine``).  Where it says
    a position is unknown (start of program, tool change, G43, a coordinate-system change, ...)
    the axis stays where it was, in that machine; after G28/G30 the moved axes are at 0; an
    axis named on such a line gets the named value (G53 and G90: value, G91: old + value).
    An arc on a line with other words (a plane or M word, ...: not a feed event for the
    interpreter) gets its centre from the line's words, from the resolved start.
    """
    from subtraj.core.prepare.arcs import ArcMove, sample_arc
    from subtraj.gcode.codes import PLANE_AXES
    from subtraj.gcode.events import Feed
    from subtraj.gcode.lexer import tokenize
    from subtraj.gcode.machine import MM_PER_INCH, Machine

    path = Path(program)
    machine = Machine(path.name)
    known = np.array(start_mm, dtype=np.float64)
    a_list: list[np.ndarray] = []
    b_list: list[np.ndarray] = []
    lines: list[int] = []
    unmodelled: list[int] = []
    arc_error = 0.0

    def add_arc(start: np.ndarray, end: np.ndarray, centre: np.ndarray, plane: Plane,
                clockwise: bool, turns: int, number: int) -> None:
        nonlocal arc_error
        pts, err = sample_arc(ArcMove(start, end, centre, PLANE_AXES[plane], clockwise, turns),
                              max_error_mm=ARC_SAMPLING_MM)
        arc_error = max(arc_error, err)
        chain = np.vstack([start[None, :], pts])
        a_list.append(chain[:-1])
        b_list.append(chain[1:])
        lines.extend([number] * len(pts))

    with open(path, encoding="latin-1", newline="") as fh:
        text_lines = fh.read().splitlines()
    for number, raw in enumerate(text_lines, start=1):
        event = machine.line(raw, number)
        if isinstance(event, Feed):
            start = _fill(event.start_mm, known)
            end = _fill(event.end_mm, known)
            if event.kind == "line":
                a_list.append(start[None, :])
                b_list.append(end[None, :])
                lines.append(number)
            else:
                assert event.centre_mm is not None
                add_arc(start, end, _fill(event.centre_mm, known), event.modal.plane,
                        event.clockwise, event.turns, number)
            known = end
            continue
        position = np.asarray(event.position_mm, dtype=np.float64)
        if not event.motion and not np.isnan(position).any():
            known = position.copy()
            continue
        block = tokenize(event.text, name=path.name, line=number)
        scale = MM_PER_INCH if event.modal.units == "G20" else 1.0
        new = position.copy()
        homed = 280 in block.g or 300 in block.g
        if 920 in block.g or 520 in block.g or (100 in block.g and block.words.get("L") in
                                                 (2.0, 20.0)):
            unmodelled.append(number)  # program coordinates no longer machine coordinates
        for axis, letter in enumerate("XYZ"):
            if not math.isnan(new[axis]):
                continue
            if homed and (letter in block.words or not any(k in block.words for k in "XYZ")):
                new[axis] = 0.0
            elif letter in block.words and event.motion and not homed:
                value = block.words[letter] * scale
                incremental = event.modal.distance == "G91" and 530 not in block.g
                new[axis] = known[axis] + value if incremental else value
            else:
                new[axis] = known[axis]
        if event.motion and machine.motion in (20, 30) and not homed:
            # an arc on a line with other words (``g17 g02 i.5 j.5``, ``N10 G2 ... M8``): the
            # interpreter does not hand it out as a Feed, so its centre is found here
            arc = _verbatim_arc(machine, block, known, new)
            if arc is None:
                unmodelled.append(number)
            else:
                add_arc(known, new, arc[0], machine.plane, machine.motion == 20, arc[1],
                        number)
        elif event.motion and machine.motion == 10 and not homed:
            a_list.append(known[None, :].copy())
            b_list.append(new[None, :].copy())
            lines.append(number)
        known = new
    if a_list:
        a = np.vstack(a_list)
        b = np.vstack(b_list)
    else:
        a = b = np.zeros((0, 3))
    return FeedPath(a, b, np.array(lines, dtype=np.int64), unmodelled, arc_error)


def _verbatim_arc(machine: Machine, block: Block, start: np.ndarray, end: np.ndarray
                  ) -> tuple[np.ndarray, int] | None:
    """The centre (3,) mm and the turns of the arc of a line the interpreter has just read
    (``machine`` after the line: plane, units, G90.1/G91.1 as the arc ran), from ``start``
    to ``end`` (mm, known); None where rs274ngc would refuse it."""
    from subtraj.gcode.arc_centres import ArcProblem
    from subtraj.gcode.codes import PLANE_AXES, PLANE_OFFSETS

    words = block.words
    first, second, normal = PLANE_AXES[machine.plane]
    off1, off2, _ = PLANE_OFFSETS[machine.plane]
    s1, s2, e1, e2 = start[first], start[second], end[first], end[second]
    try:
        if "R" in words:
            c1, c2 = machine.arc_r(s1, s2, e1, e2, words["R"] * machine.scale,
                                   machine.motion == 20)
        else:
            c1, c2 = machine.arc_ijk(s1, s2, e1, e2, words.get(off1, 0.0) * machine.scale,
                                     words.get(off2, 0.0) * machine.scale)
    except ArcProblem:
        return None
    centre = np.empty(3)
    centre[first], centre[second], centre[normal] = c1, c2, start[normal]
    return centre, round(words.get("P", 1.0))


def _fill(value: np.ndarray, known: np.ndarray) -> np.ndarray:
    out = np.array(value, dtype=np.float64)
    unknown = np.isnan(out)
    out[unknown] = known[unknown]
    return out


# ------------------------------------------------------------------------- deviation
def deviation(rec: Recording, path: FeedPath, *, mask: np.ndarray | None = None
              ) -> dict[str, object]:
    """Distance of the cutting samples (or those in ``mask``) from the nearest point of the
    feed path: max, p99, rms (mm) and where the max is (time from the first sample, program
    line, position).  Exact for the chords (to float rounding); the chords are within
    ``path.arc_error_mm`` of the arcs."""
    chosen = rec.cutting() if mask is None else mask
    index = np.flatnonzero(chosen)
    out: dict[str, object] = {"samples": int(len(index))}
    if not len(index):
        return out
    if not len(path.a):
        out["dev_max_mm"] = math.inf
        return out
    dist = nearest_distances(rec.pos[index], path.a, path.b)
    worst = int(np.argmax(dist))
    at = int(index[worst])
    out.update(
        dev_max_mm=float(dist[worst]),
        dev_p99_mm=float(np.percentile(dist, 99)),
        dev_rms_mm=float(np.sqrt(np.mean(dist ** 2))),
        dev_max_at={"sample": at, "line": int(rec.line[at]),
                    "pos": [round(float(c), 6) for c in rec.pos[at]]},
    )
    return out


def nearest_distances(points: np.ndarray, a: np.ndarray, b: np.ndarray,
                      cell_mm: float = 0.2) -> np.ndarray:
    """(n,) distance of every point to the nearest of the segments a[i] -> b[i].

    The segments are cut into pieces no longer than the grid cell h and each piece is filed
    under the cell of its midpoint.  A point whose nearest candidate in the 27 cells around
    it is within h/2 is exact (any nearer piece has its midpoint within h of the point);
    the others are looked up again on a grid 8x coarser, and so on.
    """
    pa, pb = _pieces(a, b, cell_mm)
    result = np.full(len(points), np.inf)
    todo = np.arange(len(points))
    h = cell_mm
    span = float(np.ptp(np.vstack([pa, pb, points]), axis=0).max()) if len(points) else 0.0
    while len(todo):
        if h > 4.0 * span + 1.0:  # one cell holds everything: brute force what is left
            result[todo] = _brute(points[todo], pa, pb)
            break
        found = _grid_query(points[todo], pa, pb, h)
        result[todo] = np.minimum(result[todo], found)
        todo = todo[~(result[todo] <= h / 2.0)]
        h *= 8.0
    return result


def _pieces(a: np.ndarray, b: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    length = np.sqrt(((b - a) ** 2).sum(axis=1))
    count = np.maximum(1, np.ceil(length / h).astype(np.int64))
    owner = np.repeat(np.arange(len(a)), count)
    first = np.cumsum(count) - count
    k = np.arange(len(owner)) - np.repeat(first, count)
    n = count[owner].astype(np.float64)
    d = b[owner] - a[owner]
    return a[owner] + d * (k / n)[:, None], a[owner] + d * ((k + 1) / n)[:, None]


_OFFSETS = np.array([(i, j, k) for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1)],
                    dtype=np.int64)
_SHIFT = np.int64(1 << 20)


def _keys(cells: np.ndarray) -> np.ndarray:
    c = cells + (_SHIFT >> 1)
    return (c[..., 0] * _SHIFT + c[..., 1]) * _SHIFT + c[..., 2]


def _grid_query(points: np.ndarray, pa: np.ndarray, pb: np.ndarray, h: float,
                max_pairs: int = 1 << 20) -> np.ndarray:
    """Nearest distance among the pieces filed in the 27 cells around each point (inf if
    none)."""
    mid_keys = _keys(np.floor((pa + pb) / (2.0 * h)).astype(np.int64))
    order = np.argsort(mid_keys, kind="stable")
    uniq, starts, counts = np.unique(mid_keys[order], return_index=True, return_counts=True)
    keys = _keys(np.floor(points / h).astype(np.int64)[:, None, :] + _OFFSETS[None, :, :])
    slot = np.minimum(np.searchsorted(uniq, keys), len(uniq) - 1)
    hit = uniq[slot] == keys  # (n, 27)
    per_point = np.where(hit, counts[slot], 0).sum(axis=1)
    out = np.full(len(points), np.inf)
    bounds = np.cumsum(per_point)
    lo = 0
    while lo < len(points):
        # as many points as keep the candidate pairs under max_pairs (at least one)
        base = bounds[lo - 1] if lo else 0
        hi = max(lo + 1, int(np.searchsorted(bounds, base + max_pairs, side="right")))
        owner, which = np.nonzero(hit[lo:hi])
        s = starts[slot[lo:hi][owner, which]]
        n = counts[slot[lo:hi][owner, which]]
        total = int(n.sum())
        if total:
            rep_owner = np.repeat(owner, n)
            offs = np.arange(total) - np.repeat(np.cumsum(n) - n, n)
            piece = order[np.repeat(s, n) + offs]
            d = _seg_dist(points[lo:hi][rep_owner], pa[piece], pb[piece])
            best = np.full(hi - lo, np.inf)
            np.minimum.at(best, rep_owner, d)
            out[lo:hi] = best
        lo = hi
    return out


def _brute(points: np.ndarray, pa: np.ndarray, pb: np.ndarray) -> np.ndarray:
    out = np.empty(len(points))
    for i, p in enumerate(points):
        out[i] = _seg_dist(np.broadcast_to(p, pa.shape), pa, pb).min()
    return out


def _seg_dist(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise distance of p[i] from the segment a[i] -> b[i]."""
    d = b - a
    dd = (d * d).sum(axis=1)
    t = ((p - a) * d).sum(axis=1) / np.where(dd > 0.0, dd, 1.0)
    t = np.clip(t, 0.0, 1.0)
    q = a + t[:, None] * d
    return np.sqrt(((p - q) ** 2).sum(axis=1))
