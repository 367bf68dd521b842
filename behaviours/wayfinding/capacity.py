"""The way-finders' fixed capacities (docs/writing-a-module.md, "Variable-size memory"): how many
landmark identities an arena can show, and the error when a capacity the user gave is exceeded.

- At validation, :func:`arena_identities` counts from the arena's params the identities a
  ``landmark_sensor`` can report: the landmarks' ids (fixed ones and ``layout.landmarks.count``
  random ones), or, where landmarks look alike, their kinds (the fixed kinds and the
  ``layout.landmarks.kinds`` values) — the smaller of the two, since a sensor reports one or the other.
  A capacity of landmark units below it cannot hold what the arena shows.
- At run time, :func:`capacity_error` is what a full memory raises: a
  :class:`~animat.errors.CapacityError` naming the module, the param, the run and trial, and a value
  to set.
"""

from __future__ import annotations

from typing import Any

from animat.errors import CapacityError


def arena_identities(world_params: Any) -> int | None:
    """The fewest identities an arena's landmark_sensor can report (see the module docstring); None when
    ``world_params`` are not an arena's."""
    if not hasattr(world_params, "landmarks") or not hasattr(world_params, "layout"):
        return None
    fixed = list(world_params.landmarks)
    spec = world_params.layout.landmarks if world_params.layout is not None else None
    ids = len(fixed) + (spec.count if spec is not None else 0)
    kinds = {m.id if m.kind is None else m.kind for m in fixed}
    if spec is not None and spec.count:
        if spec.kinds is None:  # each random landmark is its own kind: its id, numbered after the fixed ones
            first = max((m.id for m in fixed), default=-1) + 1
            kinds |= set(range(first, first + spec.count))
        else:
            kinds |= set(range(spec.kinds))
    return min(ids, len(kinds))


def ordinal(n: int) -> str:
    return f"{n}{'th' if 10 <= n % 100 <= 20 else {1: 'st', 2: 'nd', 3: 'rd'}.get(n % 10, 'th')}"


def capacity_error(module: Any, param: str, capacity: int, what: str, run: int, trial: int, suggest: int,
                   why: str) -> CapacityError:
    """``<type> '<name>': <param>: <capacity> is too small: run <run> <what> in its <n-th> trial; set
    agent.modules.<name>.<param> to <suggest> or more (<why>)``; ``trial`` is 0-based, counted over phases."""
    return CapacityError(f"{module.type_name} '{module.name}': {param}: {capacity} is too small: run {run} {what} "
                         f"in its {ordinal(trial + 1)} trial; set agent.modules.{module.name}.{param} to {suggest} "
                         f"or more ({why})")
