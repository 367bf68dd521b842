"""Backends: where a run's jobs execute — this process, a local pool of processes, or Ray.

The seam is one small protocol, :class:`Backend`: ``run(tasks, progress, holder)`` runs
every :class:`Task` (a job of a scenario and the run directory it belongs to), calls
``progress(trials, ticks)`` as they advance, stops at the end of a tick once
``holder["interrupt"]`` is set (see :mod:`animat.signals`), and returns one
:class:`Result` per task. A job that raises is a ``failed`` result with its traceback;
the other jobs go on. ``then`` (optional) is called in this process with each result
as it comes back and returns more tasks to run on the same workers (none once an
interrupt is asked): ``animat tune`` feeds a setting's next pack, or the next setting,
that way, keeping every worker busy without waiting for the slowest task. Every
backend leaves the same files in the run directory (a checkpoint per job, a part per
finished job), so ``report``, ``compare`` and ``--resume`` never ask which one ran.

:func:`make_backend` builds one from the command line's ``--backend``, ``--address``
and ``--workers`` (call its ``close()`` when done: a Ray it started stops);
:func:`evaluate` runs tasks of several scenarios (e.g. the settings of a tuning study,
each with its own run directory) on one backend at once.
"""

from __future__ import annotations

import traceback
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

from ..dsl.loader import Document
from ..rundir import Job
from ..runs import run_job

BACKENDS = ("local", "ray")
Progress = Callable[[int, int], None]


@dataclass
class Task:
    """One job of a scenario (its validated document) and the run directory its files go into."""

    doc: Document
    job: Job
    out: Path


@dataclass
class Result:
    """What became of a task: ``complete``, ``interrupted`` (checkpointed, resumable) or
    ``failed`` (``error``: the exception, the scenario module it came from, the traceback)."""

    task: Task
    status: str
    error: dict[str, Any] | None = field(default=None)


Then = Callable[[Result], list[Task]]


class Backend(Protocol):
    """Runs tasks, reports progress, honours an interrupt (see the module docstring)."""

    name: str

    def run(self, tasks: list[Task], progress: Progress, holder: dict[str, Any],
            then: Then | None = None) -> list[Result]: ...

    def close(self) -> None: ...


class BackendError(Exception):
    """A backend that cannot start (Ray not installed, no cluster at ``--address``): exit 2."""


def make_backend(name: str = "local", address: str | None = None, workers: int | None = None) -> Backend:
    """``local`` (worker processes on this machine; ``workers`` of them, default one per core) or
    ``ray`` (a Ray cluster at ``address``, else a local Ray of ``workers`` CPUs)."""
    if name == "local":
        if address is not None:
            raise BackendError("--address names a Ray cluster: use it with --backend ray")
        from .local import LocalBackend

        return LocalBackend(workers)
    if name == "ray":
        from .ray import RayBackend

        return RayBackend(address=address, num_cpus=workers)
    raise BackendError(f"unknown backend '{name}' (expected one of: {', '.join(BACKENDS)})")


def evaluate(tasks: list[Task], backend: Backend | None = None, progress: Progress | None = None,
             then: Then | None = None) -> list[Result]:
    """Run ``tasks`` (of one scenario or many) on ``backend`` (default: the local pool), with
    SIGINT/SIGTERM stopping them at the end of a tick; one :class:`Result` per task, in order
    (the tasks ``then`` added after the given ones, in the order they were added).

    This is the call for anything that runs many scenarios at once: each task names its own
    document and run directory; pass the results' run directories to :func:`animat.runs.finish`
    (or read their parts) to score them. ``animat tune`` (:mod:`animat.tune.parallel`) calls
    ``backend.run`` with its own interrupt holder in the same way."""
    from ..signals import Interrupts

    backend = backend or make_backend()
    with Interrupts() as holder:
        return backend.run(tasks, progress or (lambda trials, ticks: None), holder, then)


def run_task(task: Task, progress: Progress | None, holder: dict[str, Any]) -> Result:
    """Run one task in this process: a job that raises becomes a ``failed`` result."""
    try:
        status = run_job(task.doc, task.job, Path(task.out), progress=progress, holder=holder)
    except Exception as exc:
        return Result(task, "failed", failure(exc))
    return Result(task, status)


def failure(exc: BaseException) -> dict[str, Any]:
    """The exception, the innermost scenario component (module or world) it was raised in, and the
    traceback — what ``summary.json`` records for a failed job."""
    from ..module import Component

    where = None
    tb = exc.__traceback__
    while tb is not None:
        owner = tb.tb_frame.f_locals.get("self")
        if isinstance(owner, Component):
            where = {"module": owner.name, "type": type(owner).type_name or type(owner).__name__}
        tb = tb.tb_next
    return {"error": f"{type(exc).__name__}: {exc}", **(where or {}),
            "traceback": "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))}
