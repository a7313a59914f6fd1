"""Machine profiles: what a controller reads, what it accepts, and how its planner runs.

A :class:`Profile` has three parts: :class:`Reading` (how the controller reads a program, and
so how subtraj reads the input for it), :class:`Writing` (what the output may hold: digits,
line length, codes, the path mode lines) and its :class:`~subtraj.core.job.Controller` (the
servo period, the maximum feed and the planner model that the pipeline plans blocks for).
Every key is declared once, in :data:`subtraj.gcode.profile_keys.KEYS`; this module reads
profiles by that declaration.  The shipped ones (``linuxcnc``, the default, ``grbl``,
``generic``) live in ``builtin_profiles/`` beside this module; ``--profile FILE.yaml`` loads a
user's own.  Every error names the file and the key (and its line): ``FILE:LINE: key 'k':
what is wrong``.

A shipped profile is read from the JSON copy of its parsed YAML that the build writes beside
it (:mod:`subtraj.gcode.profile_cache`), which spares a conversion the import and parse of
YAML; where that copy is missing or is not of the YAML beside it, the YAML is read.
"""

from __future__ import annotations

import codecs
import dataclasses
import os
from dataclasses import dataclass, field
from functools import lru_cache
from typing import TYPE_CHECKING, Any

from subtraj.core.errors import InputError, UsageError
from subtraj.core.job import Controller
from subtraj.gcode.codes import code_name, normal_code
from subtraj.gcode.lexer import tokenize
from subtraj.gcode.profile_cache import CACHE_SUFFIX, cached_data
from subtraj.gcode.profile_keys import KEYS, KEYS_BY_NAME, BadValue

if TYPE_CHECKING:
    import yaml

__all__ = [
    "Profile",
    "Reading",
    "Writing",
    "check_line",
    "load_profile",
    "profile_path",
    "parse_profile",
    "read_profile_text",
    "builtin_profiles",
    "reference",
    "DEFAULT_PROFILE",
    "PROFILE_DIR",
    "MAX_PROFILE_BYTES",
]

#: Where the shipped profiles are (package data beside this module).
PROFILE_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "builtin_profiles")
#: The profile used where none is named.
DEFAULT_PROFILE = "linuxcnc"
#: A profile file is a few hundred bytes; anything bigger than this is not one.
MAX_PROFILE_BYTES = 64 * 1024


@dataclass(frozen=True)
class Reading:
    """How the controller reads a program: checksums : lines may end in a ``*NN`` checksum;
    program_end : a program without M2, M30 or a closing '%' is warned about."""

    checksums: bool = True
    program_end: bool = False


@dataclass(frozen=True)
class Writing:
    """What the output may hold.  None means 'no limit' (or 'choose', for decimals).

    decimals : digits after the point of generated coordinates.  max_line_length : characters
    per line after stripping (verbatim lines included).  max_digits : digits per number.
    codes : accepted G/M codes ('G64', 'M3'; None = all); refuse : codes refused anyway.
    path_mode : the line each run needs (``{band}`` stands for its share of the band, in
    program units); default_mode : the path mode where a program sets none (restored after
    each run).
    """

    decimals: int | None = None
    max_line_length: int | None = None
    max_digits: int | None = None
    codes: frozenset[str] | None = None
    refuse: frozenset[str] = frozenset()
    path_mode: str | None = None
    default_mode: str | None = None

    def accepts(self, code: str) -> bool:
        """Whether the controller takes ``code`` ('G64', 'g01', 'M3')."""
        name = normal_code(code) or code
        if name in self.refuse:
            return False
        return self.codes is None or name in self.codes


@dataclass(frozen=True)
class Profile:
    """A controller: its name, where it came from (``source``, a file name), and the three
    parts (see the module docstring)."""

    name: str
    description: str = ""
    source: str = ""
    reading: Reading = field(default_factory=Reading)
    writing: Writing = field(default_factory=Writing)
    controller: Controller = field(default_factory=Controller)


_PARTS = {"reading": Reading, "writing": Writing, "controller": Controller}


def check_line(profile: Profile, text: str, *, file: str, line: int,
               codes: tuple[str, ...] | None = None) -> None:
    """Raise InputError if a line of the output breaks the profile (its length or a code it
    does not accept).

    codes : the line's G codes, then its M codes ('G0', 'M3'), where the reader knows them
    (:class:`~subtraj.core.toolpath.Verbatim`); None: the line is tokenized for them."""
    writing = profile.writing
    stripped = text.strip()
    if writing.max_line_length is not None and len(stripped) > writing.max_line_length:
        raise InputError(
            f"line is {len(stripped)} characters long; profile {profile.name!r} allows "
            f"{writing.max_line_length}",
            file=file, line=line, col=writing.max_line_length + 1,
        )
    if writing.codes is None and not writing.refuse:
        return
    if codes is None:
        block = tokenize(text, name=file, line=line)
        codes = tuple(code_name("G", tenths) for tenths in block.g) + tuple(
            code_name("M", tenths) for tenths in block.m)
    for name in codes:
        if not writing.accepts(name):
            tenths = round(float(name[1:]) * 10)
            col, written = tokenize(text, name=file, line=line).where(f"{name[0]}{tenths}")
            raise InputError(f"{written!r}: profile {profile.name!r} does not accept {name}",
                             file=file, line=line, col=col)


def builtin_profiles() -> list[str]:
    """Names of the profiles shipped with subtraj."""
    return sorted(p[:-5] for p in os.listdir(PROFILE_DIR) if p.endswith(".yaml"))


def profile_path(spec: str) -> str | None:
    """The file that ``--profile spec`` reads (an input of the run), or None for a shipped
    profile's name."""
    if spec.endswith((".yaml", ".yml")) or os.sep in spec or "/" in spec:
        return spec
    return None


def load_profile(spec: str | None = None) -> Profile:
    """A shipped profile by name (None: :data:`DEFAULT_PROFILE`), or a YAML file by path."""
    spec = DEFAULT_PROFILE if spec is None else spec
    if profile_path(spec) is not None:
        return parse_profile(read_profile_text(spec), source=spec)
    return _builtin(spec)


@lru_cache(maxsize=8)
def _builtin(name: str) -> Profile:
    names = builtin_profiles()
    if name not in names:
        raise UsageError(
            f"unknown profile {name!r}: use one of {', '.join(names)} or a FILE.yaml"
        )
    path = os.path.join(PROFILE_DIR, f"{name}.yaml")
    text = read_profile_text(path)
    cached = cached_data(path + CACHE_SUFFIX, text)
    if cached is not None:
        return _profile(cached, {}, f"{name}.yaml")
    return parse_profile(text, source=f"{name}.yaml")


def read_profile_text(path: str) -> str:
    """The text of the profile file ``path``: at most :data:`MAX_PROFILE_BYTES`, in UTF-8,
    or UTF-16/32 with a byte-order mark, else read as Latin-1 (every byte is a character)."""
    try:
        with open(path, "rb") as handle:
            data = handle.read(MAX_PROFILE_BYTES + 1)
    except OSError as err:
        raise UsageError(f"cannot read profile {path}: {(err.strerror or str(err)).lower()}"
                         ) from None
    if len(data) > MAX_PROFILE_BYTES:
        raise UsageError(f"the profile is larger than {MAX_PROFILE_BYTES // 1024} KiB: not a "
                         "machine profile (a few lines of YAML)", file=path)
    for mark, encoding in ((codecs.BOM_UTF32_LE, "utf-32"), (codecs.BOM_UTF32_BE, "utf-32"),
                           (codecs.BOM_UTF8, "utf-8-sig"), (codecs.BOM_UTF16_LE, "utf-16"),
                           (codecs.BOM_UTF16_BE, "utf-16")):
        if data.startswith(mark):
            try:
                return data.decode(encoding)
            except UnicodeDecodeError as err:
                raise UsageError(f"not valid {encoding.upper()} text at byte {err.start}",
                                 file=path) from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return data.decode("latin-1")


def parse_profile(text: str, *, source: str) -> Profile:
    """Validate a profile's YAML text by the declaration of its keys; errors say
    ``FILE:LINE: key 'k': what is wrong``."""
    import yaml

    lines = _key_lines(text, source)
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as err:  # _key_lines composed it: not expected, but one line still
        raise UsageError(f"not valid YAML: {_problem(err)}", file=source) from None
    return _profile(data, lines, source)


def _profile(data: Any, lines: dict[str, int], source: str) -> Profile:
    """The profile of parsed YAML ``data`` (lines: each top-level key's line, for errors)."""
    if not isinstance(data, dict):
        raise UsageError("a profile must be a mapping of keys to values (key: value lines)",
                         file=source)
    values: dict[str, dict[str, Any]] = {part: {} for part in ("profile", *_PARTS)}
    for name, value in data.items():
        key = KEYS_BY_NAME.get(name) if isinstance(name, str) else None
        where = lines.get(str(name))
        if key is None:
            raise UsageError(f"key {str(name)!r}: unknown key; known keys: "
                             f"{', '.join(KEYS_BY_NAME)}", file=source, line=where)
        try:
            values[key.part][key.attribute] = key.kind.parse(value)
        except BadValue as err:
            raise UsageError(f"key {key.name!r}: {err}", file=source, line=where) from None
    writing = Writing(**values["writing"])
    controller = Controller(**values["controller"], blends=writing.path_mode is not None)
    top = values["profile"]
    return Profile(name=top.get("name") or _stem(source), description=top.get("description", ""),
                   source=source, reading=Reading(**values["reading"]), writing=writing,
                   controller=controller)


def _stem(source: str) -> str:
    stem = os.path.splitext(os.path.basename(source))[0]
    return "".join(c if c.isprintable() else "?" for c in stem)[:64] or "profile"


def _problem(err: yaml.YAMLError) -> str:
    """A YAML error in one line: what is wrong, without the quoted context."""
    problem = getattr(err, "problem", None) or str(err).splitlines()[0]
    context = getattr(err, "context", None)
    return f"{context}: {problem}" if context and context not in problem else str(problem)


def _key_lines(text: str, source: str) -> dict[str, int]:
    """The line of each top-level key; refuses YAML that does not parse (one line with its
    place), nesting deeper than a profile has, and a key given twice."""
    import yaml

    try:
        node = yaml.compose(text)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        raise UsageError(f"not valid YAML: {_problem(err)}", file=source,
                         line=None if mark is None else mark.line + 1,
                         col=None if mark is None else mark.column + 1) from None
    except RecursionError:
        raise UsageError("not a profile: its YAML is nested far deeper than a profile's "
                         "lists", file=source) from None
    if not isinstance(node, yaml.MappingNode):
        return {}
    lines: dict[str, int] = {}
    for key, value in node.value:
        name, line = str(key.value), key.start_mark.line + 1
        if name in lines:
            raise UsageError(f"key {name!r}: given twice (first on line {lines[name]})",
                             file=source, line=line)
        lines[name] = line
        nested = isinstance(value, yaml.MappingNode) or (
            isinstance(value, yaml.SequenceNode)
            and any(not isinstance(item, yaml.ScalarNode) for item in value.value))
        if nested and name in KEYS_BY_NAME:
            raise UsageError(f"key {name!r}: must be {KEYS_BY_NAME[name].kind.wants}, got a "
                             "nested structure", file=source, line=line)
    return lines


def reference() -> str:
    """The reference table of every profile key (Markdown): key, what it holds, what it
    takes, its default.  docs/gcode.md carries it (a test keeps the two the same)."""
    defaults = {
        **{f.name: f.default for part in _PARTS.values() for f in dataclasses.fields(part)
           if f.default is not dataclasses.MISSING},
        "name": "the file's name", "description": "",
    }
    rows = ["| key | what it holds | takes | default |", "|---|---|---|---|"]
    for key in KEYS:
        rows.append(f"| `{key.name}` | {key.doc} | {key.kind.wants} | "
                    f"{_yaml(key.name, defaults.get(key.attribute))} |")
    return "\n".join(rows)


def _yaml(name: str, value: Any) -> str:
    """A default as a profile would write it."""
    if name == "name":
        return "the file's name"
    if value is None:
        return {"decimals": "`auto`", "codes": "`all`"}.get(name, "`null`")
    if isinstance(value, bool):
        return f"`{str(value).lower()}`"
    if isinstance(value, frozenset):
        return f"`[{', '.join(sorted(value))}]`"
    if value == "":
        return "empty"
    return f"`{value}`"
