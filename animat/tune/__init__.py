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
    """How a tuning run ended: ``complete``, ``interrupted`` (Ctrl-C: exit 130) or ``halted`` (a fault
    outside the scenarios — a full disk, a read-only folder, a lost worker, the study's database —
    stopped it: exit 2, ``why`` says what; ``--resume`` goes on, nothing of it counted) or ``failed``
    (every setting of a study failed: no best setting to confirm, exit 1)."""

    path: Path
    status: str  # complete | interrupted | halted | failed
    rows: list = field(default_factory=list)
    why: str = ""

    @property
    def exit_code(self) -> int:
        return {"interrupted": 130, "halted": 2, "failed": 1}.get(self.status, 0)


def new_tune_dir(plan: Plan, text: str, root: str | Path = "runs") -> Path:
    stamp = datetime.now(timezone.utc).strftime("%Y%m%dT%H%M%S.%fZ")
    path = Path(root) / plan.name / f"{stamp}-{hashlib.sha1(text.encode()).hexdigest()[:7]}"
    path.mkdir(parents=True, exist_ok=False)
    return path


def subject_dir(out: Path, subjects: list[Subject], s: Subject) -> Path:
    return out if len(subjects) == 1 else out / s.name


class TuneDirError(Exception):
    """A tuning run directory that cannot be used (no tune.json, a damaged one, a study.db missing): exit 2."""


def load_source(out: Path) -> dict:
    """tune.json of a tuning run directory: the file, its text, the --set values, the variants and the
    storage; anything else is a :class:`TuneDirError` naming the file."""
    path = Path(out) / "tune.json"
    if not Path(out).is_dir():
        raise TuneDirError(f"{out}: no such directory")
    try:
        source = json.loads(path.read_bytes().decode("utf-8"))
    except FileNotFoundError:
        raise TuneDirError(f"{out}: not a tuning run directory (no tune.json)") from None
    except OSError as exc:
        raise TuneDirError(f"{path}: cannot read ({exc.strerror})") from None
    except (UnicodeDecodeError, ValueError) as exc:
        raise TuneDirError(f"{path}: not valid JSON ({exc}); it records the tuning file and its --set values: "
                           "restore it, or tune again into a new directory") from None
    ok = (isinstance(source, dict) and isinstance(source.get("file"), str) and isinstance(source.get("text"), str)
          and all(isinstance(source.get(k, []), list) and all(isinstance(v, str) for v in source.get(k, []))
                  for k in ("sets", "variants"))
          and isinstance(source.get("storage", ""), (str, type(None))))
    if not ok:
        raise TuneDirError(f"{path}: expected {{file: str, text: str, sets: [str], variants: [str], storage: str}}; "
                           "restore it, or tune again into a new directory")
    source.setdefault("sets", [])
    source.setdefault("variants", [])
    return source


def storage_in(source: dict, out: Path) -> str:
    """The storage URL of a tuning run directory from its tune.json: ``study.db`` (or none) is the
    directory's own; an absolute SQLite URL to another directory's study.db (as tune.json held before it
    was made relative) is this directory's own when this one has its study.db (it was copied)."""
    from .study import DEFAULT_STORAGE, storage_of

    recorded = source.get("storage")
    if isinstance(recorded, str) and recorded.startswith("sqlite:///") and recorded.endswith("/study.db"):
        mine = (Path(out) / "study.db")
        if Path(recorded.removeprefix("sqlite:///")) != mine.resolve() and mine.is_file():
            recorded = DEFAULT_STORAGE
        elif Path(recorded.removeprefix("sqlite:///")) == mine.resolve():
            recorded = DEFAULT_STORAGE
    return storage_of(recorded, out)


def tune(plan: Plan, subjects: list[Subject], source: dict, out: Path, storage: str | None = None,
         progress: bool = True, echo: Callable[[str], None] = print, join: bool = False,
         workers: int = 1, backend=None, resume: bool = False) -> TuneOutcome:
    """Tune every subject (new or, ``resume``, resumed in ``out``), confirm each, and write the table.
    ``join``: only evaluate settings beside the process that runs the tuning (no confirmation, no
    table). ``workers``: evaluate that many settings at once on ``backend`` (:mod:`animat.backends`;
    default: the local pool of ``workers`` processes, this process for 1), and confirm that many
    variants at once (on a Ray backend the confirmations' jobs go to Ray, one variant after the other).

    The process that tunes holds the directory's lock (as ``animat run`` does): a second ``--resume``
    beside it is a :class:`~animat.rundir.RunDirError`. A study that cannot be used is a
    :class:`~animat.tune.study.StudyError`; a fault while tuning (a full disk, a read-only folder, a lost
    worker, the database) ends it ``halted``, resumable."""
    require_optuna()
    from animat.rundir import RunDir

    out = Path(out)
    if join:
        return _tune(plan, subjects, source, out, storage, progress, echo, join, workers, backend, resume)
    with RunDir(out):  # the lock, released when this returns (or the process ends, however)
        return _tune(plan, subjects, source, out, storage, progress, echo, join, workers, backend, resume)


def _tune(plan: Plan, subjects: list[Subject], source: dict, out: Path, storage: str | None, progress: bool,
          echo: Callable[[str], None], join: bool, workers: int, backend, resume: bool) -> TuneOutcome:
    from animat.backends import make_backend
    from animat.rundir import RunDirError
    from animat.signals import Interrupts

    from . import study as st
    from .parallel import run_studies

    given = storage
    storage = given or storage_in(source, out)
    if resume or join:
        st.check_resumable(storage, out)
    outs = [subject_dir(out, subjects, s) for s in subjects]
    faults = (OSError, RunDirError)
    with Interrupts() as holder:
        try:
            studies = [st.prepare_study(plan, s, storage) for s in subjects]
        except st.storage_errors() as exc:
            raise st.StudyError(f"{st.storage_problem(exc, storage)}; restore it, or tune again into a new "
                                "directory") from None
        if not join:  # written once the studies exist: a tune.json always has its study.db
            record = given if given is not None else (None if storage == st.storage_url(out) else source.get("storage"))
            try:
                atomic_write(out / "tune.json", json.dumps({**source, "storage": st.stored_storage(record)}, indent=2))
            except faults as exc:
                return TuneOutcome(out, "halted", why=st.fault_text(exc))
        for s in subjects:
            if s.skipped:
                echo(f"{s.name}: not searched (the file does not set them): {', '.join(s.skipped)}")
        status = run_studies(plan, subjects, studies, outs, holder, echo if progress else (lambda _: None),
                             wait=not join, backend=backend or make_backend("local", workers=workers),
                             slots=workers)
    if status == "halted":
        return TuneOutcome(out, "halted", why=holder["halted"])
    if status == "interrupted":
        return TuneOutcome(out, "interrupted")
    if join:
        return TuneOutcome(out, "complete")
    try:
        return _finish(plan, subjects, studies, outs, out, storage, progress, workers, backend)
    except (*faults, *st.storage_errors()) as exc:
        return TuneOutcome(out, "halted", why=st.fault_text(exc))


def _finish(plan: Plan, subjects: list[Subject], studies: list, outs: list[Path], out: Path, storage: str,
            progress: bool, workers: int, backend) -> TuneOutcome:
    """Every budget used: trials.csv and the figures, the confirmations, the table."""
    from animat.signals import Interrupts

    from . import study as st
    from .confirm import confirm
    from .outputs import draw_figures, write_trials
    from .table import make_rows, write_table

    with Interrupts() as holder:  # a Ctrl-C while drawing: stop before the confirmations, exit 130
        for s, study, where in zip(subjects, studies, outs):
            study.set_user_attr("objective", f"{plan.spec.objective.summary} {plan.spec.objective.metric}")
            write_trials(study, s, where / "trials.csv")
            draw_figures(study, s, plan.spec.objective.direction, where / "figures")
    if holder["interrupt"]:
        return TuneOutcome(out, "interrupted")
    for s, study in zip(subjects, studies):
        try:
            st.best_trial(study, plan.spec.settings, plan.spec.objective.direction)
        except ValueError:
            return TuneOutcome(out, "failed", why=f"{s.name}: no setting finished (each failed or scored NaN; "
                               "their errors are in trials.csv): nothing to confirm")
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

    return confirm(plan, subject, open_study(plan, subject, storage, replay=False), where, progress=False)


__all__ = ["TuneDirError", "TuneMissing", "TuneOutcome", "load_plan", "load_source", "new_tune_dir", "tune"]
