"""A search space on a scenario document: which paths a variant has, Optuna's distributions, writing a
setting in (a schedule's start value when the path holds a schedule)."""

from __future__ import annotations

from typing import Any

from animat.dsl.tune import ParamRange

SCHEDULE_KINDS = ("linear", "exponential")


def lookup(data: Any, path: str) -> tuple[bool, Any]:
    """(found, value) of a dotted path in plain YAML data (list items by index)."""
    node = data
    for part in path.split("."):
        if isinstance(node, dict) and part in node:
            node = node[part]
        elif isinstance(node, list) and part.isdigit() and int(part) < len(node):
            node = node[int(part)]
        else:
            return False, None
    return True, node


def applicable(data: Any, space: dict[str, ParamRange]) -> dict[str, ParamRange]:
    """The part of ``space`` whose paths the scenario sets (a variant without priors has no lr_scale)."""
    return {path: r for path, r in space.items() if lookup(data, path)[0]}


def write_setting(data: dict, setting: dict[str, Any]) -> None:
    """Write ``setting`` (path -> value) into ``data`` in place; a schedule gets a new start value."""
    from animat.dsl.validate import _set

    for path, value in setting.items():
        found, current = lookup(data, path)
        if found and isinstance(current, dict):
            kinds = [k for k in SCHEDULE_KINDS if k in current and isinstance(current[k], list)]
            if kinds:
                current[kinds[0]] = [value, *current[kinds[0]][1:]]
                continue
        _set(data, path.split("."), value)


def distributions(space: dict[str, ParamRange]) -> dict[str, Any]:
    """Optuna distributions, one per path."""
    from optuna.distributions import CategoricalDistribution, FloatDistribution, IntDistribution

    out: dict[str, Any] = {}
    for path, r in space.items():
        if r.kind == "choice":
            out[path] = CategoricalDistribution(r.choice)
        elif r.kind == "int":
            out[path] = IntDistribution(*r.bounds)
        else:
            lo, hi = r.bounds
            out[path] = FloatDistribution(float(lo), float(hi), log=r.kind == "log")
    return out


def at_edge(r: ParamRange, value: Any, margin: float = 0.05) -> bool:
    """Whether a chosen value lies within ``margin`` of its range's ends (log ranges: in log units):
    a best setting there says the range was too small."""
    import math

    if r.kind == "choice":
        return False
    lo, hi = r.bounds
    if r.kind == "log":
        lo, hi, value = math.log(lo), math.log(hi), math.log(value)
    span = hi - lo
    return value - lo <= margin * span or hi - value <= margin * span
