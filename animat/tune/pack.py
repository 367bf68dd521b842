"""Several settings as rows of one batch (``tune.batch``): K settings × the tuning seeds run in
lock-step as one job per sweep cell, each row with its own values of the searched params
(:mod:`animat.row_params`). The engine's cost per tick is mostly per call, not per row, so on the
chapter-4 X task a batch of 20 settings costs about what 2 cost one by one (docs/tuning.md, the
measurement). Each row computes exactly what the setting computes alone (tested bit for bit), so a
setting's objective does not depend on the settings it was batched with.

A batch's jobs checkpoint in ``settings/batch-<hash>/`` like any job: an interrupted batch resumes
from its checkpoints (its settings are queued again in the same order, so the hash is the same).
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from animat.metrics import per_run, stat

from .study import Evaluation, cells_mean, setting_dir

if TYPE_CHECKING:
    from .subject import Plan, Subject


class BatchRun:
    """K settings evaluated together: one job per sweep cell, K × runs rows (setting-major), the
    tuning seeds repeated for every setting. Same interface as :class:`~animat.tune.study.SettingRun`."""

    def __init__(self, plan: Plan, subject: Subject, settings: list[dict[str, Any]], out: Path):
        from animat.dsl.validate import validate
        from animat.rundir import Job

        spec = plan.spec
        self.plan, self.settings = plan, settings
        doc = subject.document(settings[0], plan.tune_seed, spec.runs, spec.objective.where, bare=True)
        self.scenario = validate(doc)
        self.where = setting_dir(out, settings, prefix="batch-")
        runs = list(range(spec.runs))
        rows = [{p: float(s[p]) for p in subject.space} for s in settings for _ in runs]
        cells = self.scenario.cells or [{}]
        self.jobs = [Job(c, c, params, runs * len(settings), rows) for c, params in enumerate(cells)]
        self.status: str | None = None
        self.error: dict | None = None
        self.values: list[float | None] = [None] * len(settings)
        self.t0 = time.perf_counter()

    def tasks(self) -> list:
        from animat.backends import Task
        from animat.rundir import RunDir

        if self.status is not None:
            return []
        todo = [j for j in self.jobs if not RunDir(self.where).part(j).exists()]
        if todo:
            return [Task(self.scenario.doc, j, self.where) for j in todo]
        self._score()
        return []

    def fail(self, error: dict | None) -> None:
        self.status, self.error = "failed", error

    def _score(self) -> None:
        from animat.rundir import Part, RunDir

        spec = self.plan.spec
        k, r = len(self.settings), spec.runs
        per_cell = []
        for job in self.jobs:
            table, _ = Part.load(RunDir(self.where).part(job))
            per_cell.append(per_run(table, self.scenario, k * r)[spec.objective.metric])
        rows = cells_mean(np.vstack(per_cell))  # (cells, K·runs): a sweep's cells averaged run by run
        self.values = [stat(v, spec.objective.summary) for v in rows.reshape(k, r)]
        self.status = "complete"

    def evaluations(self) -> list[Evaluation]:
        seconds = (time.perf_counter() - self.t0) / len(self.settings)  # the batch's time, shared
        if self.status in (None, "failed"):
            return [Evaluation(self.status or "interrupted", None, 0, seconds, self.error) for _ in self.settings]
        return [Evaluation("nan", None, 1, seconds) if v is None or np.isnan(v) else
                Evaluation("complete", float(v), 1, seconds) for v in self.values]
