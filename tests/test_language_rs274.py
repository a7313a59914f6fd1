"""The language against LinuxCNC's own interpreter (``rs274``): programs with parameters,
expressions, O-word blocks, polar words and NURBS blocks run through both, and

* every move LinuxCNC makes (its canonical STRAIGHT_TRAVERSE, STRAIGHT_FEED and ARC_FEED
  calls, loops and calls unrolled) ends where subtraj's interpreter says it ends;
* a program LinuxCNC refuses is refused, at the same line, and one it runs is not;
* a converted program reads under rs274 with the same non-motion calls and rapids and a
  feed path within the band (the checks of tests/test_rs274.py).

Hand-written cases for each construct, and random programs (hypothesis).
"""

from __future__ import annotations

import math
import os
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from test_rs274 import RS274, _convert, _one_way, needs_rs274, parse_canon, run_rs274

from subtraj.core.errors import InputError
from subtraj.gcode.codes import CYCLES
from subtraj.gcode.interpreter import interpret
from subtraj.gcode.lexer import Block
from subtraj.gcode.machine import Machine

_CALL = re.compile(r"^\s*\d+\s+N(\S+)\s+(STRAIGHT_FEED|STRAIGHT_TRAVERSE|ARC_FEED|"
                   r"NURBS_FEED)\((.*)\)")
_PLANE = re.compile(r"SELECT_PLANE\(CANON_PLANE_(\w+)\)")
_ORDER = {"XY": (0, 1, 2), "XZ": (2, 0, 1), "YZ": (1, 2, 0)}
Move = tuple[float, float, float] | None  # None: a NURBS curve (rs274 prints no end)


def linuxcnc(tmp_path: Path, lines: list[str]
             ) -> tuple[list[tuple[int, Move]], int | None, str]:
    """rs274's moves (their lines, and where they end: program units), and the line it
    refuses the program at (N numbers name the lines), with its message."""
    assert RS274 is not None
    numbered = [(f"/N{index} {line[1:]}" if line.startswith("/") else f"N{index} {line}")
                if line.strip() else line for index, line in enumerate(lines, start=1)]
    path = tmp_path / "p.ngc"
    path.write_text("\n".join(numbered) + "\n", encoding="latin-1")
    home = tmp_path / "home"
    home.mkdir(exist_ok=True)
    done = subprocess.run([RS274, "-g", str(path)], capture_output=True, text=True,
                          stdin=subprocess.DEVNULL, timeout=120, encoding="latin-1",
                          env={**os.environ, "HOME": str(home)}, cwd=str(home))
    moves: list[tuple[int, Move]] = []
    plane = "XY"
    for row in done.stdout.splitlines():
        found = _PLANE.search(row)
        if found:
            plane = found.group(1)
        call = _CALL.match(row)
        if call is None:
            continue
        number = int(call.group(1)) if call.group(1).isdigit() else 0
        if call.group(2) == "NURBS_FEED":
            moves.append((number, None))
            continue
        args = [float(a) for a in re.split(r"[,\s]+", call.group(3)) if a]
        if call.group(2) == "ARC_FEED":
            end = [0.0, 0.0, 0.0]
            first, second, normal = _ORDER[plane]
            end[first], end[second], end[normal] = args[0], args[1], args[5]
            moves.append((number, (end[0], end[1], end[2])))
        else:
            moves.append((number, (args[0], args[1], args[2])))
    report = [row.strip() for row in done.stderr.splitlines()
              if row.strip() and row.strip() != "executing"]
    line = None
    if report:
        where = re.match(r"/?N(\d+)\b", report[-1])
        line = int(where.group(1)) if where else len(lines)
    return moves, line, " ".join(report)


class _Recording(Machine):
    """The interpreter, noting where each move it runs ends (program units), and which
    lines ran canned cycles (one move here, several in rs274)."""

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self.moves: list[tuple[int, Move]] = []
        self.cycles: set[int] = set()

    def step(self, block: Block) -> object:  # type: ignore[override]
        event = super().step(block)
        if self._moved:
            if 53 in block.g:  # G5.3: the NURBS curve
                self.moves.append((block.line, None))
            elif self.motion in CYCLES:
                self.cycles.add(block.line)
                self.moves.append((block.line, self._end()))
            elif self.motion != 52:  # (a control point is no move yet)
                self.moves.append((block.line, self._end()))
        return event

    def _end(self) -> tuple[float, float, float]:
        scale = self.scale
        return self.x / scale, self.y / scale, self.z / scale


def ours(lines: list[str]) -> tuple[_Recording, InputError | None]:
    machine = _Recording("p.ngc")
    try:
        for _ in interpret(lines, name="p.ngc", machine=machine):
            pass
    except InputError as error:
        return machine, error
    return machine, None


def _cycles_once(moves: list[tuple[int, Move]], cycles: set[int]) -> list[Move]:
    """The moves, each run of a canned cycle's moves (one line's, in a row) as its last."""
    out: list[Move] = []
    for index, (line, move) in enumerate(moves):
        if line in cycles and index + 1 < len(moves) and moves[index + 1][0] == line:
            continue
        out.append(move)
    return out


#: Half of rs274's last printed digit (it prints 4 decimals), and a little for the float.
PRINTED = 0.5e-4 * (1 + 1e-6)


def _distinct(moves: list[Move]) -> list[Move]:
    """Moves that go somewhere (rs274 also prints a G1 that names no axis), NaN = NaN; a
    move shorter than rs274's printed last digit on every axis is no move (it prints 4
    decimals: a polar move of 35 nm prints as none)."""
    out: list[Move] = []
    for move in moves:
        last = out[-1] if out else None
        if move is not None and last is not None and all(
                a == b or abs(a - b) <= PRINTED or (a != a and b != b)
                for a, b in zip(move, last, strict=True)):
            continue
        out.append(move)
    return out


def agree(tmp_path: Path, lines: list[str]) -> str:
    """Assert that rs274 and subtraj agree; 'moves' or 'refused' (what was compared)."""
    theirs, line, message = linuxcnc(tmp_path, lines)
    machine, error = ours(lines)
    if line is not None or error is not None:
        assert line is not None, f"rs274 runs it, subtraj refuses: {error}\n" + "\n".join(lines)
        assert error is not None, f"rs274 refuses it at {line} ({message})\n" + "\n".join(lines)
        assert error.line == line, (str(error), message, "\n".join(lines))
        return "refused"
    a = _distinct(_cycles_once(theirs, machine.cycles))
    b = _distinct(_cycles_once(machine.moves, machine.cycles))
    assert len(a) == len(b), (a[:40], b[:40], "\n".join(lines))
    for index, (one, two) in enumerate(zip(a, b, strict=True)):
        assert (one is None) == (two is None), (index, one, two)
        if one is None or two is None:
            continue
        for p, q in zip(one, two, strict=True):
            if not math.isnan(q):  # ours unknown: rs274's is what its simulation gives
                assert abs(p - q) <= 1e-4 * max(1.0, abs(p)), (index, one, two)
    return "moves"


CASES = {
    "parameters": "#1 = 2\n#<s> = [#1 * 1.5]\n#<_g> = 3\nG1 X[#<s> * 2] Y#1 Z#<_g>\n"
                  "#2 = 7\n#7 = 3\nG1 X##2 Y#[#2 - 4]\n#3=15\n#3=6 G1 X#3\nG1 Y#3",
    "named self": "#<a> = [#<a> + 1]\nG1 X#<a>\n#< My Name > = 4\nG1 Y#<myname>",
    "expressions": "G1 X[1 + 2 * 3 ** 2 - 4 / 2] Y[[1 LT 2] AND [3 GT 4] OR [1 XOR 0]]\n"
                   "G1 X[-7 MOD 3] Y[7 MOD -3] Z[2 ** 3 ** 2]\nG1 X--1 Y-[2] Z+-3",
    "functions": "G1 X[FIX[2.7]] Y[FUP[-2.7]] Z[ROUND[2.5]]\n"
                 "G1 X[ABS[-3] + EXP[0] + LN[1] + SQRT[16]] Y[ACOS[0] + ASIN[1]] "
                 "Z[COS[60] + TAN[45]]\nG1 X[ATAN[1]/[-1]] Y[SIN[30] * 10] Z[ROUND[-2.5]]\n"
                 "G1 X[1 EQ 1.00005] Y[1 NE 1.00005] Z[EXISTS[#<nope>]]",
    "system": "G1 X1 F1\nG0 X#<_motion_mode> Y#<_plane> Z#<_metric>\nG0 X#<_line>\n"
              "G1 F123 X1\nG0 X#<_feed>\nG91 G0 X#<_incremental> Y#<_absolute>\nG90\n"
              "G0 X[#5420 + 1] Y[#<_y> + 2] Z#5422",
    "while": "#1 = 0\no100 while [#1 LT 5]\nG1 X#1 Y[#1 * 2]\n#1 = [#1 + 1]\no100 endwhile\n"
             "G1 X#1 Y0",
    "repeat": "o300 repeat [3]\nG91 G1 X1 Y[2 MOD 1.5]\no300 endrepeat\nG90 G1 Y0\n"
              "o301 repeat [0]\nG0 X9\no301 endrepeat",
    "do": "#2 = 0\no400 do\n#2 = [#2 + 1]\no410 if [#2 EQ 2]\no400 continue\n"
          "o410 elseif [#2 GT 4]\no400 break\no410 else\nG1 X[#2 ** 2] Y[-#2]\no410 endif\n"
          "o400 while [#2 LT 10]\nG1 X#2",
    "break": "#1=0\no1 while [1]\n#1=[#1+1]\no2 if [#1 GT 3]\no1 break\no2 endif\nG0 X#1\n"
             "o1 endwhile\nG0 Y5",
    "if chains": "#1=3\no1 if [#1 EQ 1]\nG0 X1\no1 elseif [#1 EQ 2]\nG0 X2\no1 elseif "
                 "[#1 EQ 3]\nG0 X3\no1 else\nG0 X4\no1 endif\no2 if [0]\nG0 X5\no2 else\n"
                 "G0 Y5\no2 endif",
    "subs": "#1=5\no1 sub\n#1=9\n#<a>=2\n#<_gb>=[#<_gb> + #2]\nG0 X#1 Y#2 Z#3\no1 endsub\n"
            "#<_gb>=1\no1 call [3] [4]\nG0 X#1 Y#<_gb>\no<foo> sub\nG0 X#1\no<foo> endsub\n"
            "o<foo> call [4] (a comment) [5]",
    "recursion": "o1 sub\no2 if [#1 GT 0]\nG0 X#1\no1 call [#1-1]\no2 endif\no1 return [#1*2]\n"
                 "o1 endsub\no1 call [3]\nG0 X#<_value> Y#<_value_returned>",
    "endsub value": "o1 sub\no1 endsub [7]\nG0 X#<_value>\no1 call\nG0 Y#<_value>",
    "indirect o": "#1=100\no[#1] sub\nG0 X3\no[#1] endsub\no100 call\nG0 Y1",
    "polar": "G1 @5 ^90\nG1 ^45\nG91 G1 ^45\nG91 G1 @1\nG90 G1 X#5420 Y[#<_y> + 1]\n"
             "G0 X1 Y0\nG3 @1 ^90 I-1 J0",
    "bolt circle": "G0 X10 Y0 Z5\nG91 G98 G81 ^60 Z-3 R-2 L6\nG90 G80\n"
                   "G91 G99 G81 @2 ^30 Z-3 R-2 L3\nG90 G80\nG0 Z#5422\nG1 X[#5420 + 1]",
    "nurbs": "G5.2 X0 Y1 P1 L3\nX2 Y2 P1\nX2 Y0 P1\nX3 Y0 P2\nG5.3\nG91 G1 X1 Y0\n"
             "G5.2 X1 Y1 P1 L4\nX1 Y0 P1\nX0 Y1 P1\nG5.3\nG1 X1\nG90 G1 X0 Y0",
    "modes on moves": "G17 G2 X2 Y0 I1 J0\nG17 G1 X3\nG91 G1 X1\nG90 G1 X5\nG21 G1 X6\n"
                      "G18 G2 X7 Z1 I0.5 K0.5\nG17 G1 X8",
    "block delete": "#1=1\n/#1=2\nG0 X#1",
    # refused by both, at the same line
    "undefined name": "G1 X#<nope>",
    "division": "#1=[1/0]",
    "sqrt": "#1=SQRT[-1]",
    "power": "#1=[-2 ** 0.5]",
    "mod zero": "#1=[1 MOD 0]",
    "unclosed": "#1=[1+2",
    "operation": "#1=[1 & 2]",
    "range": "#6000=1",
    "read-only": "#5420=1",
    "equal sign": "#1 1",
    "endif alone": "o1 endif",
    "endsub alone": "o1 endsub",
    "call undefined": "o9 call",
    "call early": "o9 call\nG0 X1\no9 sub\nG0 Y1\no9 endsub",
    "duplicate if": "#1=1\no100 if [#1]\nG0 X1\no100 endif\no100 if [#1]\nG0 X2\no100 endif",
    "nested sub": "o1 sub\no2 sub\no2 endsub\no1 endsub",
    "no bracket": "#1=0\no1 while #1 LT 2\no1 endwhile",
    "after o-word": "o1 if [1] G0 X1\no1 endif",
    "unknown o": "o1 foo",
    "levels": "o1 sub\nG0 X1\no1 call\no1 endsub\no1 call",
    "locals": "#<a>=1\no1 sub\nG0 X#<a>\no1 endsub\no1 call",
    "global axis": "#<_a>=1",
    "continue repeat": "o1 repeat [3]\no1 continue\no1 endrepeat",
    "polar origin": "G0 X0 Y0\nG1 @1",
    "polar g91 origin": "G0 X0 Y0\nG91 G1 ^10",
    "polar x": "G0 X1 Y1\nG1 X1 @1",
    "polar plane": "G0 X1 Y1\nG18\nG1 @1",
    "nurbs order": "G5.2 X1 Y1 P1 L4\nX2 Y2 P1\nG5.3",
    "nurbs alone": "G5.3",
    "nurbs weight": "G5.2 X1 Y1 P1\nX2 Y2",
}


@needs_rs274
@pytest.mark.parametrize("name", list(CASES))
def test_constructs_agree_with_rs274(name: str, tmp_path: Path) -> None:
    lines = ["G21 G90 G17", "G0 X0 Y0 Z0", "G1 F100", *CASES[name].splitlines(), "M2"]
    what = agree(tmp_path, lines)
    assert what == ("refused" if list(CASES).index(name) >= list(CASES).index(
        "undefined name") else "moves")


# ------------------------------------------------------------------ random programs
_NUMBER = st.floats(-5, 5, allow_nan=False).map(lambda v: f"{v:.3f}")
_PARAMS = ("#31", "#32", "#33", "#<a>", "#<_g>")
_FUNCTIONS = ("ABS", "FIX", "FUP", "ROUND", "SIN", "COS", "ATAN", "SQRT", "EXP", "LN", "TAN",
              "ACOS", "ASIN")
_OPERATORS = ("+", "-", "*", "/", "MOD", "**", "EQ", "NE", "GT", "GE", "LT", "LE", "AND",
              "OR", "XOR")


@st.composite
def _expression(draw: st.DrawFn, depth: int = 0) -> str:
    kind = draw(st.sampled_from(["number", "number", "param", "binary", "binary", "function"]
                                if depth < 3 else ["number", "param"]))
    if kind == "number":
        return str(draw(_NUMBER))
    if kind == "param":
        return draw(st.sampled_from(_PARAMS))
    if kind == "function":
        name = draw(st.sampled_from(_FUNCTIONS))
        inner = draw(_expression(depth + 1))
        if name == "ATAN":
            return f"ATAN[{inner}]/[{draw(_expression(depth + 1))}]"
        return f"{name}[{inner}]"
    terms = [draw(_expression(depth + 1)) for _ in range(draw(st.integers(2, 4)))]
    text = terms[0]
    for term in terms[1:]:
        text += f" {draw(st.sampled_from(_OPERATORS))} {term}"
    return f"[{text}]"


@st.composite
def _statements(draw: st.DrawFn, depth: int, labels: list[int]) -> list[str]:
    out: list[str] = []
    for _ in range(draw(st.integers(1, 6 if depth == 0 else 3))):
        kind = draw(st.sampled_from(
            ["assign", "assign", "move", "move", "rapid", "polar", "arc", "call"]
            + (["if", "repeat", "while"] if depth < 2 else [])))
        if kind == "assign":
            out.append(f"{draw(st.sampled_from(_PARAMS))} = {draw(_expression())}")
        elif kind in ("move", "rapid"):
            axes = draw(st.lists(st.sampled_from("XYZ"), min_size=1, max_size=3, unique=True))
            code = "G1" if kind == "move" else "G0"
            out.append(code + "".join(f" {a}[{draw(_expression())}]" for a in sorted(axes)))
        elif kind == "polar":
            out.append(f"G1 @[ABS[{draw(_expression())}] + 0.5] ^{draw(_NUMBER)}")
        elif kind == "arc":  # incremental: on the circle wherever the tool is
            i, j = draw(_NUMBER), draw(_NUMBER)
            if math.hypot(float(i), float(j)) < 0.1:
                i = "0.5"
            turn = draw(st.floats(0.3, 5.0))
            ra = -float(i) * math.cos(turn) + float(j) * math.sin(turn)
            rb = -float(i) * math.sin(turn) - float(j) * math.cos(turn)
            dx, dy = float(i) + ra, float(j) + rb
            out.append(f"G91 G3 X[{dx:.4f} + 0] Y{dy:.4f} I[{i}] J{j}")
            out.append("G90")
        elif kind == "call":
            out.append(f"o900 call [{draw(_expression())}] [{draw(_NUMBER)}]")
        else:
            label = 100 + len(labels)
            labels.append(label)
            body = draw(_statements(depth + 1, labels))
            if kind == "if":
                out.append(f"o{label} if [{draw(_expression())}]")
                out += body
                if draw(st.booleans()):
                    out.append(f"o{label} elseif [{draw(_expression())}]")
                    out += draw(_statements(depth + 1, labels))
                if draw(st.booleans()):
                    out.append(f"o{label} else")
                    out += draw(_statements(depth + 1, labels))
                out.append(f"o{label} endif")
            elif kind == "repeat":
                out.append(f"o{label} repeat [{draw(st.integers(0, 3))}]")
                out += body
                out.append(f"o{label} endrepeat")
            else:  # a counted loop, maybe left early
                counter = f"#{40 + depth}"
                out.append(f"{counter} = 0")
                out.append(f"o{label} while [{counter} LT {draw(st.integers(0, 3))}]")
                out.append(f"{counter} = [{counter} + 1]")
                if draw(st.booleans()):
                    out.append(f"o{label + 50} if [{draw(_expression())}]")
                    out.append(f"o{label} {draw(st.sampled_from(['break', 'continue']))}")
                    out.append(f"o{label + 50} endif")
                out += body
                out.append(f"o{label} endwhile")
    return out


@st.composite
def _programs(draw: st.DrawFn) -> list[str]:
    sub = ["o900 sub", "#<local> = [#1 * 2]", f"G1 X[#<local> + #2] Y[{draw(_expression())}]",
           "o901 if [#1 GT 1]", "o900 return [#1]", "o901 endif", "#<_g> = [#<_g> + 1]",
           "o900 endsub"]
    head = ["G21 G90 G17", "G0 X1 Y1 Z0", "G1 F100", "#<a> = 1", "#<_g> = 2", *sub]
    return [*head, *draw(_statements(0, [])), "G0 X#<_value> Y#<_g>", "M2"]


@needs_rs274
@settings(max_examples=60, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(_programs())
def test_random_programs_agree_with_rs274(tmp_path: Path, lines: list[str]) -> None:
    assume(all(len(line) < 240 for line in lines))  # rs274: 'Command too long' from 256
    agree(tmp_path, lines)


# ------------------------------------------------------------------ conversions
CONVERTED = {
    "pycam": "G21 G90\n#1=0.1\n#2=-1.5\nG0 X0 Y0 Z5\nG1 Z#2 F300\n"
             + "".join(f"G1 X[{i} * #1 * 10] Y[SIN[{i * 9}] * 5]\n" for i in range(60))
             + "G0 Z5\nM2",
    "blocks": "G21 G90 G17\n#<depth> = -1\nG0 X0 Y0 Z5\no10 sub\nG1 Z[#1] F200\n"
              "G1 X10\nG1 Y10\nG1 X0\nG1 Y0\no10 endsub\n#2 = 0\no20 repeat [3]\n"
              "#2 = [#2 + #<depth>]\no10 call [#2]\no20 endrepeat\nG0 Z5\n"
              + "".join(f"G17 G1 X{10 + i * 0.5} Y[{i} * 0.25]\n" for i in range(40))
              + "G0 Z5\nM2",
    "modes": "G21 G90 G17\nG0 X0 Y0 Z0\nG1 X1 F100\n"
             + "".join(f"G17 G2 X{2 + i} Y0 I0.5 J0\nG17 G1 X{2.5 + i} Y0.5\n"
                       f"G17 G1 X{3 + i} Y0\n" for i in range(20))
             + "G91 G1 X1\nG90 G18 G2 X24 Z1 I0.5 K0.5\nG17 G20 G1 X1.2\nG21\nM2",
}


@needs_rs274
@pytest.mark.parametrize("name", list(CONVERTED))
def test_conversions_read_the_same_under_rs274(name: str, tmp_path: Path) -> None:
    source = tmp_path / f"{name}.ngc"
    source.write_text(CONVERTED[name])
    out = tmp_path / "out.ngc"
    _convert(source, out, "--period", "1ms", "--tolerance", "0.01mm")
    step = 0.001
    before = parse_canon(run_rs274(source, tmp_path / "home"), step)
    after = parse_canon(run_rs274(out, tmp_path / "home"), step)
    assert after.commands == before.commands
    assert after.rapids == before.rapids
    path_in, path_out = np.vstack(before.feeds), np.vstack(after.feeds)
    allowed = 0.01 + step / 2 + math.sqrt(3) * 0.5e-4 * (25.4 if before.inch else 1.0)
    assert _one_way(path_out, path_in) <= allowed
    assert _one_way(path_in, path_out) <= allowed
    if name != "blocks":  # smoothed: fewer blocks than the program's own moves
        assert sum(len(feed) > 1 for feed in after.feeds) > 0
