"""One subject's Optuna study: evaluate settings through the run engine, prune, resume, confirm.

A setting is one Optuna trial, evaluated by :func:`evaluate_trial` with the tuning seeds as batched
jobs (``packs`` of them) in its own directory, ``settings/<hash>/``, that holds the jobs'
checkpoints: an interrupted setting resumes where it stopped. Studies live in an Optuna RDB storage
(SQLite, ``study.db`` in the tuning run directory, by default), so any process that opens the same
storage works on the same study: a resumed run, or a second process joining it.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import socket
import time
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from animat.metrics import stat

from .subject import Plan, Subject


def storage_url(out: Path) -> str:
    return f"sqlite:///{Path(out).resolve() / 'study.db'}"


def open_study(plan: Plan, subject: Subject, storage: str):
    """The subject's study in ``storage`` (created on first use), with the plan's sampler and pruner."""
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
    spec = plan.spec
    rdb = _storage(storage)
    try:  # a resumed study: seed the sampler past the settings already drawn, not the same ones again
        done = len(optuna.load_study(study_name=subject.name, storage=rdb).trials)
    except KeyError:
        done = 0
    seed = plan.tune_seed + done
    if spec.sampler == "random":
        sampler = optuna.samplers.RandomSampler(seed=seed)
    else:  # constant_liar: a setting still being evaluated (by a worker of this process or by another
        # process) counts as a bad one, so a setting asked while others run is not drawn next to them
        sampler = optuna.samplers.TPESampler(seed=seed, n_startup_trials=spec.startup, multivariate=True,
                                             constant_liar=True)
    pruner = (optuna.pruners.MedianPruner(n_startup_trials=5, n_warmup_steps=0) if spec.pruner == "median"
              else optuna.pruners.NopPruner())
    return optuna.create_study(study_name=subject.name, storage=rdb, sampler=sampler, pruner=pruner,
                               direction=spec.objective.direction, load_if_exists=True)


def _storage(url: str):
    """Optuna's RDB storage; two processes creating one SQLite file at once may race on its tables,
    so the loser tries again once they exist."""
    import optuna
    from sqlalchemy.exc import OperationalError

    kwargs = {"connect_args": {"timeout": 60}} if url.startswith("sqlite") else {}
    for attempt in range(5):
        try:
            return optuna.storages.RDBStorage(url, engine_kwargs=kwargs)
        except OperationalError:
            if attempt == 4:
                raise
            time.sleep(0.5 * (attempt + 1))


def setting_dir(out: Path, setting: dict[str, Any] | list[dict[str, Any]], prefix: str = "") -> Path:
    """Where a setting (or, with ``prefix="batch-"``, a batch of settings) keeps its jobs' files."""
    key = hashlib.sha1(json.dumps(setting, sort_keys=True).encode()).hexdigest()[:12]
    return Path(out) / "settings" / f"{prefix}{key}"


def cells_mean(table: np.ndarray) -> np.ndarray:
    """Per run, the mean over a sweep's cells (rows of ``table``) of the values that are not NaN (NaN for a
    run no cell has a value of yet)."""
    counts = (~np.isnan(table)).sum(axis=0)
    with np.errstate(invalid="ignore"):
        return np.where(counts > 0, np.nansum(table, axis=0) / np.maximum(counts, 1), np.nan)


def run_values(summary: dict, metric: str) -> np.ndarray:
    """The objective metric per run from a run summary (a sweep's cells averaged run by run)."""
    def values(metrics: dict) -> np.ndarray:
        m = metrics.get(metric)
        return np.array([np.nan if v is None else v for v in m["values"]], float) if m else np.array([])

    if summary["cells"]:
        rows = [values(c["metrics"]) for c in summary["cells"] if c["metrics"]]
        if not rows:
            return np.array([])
        return cells_mean(np.vstack(rows))  # a run no pack has reached yet stays NaN
    return values(summary["metrics"])


@dataclass
class Evaluation:
    status: str  # complete | pruned | interrupted | nan | failed
    value: float | None
    packs: int
    seconds: float
    error: dict | None = None  # failed: the job's error, module and traceback


class SettingRun:
    """One setting's evaluation on the tuning seeds, pack by pack, as jobs for a backend.

    :meth:`tasks` gives the jobs of the next pack still to run (a job whose part is in the setting's
    directory has run); once they are back, :meth:`tasks` scores the pack — the objective over the
    seeds done so far, reported to ``trial`` as the intermediate value at step k for the pruner — and
    gives the next pack's jobs, or none when the evaluation is over (:attr:`status` says how)."""

    def __init__(self, plan: Plan, subject: Subject, setting: dict[str, Any], out: Path, trial=None):
        from animat.dsl.validate import validate
        from animat.rundir import plan_jobs

        spec = plan.spec
        self.plan, self.trial = plan, trial
        doc = subject.document(setting, plan.tune_seed, spec.runs, spec.objective.where, bare=True)
        self.scenario = validate(doc)
        self.where = setting_dir(out, setting)
        size = math.ceil(spec.runs / spec.packs)
        jobs = sorted(plan_jobs(self.scenario, size), key=lambda j: (j.runs[0], j.cell))
        self.packs = [[j for j in jobs if j.runs[0] == start] for start in sorted({j.runs[0] for j in jobs})]
        self.k, self.done, self.value = 0, [], None
        self.status: str | None = None
        self.error: dict | None = None
        self.t0 = time.perf_counter()

    def tasks(self) -> list:
        from animat.backends import Task
        from animat.rundir import RunDir

        while self.status is None:
            todo = [j for j in self.packs[self.k] if not RunDir(self.where).part(j).exists()]
            if todo:
                return [Task(self.scenario.doc, j, self.where) for j in todo]
            self._score_pack()
        return []

    def fail(self, error: dict | None) -> None:
        self.status, self.error = "failed", error

    def _score_pack(self) -> None:
        from animat.runs import finish

        spec = self.plan.spec
        self.done += self.packs[self.k]
        self.k += 1
        summary = finish(self.scenario, self.done, self.where, "complete", figures=False).summary
        self.value = stat(run_values(summary, spec.objective.metric), spec.objective.summary)
        if math.isnan(self.value):
            self.status, self.value = "nan", None
        elif self.k == len(self.packs):
            self.status = "complete"
        elif self.trial is not None:
            self.trial.report(self.value, self.k)
            if self.trial.should_prune():
                self.status = "pruned"

    def evaluation(self) -> Evaluation:
        return Evaluation(self.status or "interrupted", self.value if self.status else None, self.k,
                          time.perf_counter() - self.t0, self.error)


def evaluate_setting(plan: Plan, subject: Subject, setting: dict[str, Any], out: Path, holder: dict,
                     trial=None) -> Evaluation:
    """The objective of ``setting`` on the tuning seeds, evaluated in this process (``trial``: where to
    report and ask to prune). :mod:`animat.tune.parallel` runs several settings' jobs on a backend."""
    from animat.backends import run_task

    run = SettingRun(plan, subject, setting, out, trial)
    while tasks := run.tasks():
        for task in tasks:
            result = run_task(task, None, holder) if not holder["interrupt"] else None
            if result is None or result.status == "interrupted":
                return run.evaluation()
            if result.status == "failed":
                run.fail(result.error)
                return run.evaluation()
    return run.evaluation()


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def spent(t) -> bool:
    """A failed trial that used its setting: its objective was NaN, or a job of it failed (raised, or
    lost its worker twice). An interrupted one did not: it is queued again."""
    return bool(t.user_attrs.get("nan") or t.user_attrs.get("error"))


def used(study) -> int:
    """Settings that count against the budget: finished, pruned, failed (NaN or a failed job), or running."""
    from optuna.trial import TrialState

    n = 0
    for t in study.get_trials(deepcopy=False):
        if t.state in (TrialState.COMPLETE, TrialState.PRUNED, TrialState.RUNNING):
            n += 1
        elif t.state == TrialState.FAIL and spent(t):
            n += 1
    return n


def recover(study) -> int:
    """Settings left RUNNING by a process of this machine that is gone (killed, not interrupted) are
    marked failed and queued again with the same params; returns how many."""
    from optuna.trial import TrialState

    host, n = socket.gethostname(), 0
    for t in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
        if t.user_attrs.get("host") == host and not _alive(int(t.user_attrs.get("pid", -1))):
            study.tell(t.number, state=TrialState.FAIL)
            study.enqueue_trial(t.params, user_attrs={"resumes": t.number})
            n += 1
    return n


def others_running(study) -> int:
    from optuna.trial import TrialState

    return len(study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)))


def prepare_study(plan: Plan, subject: Subject, storage: str):
    """Open the subject's study, requeue settings a dead process left running, queue the baseline."""
    study = open_study(plan, subject, storage)
    recover(study)
    if plan.spec.baseline and not study.trials:
        study.enqueue_trial(subject.current(), user_attrs={"baseline": True}, skip_if_exists=True)
    return study


def counted(study, budget: int) -> list:
    """The first ``budget`` settings that count (finished, pruned, NaN, failed), in order of their trial
    numbers: settings past the budget (another process's, or an earlier run's with a larger budget) do
    not take part."""
    from optuna.trial import TrialState

    keep = [t for t in study.get_trials(deepcopy=False) if t.state in (TrialState.COMPLETE, TrialState.PRUNED)
            or (t.state == TrialState.FAIL and spent(t))]
    return keep[:budget]


def best_trial(study, budget: int, direction: str):
    from optuna.trial import TrialState

    done = [t for t in counted(study, budget) if t.state == TrialState.COMPLETE]
    if not done:
        raise ValueError("no setting finished")
    return (max if direction == "maximize" else min)(done, key=lambda t: t.value)


def setting_line(study, subject: Subject, number: int, ev: Evaluation, budget: int, direction: str) -> str:
    try:
        best = f"best {best_trial(study, budget, direction).value:.4g}"
    except ValueError:
        best = "no best yet"
    if ev.status == "complete":
        what = f"{ev.value:.4g}"
    elif ev.status == "pruned":
        what = f"pruned after {ev.packs} pack(s) at {ev.value:.4g}"
    elif ev.status == "nan":
        what = "objective NaN"
    else:
        what = f"failed: {(ev.error or {}).get('error', 'a job failed')}"
    n = len(counted(study, budget))
    return f"{subject.name}: setting {n}/{budget} (#{number}) {what} ({best}) {ev.seconds:.1f} s"
