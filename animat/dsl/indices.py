"""Run, trial and cell indices of ``record:`` and ``figures:`` checked against the scenario's sizes.

A trial index counts within its phase from 0 (``record: [{trials: [99]}]`` in a 60-trial phase
records nothing; a ``trajectories`` figure ``at: [60]`` draws an empty panel). An index past what
the file itself says is an error. One past a phase that an override shortened (``--set``,
``--quick`` or a tuning file's ``tune.set``) is a warning instead: the scenario is right, the shorter
run just has no such trial.
"""

from __future__ import annotations

import math
from typing import Any

from .errors import Problem
from .loader import Document


def phase_trials(spec: Any) -> dict[str, tuple[int, tuple]]:
    """Phase name -> (its trials, the path of the key that says so)."""
    phases = spec.schedule.phases
    if not phases:
        return {"main": (spec.schedule.trials, ("schedule", "trials"))}
    return {p.name: (p.trials, ("schedule", "phases", i, "trials")) for i, p in enumerate(phases)}


def index_problems(spec: Any, figures: list, doc: Document, top: bool = True) -> tuple[list[Problem], list[Problem]]:
    """(errors, warnings) of the indices of ``record:`` and of the validated ``figures``; ``top`` is False
    for one cell of a sweep (whose own spec has no sweep left: its figures' cells are not checked again)."""
    errors: list[Problem] = []
    warnings: list[Problem] = []
    trials = phase_trials(spec)
    cells = math.prod(len(v) for v in spec.sweep.values()) if spec.sweep else 1

    def overridden(*paths: tuple) -> bool:
        return any(doc.where(p)[0] == "--set" for p in paths)

    def index_past(path: tuple, keys: list[tuple], what: str, count: str) -> None:
        """A figure's run or cell past the scenario's: an error, or a warning where an override shrank it."""
        if overridden(*keys):
            warnings.append(doc.problem(path, f"{what} of this run, which an override shortened to {count}: "
                                        "the figure is skipped"))
        else:
            errors.append(doc.problem(path, f"{what}: the scenario has {count}"))

    def trial_index(path: tuple, k: int, phase: str | None, then: str) -> None:
        names = [phase] if phase in trials else list(trials)
        n, key = max((trials[name] for name in names), key=lambda t: t[0])
        if k < n:
            return
        where = f"phase '{names[0]}'" if len(names) == 1 else "the longest phase"
        count = f"{n} trial{'s' if n != 1 else ''}"
        if doc.where(key)[0] == "--set":
            warnings.append(doc.problem(path, f"trial {k} (0-based) is past the end of {where}, which an override "
                                        f"shortened to {count}: {then}"))
        else:
            errors.append(doc.problem(path, f"trial {k} (0-based) is past the end of {where}, which has {count} "
                                      f"(trials count from 0 within a phase): {then}"))

    for i, r in enumerate(spec.record):
        for j, run in enumerate(r.runs or []):
            if run >= spec.runs:
                errors.append(doc.problem(("record", i, "runs", j), f"run {run} (0-based) is not a run: the "
                                          f"scenario has {spec.runs} run{'s' if spec.runs != 1 else ''}"))
        for j, k in enumerate(r.trials or []):
            trial_index(("record", i, "trials", j), k, r.phase, "nothing would be recorded for it")
    for i, fig in enumerate(figures):
        path = ("figures", i)
        run = getattr(fig, "run", None)
        if isinstance(run, int) and run >= spec.runs:
            index_past(path + ("run",), [("runs",)], f"run {run} (0-based) is not a run",
                       f"{spec.runs} run{'s' if spec.runs != 1 else ''}")
        cell = getattr(fig, "cell", None)
        if top and isinstance(cell, int) and cell >= cells:
            index_past(path + ("cell",), [("sweep",), *(("sweep", a) for a in spec.sweep or {})],
                       f"cell {cell} (0-based) is not a sweep cell", str(cells))
        phase = getattr(fig, "phase", None)
        at = getattr(fig, "at", None)
        for j, k in enumerate(at if isinstance(at, list) else []):
            if isinstance(k, int):
                trial_index(path + ("at", j), k, phase, "its panel would be empty")
        trial = getattr(fig, "trial", None)
        if isinstance(trial, int) and not isinstance(trial, bool):
            trial_index(path + ("trial",), trial, phase, "the figure would be empty")
    return errors, warnings
