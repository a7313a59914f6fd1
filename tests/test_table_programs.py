"""Property test: a servo table of a random G-code program (rapids, lines at several feeds,
arcs both ways, dwells, spindle lines) keeps every axis within the limits as the written rows
count it, from rest to rest; its rows stay within the band of the programmed path and the
path within the band of the rows; its events are the program's other lines, in order; and
every dwell is rows at rest for at least its time."""

from __future__ import annotations

import io
import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from subtraj.core.motion import axis_limits, limit_ratios
from subtraj.gcode.program import convert_text

BAND_MM = 0.01
VELOCITY, ACCEL, PERIOD = 80.0, 800.0, 0.001
POINT = st.tuples(st.integers(-2000, 2000), st.integers(-2000, 2000)).map(
    lambda p: np.array([p[0] / 100.0, p[1] / 100.0]))


@st.composite
def programs(draw: st.DrawFn) -> tuple[str, list[np.ndarray], list[str], list[float]]:
    """(program text, its path as dense polylines, its event lines, its dwells (s))."""
    lines = ["G21 G90 G17 G94"]
    events = [lines[0]]
    here = np.zeros(2)
    path: list[np.ndarray] = []
    dwells: list[float] = []
    for _ in range(draw(st.integers(2, 9))):
        kind = draw(st.sampled_from(["rapid", "line", "line", "arc", "dwell", "spindle"]))
        if kind == "dwell":
            seconds = draw(st.sampled_from([0.05, 0.2]))
            lines.append(f"G4 P{seconds:.2f}")
            dwells.append(seconds)
            events.append(lines[-1])
            continue
        if kind == "spindle":
            lines.append(draw(st.sampled_from(["M3 S10000", "M5", "M8", "M9"])))
            events.append(lines[-1])
            continue
        if kind == "arc":
            centre = here + draw(POINT) / 4.0
            radius = float(np.linalg.norm(here - centre))
            if radius < 0.2:
                continue
            start = math.atan2(here[1] - centre[1], here[0] - centre[0])
            sweep = draw(st.floats(0.3, 5.5)) * draw(st.sampled_from([-1.0, 1.0]))
            end = centre + radius * np.array([math.cos(start + sweep), math.sin(start + sweep)])
            end = np.round(end, 4)
            code = "G3" if sweep > 0 else "G2"
            feed = draw(st.sampled_from([300.0, 1200.0, 3000.0]))
            i, j = centre - here
            lines.append(f"{code} X{end[0]:.4f} Y{end[1]:.4f} I{i:.4f} J{j:.4f} F{feed:.1f}")
            # the arc as LinuxCNC moves it: about the centre, to the (rounded) end
            r0 = np.linalg.norm(here - centre)
            a0 = math.atan2(*(here - centre)[::-1])
            a1 = math.atan2(*(end - centre)[::-1])
            turn = (a1 - a0) % (2 * math.pi) if sweep > 0 else -((a0 - a1) % (2 * math.pi))
            t = np.linspace(0.0, 1.0, 1501)[:, None]
            r1 = np.linalg.norm(end - centre)
            radii = r0 + (r1 - r0) * t
            angles = a0 + turn * t
            path.append(centre + radii * np.hstack([np.cos(angles), np.sin(angles)]))
            here = end
            continue
        target = draw(POINT)
        if np.allclose(target, here):
            continue
        if kind == "rapid":
            lines.append(f"G0 X{target[0]:.2f} Y{target[1]:.2f}")
        else:
            feed = draw(st.sampled_from([300.0, 1200.0, 3000.0]))
            lines.append(f"G1 X{target[0]:.2f} Y{target[1]:.2f} F{feed:.1f}")
        path.append(here + np.linspace(0.0, 1.0, 1501)[:, None] * (target - here))
        here = target
    lines.append("M2")
    events.append("M2")
    return "\n".join(lines) + "\n", path, events, dwells


def _distance(points: np.ndarray, polyline: np.ndarray) -> np.ndarray:
    """(N,) each point's distance from the polyline (M, 2)."""
    keep = np.concatenate([[True], np.linalg.norm(np.diff(polyline, axis=0), axis=1) > 0])
    polyline = polyline[keep]
    if len(polyline) == 1:
        return np.linalg.norm(points - polyline[0], axis=1)
    a, b = polyline[None, :-1], polyline[None, 1:]
    ab = b - a
    out = []
    for lo in range(0, len(points), 128):
        p = points[lo:lo + 128, None]
        t = np.clip(((p - a) * ab).sum(-1) / (ab * ab).sum(-1), 0.0, 1.0)
        out.append(np.linalg.norm(p - (a + t[..., None] * ab), axis=-1).min(axis=1))
    return np.concatenate(out) if out else np.zeros(0)


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(programs())
def test_a_random_program_streams_within_the_limits_and_the_band(
        program: tuple[str, list[np.ndarray], list[str], list[float]]) -> None:
    text, path, events, dwells = program
    table = convert_text(text, kind="gcode", to="csv", tolerance_mm=BAND_MM,
                         max_velocity_mm_s=VELOCITY, max_accel_mm_s2=ACCEL)
    lines = table.splitlines()
    rows = np.loadtxt(io.StringIO(table), delimiter=",", skiprows=1, usecols=range(8),
                      ndmin=2)
    xy = rows[:, 1:3]
    decimals = len(lines[1].split(",")[1].split(".")[1])
    rounding = 0.5 * 10.0 ** -decimals * math.sqrt(2.0)
    assert limit_ratios(rows[:, 1:4], PERIOD, axis_limits(VELOCITY, ACCEL, axes=3)).within
    assert np.array_equal(xy[0], [0.0, 0.0])  # a homed machine, at rest
    written = [event for event in (_event(line) for line in lines[1:]) if event]
    assert " | ".join(written).split(" | ") == events
    if not path:
        return
    whole = np.vstack(path)
    assert _distance(xy, np.vstack([np.zeros((1, 2)), whole])).max() <= BAND_MM + rounding
    assert _distance(whole, xy).max() <= BAND_MM + rounding
    still = np.all(np.diff(xy, axis=0) == 0.0, axis=1)
    assert still.sum() * PERIOD >= sum(dwells) - 1e-9


def _event(line: str) -> str:
    """The event column of a table line (quoted, inner quotes doubled), '' where none."""
    parts = line.split(",", 9)
    if len(parts) < 10 or not parts[9]:
        return ""
    return parts[9][1:-1].replace('""', '"')
