"""subtraj's version: the one place it is written (``pyproject.toml`` reads it from here, so the
installed metadata says the same; reading the metadata costs an ``importlib.metadata`` import,
about 40 ms of every run), and what ``subtraj --version`` says: the version, the form the
compiled kernels run in (``kernels: built | jit | python``, as black says ``compiled: yes``)
and why, and the Python that runs it."""

from __future__ import annotations

import os
import platform

#: The package version.
VERSION = "0.1.0"

#: Where the build writes why it did not build the kernels (``setup.py``).
BUILD_NOTE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "kernel_build.txt")

#: What each form of the kernels means, for ``--version``.
FORMS = {
    "built": "compiled ahead of time, at the install",
    "jit": "numba compiles them at run time for big jobs, small ones run plain Python",
    "python": "plain Python",
}


def package_version() -> str:
    """The version of the running subtraj."""
    return VERSION


def build_note() -> str | None:
    """Why the install did not build the kernels, as the build said it (None: it did, or
    it left no word)."""
    try:
        with open(BUILD_NOTE, encoding="utf-8", errors="replace") as handle:
            return handle.readline().strip() or None
    except OSError:
        return None


def version_text() -> str:
    """The lines of ``subtraj --version``."""
    from subtraj.core.jit import kernel_form

    form = kernel_form()
    why = FORMS[form]
    if form == "python" and os.environ.get("SUBTRAJ_JIT", "") == "0":
        why += ", as SUBTRAJ_JIT=0 asks"
    elif form == "python":
        why += ": numba cannot be imported"
    if form != "built":
        note = build_note()
        if os.environ.get("SUBTRAJ_AOT", "") == "0":
            why += "; SUBTRAJ_AOT=0 leaves the built ones aside"
        elif note is not None:
            why += f"; not built at the install: {note}"
    return (f"subtraj, version {VERSION}\nkernels: {form} ({why})\n"
            f"Python ({platform.python_implementation()}) {platform.python_version()}")
