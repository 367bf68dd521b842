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
