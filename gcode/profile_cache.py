"""The parsed copy of a shipped profile that the build writes beside its YAML.

``NAME.yaml.json`` holds the data ``yaml.safe_load`` gives for ``NAME.yaml`` and that YAML
text itself, so that a conversion reads a shipped profile without importing and
running a YAML parser; a copy that is missing, unreadable or not of the YAML beside it is
ignored (the YAML is read).  It imports nothing of subtraj: the build (``setup.py``) loads it
from the source tree.
"""

from __future__ import annotations

import json
from typing import Any

__all__ = ["CACHE_SUFFIX", "cache_text", "cached_data"]

#: ``NAME.yaml`` has its parsed copy in ``NAME.yaml`` + this.
CACHE_SUFFIX = ".json"


def cache_text(text: str, data: Any) -> str:
    """The JSON copy of a profile's YAML ``text``, parsed into ``data``."""
    return json.dumps({"yaml": text, "data": data}, indent=1, sort_keys=True) + "\n"


def cached_data(path: str, text: str) -> Any:
    """The data of the copy at ``path`` if it is the copy of ``text``, else None."""
    try:
        with open(path, encoding="utf-8") as handle:
            cache = json.load(handle)
    except (OSError, ValueError):
        return None
    if not isinstance(cache, dict) or cache.get("yaml") != text:
        return None
    return cache.get("data")
