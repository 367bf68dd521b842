"""The Ray backend: each job is one Ray task; its files travel back to the driver.

A task receives the scenario document (put in Ray's object store once per scenario),
its job and the bytes of the job's checkpoint (when resuming); it runs the job in a
scratch directory on whichever node Ray picked and returns the files the job wrote
(its checkpoint, and its part when finished) as bytes. The driver — the process that
ran ``animat run`` — writes them into the one run directory, so the workers need no
shared filesystem and nothing but the driver ever writes into a run directory.

Progress and interrupts go through one small actor: tasks add their trials and ticks
to it every 0.2 s and read back whether to stop; on Ctrl-C (or SIGTERM) the driver
sets its stop flag, running tasks stop at the end of their tick and return their
checkpoints, tasks not yet started return at once, and whatever has not come back
after :data:`GRACE_S` seconds is cancelled. A task whose worker process (or node) is
lost is run again once by Ray (``max_retries=1``); a second loss is a failed job.

With no ``address`` a local Ray is started (``num_cpus`` = ``--workers``, else one per
core) on 127.0.0.1, without dashboard or usage statistics, and stopped by
:meth:`RayBackend.close` (or, if the driver is killed, by :mod:`animat.backends.janitor`);
with one, the driver joins that cluster (the address ``ray start --head`` printed).
"""

from __future__ import annotations

import os
import shutil
import tempfile
import time
from pathlib import Path
from typing import Any

from . import BackendError, Progress, Result, Task, Then, run_task

RETRIES = 1  # a lost worker's task is run once more
GRACE_S = 30.0  # after a stop request: how long running tasks get to return their checkpoints
REPORT_S = 0.2


def import_ray():
    """``ray``, with usage statistics off (nothing leaves this machine) and, for a Ray started here,
    its node address on the loopback interface."""
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    try:
        import ray
    except ImportError:
        raise BackendError("--backend ray needs Ray: pip install 'animat[ray]'") from None
    return ray


class RayBackend:
    """A Ray cluster at ``address`` (``HOST:PORT``, or ``auto``), else a local Ray of ``num_cpus`` CPUs."""

    name = "ray"

    def __init__(self, address: str | None = None, num_cpus: int | None = None):
        self.address, self.num_cpus = address, num_cpus
        self._owned = False
        self._janitor = None

    def connect(self):
        """Join (or start) Ray; returns the ``ray`` module."""
        if self.address is None or _loopback(self.address):
            # a Ray started here (or a cluster on 127.0.0.1) uses 127.0.0.1, not this machine's network
            # address: Ray reads this at import
            os.environ.setdefault("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "0")
        ray = import_ray()
        if os.environ.get("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER") == "0":  # also when Ray was imported before
            from ray._private import ray_constants

            ray_constants.ENABLE_RAY_CLUSTER = False
        if ray.is_initialized():
            return ray
        quiet = {"include_dashboard": False, "logging_level": "ERROR", "log_to_driver": False}
        try:
            if self.address is not None:
                ray.init(address=self.address, **quiet)
            else:
                from .local import default_workers

                # "local": a new Ray even where RAY_ADDRESS or a `ray start` of this machine would be found
                ray.init(address="local", num_cpus=self.num_cpus or default_workers(), **quiet)
        except (ConnectionError, RuntimeError, ValueError) as exc:
            where = f"at {self.address}" if self.address else "on this machine"
            hint = ""
            if self.address is not None and "RAY_AUTH_MODE" not in os.environ:
                hint = (" (a cluster from `ray start` checks a token: export RAY_AUTH_MODE=token, with the head "
                        "node's ~/.ray/auth_token on this machine)")
            raise BackendError(f"--backend ray: cannot start or join a Ray cluster {where}: {exc}{hint}") from None
        self._owned = True
        if self.address is None:
            from . import janitor

            node = getattr(ray._private.worker, "_global_node", None)  # the processes Ray started here
            infos = [i for group in (node.all_processes.values() if node else []) for i in group]
            self._janitor = janitor.start([i.process.pid for i in infos if i.process is not None])
        return ray

    def close(self) -> None:
        """Stop the Ray this backend started (a joined cluster goes on)."""
        if self._owned:
            import ray

            from . import janitor

            ray.shutdown()
            self._owned = False
            janitor.release(self._janitor)
            self._janitor = None

    def run(self, tasks: list[Task], progress: Progress, holder: dict[str, Any],
            then: Then | None = None) -> list[Result]:
        if not tasks:
            return []
        return self._run(self.connect(), list(tasks), progress, holder, then)

    def cpus(self) -> int:
        """The CPUs of the cluster (joined or started): how many one-CPU tasks run at once."""
        return max(1, int(self.connect().cluster_resources().get("CPU", 1)))

    def _run(self, ray, tasks: list[Task], progress: Progress, holder: dict[str, Any],
             then: Then | None) -> list[Result]:
        coordinator = ray.remote(num_cpus=0)(Coordinator).remote()
        job_fn = ray.remote(max_retries=RETRIES, retry_exceptions=False)(run_remote)
        docs: dict[int, Any] = {}  # one copy of each scenario document in the object store
        refs = {}
        results: list[Result | None] = [None] * len(tasks)

        def submit(i: int) -> None:
            t = tasks[i]
            if id(t.doc) not in docs:
                docs[id(t.doc)] = ray.put(t.doc)
            refs[job_fn.remote(docs[id(t.doc)], t.job, job_inputs(t), coordinator, os.getcwd())] = i

        for i in range(len(tasks)):
            submit(i)
        deadline = None
        while refs:
            if holder["interrupt"] and deadline is None:
                coordinator.halt.remote()
                deadline = time.monotonic() + GRACE_S
            if deadline is not None and time.monotonic() > deadline:
                for ref in refs:
                    ray.cancel(ref, force=True)
                break
            ready, _ = ray.wait(list(refs), num_returns=len(refs), timeout=REPORT_S)
            for ref in ready:
                i = refs.pop(ref)
                results[i] = self._collect(ray, ref, tasks[i])
                more = then(results[i]) if then is not None else []
                if more and not holder["interrupt"]:
                    for task in more:
                        tasks.append(task)
                        results.append(None)
                        submit(len(tasks) - 1)
            trials, ticks = ray.get(coordinator.take.remote())
            if trials or ticks:
                progress(trials, ticks)
        return [r or Result(tasks[i], "interrupted") for i, r in enumerate(results)]

    @staticmethod
    def _collect(ray, ref, task: Task) -> Result:
        from ..rundir import atomic_write

        try:
            status, error, files = ray.get(ref)
        except ray.exceptions.RayError as exc:  # the worker (or its node) was lost, RETRIES + 1 times
            return Result(task, "failed", {"error": f"{type(exc).__name__}: {exc}", "traceback": ""})
        for rel, data in files.items():
            atomic_write(Path(task.out) / rel, data)
        return Result(task, status, error)


def _loopback(address: str) -> bool:
    host = address.removeprefix("ray://").rsplit(":", 1)[0].strip("[]")
    return host in ("localhost", "::1") or host.startswith("127.")


def job_inputs(task: Task) -> dict[str, bytes]:
    """The files of the run directory a job reads: its checkpoint, when it is being resumed."""
    from ..rundir import RunDir

    rd = RunDir(task.out)
    path = rd.checkpoint(task.job)
    return {str(path.relative_to(rd.path)): path.read_bytes()} if path.exists() else {}


class Coordinator:
    """The actor between the driver and its tasks: progress totals, and the stop flag."""

    def __init__(self):
        self.trials = self.ticks = 0
        self.stop = False

    def add(self, trials: int, ticks: int) -> bool:
        self.trials += trials
        self.ticks += ticks
        return self.stop

    def take(self) -> tuple[int, int]:
        out = (self.trials, self.ticks)
        self.trials = self.ticks = 0
        return out

    def halt(self) -> None:
        self.stop = True

    def stopped(self) -> bool:
        return self.stop


def run_remote(doc, job, inputs: dict[str, bytes], coordinator, cwd: str) -> tuple[str, dict | None, dict]:
    """The body of a Ray task: the job in a scratch directory; returns (status, error, files written)."""
    import ray

    from ..signals import new_holder, request_stop

    if os.path.isdir(cwd):  # relative paths of the scenario (rule files) as the driver sees them
        os.chdir(cwd)
    holder = new_holder()
    if ray.get(coordinator.stopped.remote()):
        return "interrupted", None, {}
    scratch = Path(tempfile.mkdtemp(prefix="animat-job-"))
    pending: dict[str, Any] = {"trials": 0, "ticks": 0, "at": time.monotonic(), "ref": None}

    def report() -> None:
        ref = pending["ref"]
        if ref is not None:
            done, _ = ray.wait([ref], timeout=0)
            if done and ray.get(ref):
                request_stop(holder)
        pending["ref"] = coordinator.add.remote(pending["trials"], pending["ticks"])
        pending.update(trials=0, ticks=0, at=time.monotonic())

    def progress(trials: int, ticks: int) -> None:
        pending["trials"] += trials
        pending["ticks"] += ticks
        if time.monotonic() - pending["at"] > REPORT_S:
            report()

    try:
        for rel, data in inputs.items():
            (scratch / rel).parent.mkdir(parents=True, exist_ok=True)
            (scratch / rel).write_bytes(data)
        result = run_task(Task(doc, job, scratch), progress, holder)
        report()
        files = {str(p.relative_to(scratch)): p.read_bytes() for p in sorted(scratch.rglob("*"))
                 if p.is_file() and not p.name.startswith(".")}
        return result.status, result.error, files
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
