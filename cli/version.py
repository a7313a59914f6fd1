"""subtraj's version: the one place it is written (``pyproject.toml`` reads it from here, so the
installed metadata says the same; reading the metadata costs an ``importlib.metadata`` import,
about 40 ms of every run)."""

from __future__ import annotations

#: The package version.
VERSION = "0.1.0"


def package_version() -> str:
    """The version of the running subtraj."""
    return VERSION
