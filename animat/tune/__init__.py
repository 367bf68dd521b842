"""``animat tune``: fair tuning on Optuna — the same space, budget and seeds for every variant, the best
setting confirmed on fresh seeds (docs/tuning.md).

A tuning run directory ``runs/<name>/<UTC time>-<hash>/`` holds ``tune.json`` (what to resume),
``study.db`` (the Optuna studies, SQLite) and, per subject (at the top for one scenario, in
``<variant>/`` for several): ``trials.csv``, ``best.yaml``, ``confirm/`` (the confirmation's run
directory), ``figures/`` and ``settings/<hash>/`` (each setting's jobs); with variants also
``variants.md|csv|json``: the comparison table.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path

from animat.rundir import atomic_write

from .subject import Plan, Subject, load_plan


class TuneMissing(RuntimeError):
    """Optuna is not installed (the ``tune`` extra)."""


def require_optuna() -> None:
    try:
        import optuna  # noqa: F401
    except ImportError:
        raise TuneMissing("animat tune needs Optuna: pip install 'animat[tune]'") from None


@dataclass
class TuneOutcome:
    path: Path
    status: str  # complete | interrupted
    rows: list = field(default_factory=list)

    @property
    def exit_code(self) -> int:
        return 130 if self.status == "interrupted" else 0


def new_tune_dir(plan: Plan, text: str, root: str | Path = "runs") -> Path:
    stamp = datetime.now(timezone.utc).strftime("%Y%m%dT%H%M%S.%fZ")
    path = Path(root) / plan.name / f"{stamp}-{hashlib.sha1(text.encode()).hexdigest()[:7]}"
    path.mkdir(parents=True, exist_ok=False)
    return path


def subject_dir(out: Path, subjects: list[Subject], s: Subject) -> Path:
    return out if len(subjects) == 1 else out / s.name


def load_source(out: Path) -> dict:
    """tune.json of a tuning run directory: the file, its text, the --set values and the variants."""
    return json.loads((Path(out) / "tune.json").read_text())


def tune(plan: Plan, subjects: list[Subject], source: dict, out: Path, storage: str | None = None,
         progress: bool = True, echo: Callable[[str], None] = print, join: bool = False,
         workers: int = 1, backend=None) -> TuneOutcome:
    """Tune every subject (new or resumed in ``out``), confirm each, and write the table. ``join``: only
    evaluate settings beside the process that runs the tuning (no confirmation, no table). ``workers``:
    evaluate that many settings at once on ``backend`` (:mod:`animat.backends`; default: the local pool
    of ``workers`` processes, this process for 1), and confirm that many variants at once (on a Ray
    backend the confirmations' jobs go to Ray, one variant after the other)."""
    require_optuna()
    from animat.backends import make_backend
    from animat.signals import Interrupts

    from .confirm import confirm
    from .outputs import draw_figures, write_trials
    from .parallel import run_studies
    from .study import prepare_study, storage_url
    from .table import make_rows, write_table

    out = Path(out)
    storage = storage or source.get("storage") or storage_url(out)
    if not join:
        atomic_write(out / "tune.json", json.dumps({**source, "storage": storage}, indent=2))
    outs = [subject_dir(out, subjects, s) for s in subjects]
    with Interrupts() as holder:
        studies = [prepare_study(plan, s, storage) for s in subjects]
        for s in subjects:
            if s.skipped:
                echo(f"{s.name}: not searched (the file does not set them): {', '.join(s.skipped)}")
        status = run_studies(plan, subjects, studies, outs, holder, echo if progress else (lambda _: None),
                             wait=not join, backend=backend or make_backend("local", workers=workers),
                             slots=workers)
    if status == "interrupted":
        return TuneOutcome(out, "interrupted")
    if join:
        return TuneOutcome(out, "complete")
    with Interrupts() as holder:  # a Ctrl-C while drawing: stop before the confirmations, exit 130
        for s, study, where in zip(subjects, studies, outs):
            study.set_user_attr("objective", f"{plan.spec.objective.summary} {plan.spec.objective.metric}")
            write_trials(study, s, where / "trials.csv")
            draw_figures(study, s, plan.spec.objective.direction, where / "figures")
    if holder["interrupt"]:
        return TuneOutcome(out, "interrupted")
    on_ray = backend is not None and backend.name == "ray"
    if workers > 1 and len(subjects) > 1 and not on_ray:
        import multiprocessing as mp
        from concurrent.futures import ProcessPoolExecutor

        with Interrupts() as holder, ProcessPoolExecutor(min(workers, len(subjects)),
                                                         mp_context=mp.get_context("spawn")) as pool:
            futures = [pool.submit(_confirm, plan, s, storage, where) for s, where in zip(subjects, outs)]
            holder["pids"] = list(pool._processes)  # a SIGINT of this process alone reaches the workers too
            confirmations = [f.result() for f in futures]
    else:
        confirmations = [confirm(plan, s, study, where, progress, backend if on_ray else None)
                         for s, study, where in zip(subjects, studies, outs)]
    if any(c.status == "interrupted" for c in confirmations):
        return TuneOutcome(out, "interrupted")
    rows = make_rows(plan, subjects, studies, confirmations)
    write_table(plan, rows, out)
    return TuneOutcome(out, "complete", rows)


def _confirm(plan: Plan, subject: Subject, storage: str, where: Path):
    """One variant's confirmation in a worker process (its study reopened from the shared storage)."""
    from .confirm import confirm
    from .study import open_study

    return confirm(plan, subject, open_study(plan, subject, storage), where, progress=False)


__all__ = ["TuneMissing", "TuneOutcome", "load_plan", "load_source", "new_tune_dir", "tune"]
