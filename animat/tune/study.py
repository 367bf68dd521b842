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
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from animat.metrics import stat

from .space import distributions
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
    else:
        sampler = optuna.samplers.TPESampler(seed=seed, n_startup_trials=spec.startup, multivariate=True)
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


def setting_dir(out: Path, setting: dict[str, Any]) -> Path:
    key = hashlib.sha1(json.dumps(setting, sort_keys=True).encode()).hexdigest()[:12]
    return Path(out) / "settings" / key


def run_values(summary: dict, metric: str) -> np.ndarray:
    """The objective metric per run from a run summary (a sweep's cells averaged run by run)."""
    def values(metrics: dict) -> np.ndarray:
        m = metrics.get(metric)
        return np.array([np.nan if v is None else v for v in m["values"]], float) if m else np.array([])

    if summary["cells"]:
        rows = [values(c["metrics"]) for c in summary["cells"] if c["metrics"]]
        if not rows:
            return np.array([])
        table = np.vstack(rows)
        counts = (~np.isnan(table)).sum(axis=0)
        with np.errstate(invalid="ignore"):  # a run no pack has reached yet stays NaN
            return np.where(counts > 0, np.nansum(table, axis=0) / np.maximum(counts, 1), np.nan)
    return values(summary["metrics"])


@dataclass
class Evaluation:
    status: str  # complete | pruned | interrupted | nan
    value: float | None
    packs: int
    seconds: float


def evaluate_trial(plan: Plan, subject: Subject, trial, out: Path, holder: dict) -> Evaluation:
    """Evaluate one Optuna trial's setting on the tuning seeds, pack by pack, reporting the objective
    over the seeds done so far after each pack to the trial (the pruner's intermediate values)."""
    return evaluate_setting(plan, subject, dict(trial.params), out, holder, trial)


def evaluate_setting(plan: Plan, subject: Subject, setting: dict[str, Any], out: Path, holder: dict,
                     trial=None) -> Evaluation:
    """The objective of ``setting`` on the tuning seeds (``trial``: where to report and ask to prune)."""
    from animat.dsl.validate import validate
    from animat.rundir import RunDir, plan_jobs
    from animat.runs import finish, run_job

    spec = plan.spec
    doc = subject.document(setting, plan.tune_seed, spec.runs, spec.objective.where, bare=True)
    scenario = validate(doc)
    where = setting_dir(out, setting)
    size = math.ceil(spec.runs / spec.packs)
    jobs = sorted(plan_jobs(scenario, size), key=lambda j: (j.runs[0], j.cell))
    packs = [[j for j in jobs if j.runs[0] == start] for start in sorted({j.runs[0] for j in jobs})]
    t0, done, value = time.perf_counter(), [], None
    for k, pack in enumerate(packs, start=1):
        for job in pack:
            if RunDir(where).part(job).exists():
                continue
            if holder["interrupt"] or run_job(scenario.doc, job, where, holder=holder) != "complete":
                return Evaluation("interrupted", None, k - 1, time.perf_counter() - t0)
        done += pack
        summary = finish(scenario, done, where, "complete", figures=False).summary
        v = run_values(summary, spec.objective.metric)
        value = stat(v, spec.objective.summary)
        if math.isnan(value):
            return Evaluation("nan", None, k, time.perf_counter() - t0)
        if k < len(packs) and trial is not None:
            trial.report(value, k)
            if trial.should_prune():
                return Evaluation("pruned", value, k, time.perf_counter() - t0)
    return Evaluation("complete", value, len(packs), time.perf_counter() - t0)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def used(study) -> int:
    """Settings that count against the budget: finished, pruned, failed on the objective, or running."""
    from optuna.trial import TrialState

    n = 0
    for t in study.get_trials(deepcopy=False):
        if t.state in (TrialState.COMPLETE, TrialState.PRUNED, TrialState.RUNNING):
            n += 1
        elif t.state == TrialState.FAIL and t.user_attrs.get("nan"):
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


def evaluate_next(plan: Plan, subject: Subject, study, out: Path, holder: dict) -> tuple[int, Evaluation]:
    """Ask the study for a setting (a queued one first), evaluate it and tell the study the result."""
    from optuna.trial import TrialState

    from .outputs import write_trials

    trial = study.ask(distributions(subject.space))
    trial.set_user_attr("host", socket.gethostname())
    trial.set_user_attr("pid", os.getpid())
    ev = evaluate_trial(plan, subject, trial, out, holder)
    trial.set_user_attr("seconds", round(ev.seconds, 3))
    trial.set_user_attr("packs", ev.packs)
    if ev.status == "interrupted":
        study.tell(trial, state=TrialState.FAIL)
        study.enqueue_trial(trial.params, user_attrs={"resumes": trial.number})
    elif ev.status == "nan":
        trial.set_user_attr("nan", True)
        study.tell(trial, state=TrialState.FAIL)
    elif ev.status == "pruned":
        trial.set_user_attr("partial", ev.value)
        study.tell(trial, state=TrialState.PRUNED)
    else:
        study.tell(trial, ev.value)
    write_trials(study, subject, out / "trials.csv")
    return trial.number, ev


def counted(study, budget: int) -> list:
    """The first ``budget`` settings that count (finished, pruned, NaN), in order: settings past the
    budget (another process's, or an earlier run's with a larger budget) do not take part."""
    from optuna.trial import TrialState

    keep = [t for t in study.get_trials(deepcopy=False) if t.state in (TrialState.COMPLETE, TrialState.PRUNED)
            or (t.state == TrialState.FAIL and t.user_attrs.get("nan"))]
    return keep[:budget]


def best_trial(study, budget: int, direction: str):
    from optuna.trial import TrialState

    done = [t for t in counted(study, budget) if t.state == TrialState.COMPLETE]
    if not done:
        raise ValueError("no setting finished")
    return (max if direction == "maximize" else min)(done, key=lambda t: t.value)


def run_studies(plan: Plan, subjects: list[Subject], studies: list, outs: list[Path], holder: dict,
                echo: Callable[[str], None], wait: bool = True) -> str:
    """Evaluate settings until every subject's budget is used, always the subject with the fewest
    so far: stopped at any time, the variants have had (nearly) equal budgets. ``wait``: then wait for
    other processes' settings of these studies to finish. Returns ``complete`` or ``interrupted``."""
    budget = plan.spec.settings
    while not holder["interrupt"]:
        pending = [i for i, st in enumerate(studies) if used(st) < budget]
        if not pending:
            break
        i = min(pending, key=lambda k: used(studies[k]))
        number, ev = evaluate_next(plan, subjects[i], studies[i], outs[i], holder)
        if ev.status == "interrupted":
            break
        echo(_line(studies[i], subjects[i], number, ev, budget, plan.spec.objective.direction))
    if holder["interrupt"]:
        return "interrupted"
    while wait and any(others_running(st) for st in studies):  # another process still evaluates settings
        if holder["interrupt"]:
            return "interrupted"
        time.sleep(2.0)
    return "complete"


def _line(study, subject: Subject, number: int, ev: Evaluation, budget: int, direction: str) -> str:
    try:
        best = f"best {best_trial(study, budget, direction).value:.4g}"
    except ValueError:
        best = "no best yet"
    what = {"complete": f"{ev.value:.4g}", "pruned": f"pruned after {ev.packs} pack(s) at {ev.value:.4g}",
            "nan": "objective NaN"}[ev.status]
    n = len(counted(study, budget))
    return f"{subject.name}: setting {n}/{budget} (#{number}) {what} ({best}) {ev.seconds:.1f} s"
