"""One subject's Optuna study: evaluate settings through the run engine, prune, resume, confirm.

A setting is one Optuna trial, evaluated by :func:`evaluate_trial` with the tuning seeds as batched
jobs (``packs`` of them) in its own directory, ``settings/<hash>/``, that holds the jobs'
checkpoints: an interrupted setting resumes where it stopped. Studies live in an Optuna RDB storage
(SQLite, ``study.db`` in the tuning run directory, by default), so any process that opens the same
storage works on the same study: a resumed run, or a second process joining it.
"""

from __future__ import annotations

import builtins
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

DEFAULT_STORAGE = "study.db"  # tune.json's storage: study.db of the tuning run directory, wherever it is


class StudyError(Exception):
    """A study that cannot be used (its storage missing, empty, damaged or unwritable, or made for another
    space): exit 2, the message says which and what to do."""


def storage_url(out: Path) -> str:
    return f"sqlite:///{Path(out).resolve() / 'study.db'}"


def stored_storage(storage: str | None) -> str:
    """What tune.json records: the default storage as ``study.db`` (relative to the tuning run directory,
    so that a copied or moved directory uses its own), any other URL as given."""
    return storage or DEFAULT_STORAGE


def storage_of(recorded: str | None, out: Path) -> str:
    """The storage URL of a tuning run directory from what its tune.json records."""
    return storage_url(out) if recorded in (None, DEFAULT_STORAGE) else recorded


def check_resumable(storage: str, out: Path) -> None:
    """On --resume: the default study.db must be there and hold a study (a missing or empty one would
    silently start the study again)."""
    if storage != storage_url(out):
        return
    db = Path(out) / "study.db"
    if not db.is_file():
        raise StudyError(f"{db}: missing; it holds the studies' settings, so the tuning run cannot be resumed "
                         "without it: restore it, or tune again into a new directory")
    if db.stat().st_size == 0:
        raise StudyError(f"{db}: empty (0 bytes); it held the studies' settings: restore it, or tune again "
                         "into a new directory")


def storage_errors() -> tuple[type[BaseException], ...]:
    """What the study's storage raises when its database is damaged, full or read-only."""
    import optuna
    from sqlalchemy.exc import SQLAlchemyError

    return (SQLAlchemyError, optuna.exceptions.StorageInternalError)


def storage_problem(exc: BaseException, storage: str) -> str:
    """A storage error as a sentence naming the database."""
    orig = getattr(exc, "orig", None)
    why = (str(orig or exc).splitlines() or [type(exc).__name__])[0]
    return f"{_where(storage)}: the study's database cannot be used ({why})"


def space_text(space: dict) -> str:
    """A search space as one line, to tell two apart: ``path: kind [lo, hi]; ...`` in path order."""
    return "; ".join(f"{path}: {r.kind} {r.choice if r.kind == 'choice' else r.bounds}"
                     for path, r in sorted(space.items()))


def open_study(plan: Plan, subject: Subject, storage: str, replay: bool = True):
    """The subject's study in ``storage`` (created on first use), with the plan's sampler and pruner.

    The sampler draws what an uninterrupted study draws: seeded with the tuning seed and advanced past
    the settings the study's trials already drew (``replay``; exact for ``sampler: random``, and for TPE
    at ``--workers 1``), so a resumed study goes on as if never stopped. ``replay=False`` (a process
    joining a running study) seeds it past the trials there instead, so that it does not draw the
    settings the driver draws next. A study of the same name made for another space or objective is a
    :class:`StudyError` naming both."""
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
    spec = plan.spec
    rdb = _storage(storage)
    try:
        old = optuna.load_study(study_name=subject.name, storage=rdb)
    except KeyError:
        old = None
    here = {"space": space_text(subject.space), "objective_spec": objective_text(plan)}
    if old is not None:
        _same_study(old, here, subject, storage)
    trials = old.get_trials(deepcopy=False) if old is not None else []
    sampler = make_sampler(plan, plan.tune_seed if replay else plan.tune_seed + 1_000_003 + len(trials))
    if replay and trials:
        _advance(sampler, trials, subject, spec.objective.direction)
    pruner = (optuna.pruners.MedianPruner(n_startup_trials=5, n_warmup_steps=0) if spec.pruner == "median"
              else optuna.pruners.NopPruner())
    study = optuna.create_study(study_name=subject.name, storage=rdb, sampler=sampler, pruner=pruner,
                                direction=spec.objective.direction, load_if_exists=True)
    if old is None:
        for key, value in here.items():
            study.set_user_attr(key, value)
    return study


def objective_text(plan: Plan) -> str:
    o = plan.spec.objective
    where = "".join(f" where {k}={v!r}" for k, v in o.where.items())
    return f"{o.direction} {o.summary} {o.metric}{where}"


def _same_study(old, here: dict, subject: Subject, storage: str) -> None:
    """Refuse a stored study made for another space or objective (its trials would count toward this
    budget with params this space does not have)."""
    from .space import distributions

    attrs = old.user_attrs
    had = {"space": attrs.get("space"), "objective_spec": attrs.get("objective_spec")}
    if had["space"] is None:  # a study from before spaces were recorded: its trials' distributions tell
        dists = distributions(subject.space)
        drawn = [t for t in old.get_trials(deepcopy=False) if t.distributions]
        if any(t.distributions != dists for t in drawn):
            had["space"] = "; ".join(f"{p}: {d}" for p, d in sorted(drawn[0].distributions.items()))
        else:
            had["space"] = here["space"]
    differ = [k for k in ("space", "objective_spec") if had[k] is not None and had[k] != here[k]]
    if differ:
        names = {"space": "space", "objective_spec": "objective"}
        what = " and ".join(names[k] for k in differ)
        lines = "".join(f"\n  stored {names[k]}: {had[k]}\n  this {names[k]}: {here[k]}" for k in differ)
        raise StudyError(f"{_where(storage)}: a study named '{subject.name}' was made with another "
                         f"{what}; its settings cannot count toward this one:{lines}\ntune into a new directory (or "
                         "give another --storage)")


def _where(storage: str) -> str:
    """The database a storage URL names (its file for SQLite)."""
    return storage.removeprefix("sqlite:///") if storage.startswith("sqlite:///") else storage


def make_sampler(plan: Plan, seed: int):
    import optuna

    if plan.spec.sampler == "random":
        return optuna.samplers.RandomSampler(seed=seed)
    # constant_liar: a setting still being evaluated (by a worker of this process or by another
    # process) counts as a bad one, so a setting asked while others run is not drawn next to them
    return optuna.samplers.TPESampler(seed=seed, n_startup_trials=plan.spec.startup, multivariate=True,
                                      constant_liar=True)


def _advance(sampler, trials: list, subject: Subject, direction: str) -> None:
    """Draw, in a study in memory, what each of ``trials`` that the sampler drew (not a queued one) drew,
    with the trials before it as history: the sampler's random state is then where it was after them."""
    import optuna
    from optuna.trial import TrialState

    from .space import distributions

    dists = distributions(subject.space)
    shadow = optuna.create_study(sampler=sampler, direction=direction)
    for t in sorted(trials, key=lambda t: t.number):
        if t.state == TrialState.WAITING:
            continue
        if "fixed_params" not in t.system_attrs:  # drawn by the sampler, not queued (a baseline, a resumed one)
            shadow.tell(shadow.ask(dists), state=TrialState.FAIL)
        shadow.add_trial(t)
    if hasattr(sampler, "_search_space"):  # TPE caches the search space of the one study it served: the shadow
        from optuna.search_space import IntersectionSearchSpace

        sampler._search_space = IntersectionSearchSpace(include_pruned=True)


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


_OS_ERRORS = {c.__name__ for c in vars(builtins).values() if isinstance(c, type) and issubclass(c, OSError)} | {
    "RunDirError", "MemoryError"}


def outside(error: dict | None) -> str | None:
    """Why a job failed for a reason outside the scenario — the disk (full, read-only), another I/O error,
    the machine's memory, a worker lost twice — as a sentence, or ``None`` for a failure of the scenario's
    own (an exception of a module, a NaN). Such a setting is no result: it is queued again, not counted."""
    if not error:
        return None
    text = str(error.get("error") or "")
    name = text.split(":", 1)[0]
    if name in _OS_ERRORS:
        return _advice_dropped(text[len(name) + 2:] if name == "RunDirError" else text)
    if not error.get("traceback"):  # no exception of the job's own: the backend lost its worker
        return text or "a worker was lost"
    return None


def fault_text(exc: BaseException) -> str:
    """An exception of the tuning process's own files as a sentence (no advice meant for ``animat run``)."""
    if isinstance(exc, OSError):
        return f"{exc.filename or 'a file'}: {exc.strerror or exc}"
    return _advice_dropped(str(exc))


def _advice_dropped(text: str) -> str:
    """A run directory's error without its advice (``animat run --resume``: a tune resumes otherwise)."""
    return text.split("; nothing was left half-written")[0]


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


def recover(study, untagged_after: float = 30.0) -> int:
    """Settings left RUNNING by a process that is gone (killed, not interrupted) are marked failed and
    queued again with the same params; returns how many. Gone: a process of this machine (``host``) whose
    ``pid`` no longer exists, or — a process killed between asking for a setting and tagging it with its
    host and pid — a setting untagged for more than ``untagged_after`` seconds (a live process tags its
    setting at once)."""
    import datetime

    from optuna.trial import TrialState

    host, n = socket.gethostname(), 0
    now = datetime.datetime.now()
    for t in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
        if "host" in t.user_attrs:
            gone = t.user_attrs["host"] == host and not _alive(int(t.user_attrs.get("pid", -1)))
        else:
            gone = t.datetime_start is not None and (now - t.datetime_start).total_seconds() > untagged_after
        if gone:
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
