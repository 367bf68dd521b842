"""The confirmation: the best setting re-run on seeds no setting saw, in its own run directory."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from animat.metrics import stats

from .outputs import write_best
from .study import best_trial, run_values
from .subject import Plan, Subject


@dataclass
class Confirmation:
    setting: dict[str, Any]
    tuned: float  # the best setting's objective on the tuning seeds (optimistic: it was picked for it)
    values: np.ndarray  # the objective metric per confirmation run
    status: str
    path: Path

    @property
    def stats(self) -> dict:
        return stats(self.values)


def confirm(plan: Plan, subject: Subject, study, out: Path, progress: bool, backend=None) -> Confirmation:
    """Write best.yaml and run it, the objective's sweep cell only, on the confirmation seeds
    (``out/confirm/``; an interrupted confirmation resumes there), in this process or on ``backend``."""
    from animat.dsl.loader import load_text
    from animat.dsl.validate import prepare
    from animat.runs import run_scenario

    best = best_trial(study, plan.spec.settings, plan.spec.objective.direction)
    setting = dict(best.params)
    path = out / "best.yaml"
    text = write_best(plan, subject, setting, path)
    sets = subject.narrowing(plan.spec.objective.where)
    scenario = prepare(load_text(text, str(path)), sets)
    run_dir = out / "confirm"
    run_dir.mkdir(parents=True, exist_ok=True)
    source = {"file": str(path), "text": text, "sets": sets, "quick": False}
    outcome = run_scenario(scenario, source, run_dir, workers=1, progress=progress, backend=backend)
    values = run_values(outcome.summary, plan.spec.objective.metric)
    return Confirmation(setting, float(best.value), values, outcome.status, run_dir)
