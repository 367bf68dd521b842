"""animat: modular adaptive agents described in YAML (Prescott 1993, as scenario files).

    import animat
    run = animat.run("scenarios/ch2_random_walk_repeated.yaml", runs=10)   # docs/python.md
    run.metrics                                                              # a pandas DataFrame

Names are imported lazily so that ``animat --help`` does not pay for numpy.
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

_EXPORTS = {
    "Scenario": "animat.dsl", "ScenarioError": "animat.dsl", "load_scenario": "animat.dsl",
    "load_scenario_text": "animat.dsl", "In": "animat.module", "Module": "animat.module",
    "Out": "animat.module", "Params": "animat.module", "module": "animat.module", "world": "animat.module",
    "Simulation": "animat.scheduler", "check_module": "animat.checks",
    "run": "animat.api", "load_run": "animat.api", "Run": "animat.api",
}
__all__ = [*_EXPORTS, "__version__"]


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'animat' has no attribute {name!r}")
