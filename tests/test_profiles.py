"""Machine profiles: shipped copies, validation errors, line checks, decimals that fit."""

from __future__ import annotations

from pathlib import Path

import pytest

from subtraj.core.budget import run_decimals
from subtraj.core.errors import InputError, UsageError
from subtraj.gcode.profiles import (
    PROFILE_DIR,
    builtin_profiles,
    check_line,
    load_profile,
    parse_profile,
)

ROOT = Path(__file__).resolve().parent.parent


def test_shipped_profiles_are_identical_to_the_samples() -> None:
    packaged = sorted(Path(PROFILE_DIR).glob("*.yaml"))
    samples = sorted((ROOT / "samples" / "profiles").glob("*.yaml"))
    assert [p.name for p in packaged] == [p.name for p in samples]
    assert [p.name[:-5] for p in packaged] == builtin_profiles()
    for a, b in zip(packaged, samples, strict=True):
        assert a.read_bytes() == b.read_bytes(), a.name


@pytest.mark.parametrize("name", ["linuxcnc", "grbl", "generic"])
def test_builtin_profiles_load(name: str) -> None:
    profile = load_profile(name)
    assert profile.name == name
    assert profile.accepts("G1") and profile.accepts("G90") and profile.accepts("G91")


def test_grbl_limits() -> None:
    grbl = load_profile("grbl")
    assert grbl.max_line_length == 80 and grbl.max_digits == 8
    for code in ("G64", "G5", "G90.1", "g64", "G05"):
        assert not grbl.accepts(code), code
    with pytest.raises(InputError, match="'G64': profile 'grbl' does not accept G64") as err:
        check_line(grbl, "G1 X1 G64 P0.01", file="p.nc", line=4)
    assert str(err.value).startswith("p.nc:4:7:")
    with pytest.raises(InputError, match="81 characters"):
        check_line(grbl, "(" + "x" * 79 + ")", file="p.nc", line=1)
    check_line(grbl, "  G1 X1 ; " + "y" * 60 + "   ", file="p.nc", line=1)  # 80 after strip


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("name: x\nperiod: 1ms\nspeed: 3\n", r"p.yaml:3: key 'speed': unknown key"),
        ("period: fast\n", r"p.yaml:1: key 'period': duration 'fast'"),
        ("period: -1ms\n", r"key 'period'.*greater than zero"),
        ("decimals: 13\n", r"key 'decimals': must be auto or a whole number 0..12"),
        ("max_line_length: 5\n", r"key 'max_line_length': must be a whole number of at least 20"),
        ("max_digits: true\n", r"key 'max_digits'"),
        ("codes: G1\n", r"key 'codes': must be all or a list of codes"),
        ("codes: [G1, X5]\n", r"key 'codes': 'X5' is not a G or M code"),
        ("refuse: all\n", r"key 'refuse': must be a list of codes"),
        ("max_feed: 10 furlongs\n", r"key 'max_feed'"),
        ("name: [1]\n", r"key 'name': must be a non-empty string"),
        ("- a\n- b\n", r"p.yaml: a profile must be a mapping"),
        ("period: [1ms\n", r"p.yaml:2: not valid YAML"),
    ],
)
def test_profile_errors_name_file_and_key(text: str, match: str) -> None:
    with pytest.raises(UsageError, match=match):
        parse_profile(text, source="p.yaml")


def test_user_profile_file(tmp_path: Path) -> None:
    path = tmp_path / "mill.yaml"
    path.write_text("name: mill\nperiod: 250us\nmax_feed: 3000mm/min\ndecimals: 4\n"
                    "codes: [G0, G1, G90, G91, M3, M5]\n")
    profile = load_profile(str(path))
    assert (profile.period_s, profile.max_feed_mm_min, profile.decimals) == (0.00025, 3000.0, 4)
    assert profile.accepts("M3") and not profile.accepts("M8")
    with pytest.raises(UsageError, match="unknown profile 'nope'"):
        load_profile("nope")
    with pytest.raises(UsageError, match="cannot read profile"):
        load_profile(str(tmp_path / "missing.yaml"))


def test_decimals_are_lowered_to_fit_grbl_or_refused() -> None:
    grbl, linuxcnc = load_profile("grbl"), load_profile("linuxcnc")
    auto = dict(chord_mm=0.001, unit_mm=1.0, max_abs=1234.5, axes=3)
    assert run_decimals(profile=linuxcnc, **auto) == 7
    assert run_decimals(profile=grbl, **auto) == 4  # 4 digits before the point, 8 in all
    with pytest.raises(UsageError, match="do not fit profile 'grbl'"):
        run_decimals(profile=grbl, requested=6, **auto)
    assert run_decimals(profile=grbl, requested=4, **auto) == 4
