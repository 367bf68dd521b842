"""The local backend: jobs in this process (one worker), else in a pool of spawned processes.

The pool hands out one task at a time to whichever worker asks for one, so that it
always knows which job each worker holds (and tasks that ``then`` adds go to the next
free worker): a worker that dies in the middle of a job
(killed, out of memory, a crash in native code) has that job run again once by a fresh
worker; a second loss makes it a ``failed`` job. Workers write their checkpoints and
parts straight into the run directory (they share this machine's disk), die with the
parent (:func:`animat.signals.die_with_parent`), and stop at the end of a tick on
SIGINT/SIGTERM (passed on by the parent's :class:`animat.signals.Interrupts`).
"""

from __future__ import annotations

import multiprocessing as mp
import os
import queue
import time
from collections import deque
from typing import Any

from . import Progress, Result, Task, Then, run_task

RETRIES = 1  # a lost worker's job is run once more


def default_workers() -> int:
    return max(1, os.cpu_count() or 1)


class LocalBackend:
    """Worker processes on this machine (``workers``, default one per core; 1: in this process)."""

    name = "local"

    def __init__(self, workers: int | None = None):
        self.workers = workers

    def close(self) -> None:
        """Nothing outlives a run: the pool's processes end with it."""

    def run(self, tasks: list[Task], progress: Progress, holder: dict[str, Any],
            then: Then | None = None) -> list[Result]:
        workers = self.workers or default_workers()
        if then is None:  # no task can be added: no more workers than tasks
            workers = min(workers, len(tasks))
        if workers <= 1 or not tasks:
            return _sequential(tasks, progress, holder, then)
        return _Pool(tasks, workers, progress, holder, then).run()


def _sequential(tasks: list[Task], progress: Progress, holder: dict[str, Any], then: Then | None) -> list[Result]:
    todo, results = deque(tasks), []
    while todo:
        task = todo.popleft()
        if holder["interrupt"]:
            results.append(Result(task, "interrupted"))  # not started: --resume runs it
            continue
        result = run_task(task, progress, holder)
        results.append(result)
        if then is not None:
            more = then(result)
            if more and not holder["interrupt"]:
                todo.extend(more)
    return results


class _Pool:
    def __init__(self, tasks: list[Task], workers: int, progress: Progress, holder: dict[str, Any],
                 then: Then | None):
        self.tasks, self.progress, self.holder, self.then = list(tasks), progress, holder, then
        self.ctx = mp.get_context("spawn")
        self.results_q = self.ctx.Queue()
        self.pending = deque(range(len(tasks)))
        self.results: list[Result | None] = [None] * len(tasks)
        self.procs: dict[int, Any] = {}
        self.inboxes: dict[int, Any] = {}
        self.holding: dict[int, int] = {}  # worker → the task it runs
        self.idle: deque[int] = deque()  # workers waiting for a task
        self.losses: dict[int, int] = {}
        self.next_id = 0
        for _ in range(workers):
            self._start_worker()

    def _start_worker(self) -> None:
        wid, self.next_id = self.next_id, self.next_id + 1
        inbox = self.ctx.Queue()
        p = self.ctx.Process(target=_worker, args=(wid, os.getpid(), inbox, self.results_q), daemon=True)
        p.start()
        self.procs[wid], self.inboxes[wid] = p, inbox
        self.holder["pids"] = [q.pid for q in self.procs.values()]

    def run(self) -> list[Result]:
        try:
            while self.procs:
                try:
                    self._handle(self.results_q.get(timeout=0.2))
                except queue.Empty:
                    self._reap()
                    self._dispatch()  # an interrupt releases the idle workers
        finally:
            for p in self.procs.values():
                p.terminate()
        for p in self.procs.values():
            p.join(timeout=10)
        return [r or Result(self.tasks[i], "interrupted") for i, r in enumerate(self.results)]

    def _handle(self, msg: tuple) -> None:
        kind, wid, *rest = msg
        if kind == "progress":
            self.progress(*rest)
        elif kind == "ready":
            if wid in self.procs:
                self.idle.append(wid)
                self._dispatch()
        elif kind == "done":
            i, status, error = rest
            self.results[i] = Result(self.tasks[i], status, error)
            self.holding.pop(wid, None)
            if self.then is not None:
                self._add(self.then(self.results[i]))
        elif kind == "exit":
            p = self.procs.pop(wid, None)
            if p is not None:
                p.join(timeout=10)
            self.holder["pids"] = [q.pid for q in self.procs.values()]
        elif kind == "error":  # the worker itself broke (not a job): a bug
            raise RuntimeError(f"a worker failed:\n{rest[0]}")

    def _add(self, tasks: list[Task]) -> None:
        if self.holder["interrupt"]:
            return
        for task in tasks:
            self.pending.append(len(self.tasks))
            self.tasks.append(task)
            self.results.append(None)

    def _dispatch(self) -> None:
        """Give idle workers the pending tasks; let them go once no task is left to come (a task
        still running may add more through ``then``)."""
        while self.idle:
            more_may_come = self.then is not None and bool(self.holding)
            if self.holder["interrupt"] or not (self.pending or more_may_come):
                self.inboxes[self.idle.popleft()].put(None)
            elif self.pending:
                wid, i = self.idle.popleft(), self.pending.popleft()
                self.holding[wid] = i
                self.inboxes[wid].put((i, self.tasks[i]))
            else:
                break

    def _reap(self) -> None:
        """Workers that died without saying so: their job runs again once (on a new worker)."""
        dead = [wid for wid, p in self.procs.items() if not p.is_alive()]
        if not dead:
            return
        while True:  # what they said before dying counts first
            try:
                self._handle(self.results_q.get_nowait())
            except queue.Empty:
                break
        for wid in dead:
            p = self.procs.pop(wid, None)
            if p is None:
                continue
            self.holder["pids"] = [q.pid for q in self.procs.values()]
            if wid in self.idle:
                self.idle.remove(wid)
            i = self.holding.pop(wid, None)
            if i is None:
                continue
            if self.holder["interrupt"]:
                self.results[i] = Result(self.tasks[i], "interrupted")
                continue
            self.losses[i] = self.losses.get(i, 0) + 1
            if self.losses[i] <= RETRIES:
                self.pending.appendleft(i)
                self._start_worker()
            else:
                self.results[i] = Result(self.tasks[i], "failed", {
                    "error": f"the worker process running this job died (exit code {p.exitcode}), "
                             f"{self.losses[i]} times",
                    "traceback": ""})
                if self.then is not None:
                    self._add(self.then(self.results[i]))
        if self.pending and not self.procs and not self.holder["interrupt"]:
            self._start_worker()


def _worker(wid: int, parent: int, inbox, results) -> None:
    from ..signals import die_with_parent, new_holder, worker_signals

    die_with_parent(parent)
    holder = new_holder()
    worker_signals(holder)
    pending = [0, 0, time.monotonic()]

    def progress(trials: int, ticks: int) -> None:
        pending[0] += trials
        pending[1] += ticks
        if time.monotonic() - pending[2] > 0.2:
            results.put(("progress", wid, pending[0], pending[1]))
            pending[:] = [0, 0, time.monotonic()]

    try:
        while True:
            results.put(("ready", wid))
            item = inbox.get()
            if item is None:
                break
            i, task = item
            result = run_task(task, progress, holder)
            results.put(("progress", wid, pending[0], pending[1]))
            pending[:2] = [0, 0]
            results.put(("done", wid, i, result.status, result.error))
    except Exception:  # a bug outside any job must not hang the parent
        import traceback

        results.put(("error", wid, traceback.format_exc()))
    results.put(("exit", wid))
