"""Golden files for the writers: every folder in tests/golden is one case, run through the
program API (:func:`subtraj.gcode.program.convert_text`).

A case holds ``settings.yaml`` (the keyword options of
:func:`~subtraj.gcode.settings.make_settings`), ``input.*`` (its suffix gives its kind, as
for the command) and ``expected`` (the output, with the version written as ``VERSION``).
``SUBTRAJ_REGOLD=1 pytest tests/test_golden.py`` rewrites the expected files after a
deliberate change (then review the diff).  One case is also run through the command, to
show that the command writes what the API writes.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner

from subtraj.cli.main import cli
from subtraj.cli.version import package_version
from subtraj.gcode.points import POINT_SUFFIXES
from subtraj.gcode.program import convert_text

GOLDEN = Path(__file__).resolve().parent / "golden"
CASES = sorted(p for p in GOLDEN.iterdir() if (p / "settings.yaml").exists())


def _case(case: Path) -> tuple[Path, dict[str, object]]:
    inputs = [p for p in case.iterdir() if p.name.startswith("input")]
    assert len(inputs) == 1, f"{case.name}: exactly one input file"
    options = yaml.safe_load((case / "settings.yaml").read_text()) or {}
    return inputs[0], options


@pytest.mark.parametrize("case", CASES, ids=[p.name for p in CASES])
def test_golden(case: Path) -> None:
    source, options = _case(case)
    kind = "points" if source.suffix.lower() in POINT_SUFFIXES else "gcode"
    text = convert_text(source.read_bytes().decode("latin-1"), name=str(source), kind=kind,
                        version=package_version(), **options)  # type: ignore[arg-type]
    text = text.replace(package_version(), "VERSION")
    expected = case / "expected"
    if os.environ.get("SUBTRAJ_REGOLD"):
        expected.write_bytes(text.encode("latin-1"))
    assert text == expected.read_bytes().decode("latin-1")  # line endings included


def test_the_command_writes_what_the_api_writes(tmp_path: Path) -> None:
    case = GOLDEN / "gcode-grbl-crlf"
    source, _ = _case(case)
    out = tmp_path / "out.tap"
    result = CliRunner().invoke(cli, ["convert", str(source), "--profile", "grbl", "--period",
                                      "20ms", "-o", str(out)])
    assert result.exit_code == 0, result.output
    written = out.read_bytes().decode("latin-1").replace(package_version(), "VERSION")
    assert written == (case / "expected").read_bytes().decode("latin-1")
