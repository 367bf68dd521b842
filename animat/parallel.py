"""Running a scenario's jobs on a backend (:mod:`animat.backends`), with a progress bar.

:func:`run_jobs` is what ``run_scenario`` calls: it wraps each job in a
:class:`~animat.backends.Task`, hands them to the backend (the local pool unless one
is given) under :class:`~animat.signals.Interrupts`, and sums up what came back.
"""

from __future__ import annotations

from pathlib import Path

from .backends import Backend, Result, Task, make_backend
from .backends.local import default_workers
from .rundir import Job
from .signals import Interrupts

__all__ = ["default_workers", "run_jobs"]


def run_jobs(scenario, jobs: list[Job], out: Path, workers: int | None = None, show: bool = True,
             backend: Backend | None = None) -> tuple[str, dict[int, dict]]:
    """Run ``jobs`` of ``scenario`` into ``out``; returns the status (``complete`` or ``interrupted``)
    and the failed jobs (job index → error, module and traceback)."""
    from .scheduler import Simulation  # noqa: F401 - import cost paid before the clock of the bar

    backend = backend or make_backend("local", workers=workers)
    tasks = [Task(scenario.doc, job, Path(out)) for job in jobs]
    with _Progress(show, _total_trials(scenario, jobs), scenario.name) as bar, Interrupts() as holder:
        results: list[Result] = backend.run(tasks, bar.advance, holder)
        failed = {r.task.job.index: r.error for r in results if r.status == "failed"}
        stopped = holder["interrupt"] or any(r.status == "interrupted" for r in results)
        bar.stopped = stopped
        if not stopped:
            bar.complete()  # trials a stop criterion skipped count as run
    return ("interrupted" if stopped else "complete"), failed


def _total_trials(scenario, jobs: list[Job]) -> int:
    spec = scenario.spec
    per_run = sum(p.trials for p in spec.schedule.phases) if spec.schedule.phases else spec.schedule.trials
    return per_run * sum(len(j.runs) for j in jobs)


class _Progress:
    """A rich progress bar over trials, with steps and ETA; silent when ``show`` is false."""

    def __init__(self, show: bool, total: int, name: str):
        self.show, self.total, self.name = show, total, name
        self.ticks = 0
        self.stopped = False  # interrupted: the bar stays where it got to and says so

    def __enter__(self):
        if self.show:
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                Progress,
                TextColumn,
                TimeElapsedColumn,
                TimeRemainingColumn,
            )

            from .summary_text import table_console

            self.bar = Progress(TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(),
                                TextColumn("trials  {task.fields[steps]:,} ticks"), TimeElapsedColumn(),
                                TextColumn("ETA"), TimeRemainingColumn(), transient=False,
                                console=table_console())  # piped: the last line whole, not cut at 80
            self.bar.__enter__()
            self.task = self.bar.add_task(self.name, total=self.total, steps=0)
        return self

    def advance(self, trials: int, ticks: int) -> None:
        if self.show:
            self.ticks += ticks
            self.bar.update(self.task, advance=trials, steps=self.ticks)

    def complete(self) -> None:
        if self.show:
            self.bar.update(self.task, completed=self.total)

    def __exit__(self, *exc):
        if self.show:
            if self.stopped:
                self.bar.update(self.task, description=f"{self.name} (interrupted)")
            self.bar.__exit__(*exc)
        return False
