"""Machine profiles: what a controller accepts, loaded from YAML with ``yaml.safe_load``.

A profile (:class:`subtraj.core.job.Profile`) holds the servo (block) period, the maximum
feed, the decimals of generated numbers, the longest line and the most digits per number the
controller reads, and the G/M codes it accepts.  The shipped ones (``linuxcnc``, ``grbl``,
``generic``) live in ``subtraj/gcode/builtin_profiles/*.yaml`` (copies in ``samples/profiles/``);
``--profile FILE.yaml`` loads a user's own.  Every error names the file and the key (and its line).
"""

from __future__ import annotations

import math
import os
from typing import Any

import yaml

from subtraj.core.errors import InputError, SubtrajError, UsageError
from subtraj.core.job import Profile, code_name, normal_code
from subtraj.core.units import (
    parse_accel_mm_s2,
    parse_duration_s,
    parse_length_mm,
    parse_speed_mm_min,
)
from subtraj.gcode.lexer import tokenize

__all__ = [
    "Profile",
    "check_line",
    "normal_code",
    "load_profile",
    "parse_profile",
    "builtin_profiles",
    "code_name",
    "PROFILE_KEYS",
    "PROFILE_DIR",
]

#: Where the shipped profiles are (package data beside this module).
PROFILE_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "builtin_profiles")

#: key -> what it holds (for error messages).
PROFILE_KEYS: dict[str, str] = {
    "name": "a short name",
    "description": "free text",
    "period": "the servo or block period, e.g. 1ms",
    "max_feed": "the highest feed the controller takes, e.g. 5000mm/min, or null",
    "decimals": "digits after the point of generated numbers: auto or 0..12",
    "max_line_length": "the longest line (characters, after stripping), or null",
    "max_digits": "the most digits in one number, or null",
    "codes": "the G/M codes the controller accepts: all, or a list like [G0, G1, M3]",
    "refuse": "codes refused even when codes is all: a list",
    "block_periods": "the fewest servo periods one G-code block may last (1: any), e.g. 2",
    "block_rate": "the most blocks per second the controller hands its planner, or null",
    "lookahead": "how many blocks its planner looks ahead, or null",
    "accel": "the axis acceleration to plan blocks for, e.g. 1000mm/s^2, or null",
    "junction_deviation": "Grbl's $11: how far its planner's joins may cut, e.g. 0.01mm, "
                          "or null",
    "baud": "the serial line's speed in bits per second (8N1), e.g. 115200, or null",
    "steps_per_mm": "the axes' steps per mm (Grbl's $100-$102), e.g. 250, or null",
    "path_mode": "the path mode each run needs, with {band} for its share of the band, "
                 "e.g. 'G64 P{band} Q0', or null",
    "path_share": "the share of the band the path mode's blending may use, 0..0.9",
    "default_mode": "the path mode the controller is in where a program sets none, e.g. G64",
    "checksums": "whether lines may end in a '*NN' checksum: true or false",
    "program_end": "whether a program must end in M2, M30 or '%' (else a warning): true or "
                   "false",
}


def check_line(profile: Profile, text: str, *, file: str, line: int,
               codes: tuple[str, ...] | None = None) -> None:
    """Raise InputError if a verbatim line breaks the profile (length or a refused code).

    codes : the line's G codes, then its M codes ('G0', 'M3'), where the reader knows them
    (:class:`~subtraj.core.toolpath.Verbatim`); None: the line is tokenized for them."""
    stripped = text.strip()
    if profile.max_line_length is not None and len(stripped) > profile.max_line_length:
        raise InputError(
            f"line is {len(stripped)} characters long; profile {profile.name!r} allows "
            f"{profile.max_line_length}",
            file=file, line=line, col=profile.max_line_length + 1,
        )
    if profile.codes is None and not profile.refuse:
        return
    if codes is None:
        block = tokenize(text, name=file, line=line)
        codes = tuple(code_name("G", tenths) for tenths in block.g) + tuple(
            code_name("M", tenths) for tenths in block.m)
    for name in codes:
        if not profile.accepts(name):
            tenths = round(float(name[1:]) * 10)
            col, written = tokenize(text, name=file, line=line).where(f"{name[0]}{tenths}")
            raise InputError(f"{written!r}: profile {profile.name!r} does not accept {name}",
                             file=file, line=line, col=col)


def builtin_profiles() -> list[str]:
    """Names of the profiles shipped with subtraj."""
    return sorted(p[:-5] for p in os.listdir(PROFILE_DIR) if p.endswith(".yaml"))


def load_profile(spec: str) -> Profile:
    """A shipped profile by name, or a YAML file by path."""
    if spec.endswith((".yaml", ".yml")) or os.sep in spec or "/" in spec:
        try:
            with open(spec, encoding="utf-8") as handle:
                text = handle.read()
        except OSError as err:
            raise UsageError(f"cannot read profile {spec}: {err.strerror}") from None
        return parse_profile(text, source=spec)
    names = builtin_profiles()
    if spec not in names:
        raise UsageError(
            f"unknown profile {spec!r}: use one of {', '.join(names)} or a FILE.yaml"
        )
    with open(os.path.join(PROFILE_DIR, f"{spec}.yaml"), encoding="utf-8") as handle:
        text = handle.read()
    return parse_profile(text, source=f"{spec}.yaml")


def _key_lines(text: str) -> dict[str, int]:
    try:
        node = yaml.compose(text)
    except yaml.YAMLError:
        return {}
    if not isinstance(node, yaml.MappingNode):
        return {}
    return {str(k.value): k.start_mark.line + 1 for k, _ in node.value}


def parse_profile(text: str, *, source: str) -> Profile:
    """Validate a profile's YAML text; errors say ``FILE:LINE: key 'k': what is wrong``."""
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        line = mark.line + 1 if mark is not None else None
        raise UsageError(f"not valid YAML: {err}", file=source, line=line) from None
    if not isinstance(data, dict):
        raise UsageError("a profile must be a mapping of keys to values", file=source)
    lines = _key_lines(text)

    def fail(key: str, message: str) -> SubtrajError:
        return UsageError(f"key {key!r}: {message}", file=source, line=lines.get(key))

    for key in data:
        if key not in PROFILE_KEYS:
            raise fail(str(key), f"unknown key; known keys: {', '.join(PROFILE_KEYS)}")
    name = data.get("name", os.path.splitext(os.path.basename(source))[0])
    if not isinstance(name, str) or not name:
        raise fail("name", "must be a non-empty string")
    return Profile(
        name=name,
        period_s=_quantity(data, "period", parse_duration_s, fail),
        max_feed_mm_min=_quantity(data, "max_feed", parse_speed_mm_min, fail),
        decimals=_decimals(data.get("decimals", "auto"), fail),
        max_line_length=_count(data, "max_line_length", 20, fail),
        max_digits=_count(data, "max_digits", 4, fail),
        codes=_codes(data.get("codes", "all"), "codes", fail, allow_all=True),
        refuse=_codes(data.get("refuse", []), "refuse", fail, allow_all=False) or frozenset(),
        block_periods=_count(data, "block_periods", 1, fail) or 1,
        block_rate=_count(data, "block_rate", 1, fail),
        lookahead=_count(data, "lookahead", 1, fail),
        accel_mm_s2=_quantity(data, "accel", parse_accel_mm_s2, fail),
        junction_deviation_mm=_quantity(data, "junction_deviation", parse_length_mm, fail),
        baud=_count(data, "baud", 300, fail),
        steps_per_mm=_quantity(data, "steps_per_mm", _positive_number, fail),
        path_mode=_mode(data, "path_mode", fail, template=True),
        path_share=_share(data.get("path_share", 0.0), fail),
        default_mode=_mode(data, "default_mode", fail, template=False),
        checksums=_flag(data, "checksums", True, fail),
        program_end=_flag(data, "program_end", False, fail),
        source=source,
    )


def _mode(data: dict[str, Any], key: str, fail: Any, *, template: bool) -> str | None:
    """A path-mode line (G61, G61.1 or G64 with P/Q): checked by the tokenizer."""
    value = data.get(key)
    if value is None:
        return None
    if not isinstance(value, str):
        raise fail(key, f"must be {PROFILE_KEYS[key]}, got {value!r}")
    text = value.replace("{band}", "0.001") if template else value
    try:
        block = tokenize(text, name="profile")
    except InputError as err:
        raise fail(key, f"not a G-code line: {err.message}") from None
    if block.m or block.words.keys() - {"P", "Q"} or block.g not in ([610], [611], [640]):
        raise fail(key, f"must be G61, G61.1 or G64 [P..] [Q..], got {value!r}")
    return value


def _positive_number(text: str) -> float:
    value = float(text) if text.replace(".", "", 1).isdigit() else math.nan
    if not value > 0.0:
        raise UsageError(f"must be a number greater than zero, got {text!r}")
    return value


def _flag(data: dict[str, Any], key: str, default: bool, fail: Any) -> bool:
    value = data.get(key, default)
    if not isinstance(value, bool):
        raise fail(key, f"must be true or false, got {value!r}")
    return value


def _share(value: Any, fail: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0 <= value <= 0.9:
        raise fail("path_share", f"must be a number from 0 to 0.9, got {value!r}")
    return float(value)


def _quantity(data: dict[str, Any], key: str, parse: Any, fail: Any) -> float | None:
    value = data.get(key)
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise fail(key, f"must be {PROFILE_KEYS[key]}, got {value!r}")
    try:
        return float(parse(str(value)))
    except UsageError as err:
        raise fail(key, err.message) from None


def _decimals(value: Any, fail: Any) -> int | None:
    if value == "auto" or value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= 12:
        raise fail("decimals", f"must be auto or a whole number 0..12, got {value!r}")
    return value


def _count(data: dict[str, Any], key: str, least: int, fail: Any) -> int | None:
    value = data.get(key)
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int) or value < least:
        raise fail(key, f"must be a whole number of at least {least} or null, got {value!r}")
    return value


def _codes(value: Any, key: str, fail: Any, *, allow_all: bool) -> frozenset[str] | None:
    if allow_all and value == "all":
        return None
    if not isinstance(value, list):
        what = "all or a list of codes" if allow_all else "a list of codes"
        raise fail(key, f"must be {what}, got {value!r}")
    out = set()
    for item in value:
        code = normal_code(item)
        if code is None:
            raise fail(key, f"{item!r} is not a G or M code (like G64 or M3)")
        out.add(code)
    return frozenset(out)
