"""Evaluating settings in parallel: several Optuna trials in flight, their jobs on one backend.

:func:`run_studies` keeps ``slots`` settings in flight (``animat tune --workers N``). Each is an
Optuna trial asked from the shared study (``study.ask``) and evaluated by a
:class:`~animat.tune.study.SettingRun`, whose jobs — one per pack of tuning seeds (and sweep
cell) — go to the backend (:mod:`animat.backends`: this process, the local pool or Ray). As a
setting's last job comes back the driver scores it, tells the study (``study.tell``) and asks
for the next setting at once, so no worker waits for the slowest setting. Only the driver
talks to the study; workers only run jobs.

With ``tune.batch: K`` a flight is K settings asked at once and evaluated as rows of one batch
(:mod:`animat.tune.pack`); TPE then draws the K of a batch from the same model.

Which settings are drawn: the random sampler draws a trial's params when it is asked, in ask
order, whatever is finished by then, so with ``sampler: random`` the settings and their
objectives are the same at any ``--workers`` and on any backend. TPE models the settings told
so far, and treats those still in flight as bad ones (``constant_liar``): which settings it
draws depends on the order they finish in, so a TPE study at ``--workers 2`` is not the one at
``--workers 1``, nor always the same twice; each setting's objective is still the one its
params give (the engine's determinism). The median pruner likewise judges a setting against
the settings that reported before it.
"""

from __future__ import annotations

import os
import signal
import socket
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .pack import BatchRun
from .space import distributions
from .study import Evaluation, SettingRun, others_running, recover, setting_line, used
from .subject import Plan, Subject


@dataclass
class Flight:
    """A setting in flight (or, with ``tune.batch``, a batch of settings evaluated together): its
    study, trials and evaluation, and the jobs of it not yet back."""

    index: int  # which subject
    trials: list
    run: Any  # SettingRun, or BatchRun for several trials
    outstanding: int = 0
    stopped: bool = False  # a job of it came back interrupted
    error: dict | None = None  # a job of it failed
    tasks: list = field(default_factory=list)


def halt(holder: dict, why: str) -> None:
    """Stop the study for a reason outside the scenario (``why``): every setting in flight stops at the end
    of its tick, as on Ctrl-C, and is queued again; the first reason is the one reported."""
    from animat.signals import request_stop

    holder.setdefault("halted", why)
    request_stop(holder)
    for pid in holder.get("pids", []):
        try:
            os.kill(pid, signal.SIGINT)
        except OSError:
            pass


def run_studies(plan: Plan, subjects: list[Subject], studies: list, outs: list[Path], holder: dict,
                echo: Callable[[str], None], wait: bool = True, backend=None, slots: int = 1) -> str:
    """Evaluate settings until every subject's budget is used, ``slots`` at a time, each new one for
    the subject with the fewest so far (running ones included): stopped at any time, the variants
    have had (nearly) equal budgets. ``wait``: then wait for other processes' settings of these
    studies. Returns ``complete``, ``interrupted`` or ``halted`` (``holder["halted"]`` says why: a job
    or this process could not write, a worker was lost, the study's database failed); the settings in
    flight are then marked failed in their study and queued again with the same params, to resume from
    their checkpoints, and count toward no budget."""
    from animat.backends import make_backend
    from animat.rundir import RunDirError

    from .study import fault_text, outside, storage_errors

    backend = backend or make_backend("local", workers=1)
    budget = plan.spec.settings
    flights: list[Flight] = []
    owner: dict[int, Flight] = {}  # id(task) → its setting
    asked: list[tuple[int, Any]] = []  # (subject, trial) of every trial this process asked
    faults = (OSError, RunDirError, *storage_errors())

    def guarded(step: Callable[..., list]) -> Callable[..., list]:
        """A step of the driver whose file or database write failed halts the study (exit 2, resumable)."""
        def run(*args) -> list:
            try:
                return step(*args)
            except faults as exc:
                halt(holder, fault_text(exc))
                return []
        return run

    def send(f: Flight, tasks: list) -> list:
        f.tasks, f.outstanding = tasks, len(tasks)  # f.tasks keeps them alive: their ids stay theirs
        for t in tasks:
            owner[id(t)] = f
        return tasks

    def land(f: Flight) -> None:
        flights.remove(f)
        for trial, ev in zip(f.trials, evaluations(f), strict=True):
            tell(plan, subjects[f.index], studies[f.index], outs[f.index], trial, ev, echo)

    def launch() -> list:
        new: list = []
        while len(flights) < slots and not holder["interrupt"]:
            pending = [i for i, st in enumerate(studies) if used(st) < budget]
            if not pending:
                break
            i = min(pending, key=lambda k: used(studies[k]))
            trials = []
            for _ in range(min(plan.spec.batch, budget - used(studies[i]))):
                trial = studies[i].ask(distributions(subjects[i].space))
                asked.append((i, trial))
                trial.set_user_attr("host", socket.gethostname())
                trial.set_user_attr("pid", os.getpid())
                trials.append(trial)
            if plan.spec.batch > 1:
                run = BatchRun(plan, subjects[i], [dict(t.params) for t in trials], outs[i])
            else:
                run = SettingRun(plan, subjects[i], dict(trials[0].params), outs[i], trials[0])
            f = Flight(i, trials, run)
            flights.append(f)
            tasks = f.run.tasks()
            if tasks:
                new += send(f, tasks)
            else:  # every job of it had run (a resumed setting): scored already
                land(f)
        return new

    def then(result) -> list:
        f = owner.pop(id(result.task))
        f.outstanding -= 1
        if result.status == "failed" and (why := outside(result.error)):
            f.stopped = True  # no result: the setting is queued again (below) and the study stops
            halt(holder, why)
        elif result.status == "failed" and f.error is None:
            f.error = result.error
        elif result.status == "interrupted":
            f.stopped = True
        if f.outstanding or f.stopped:
            return []  # the rest of its jobs are still out, or it resumes later
        if f.error is not None:
            f.run.fail(f.error)
        elif tasks := f.run.tasks():  # the next pack, unless the pruner stopped it
            return [] if holder["interrupt"] else send(f, tasks)
        land(f)
        return launch()

    tasks = guarded(launch)()
    if tasks:
        backend.run(tasks, lambda trials, ticks: None, holder, guarded(then))
    guarded(_requeue)(plan, studies, flights, asked, holder.get("halted"))
    if holder.get("halted"):
        return "halted"
    if holder["interrupt"]:
        return "interrupted"
    while wait and any(others_running(st) for st in studies):  # another process still evaluates settings
        if holder["interrupt"]:
            return "interrupted"
        if sum(recover(st) for st in studies):  # one of them died: its settings queued again, ours to run
            return run_studies(plan, subjects, studies, outs, holder, echo, wait, backend, slots)
        time.sleep(2.0)
    return "complete"


def _requeue(plan: Plan, studies: list, flights: list[Flight], asked: list, why: str | None) -> list:
    """Settings that did not end (interrupted, or stopped by a fault): failed in their study and queued
    again with the same params, in order; a trial whose ending could not be told (its database write
    failed) is failed and queued the same way. ``why``: the fault, recorded on each."""
    from optuna.trial import TrialState

    for f in list(flights):
        flights.remove(f)
        for trial, ev in zip(f.trials, evaluations(f), strict=True):
            _attrs(trial, ev)
            if why:
                trial.set_user_attr("outside", why)
            studies[f.index].tell(trial, state=TrialState.FAIL)
            studies[f.index].enqueue_trial(trial.params, user_attrs={"resumes": trial.number})
    for i, trial in asked:
        if studies[i].get_trials(deepcopy=False)[trial.number].state == TrialState.RUNNING:
            if why:
                trial.set_user_attr("outside", why)
            studies[i].tell(trial, state=TrialState.FAIL)
            studies[i].enqueue_trial(trial.params, user_attrs={"resumes": trial.number})
    return []


def evaluations(f: Flight) -> list[Evaluation]:
    return f.run.evaluations() if isinstance(f.run, BatchRun) else [f.run.evaluation()]


def _attrs(trial, ev: Evaluation) -> None:
    trial.set_user_attr("seconds", round(ev.seconds, 3))
    trial.set_user_attr("packs", ev.packs)


def tell(plan: Plan, subject: Subject, study, out: Path, trial, ev: Evaluation, echo: Callable[[str], None]) -> None:
    """Tell the study how the setting ended, rewrite trials.csv and print its line."""
    from optuna.trial import TrialState

    from .outputs import write_trials

    _attrs(trial, ev)
    if ev.status == "nan":
        trial.set_user_attr("nan", True)
        study.tell(trial, state=TrialState.FAIL)
    elif ev.status == "failed":
        error = ev.error or {}
        trial.set_user_attr("error", error.get("error") or "a job failed")
        for key in ("module", "type", "traceback"):
            if error.get(key):
                trial.set_user_attr(key, error[key])
        study.tell(trial, state=TrialState.FAIL)
    elif ev.status == "pruned":
        trial.set_user_attr("partial", ev.value)
        study.tell(trial, state=TrialState.PRUNED)
    else:
        study.tell(trial, ev.value)
    write_trials(study, subject, out / "trials.csv")
    echo(setting_line(study, subject, trial.number, ev, plan.spec.settings, plan.spec.objective.direction))
