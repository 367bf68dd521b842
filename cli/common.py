"""What every command shares. A command module imports from here, never from ``cli/main.py``
(which imports every command module to register it: the other way would be a cycle)."""

from __future__ import annotations

from pathlib import Path
from typing import NoReturn

import typer


def table_console(stderr: bool = False):
    """The console the commands print tables on (``animat.summary_text.table_console``: piped, no cell cut)."""
    from animat.summary_text import table_console as make

    return make(stderr)


def fail(exc: BaseException) -> NoReturn:
    """Print located problems to stderr and exit 2 (no traceback)."""
    typer.echo(str(exc), err=True)
    n = len(getattr(exc, "problems", [])) or 1
    typer.echo(f"{n} problem{'s' if n != 1 else ''} found", err=True)
    raise typer.Exit(2)


def load(file: Path, sets: list[str], quick: bool, quiet: bool = False):
    """The validated scenario (exit 2 with its located problems otherwise); its warnings printed on stderr
    unless ``quiet``."""
    from animat.dsl import ScenarioError, load_scenario
    from animat.preload import check

    try:
        scenario = load_scenario(str(file), sets or [], quick=quick)
        check(scenario)  # load: sources read and their shapes checked, as part of validation
    except ScenarioError as exc:
        fail(exc)
    if not quiet:
        warn(scenario.warnings)
    return scenario


def warn(problems: list) -> None:
    """Each warning as ``file:line:col: warning: path: message`` on stderr."""
    for p in problems:
        typer.echo(f"{p.file}:{p.line}:{p.col}: warning: {p.path}: {p.message}", err=True)


def open_run_dir(path: Path, what: str = "a run directory"):
    """(RunDir, source, scenario) of an existing run directory; every way it can be wrong is exit 2."""
    from animat.dsl import ScenarioError
    from animat.rundir import RunDir, RunDirError

    rd = RunDir(path)
    try:
        source = rd.source()
        return rd, source, rd.scenario(source)
    except OSError as exc:
        stop(f"{path}: not {what} ({exc.strerror}: {exc.filename})")
    except RunDirError as exc:
        stop(str(exc))
    except ScenarioError as exc:
        fail(exc)


def stop(message: str) -> None:
    """A problem with a file or directory that is not a scenario's: the message, exit 2."""
    typer.echo(message, err=True)
    raise typer.Exit(2)
