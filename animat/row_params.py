"""Rows of one batch with different params: each row of a job may carry its own values of the
params its modules list in ``row_params`` (learning rates, a schedule's start value, an initial
width), so that many settings of them run in lock-step as one batch (``animat tune`` with
``tune.batch``, docs/tuning.md).

A job's ``rows`` is one dict per row, param path (``agent.modules.code.lr_centre``) → number. The
module then gets params in which each such field holds a ``(B,)`` array: a plain float field the
array itself, a schedule (:class:`~animat.dsl.schedules.Schedule`) its start value (its end and
length stay as written, as when ``animat tune`` writes a setting into a file). Every operation a
module does with such a param is elementwise, so a row computes exactly the numbers it computes in
a batch of its own with those values written into the file (tested, bit for bit).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from pydantic import BaseModel

from .dsl.schedules import Schedule

PREFIX = ("agent", "modules")


def split_path(path: str) -> tuple[str, str] | None:
    """``agent.modules.<module>.<field path>`` → (module, field path); None for another path."""
    parts = path.split(".")
    if len(parts) < 4 or tuple(parts[:2]) != PREFIX:
        return None
    return parts[2], ".".join(parts[3:])


def problem(path: str, module_types: dict[str, type]) -> str | None:
    """Why ``path`` cannot differ between the rows of a batch (None when it can)."""
    where = split_path(path)
    if where is None:
        return f"'{path}' is not a module param (agent.modules.NAME.PARAM): it cannot differ between rows"
    name, field = where
    cls = module_types.get(name)
    if cls is None:
        return f"'{path}': there is no module '{name}'"
    allowed = getattr(cls, "row_params", ())
    if field not in allowed:
        return (f"'{path}': {cls.type_name or cls.__name__} cannot take one value per row for '{field}' "
                f"(it can for: {', '.join(allowed) or 'none'})")
    return None


def module_rows(rows: list[dict[str, float]]) -> dict[str, dict[str, np.ndarray]]:
    """Per module, field path → the ``(B,)`` values of ``rows`` (every row names the same paths)."""
    out: dict[str, dict[str, np.ndarray]] = {}
    paths = list(rows[0]) if rows else []
    for path in paths:
        where = split_path(path)
        if where is None:
            raise ValueError(f"'{path}' is not a module param")
        out.setdefault(where[0], {})[where[1]] = np.array([float(r[path]) for r in rows])
    return out


def with_rows(params: BaseModel, values: dict[str, np.ndarray]) -> BaseModel:
    """``params`` with each field path of ``values`` holding its ``(B,)`` array (no validation: the
    values were validated as numbers, written into the scenario, before the batch was built)."""
    for field, arr in values.items():
        params = _put(params, field.split("."), arr)
    return params


def _put(model: BaseModel, keys: list[str], arr: np.ndarray) -> BaseModel:
    head, rest = keys[0], keys[1:]
    current: Any = getattr(model, head)
    if rest:
        new = _put(current, rest, arr)
    elif isinstance(current, Schedule):
        new = current.model_copy(update={"start": arr})
    else:
        new = arr
    return model.model_copy(update={head: new})


# ----------------------------------------------------------------------------- sweep cells as rows

GROUP_ROWS = 1024  # rows of one merged job at most, unless a batch size is given


def groupable(scenario) -> bool:
    """Whether the cells of ``scenario``'s sweep may run as rows of shared jobs: every axis is a param its
    module takes per row, every value a number, and no figure rebuilds the agent from a job's checkpoint."""
    axes = scenario.spec.sweep
    if not axes or len(scenario.cells) < 2:
        return False
    if any(problem(path, scenario.module_classes) for path in axes):
        return False
    if any(isinstance(v, bool) or not isinstance(v, (int, float)) for values in axes.values() for v in values):
        return False
    return not any(getattr(f, "source", "") == "run_dir" for f in scenario.figures)


def group_jobs(scenario, jobs: list, limit: int | None = None) -> list:
    """``jobs`` with consecutive jobs of different cells merged into one, up to ``limit`` rows (default
    :data:`GROUP_ROWS`), when the sweep is :func:`groupable`: each merged job lists its ``members`` (the
    planned jobs, whose parts it writes) and gives every row its cell's values in ``rows``."""
    from .rundir import Job

    if not jobs or not groupable(scenario):
        return jobs
    limit = limit or GROUP_ROWS
    axes = list(scenario.spec.sweep)
    out, members = [], []

    def flush() -> None:
        if len(members) == 1:
            out.append(members[0])
        elif members:
            first = members[0]
            rows = [{a: float(m.params[a]) for a in axes} for m in members for _ in m.runs]
            out.append(Job(first.index, first.cell, first.params, [r for m in members for r in m.runs], rows,
                           members=list(members)))
        members.clear()

    for job in jobs:
        if members and sum(len(m.runs) for m in members) + len(job.runs) > limit:
            flush()
        members.append(job)
    flush()
    return out
