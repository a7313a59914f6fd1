"""The G and M codes subtraj knows, as rs274ngc (LinuxCNC 2.9) groups and checks them.

Tables: the modal group of every code (tenths: ``G59.1`` is 591), the codes refused on
purpose with the reason, and which words each code uses; :func:`modal_groups` and
:func:`check_words` apply rs274ngc's checks to a tokenized line, raising an
:class:`~subtraj.core.errors.InputError` at the offending word.  The tables make up the
rs274ngc dialect (:data:`subtraj.gcode.dialect.RS274NGC`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping

from subtraj.gcode.events import Plane
from subtraj.gcode.lexer import Block

__all__ = [
    "CYCLES", "G_GROUP", "REFUSED_G", "M_GROUP", "REFUSED_M", "AXIS_USERS_0", "ALL_AXES",
    "FREE_WORDS", "WORD_USERS", "AXES", "FEED_LINE_WORDS", "FEED_ARC_WORDS", "PLANE_AXES",
    "PLANE_OFFSETS", "PLANES", "PLANE_NAMES", "UNKNOWN_MOTION", "modal_groups",
    "check_words", "code_name", "normal_code",
]


def code_name(letter: str, tenths: int) -> str:
    """('G', 901) -> 'G90.1'; ('M', 30) -> 'M3'."""
    whole, tenth = divmod(tenths, 10)
    return f"{letter}{whole}.{tenth}" if tenth else f"{letter}{whole}"


def normal_code(text: str) -> str | None:
    """'g01' -> 'G1', 'G90.10' -> 'G90.1'; None if not a G or M code."""
    text = str(text).strip().upper()
    if len(text) < 2 or text[0] not in "GM":
        return None
    try:
        value = float(text[1:])
    except ValueError:
        return None
    tenths = round(value * 10)
    if not math.isfinite(value) or value < 0 or abs(value * 10 - tenths) > 1e-6:
        return None
    return code_name(text[0], tenths)

# G codes (tenths) -> modal group, as rs274ngc groups them (0 = non-modal).
CYCLES = frozenset({730, 740, 810, 820, 830, 840, 850, 860, 870, 880, 890})

G_GROUP: dict[int, int] = {
    0: 1, 10: 1, 20: 1, 30: 1, 382: 1, 383: 1, 384: 1, 385: 1, 800: 1, 52: 1,
    **{code: 1 for code in CYCLES},
    40: 0, 100: 0, 280: 0, 281: 0, 300: 0, 301: 0, 520: 0, 530: 0, 53: 0,
    920: 0, 921: 0, 922: 0, 923: 0,
    170: 2, 180: 2, 190: 2,
    900: 3, 910: 3,
    901: 4, 911: 4,
    940: 5,
    200: 6, 210: 6,
    400: 7,
    430: 8, 431: 8, 432: 8, 490: 8,
    980: 10, 990: 10,
    540: 12, 550: 12, 560: 12, 570: 12, 580: 12, 590: 12, 591: 12, 592: 12, 593: 12,
    610: 13, 611: 13, 640: 13,
    970: 14,
    80: 15,
}

REFUSED_G = {
    50: "G5 cubic splines are not supported",
    51: "G5.1 quadratic splines are not supported",
    70: "G7 lathe diameter mode is not supported",
    330: "G33 spindle-synchronized motion is not supported",
    331: "G33.1 rigid tapping is not supported",
    410: "G41 cutter radius compensation is not supported (the path must be the tool centre)",
    411: "G41.1 cutter radius compensation is not supported (the path must be the tool centre)",
    420: "G42 cutter radius compensation is not supported (the path must be the tool centre)",
    421: "G42.1 cutter radius compensation is not supported (the path must be the tool centre)",
    760: "G76 threading cycle is not supported",
    930: "G93 inverse-time feed is not supported (use G94 units per minute)",
    950: "G95 units-per-revolution feed is not supported (use G94 units per minute)",
    960: "G96 constant surface speed is not supported",
    171: "G17.1 UVW planes are not supported",
    181: "G18.1 UVW planes are not supported",
    191: "G19.1 UVW planes are not supported",
}

# M codes (tenths) -> group (rs274ngc: 4 stop, 5 I/O, 6 tool, 7 spindle, 8 coolant, 9 override)
M_GROUP: dict[int, int] = {
    0: 4, 10: 4, 20: 4, 300: 4, 600: 4,
    30: 7, 40: 7, 50: 7, 190: 7,
    60: 6, 610: 6,
    70: 8, 80: 8, 90: 8,
    480: 9, 490: 9, 500: 9, 510: 9, 520: 9, 530: 9,
    620: 5, 630: 5, 640: 5, 650: 5, 660: 5, 670: 5, 680: 5,
}

REFUSED_M = {
    700: "M70 (save modal state) is not supported",
    710: "M71 (invalidate saved modal state) is not supported",
    720: "M72 (restore modal state) is not supported",
    730: "M73 (save and autorestore modal state) is not supported",
    980: "M98 subprogram calls are not supported",
    990: "M99 subprogram returns are not supported",
}

AXIS_USERS_0 = frozenset({100, 280, 300, 520, 920})  # non-modal codes that take axis words

ALL_AXES = frozenset("XYZABCUVW")

FREE_WORDS = ALL_AXES | {"F", "S", "T"}

NOT_NEGATIVE = (("F", "feed rate"), ("S", "spindle speed"), ("T", "tool number"),
                 ("L", "repeat count (L)"))

INTEGER_WORDS = ("T", "H", "L")

_WordUse = Callable[[int | None, dict[int, int], list[int]], bool]

def _ijk_used(motion: int | None, groups: dict[int, int], ms: list[int]) -> bool:
    return motion in (20, 30, 870) or groups.get(0) == 100

def _r_used(motion: int | None, groups: dict[int, int], ms: list[int]) -> bool:
    return motion in (20, 30) or motion in CYCLES or groups.get(0) == 100 or 190 in ms

def _p_used(motion: int | None, groups: dict[int, int], ms: list[int]) -> bool:
    return (motion in (20, 30, 52, 820, 860, 880, 890) or groups.get(0) in (40, 100)
            or groups.get(13) == 640
            or any(m in (190, 500, 510, 520, 530, 620, 630, 640, 650, 660) for m in ms))

def _q_used(motion: int | None, groups: dict[int, int], ms: list[int]) -> bool:
    return (motion in (730, 830, 870) or groups.get(0) == 100 or groups.get(13) == 640
            or any(m in (190, 610, 660, 670, 680) for m in ms))

def _l_used(motion: int | None, groups: dict[int, int], ms: list[int]) -> bool:
    return motion in CYCLES or motion == 52 or groups.get(0) == 100 or 660 in ms

def _h_used(motion: int | None, groups: dict[int, int], ms: list[int]) -> bool:
    return groups.get(8) in (430, 432)

def _e_used(motion: int | None, groups: dict[int, int], ms: list[int]) -> bool:
    return any(m in (660, 670, 680) for m in ms)

def _never(motion: int | None, groups: dict[int, int], ms: list[int]) -> bool:
    return False

# rs274ngc's 'X word with no G code that uses it': letter -> (is it used?, who uses it)
WORD_USERS: dict[str, tuple[_WordUse, str]] = {
    "I": (_ijk_used, "G2, G3, G10 or G87"),
    "J": (_ijk_used, "G2, G3, G10 or G87"),
    "K": (_ijk_used, "G2, G3, G10 or G87"),
    "R": (_r_used, "G2, G3, G10, M19 or a canned cycle"),
    "P": (_p_used, "G2, G3, G4, G5.2, G10, G64, G82, G86, G88, G89, M19, M50-M53 or "
                   "M62-M66"),
    "Q": (_q_used, "G10, G64, G73, G83, M19, M61, M66, M67 or M68"),
    "L": (_l_used, "G5.2, G10, a canned cycle or M66"),
    "H": (_h_used, "G43 or G43.2"),
    "D": (_never, "cutter compensation (refused)"),
    "E": (_e_used, "M66, M67 or M68"),
}

AXES = "XYZ"

FEED_LINE_WORDS = frozenset("XYZF")

FEED_ARC_WORDS = frozenset("XYZFIJKRP")

PLANE_AXES = {"G17": (0, 1, 2), "G18": (2, 0, 1), "G19": (1, 2, 0)}

PLANE_OFFSETS = {"G17": ("I", "J", "K"), "G18": ("K", "I", "J"), "G19": ("J", "K", "I")}

PLANES: dict[int, Plane] = {170: "G17", 180: "G18", 190: "G19"}

PLANE_NAMES = {"G17": "XY", "G18": "XZ", "G19": "YZ"}

UNKNOWN_MOTION = -1  # after a '/' line that changed the motion mode

# ------------------------------------------------------------ validation
def modal_groups(block: Block, letter: str, groups_of: Mapping[int, int],
                 refused: Mapping[int, str]) -> dict[int, int]:
    """Modal group -> code of the line's ``letter`` codes ('G' or 'M'), as rs274ngc groups
    them (``groups_of``; a code in ``refused`` is refused with its reason, any other unknown
    one as unknown); two codes of one group are an error, but G80 beside a motion code
    (which wins)."""
    groups: dict[int, int] = {}
    for code in block.g if letter == "G" else block.m:
        group = groups_of.get(code)
        key = f"{letter}{code}"
        if group is None:
            raise block.error(key, refused.get(code, f"unknown {letter} code"))
        if group in groups:
            if letter == "G" and group == groups_of[800] and 800 in (code, groups[group]):
                # rs274ngc lets G80 share a line with a motion code, which wins
                # (Vectric posts start with `G00 G21 G17 G90 G40 G49 G80`)
                groups[group] = groups[group] if code == 800 else code
                continue
            raise block.error(key, f"two {letter} codes from the same modal group "
                                   f"({code_name(letter, groups[group])} and "
                                   f"{code_name(letter, code)})")
        groups[group] = code
    return groups


def check_words(block: Block, groups: dict[int, int], mgroups: dict[int, int],
                 effective: int | None, has_axes: bool) -> None:
    """rs274ngc's 'X word with no G code that uses it' checks."""
    words = block.words
    nonmodal = groups.get(0)
    if has_axes:
        if nonmodal in AXIS_USERS_0 and 1 in groups:
            raise block.error(f"G{groups[1]}", "two G codes that both use axis values "
                              f"({code_name('G', nonmodal)} and {code_name('G', groups[1])})")
        if groups.get(1) == 800:
            raise block.error("G800", "cannot use axis values with G80")
        if effective == UNKNOWN_MOTION and nonmodal not in AXIS_USERS_0:
            letter = next(a for a in "XYZABCUVW" if a in words)
            raise block.error(letter, "axis word with no motion code, and the motion mode "
                                      "is unknown: a '/' block-delete line changed it")
        if nonmodal not in AXIS_USERS_0 and groups.get(8) != 431 and \
                (effective is None or effective == 800):
            letter = next(a for a in "XYZABCUVW" if a in words)
            raise block.error(letter, "axis word with no G code that uses it "
                                      "(no motion mode is active)")
    for letter in words.keys() - FREE_WORDS:
        used, users = WORD_USERS[letter]
        if not used(effective, groups, block.m):
            raise block.error(letter, f"{letter} word with no {users} to use it")
    for letter, what in NOT_NEGATIVE:
        if words.get(letter, 0.0) < 0:
            raise block.error(letter, f"negative {what}")
    for letter in INTEGER_WORDS:
        if letter in words:
            block.whole(letter)
