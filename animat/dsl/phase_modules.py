"""A phase's module param overrides (``schedule.phases[i].modules``): conditions a phase can change.

A phase may give any module other values of its params for that phase only — a sensor's noise, an
odometry's drift, a compass switched to ``carried`` odometry — without touching the learning that
came before (docs/scenario-language.md, "Phases"). Each override is validated by the module's own
``Params`` merged over the module's values, reported at the key it sets; an override that would change
a port's shape, or a param the module reads only when it is built (its class's ``build_params``), is
refused, since the wiring and every buffer are built once for all phases.
"""

from __future__ import annotations

from collections.abc import Callable

from pydantic import BaseModel

from ..errors import Problem, suggest
from .loader import Document
from .schema import ScenarioSpec

FIXED = ("type", "inputs", "use", "load", "frozen")  # module keys that are not params


def phase_module_params(spec: ScenarioSpec, classes: dict[str, type], params: dict[str, BaseModel], doc: Document,
                        validate_params: Callable, problems: list[Problem]) -> list[dict[str, BaseModel]]:
    """Per phase, module name → its params in that phase (only the modules the phase overrides)."""
    names = list(spec.agent.modules)
    per_phase: list[dict[str, BaseModel]] = []
    for i, phase in enumerate(spec.schedule.phases):
        own: dict[str, BaseModel] = {}
        for name, override in phase.modules.items():
            path = ("schedule", "phases", i, "modules", name)
            if name not in names:
                problems.append(doc.problem(path, f"unknown module '{name}'{suggest(name, names)}", key=True))
                continue
            if not isinstance(override, dict):
                problems.append(doc.problem(path, "expected a mapping of this module's params to their values in "
                                            "the phase"))
                continue
            fixed = [k for k in override if k in FIXED]
            for k in fixed:
                problems.append(doc.problem(path + (k,), f"a phase overrides params only; '{k}' is the same in "
                                            "every phase", key=True))
            built = [k for k in override if name in classes and k in getattr(classes[name], "build_params", ())]
            for k in built:
                problems.append(doc.problem(path + (k,), f"{spec.agent.modules[name].type} reads '{k}' only when "
                                            "it is built: it is the same in every phase", key=True))
            fixed += built
            if fixed or name not in classes:
                continue
            merged = {**spec.agent.modules[name].params(), **override}
            got = validate_params(classes[name], merged, doc, path, problems, only=set(override))
            if got is not None:
                own[name] = got
        per_phase.append(own)
    return per_phase


def shape_problems(per_phase: list[dict[str, BaseModel]], classes: dict[str, type], params: dict[str, BaseModel],
                   in_shapes: dict[str, dict], doc: Document) -> list[Problem]:
    """An override that changes a module's shape symbols (its port sizes) is refused."""
    problems = []
    for i, own in enumerate(per_phase):
        for name, pp in own.items():
            cls = classes[name]
            base = cls(name, params[name]).dims(in_shapes.get(name, {}))
            here = cls(name, pp).dims(in_shapes.get(name, {}))
            if base != here:
                problems.append(doc.problem(("schedule", "phases", i, "modules", name),
                                            f"a phase may not change {name}'s port shapes ({base} in the agent, "
                                            f"{here} here)"))
    return problems
