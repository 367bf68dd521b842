"""What every command shares. A command module imports from here, never from ``cli/main.py``
(which imports every command module to register it: the other way would be a cycle)."""

from __future__ import annotations

from typing import NoReturn

import typer


def fail(exc: BaseException) -> NoReturn:
    """Print located problems to stderr and exit 2 (no traceback)."""
    typer.echo(str(exc), err=True)
    n = len(getattr(exc, "problems", [])) or 1
    typer.echo(f"{n} problem{'s' if n != 1 else ''} found", err=True)
    raise typer.Exit(2)
