"""The run directory: jobs, atomic writes, checkpoints, resume, summary.

``runs/<name>/<UTC time>-<short hash>/`` holds::

    scenario.yaml    the resolved scenario (every default filled in)
    source.yaml      the file as given, and run.json: the overrides, to resume
    metrics.csv      one row per trial per run (per sweep cell)
    summary.json     statistics over runs and the expect verdicts (fixed shape)
    checkpoints/     job-NNNN.npz: every component's state (resumable when interrupted)
    parts/           job-NNNN.npz: a finished job's rows
    probes.npz       recorded ports
    figures/*.png

A job is one sweep cell's batch of runs. Interrupting (SIGINT or SIGTERM, see
animat/signals.py) finishes the current tick, checkpoints the jobs in flight, writes
what was measured with ``status: interrupted`` and exits 130; ``--resume DIR``
continues from the checkpoints and reaches the numbers an uninterrupted run reaches.
A job that raises is listed under ``failures`` in summary.json (its cell
``status: failed``, the run ``status: failed``, exit 1) while the others complete;
``--resume`` runs it again.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import math
import os
import tempfile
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

# ----------------------------------------------------------------------------- atomic files

_UMASK = os.umask(0)
os.umask(_UMASK)


def atomic_write(path: Path, data: str | bytes) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    with os.fdopen(fd, "wb") as fh:
        fh.write(data.encode("utf-8") if isinstance(data, str) else data)
    os.chmod(tmp, 0o666 & ~_UMASK)  # mkstemp makes 0600; results are for sharing
    os.replace(tmp, path)


def atomic_savez(path: Path, arrays: dict[str, np.ndarray]) -> None:
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    atomic_write(path, buf.getvalue())


def load_npz(path: Path) -> dict[str, np.ndarray]:
    with np.load(path, allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


# ----------------------------------------------------------------------------- jobs


@dataclass
class Job:
    index: int
    cell: int
    params: dict[str, Any]
    runs: list[int]


def plan_jobs(scenario: Scenario, batch: int | None = None) -> list[Job]:
    cells = scenario.cells or [{}]
    size = batch or scenario.spec.schedule.batch or scenario.spec.runs
    runs = list(range(scenario.spec.runs))
    jobs = []
    for c, params in enumerate(cells):
        for start in range(0, len(runs), size):
            jobs.append(Job(len(jobs), c, params, runs[start:start + size]))
    return jobs


def run_job(doc: Document, job: Job, out: Path, progress=None, holder: dict | None = None) -> str:
    """Run (or resume) one job in this process; returns ``complete`` or ``interrupted``."""
    from .scheduler import Simulation

    scenario = validate(doc).cell(job.params)
    sim = Simulation(scenario, np.array(job.runs))
    ckpt = out / "checkpoints" / f"job-{job.index:04d}.npz"
    if ckpt.exists():
        state = load_npz(ckpt)
        if str(state.get("meta/status", "")) == "interrupted":
            sim.load_state_dict(state)
    sim.progress = progress
    if holder is not None:
        holder["sim"] = sim
        if holder.get("interrupt"):
            sim.interrupt = True
    finished = sim.run()
    status = "complete" if finished else "interrupted"
    state = sim.state_dict()
    state["meta/status"] = np.array(status)
    state["meta/runs"], state["meta/cell"] = np.array(job.runs), np.array(job.cell)
    atomic_savez(ckpt, state)
    if finished:
        part = {f"col/{k}": v for k, v in sim.recorder.table().items()}
        part.update({f"probe/{k}": v for k, v in sim.recorder.probe_arrays().items()})
        atomic_savez(out / "parts" / f"job-{job.index:04d}.npz", part)
    return status


def _job_rows(out: Path, job: Job) -> tuple[dict | None, dict, bool]:
    """(table, probes, complete) of a job from its part, else from its interrupted checkpoint."""
    part = out / "parts" / f"job-{job.index:04d}.npz"
    ckpt = out / "checkpoints" / f"job-{job.index:04d}.npz"
    if part.exists():
        d, done = load_npz(part), True
        cols = {k[4:]: v for k, v in d.items() if k.startswith("col/")}
        probes = {k[6:]: v for k, v in d.items() if k.startswith("probe/")}
    elif ckpt.exists():
        d, done = load_npz(ckpt), False
        cols = {k[8:]: v for k, v in d.items() if k.startswith("rec/col/")}
        probes = {k[10:]: v for k, v in d.items() if k.startswith("rec/probe/")}
    else:
        return None, {}, False
    return cols, probes, done


# ----------------------------------------------------------------------------- the run directory


def new_run_dir(scenario: Scenario, root: str | Path = "runs") -> Path:
    text = yaml.safe_dump(scenario.resolved(), sort_keys=False, allow_unicode=True)
    short = hashlib.sha1(text.encode()).hexdigest()[:7]
    stamp = datetime.now(timezone.utc).strftime("%Y%m%dT%H%M%S.%fZ")
    path = Path(root) / scenario.name / f"{stamp}-{short}"
    path.mkdir(parents=True, exist_ok=False)
    return path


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
    atomic_write(out / "scenario.yaml", yaml.safe_dump(scenario.resolved(), sort_keys=False, allow_unicode=True))
    if not (out / "source.yaml").exists():
        atomic_write(out / "source.yaml", source["text"])
    meta = {"file": source["file"], "sets": source.get("sets", []), "quick": source.get("quick", False),
            "batch": batch}
    atomic_write(out / "run.json", json.dumps(meta, indent=2))
    jobs = plan_jobs(scenario, batch)
    todo = [j for j in jobs if not (out / "parts" / f"job-{j.index:04d}.npz").exists()]
    t0 = time.perf_counter()
    status, failures = run_jobs(scenario, todo, out, workers=workers, show=progress, backend=backend)
    elapsed = time.perf_counter() - t0
    return finish(scenario, jobs, out, status, figures=figures, elapsed=elapsed, failures=failures)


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
    _write_csv(out / "metrics.csv", scenario, merged)
    probes = {k: np.concatenate(v) for k, v in probes.items()}
    if probes:
        atomic_savez(out / "probes.npz", probes)
    if failures and status == "complete":
        status = "failed"
    summary = summarise(scenario, merged, status)
    _record_failures(summary, jobs, failures, cell_done)
    summary["elapsed_s"] = round(elapsed, 3)
    atomic_write(out / "summary.json", json.dumps(_clean(summary), indent=2))  # before any figure
    if figures and merged:
        from .plots import draw_figures

        summary["figures"] = draw_figures(scenario, merged, summary, out / "figures", probes)
        atomic_write(out / "summary.json", json.dumps(_clean(summary), indent=2))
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
    meta = json.loads((Path(path) / "run.json").read_text())
    meta["text"] = (Path(path) / "source.yaml").read_text()
    return meta
