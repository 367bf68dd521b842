"""The rule for a file name inside a run directory's folder: one owner, below the DSL and the run directory
(both use it: a figure's ``file:`` is checked at validation, and every write goes through it)."""

from __future__ import annotations

import os


def name_problem(name: str) -> str | None:
    """Why ``name`` cannot name a file of a run directory's folder (``None`` when it can): it must be
    one plain file name, so that the file lies in that folder whatever the name says."""
    if not isinstance(name, str) or not name:
        return "an empty name"
    if "\x00" in name:
        return "a NUL character in the name"
    if "/" in name or "\\" in name or (os.altsep and os.altsep in name):
        return "a folder in the name ('/' or '\\'): give a plain file name"
    if name in (".", ".."):
        return f"'{name}' is a folder, not a file name"
    if name.startswith("."):
        return "a name starting with '.' (hidden, and the run directory's own temporary files start so)"
    if len(name.encode("utf-8", "surrogateescape")) > 255:
        return "longer than 255 bytes (a file system's limit)"
    return None
