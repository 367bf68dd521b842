"""Running a scenario into its run directory: jobs, checkpoints, resume, summary.

The directory's layout and file formats belong to :mod:`animat.rundir`. A job is
one sweep cell's batch of runs. Interrupting (SIGINT or SIGTERM, see
animat/signals.py) finishes the current tick, checkpoints the jobs in flight, writes
what was measured with ``status: interrupted`` and exits 130; ``--resume DIR``
continues from the checkpoints and reaches the numbers an uninterrupted run reaches.
A job that raises is listed under ``failures`` in summary.json (its cell
``status: failed``, the run ``status: failed``, exit 1) while the others complete;
``--resume`` runs it again.
"""

from __future__ import annotations

import csv
import errno
import hashlib
import io
import json
import math
import time
from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from .dsl.loader import Document
from .dsl.validate import Scenario, validate
from .metrics import _eq, check, merge_tables, per_run, stats
from .row_params import group_jobs
from .rundir import (  # noqa: F401 - Job, plan_jobs, load_npz, atomic_write: this module's API before rundir
    Checkpoint,
    Job,
    Part,
    RunDir,
    RunDirError,
    atomic_savez,
    atomic_write,
    load_npz,
    plan_jobs,
)

# ----------------------------------------------------------------------------- jobs


def run_job(doc: Document, job: Job, out: Path, progress=None, holder: dict | None = None) -> str:
    """Run (or resume) one job in this process; returns ``complete`` or ``interrupted``. A port that
    became NaN or inf raises :class:`~animat.scheduler.NonFiniteError` after the checkpoint of that
    tick is written (``meta/status`` ``failed``, ``meta/failure`` the message)."""
    from .pruning import pruned
    from .scheduler import NonFiniteError, Simulation

    rd = RunDir(out)
    whole = validate(doc)
    scenario = whole.cell(job.params)
    sim = Simulation(scenario, np.array(job.runs), job.rows, prune=pruned(whole, scenario))
    ckpt = rd.checkpoint(job)
    if ckpt.exists():
        state = Checkpoint.load(ckpt)
        if state.status == "interrupted":
            sim.load_state_dict(state)
    sim.progress = progress
    if holder is not None:
        holder["sim"] = sim
        if holder.get("interrupt"):
            sim.interrupt = True
    finished = sim.run()
    status = "complete" if finished else "failed" if sim.failure else "interrupted"
    state = sim.state_dict()
    state.set_meta(status, job.runs, job.cell, failure=sim.failure)
    try:
        state.save(ckpt)
        if finished:
            for member, (table, probes) in _split(job, sim.recorder.table(), sim.recorder.probe_arrays()):
                Part.save(rd.part(member), table, probes)
            if job.members:  # each member's own checkpoint (a figure or `animat replay` reads one run's state)
                _member_checkpoints(rd, job, state)
    except OSError as exc:
        if exc.errno not in WRITE_ERRORS:
            raise
        raise RunDirError(_unwritable(exc, out)) from None
    if sim.failure:  # the backend records the job as failed (summary.json: failures)
        raise NonFiniteError(sim.failure)
    return status


def _split(job: Job, table: dict, probes: dict) -> list[tuple[Job, tuple[dict, dict]]]:
    """A job's rows, or a merged job's rows per member: its rows' labels turned back into run indices, sorted
    as a job of its own sorts them."""
    if not job.members:
        return [(job, (table, probes))]
    out, start = [], 0
    for m in job.members:
        rows = (start, start + len(m.runs), np.array(m.runs))
        t = _rows_of(table, rows)
        order = np.lexsort((t["trial"], t["phase"], t["run"]))
        p: dict[str, np.ndarray] = {}
        for port in {k.rsplit("/", 1)[0] for k in probes}:
            cols = _rows_of({k[len(port) + 1:]: v for k, v in probes.items() if k.rsplit("/", 1)[0] == port}, rows)
            by = np.lexsort((cols["step"], cols["trial"], cols["phase"], cols["run"]))
            p.update({f"{port}/{k}": v[by] for k, v in cols.items()})
        out.append((m, ({k: v[order] for k, v in t.items()}, p)))
        start += len(m.runs)
    return out


def _rows_of(cols: dict[str, np.ndarray], rows: tuple[int, int, np.ndarray]) -> dict[str, np.ndarray]:
    """The records of the rows ``start..stop`` of a merged job, their ``run`` the runs ``runs`` again."""
    start, stop, runs = rows
    label = cols["run"]
    keep = (label >= start) & (label < stop)
    sel = {k: v[keep] for k, v in cols.items()}
    sel["run"] = runs[label[keep] - start]
    return sel


def _member_checkpoints(rd: RunDir, job: Job, state: Checkpoint) -> None:
    """The finished state of each member of a merged job, rows sliced out, as a job of its own would leave it."""
    batch, start = len(job.runs), 0
    for m in job.members:
        rows = np.arange(start, start + len(m.runs))
        picked = {}
        for k, v in state.arrays.items():
            if k.startswith("rec/") or k.startswith("meta/") or "/rng/" in k:
                continue  # records are in the parts; streams are not a finished run's state
            v = np.asarray(v)
            picked[k] = v[rows] if v.ndim and v.shape[0] == batch else v
        ck = Checkpoint(picked)
        ck.set_meta("complete", m.runs, m.cell)
        ck.save(rd.checkpoint(m))
        start += len(m.runs)


def _job_rows(out: Path, job: Job) -> tuple[dict | None, dict, bool]:
    """(table, probes, complete) of a job from its part, else from its interrupted checkpoint."""
    rd = RunDir(out)
    part, ckpt = rd.part(job), rd.checkpoint(job)
    if part.exists():
        cols, probes = Part.load(part)
        return cols, probes, True
    if ckpt.exists():
        cols, probes = Checkpoint.load(ckpt).records()
        return cols, probes, False
    return None, {}, False


# ----------------------------------------------------------------------------- the run directory


def new_run_dir(scenario: Scenario, root: str | Path = "runs") -> Path:
    """A new, empty ``root/<name>/<UTC time>-<short hash>/``; a root that cannot hold it (a file, a
    read-only folder, a name too long for the file system) is a :class:`RunDirError`."""
    text = yaml.safe_dump(scenario.resolved(), sort_keys=False, allow_unicode=True)
    short = hashlib.sha1(text.encode()).hexdigest()[:7]
    stamp = datetime.now(timezone.utc).strftime("%Y%m%dT%H%M%S.%fZ")
    path = Path(root) / scenario.name / f"{stamp}-{short}"
    try:
        path.mkdir(parents=True, exist_ok=False)
    except OSError as exc:
        blocker = next((p for p in [*reversed(path.parents), path] if _is_file(p)), None)
        raise RunDirError(f"{blocker or exc.filename or path}: cannot make the run directory ({_why(exc)}); "
                          "choose another --out") from None
    return path


def _is_file(path: Path) -> bool:
    try:
        return path.exists() and not path.is_dir()
    except OSError:  # a name too long to ask about
        return False


WRITE_ERRORS = {errno.ENOSPC, errno.EDQUOT, errno.EROFS, errno.EACCES, errno.EPERM, errno.ENAMETOOLONG,
                errno.ENOTDIR, errno.EEXIST, errno.EISDIR, errno.EFBIG}


def _why(exc: OSError) -> str:
    if isinstance(exc, (FileExistsError, NotADirectoryError)):
        return "a file of that name is in the way"
    return exc.strerror or str(exc)


@dataclass
class Outcome:
    path: Path
    summary: dict
    status: str
    elapsed: float = 0.0
    failed: list = field(default_factory=list)

    @property
    def exit_code(self) -> int:
        if self.status == "interrupted":
            return 130
        return 1 if self.failed or self.status == "failed" else 0


def run_scenario(scenario: Scenario, source: dict, out: Path, workers: int | None = None,
                 batch: int | None = None, progress: bool = True, figures: bool = True, backend=None) -> Outcome:
    """Run every job of ``scenario`` into ``out`` (new or being resumed) and write the results.

    ``source`` is ``{"file", "text", "sets", "quick"}``: what ``--resume`` needs to rebuild it.
    ``backend``: where the jobs run (:mod:`animat.backends`; default the local pool of ``workers``).
    """
    from .parallel import run_jobs

    out = Path(out)
    rd = RunDir(out)
    try:
        with rd:  # the lock: a second process on this directory is refused
            atomic_write(rd.scenario_yaml, yaml.safe_dump(scenario.resolved(), sort_keys=False, allow_unicode=True))
            if not rd.source_yaml.exists():
                atomic_write(rd.source_yaml, source["text"])
            jobs = plan_jobs(scenario, batch)
            # a sweep over rates: cells share jobs, as rows (animat/row_params.py), still as many jobs as workers;
            # a resumed run groups them as it first did (run.json's merge), so each group finds its checkpoint
            previous = _previous(rd)  # a run from before cells were merged resumes with one job per cell
            rows = (previous.get("merge") or 1) if previous else (batch or scenario.spec.schedule.batch
                                                                  or _share(jobs, workers))
            meta = {"file": source["file"], "sets": source.get("sets", []), "quick": source.get("quick", False),
                    "batch": batch, "merge": rows}
            atomic_write(rd.run_json, json.dumps(meta, indent=2))
            merged = [g for g in group_jobs(scenario, jobs, rows)
                      if not all(rd.part(m).exists() for m in (g.members or [g]))]
            t0 = time.perf_counter()
            status, failures = run_jobs(scenario, merged, out, workers=workers, show=progress, backend=backend)
            for job in merged:  # a merged job that failed failed for every cell it ran
                for m in job.members or ():
                    if job.index in failures:
                        failures[m.index] = failures[job.index]
            unwritable = [f["error"] for f in failures.values() if f.get("error", "").startswith("RunDirError: ")]
            if unwritable:  # a job could not write its checkpoint or part: the run directory's problem
                raise RunDirError(unwritable[0][len("RunDirError: "):])
            elapsed = time.perf_counter() - t0
            return finish(scenario, jobs, out, status, figures=figures, elapsed=elapsed, failures=failures)
    except OSError as exc:
        if exc.errno not in WRITE_ERRORS:
            raise
        raise RunDirError(_unwritable(exc, out)) from None


def _previous(rd: RunDir) -> dict:
    """run.json as a run into this directory left it (empty for a new one)."""
    try:
        meta = json.loads(rd.run_json.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return meta if isinstance(meta, dict) and isinstance(meta.get("merge", 0), int) else {}


def _share(jobs: list[Job], workers: int | None) -> int:
    """Rows per merged job: the jobs' rows spread over the workers, at most GROUP_ROWS a job."""
    from .parallel import default_workers
    from .row_params import GROUP_ROWS

    if not jobs:
        return GROUP_ROWS
    rows = sum(len(j.runs) for j in jobs)
    return min(GROUP_ROWS, max(max(len(j.runs) for j in jobs), math.ceil(rows / (workers or default_workers()))))


def _unwritable(exc: OSError, out: Path) -> str:
    return (f"{exc.filename or out}: cannot write ({_why(exc)}); nothing was left half-written: make room (or fix "
            f"the permissions) and continue with  animat run --resume {out}")


def finish(scenario: Scenario, jobs: list[Job], out: Path, status: str, figures: bool = True,
           elapsed: float = 0.0, failures: dict[int, dict] | None = None) -> Outcome:
    """Merge the jobs' rows into metrics.csv, probes.npz and summary.json (and the figures).

    ``failures``: the jobs that raised (job index → error); their cells are ``status: failed``."""
    cells = scenario.cells or [{}]
    tables: dict[int, list] = {c: [] for c in range(len(cells))}
    probes: dict[str, list] = {}
    complete = True
    failures = failures or {}
    cell_done = dict.fromkeys(range(len(cells)), True)
    for job in jobs:
        cols, pr, done = _job_rows(out, job)
        complete &= done or job.index in failures
        cell_done[job.cell] &= done
        if cols is not None:
            tables[job.cell].append(cols)
            for k, v in pr.items():
                probes.setdefault(f"cell{job.cell}/{k}" if scenario.cells else k, []).append(v)
    if not complete and status == "complete":
        status = "interrupted"
    merged = {c: merge_tables(t) for c, t in tables.items() if t}
    rd = RunDir(out)
    _write_csv(rd.metrics_csv, scenario, merged)
    probes = {k: np.concatenate(v) for k, v in probes.items()}
    if probes:
        atomic_savez(rd.probes_npz, probes)
    if failures and status == "complete":
        status = "failed"
    summary = summarise(scenario, merged, status)
    if status == "interrupted":  # partial numbers judge no claim: each verdict keeps its observed value
        for verdict in [*summary["expect"], *(v for c in summary["cells"] for v in c["expect"])]:
            verdict["pass"] = None
    _record_failures(summary, jobs, failures, cell_done)
    summary["elapsed_s"] = round(elapsed, 3)
    atomic_write(rd.summary_json, json.dumps(_clean(summary), indent=2))  # before any figure
    if figures and merged and status != "interrupted":  # a resumed run draws them when complete
        from .plots import draw_figures

        summary["figures"] = draw_figures(scenario, merged, summary, rd.figures, probes)
        atomic_write(rd.summary_json, json.dumps(_clean(summary), indent=2))
    failed = [e for e in summary["expect"] if not e["pass"]]
    return Outcome(out, summary, status, elapsed, failed)


def _record_failures(summary: dict, jobs: list[Job], failures: dict[int, dict], cell_done: dict[int, bool]) -> None:
    """``failures`` in summary.json: one entry per failed job (its cell, runs, error, module,
    traceback); a sweep's cells each get ``status`` (``failed`` when one of its jobs raised)."""
    summary["failures"] = [{"job": j.index, "cell": j.cell, "runs": j.runs, **failures[j.index]}
                           for j in jobs if j.index in failures]
    failed_cells = {f["cell"]: f for f in summary["failures"]}
    for c, cell in enumerate(summary["cells"]):
        cell["status"] = "failed" if c in failed_cells else ("complete" if cell_done[c] else "interrupted")
        if c in failed_cells:
            cell["error"] = failed_cells[c]["error"]


def summarise(scenario: Scenario, merged: dict[int, dict], status: str) -> dict:
    spec = scenario.spec
    summary: dict[str, Any] = {"scenario": spec.name, "status": status, "seed": spec.seed, "runs": spec.runs,
                               "metrics": {}, "expect": [], "cells": []}
    values = {c: per_run(t, scenario, spec.runs) for c, t in merged.items()}
    if not scenario.cells:
        v = values.get(0, {})
        summary["metrics"] = {k: stats(x) for k, x in v.items()}
        summary["expect"] = [check(e, v[e.metric], versus=v.get(e.versus_metric)) if e.metric in v else _missing(e)
                             for e in spec.expect]
        return summary
    # judged in each cell (a versus_metric ratio: in the cells its where: selects), or across cells
    per_cell = [e for e in spec.expect if e.versus_metric or not (e.where or e.along or e.best_over or e.versus)]
    across = [e for e in spec.expect if not any(e is x for x in per_cell)]
    for c, params in enumerate(scenario.cells):
        v = values.get(c)
        cell = {"params": params, "metrics": {k: stats(x) for k, x in v.items()} if v else {}, "expect": []}
        if v:
            for e in per_cell:
                if not all(_eq(params.get(k), w) for k, w in e.where.items()):
                    continue
                verdict = check(e, v[e.metric], versus=v.get(e.versus_metric))
                cell["expect"].append(verdict)
                summary["expect"].append({**verdict, "where": params})
        summary["cells"].append(cell)
    for e in across:
        pairs = [(p, values[c][e.metric]) for c, p in enumerate(scenario.cells) if c in values]
        summary["expect"].append(check(e, cells=pairs))
    return summary


def _missing(e) -> dict:
    return {"metric": e.metric, "rule": e.rule, "observed": None, "pass": False, "error": "no trials recorded"}


def _clean(x: Any) -> Any:
    """JSON cannot hold NaN or inf: write them as null."""
    if isinstance(x, float):
        return None if (math.isnan(x) or math.isinf(x)) else x
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, (np.floating, np.integer, np.bool_)):
        return _clean(x.item())
    return x


def _write_csv(path: Path, scenario: Scenario, merged: dict[int, dict]) -> None:
    axes = list(scenario.spec.sweep)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    header = None
    phases = [p.name for p in scenario.spec.schedule.phases] or ["main"]
    for c in sorted(merged):
        t = merged[c]
        cols = list(t)
        if header is None:
            header = (["cell"] + axes if axes else []) + cols
            w.writerow(header)
        params = scenario.cells[c] if axes else {}
        prefix = [c] + [params[a] for a in axes] if axes else []
        n = len(t["run"])
        for i in range(n):
            row = []
            for k in cols:
                v = t[k][i]
                if k in ("run", "trial"):
                    row.append(int(v))
                elif k == "phase":
                    row.append(phases[int(v)])
                else:
                    row.append(repr(float(v)))
            w.writerow(prefix + row)
    atomic_write(path, buf.getvalue())


# ----------------------------------------------------------------------------- resume


def resume_source(path: Path) -> dict:
    return RunDir(path).source()
