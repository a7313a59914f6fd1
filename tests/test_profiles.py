"""Machine profiles: the shipped ones, every key declared once, validation errors, line
checks, decimals that fit."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from subtraj.core.budget import run_decimals
from subtraj.core.errors import InputError, UsageError
from subtraj.gcode.gcode_writer import GCODE
from subtraj.gcode.profile_cache import CACHE_SUFFIX, cache_text, cached_data
from subtraj.gcode.profile_keys import KEYS
from subtraj.gcode.profiles import (
    DEFAULT_PROFILE,
    MAX_PROFILE_BYTES,
    PROFILE_DIR,
    Profile,
    builtin_profiles,
    check_line,
    load_profile,
    parse_profile,
    reference,
)

ROOT = Path(__file__).resolve().parent.parent


def test_the_shipped_profiles_are_package_data_only() -> None:
    packaged = sorted(Path(PROFILE_DIR).glob("*.yaml"))
    assert [p.name[:-5] for p in packaged] == builtin_profiles() == ["generic", "grbl",
                                                                      "linuxcnc"]
    assert not list(ROOT.rglob("samples/**/*.yaml"))  # no copies to drift apart
    assert load_profile() == load_profile(DEFAULT_PROFILE) == load_profile("linuxcnc")


@pytest.mark.parametrize("name", ["linuxcnc", "grbl", "generic"])
def test_builtin_profiles_load(name: str) -> None:
    profile = load_profile(name)
    assert profile.name == name
    writing = profile.writing
    assert writing.accepts("G1") and writing.accepts("G90") and writing.accepts("G91")


@pytest.mark.parametrize("name", ["linuxcnc", "grbl", "generic"])
def test_the_build_writes_each_shipped_profile_parsed(name: str) -> None:
    """The installed package has the JSON copy of each shipped profile's YAML, and the
    profile read from it is the one its YAML gives."""
    path = Path(PROFILE_DIR) / f"{name}.yaml"
    text = path.read_text(encoding="utf-8")
    assert cached_data(str(path) + CACHE_SUFFIX, text) == yaml.safe_load(text)
    assert load_profile(name) == parse_profile(text, source=f"{name}.yaml")


def test_a_copy_not_of_the_yaml_beside_it_is_ignored(tmp_path: Path) -> None:
    text = "name: mine\nperiod: 2ms\n"
    copy = tmp_path / "mine.yaml.json"
    copy.write_text(cache_text(text, yaml.safe_load(text)), encoding="utf-8")
    assert cached_data(str(copy), text) == {"name": "mine", "period": "2ms"}
    assert cached_data(str(copy), text + "max_feed: 100\n") is None  # the YAML changed
    copy.write_text("{not json", encoding="utf-8")
    assert cached_data(str(copy), text) is None
    assert cached_data(str(tmp_path / "absent.json"), text) is None


def test_a_conversion_imports_no_yaml_parser(tmp_path: Path) -> None:
    """A shipped profile is read from its parsed copy: converting a program imports neither
    PyYAML nor multiprocessing (nor numpy.ma, where numpy does not import it itself), which
    cost a short conversion its start-up."""
    program = tmp_path / "p.ngc"
    program.write_text("G21 G90\nG1 X1 Y1 F100\nG1 X2 Y1\nM2\n", encoding="ascii")
    probe = ("import sys\nimport numpy\n"
             "eager = set(sys.modules)  # numpy 1.x imports numpy.ma itself\n"
             "from subtraj.cli.main import main\n"
             f"sys.argv = ['subtraj', 'convert', {str(program)!r}, '-o', "
             f"{str(tmp_path / 'o.ngc')!r}]\n"
             "try:\n    main()\nexcept SystemExit as done:\n    assert not done.code\n"
             "print(sorted(m for m in ('yaml', 'multiprocessing', 'numpy.ma') "
             "if m in sys.modules and m not in eager))\n")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                          check=True, env={"SUBTRAJ_WORKERS": "0", "PATH": ""})
    assert done.stdout.strip() == "[]"


def test_every_key_is_declared_once_and_documented() -> None:
    names = [key.name for key in KEYS]
    assert len(names) == len(set(names))
    table = reference()
    assert table.count("\n") == len(KEYS) + 1
    docs = (ROOT / "docs" / "gcode.md").read_text(encoding="utf-8")
    assert table in docs, "docs/gcode.md must carry subtraj.gcode.profiles.reference()"


def test_linuxcnc_is_what_its_file_says() -> None:
    linuxcnc = load_profile("linuxcnc")
    assert (linuxcnc.controller.period_s, linuxcnc.controller.block_periods,
            linuxcnc.controller.block_rate, linuxcnc.controller.lookahead,
            linuxcnc.controller.accel_mm_s2, linuxcnc.controller.blend_share) == (
        0.001, 2, 1000, 50, 1000.0, 0.5)
    assert linuxcnc.controller.blends and linuxcnc.writing.path_mode == "G64 P{band} Q0"
    assert (linuxcnc.writing.max_line_length, linuxcnc.reading.checksums,
            linuxcnc.reading.program_end) == (252, False, True)


def test_grbl_limits() -> None:
    grbl = load_profile("grbl")
    assert grbl.writing.max_line_length == 80 and grbl.writing.max_digits == 8
    for code in ("G64", "G5", "G90.1", "g64", "G05"):
        assert not grbl.writing.accepts(code), code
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
        ("decimals: 13\n", r"key 'decimals': must be auto or a whole number from 0 to 12"),
        ("max_line_length: 5\n", r"key 'max_line_length': must be a whole number from 20 to "),
        ("max_digits: true\n", r"key 'max_digits'"),
        ("codes: G1\n", r"key 'codes': must be all or a list of codes"),
        ("codes: [G1, X5]\n", r"key 'codes': 'X5' is not a G or M code"),
        ("refuse: all\n", r"key 'refuse': must be a list of codes"),
        ("accel: 1e300\n", r"p.yaml:1: key 'accel': must be a quantity like 1000mm/s\^2, from"),
        ("period: 10s\n", r"key 'period': must be a quantity like 1ms, from 0.000001 to 1 s"),
        ("path_mode: G64 P-1\n", r"key 'path_mode': P must be zero or more"),
        ("default_mode: G64 Q-0.5\n", r"key 'default_mode': Q must be zero or more"),
        ("path_mode: G1 X1\n", r"key 'path_mode': must be G61, G61.1 or G64"),
        ('name: "a\\nG0 X500"\n', r"key 'name': must be one line of text.*control character"),
        ("name: x\nname: y\n", r"p.yaml:2: key 'name': given twice \(first on line 1\)"),
        ("codes: [[G1]]\n", r"p.yaml:1: key 'codes': must be all or a list of codes.*nested"),
        ("period: {a: 1}\n", r"key 'period'.*nested"),
        ("lookahead: 0\n", r"key 'lookahead': must be a whole number from 1 to"),
        ("path_share: 1.5\n", r"key 'path_share': must be a number from 0 to 0.9"),
        ("max_feed: 10 furlongs\n", r"key 'max_feed'"),
        ("name: [1]\n", r"key 'name': must be one line of text"),
        ("- a\n- b\n", r"p.yaml: a profile must be a mapping"),
        ("period: [1ms\n", r"^p.yaml:2:1: not valid YAML: .*expected ',' or ']'[^\n]*$"),
        ("a: b: c\n", r"^p.yaml:1:5: not valid YAML: mapping values are not allowed here$"),
    ],
)
def test_profile_errors_name_file_and_key(text: str, match: str) -> None:
    with pytest.raises(UsageError) as err:
        parse_profile(text, source="p.yaml")
    assert "\n" not in str(err.value)
    assert re.search(match, str(err.value)), str(err.value)


def test_nesting_far_deeper_than_a_profile_is_refused_in_a_line() -> None:
    with pytest.raises(UsageError, match="nested") as err:
        parse_profile("codes: " + "[" * 900 + "]" * 900 + "\n", source="p.yaml")
    assert "\n" not in str(err.value)


def test_a_profile_file_is_read_in_any_encoding_and_capped(tmp_path: Path) -> None:
    text = "name: fräse\nperiod: 2ms\n"
    for encoding in ("utf-8", "utf-8-sig", "utf-16", "utf-32", "latin-1"):
        path = tmp_path / f"{encoding}.yaml"
        path.write_bytes(text.encode(encoding))
        profile = load_profile(str(path))
        assert (profile.name, profile.controller.period_s) == ("fräse", 0.002), encoding
    big = tmp_path / "big.yaml"
    big.write_bytes(b"# " + b"x" * MAX_PROFILE_BYTES + b"\n")
    with pytest.raises(UsageError, match="larger than 64 KiB"):
        load_profile(str(big))
    with pytest.raises(UsageError, match="larger than 64 KiB"):
        load_profile("/dev/zero")


def test_user_profile_file(tmp_path: Path) -> None:
    path = tmp_path / "mill.yaml"
    path.write_text("name: mill\nperiod: 250us\nmax_feed: 3000mm/min\ndecimals: 4\n"
                    "codes: [G0, G1, G90, G91, M3, M5]\n")
    profile = load_profile(str(path))
    assert (profile.controller.period_s, profile.controller.max_feed_mm_min,
            profile.writing.decimals) == (0.00025, 3000.0, 4)
    assert profile.writing.accepts("M3") and not profile.writing.accepts("M8")
    assert isinstance(profile, Profile) and profile.source == str(path)
    with pytest.raises(UsageError, match="unknown profile 'nope'"):
        load_profile("nope")
    with pytest.raises(UsageError, match="cannot read profile"):
        load_profile(str(tmp_path / "missing.yaml"))


def test_decimals_are_lowered_to_fit_grbl_or_refused() -> None:
    grbl, linuxcnc = (GCODE.digits(load_profile(name)) for name in ("grbl", "linuxcnc"))
    auto = dict(chord_mm=0.001, unit_mm=1.0, max_abs=1234.5, axes=3)
    assert run_decimals(digits=linuxcnc, **auto) == 7
    assert run_decimals(digits=grbl, **auto) == 4  # 4 digits before the point, 8 in all
    with pytest.raises(UsageError, match="do not fit profile 'grbl'"):
        run_decimals(digits=grbl, requested=6, **auto)
    assert run_decimals(digits=grbl, requested=4, **auto) == 4
