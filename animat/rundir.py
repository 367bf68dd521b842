"""The run directory's one owner: its paths, its files' formats, its lock.

``runs/<name>/<UTC time>-<short hash>/`` holds::

    scenario.yaml    the resolved scenario (every default filled in)
    source.yaml      the file as given, and run.json: the overrides, to resume
    metrics.csv      one row per trial per run (per sweep cell)
    summary.json     statistics over runs and the expect verdicts (fixed shape)
    checkpoints/     job-NNNN.npz: a job's state (resumable when interrupted), see Checkpoint
    parts/           job-NNNN.npz: a finished job's rows, see Part
    probes.npz       recorded ports
    figures/*.png
    .lock            held (flock) by the process running the directory

A job is one sweep cell's batch of runs (:func:`plan_jobs`). Every file is written
with :func:`atomic_write` (a reader never sees half a file; a failed write leaves
no temporary behind) and every ``.npz`` is read with :func:`load_npz` (never
unpickling; a damaged file is a :class:`RunDirError` that names it and says what
to do). This module imports nothing of the engine but the scenario language, so
that the scheduler, the plots and the behaviours can all read run directories.
"""

from __future__ import annotations

import errno
import io
import json
import os
import tempfile
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .filenames import name_problem

CHECKPOINTS, PARTS = "checkpoints", "parts"
LOCK = ".lock"


class RunDirError(Exception):
    """A run directory that cannot be made, written or read; the message names the file and what to do."""


# ----------------------------------------------------------------------------- files

_UMASK = os.umask(0)
os.umask(_UMASK)


def inside(folder: Path, name: str) -> Path:
    """``folder / name`` for a plain file name (:func:`name_problem`); any other name (absolute, with
    ``..`` or a folder in it) is a :class:`RunDirError`: nothing is written outside ``folder``."""
    why = name_problem(name)
    if why is not None:
        raise RunDirError(f"{Path(folder) / str(name)!s}: refused: {why}")
    return Path(folder) / name


def shown(text: str) -> str:
    """``text`` as it can be printed and written as UTF-8: a file name's bytes that are not UTF-8
    (Python holds them as lone surrogates) become ``\\xNN`` escapes."""
    try:
        return text.encode("utf-8", "surrogateescape").decode("utf-8", "backslashreplace")
    except UnicodeEncodeError:  # a surrogate no file name gives: as \\udNNN
        return text.encode("utf-8", "backslashreplace").decode("utf-8")


def _utf8(text: str) -> bytes:
    try:
        return text.encode("utf-8")
    except UnicodeEncodeError:
        return shown(text).encode("utf-8")


def atomic_write(path: Path, data: str | bytes) -> None:
    """Write ``path`` whole or not at all: a temporary file beside it, then a rename. On any
    failure (a full disk, an interrupt) the temporary file is removed and the old file kept.
    Text is written as UTF-8; a file name's non-UTF-8 bytes in it are written as ``\\xNN`` escapes
    (:func:`shown`)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = _open_temp(path)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(_utf8(data) if isinstance(data, str) else data)
        os.chmod(tmp, 0o666 & ~_UMASK)  # mkstemp makes 0600; results are for sharing
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def _open_temp(path: Path) -> tuple[int, str]:
    """A new temporary file beside ``path`` (its descriptor and name): every file of a run directory
    starts here, which is where the fault tests put a full or read-only disk."""
    return tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")


def atomic_savez(path: Path, arrays: dict[str, np.ndarray]) -> None:
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    atomic_write(path, buf.getvalue())


def load_npz(path: Path) -> dict[str, np.ndarray]:
    """Every array of an ``.npz``; a missing file is ``FileNotFoundError``, a damaged one (empty,
    truncated, bad CRC, an object array that would need unpickling) a :class:`RunDirError`."""
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as z:
            return {k: z[k] for k in z.files}
    except FileNotFoundError:
        raise
    except (zipfile.BadZipFile, zipfile.LargeZipFile, EOFError, ValueError, OSError, KeyError,
            AttributeError) as exc:
        why = _damage(path, exc)
        raise RunDirError(f"{path}: {why}; the file is damaged. Re-run the scenario into a new run "
                          "directory (or, if this is a checkpoint, delete it and --resume: the job starts "
                          "again from its beginning)") from None


def _damage(path: Path, exc: Exception) -> str:
    if path.exists() and path.stat().st_size == 0:
        return "empty (0 bytes)"
    text = str(exc)
    if "pickle" in text.lower():
        return "holds object (pickled) data, which animat never writes nor loads"
    if isinstance(exc, zipfile.BadZipFile) and "CRC" in text:
        return "a bad CRC (its bytes were changed)"
    if isinstance(exc, (zipfile.BadZipFile, EOFError)):
        return f"not a complete .npz archive ({text or type(exc).__name__})"
    return f"unreadable ({type(exc).__name__}: {text})"


# ----------------------------------------------------------------------------- jobs


@dataclass
class Job:
    """One sweep cell's batch of runs: the unit that is checkpointed and resumed."""

    index: int
    cell: int
    params: dict[str, Any]
    runs: list[int]
    rows: list[dict[str, float]] | None = None  # per-row param values (animat/row_params.py); runs may repeat
    members: list[Job] | None = None  # a merged job: the planned jobs (sweep cells) whose rows it runs


def plan_jobs(scenario, batch: int | None = None) -> list[Job]:
    """The jobs of a scenario: each cell (or the one cell of a scenario without sweep) cut into
    batches of ``batch`` runs (default: the schedule's batch, else every run in one job)."""
    cells = scenario.cells or [{}]
    size = batch or scenario.spec.schedule.batch or scenario.spec.runs
    runs = list(range(scenario.spec.runs))
    jobs = []
    for c, params in enumerate(cells):
        for start in range(0, len(runs), size):
            jobs.append(Job(len(jobs), c, params, runs[start:start + size]))
    return jobs


# ----------------------------------------------------------------------------- file formats


class Checkpoint:
    """A job's state: every component's state, outputs and random streams, the ``prev()`` buffers,
    the scheduler's counters, the recorder's rows so far, and meta (status, runs, cell).

    The key layout (``<component>/state|out|rng/<name>``, ``prev/<i>``, ``sched/<name>``,
    ``events/<name>``, ``streak/<i>``, ``rec/<name>``, ``meta/<name>``) is written and read here
    only."""

    SECTIONS = ("state", "out", "rng")

    def __init__(self, arrays: dict[str, np.ndarray] | None = None):
        self.arrays: dict[str, np.ndarray] = dict(arrays or {})

    # components ----------------------------------------------------------------
    def put_component(self, name: str, section: str, values: dict[str, np.ndarray], copy: bool = False) -> None:
        for k, v in values.items():
            self.arrays[f"{name}/{section}/{k}"] = v.copy() if copy else v

    def component(self, name: str, section: str) -> dict[str, np.ndarray]:
        prefix = f"{name}/{section}/"
        return {k[len(prefix):]: v for k, v in self.arrays.items() if k.startswith(prefix)}

    def has(self, name: str, section: str, key: str) -> bool:
        return f"{name}/{section}/{key}" in self.arrays

    def get(self, name: str, section: str, key: str) -> np.ndarray:
        return self.arrays[f"{name}/{section}/{key}"]

    # flat groups ---------------------------------------------------------------
    def put(self, group: str, key: str | int, value: np.ndarray) -> None:
        self.arrays[f"{group}/{key}"] = value

    def group(self, group: str) -> dict[str, np.ndarray]:
        prefix = f"{group}/"
        return {k[len(prefix):]: v for k, v in self.arrays.items() if k.startswith(prefix)}

    def item(self, group: str, key: str | int) -> np.ndarray:
        return self.arrays[f"{group}/{key}"]

    def has_item(self, group: str, key: str | int) -> bool:
        return f"{group}/{key}" in self.arrays

    # meta ----------------------------------------------------------------------
    @property
    def status(self) -> str:
        return str(self.arrays.get("meta/status", ""))

    @property
    def runs(self) -> list[int] | None:
        return self.arrays["meta/runs"].tolist() if "meta/runs" in self.arrays else None

    @property
    def cell(self) -> int | None:
        return int(self.arrays["meta/cell"]) if "meta/cell" in self.arrays else None

    @property
    def failure(self) -> str | None:
        """Why a ``failed`` job stopped (the NaN/inf guard's message)."""
        return str(self.arrays["meta/failure"]) if "meta/failure" in self.arrays else None

    def set_meta(self, status: str, runs: list[int], cell: int, failure: str | None = None) -> None:
        self.arrays["meta/status"] = np.array(status)
        self.arrays["meta/runs"], self.arrays["meta/cell"] = np.array(runs), np.array(cell)
        if failure is not None:
            self.arrays["meta/failure"] = np.array(failure)

    def records(self) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
        """(metric columns, probes) recorded so far."""
        rec = Checkpoint(self.group("rec"))
        return rec.group("col"), rec.group("probe")

    def rows(self, row: int, copies: int, batch: int) -> Checkpoint:
        """Components and ``prev()`` buffers of one row (a run of the job's ``batch`` rows),
        repeated ``copies`` times: the state of ``copies`` identical agents."""
        picked = {}
        for k, v in self.arrays.items():
            component = k.split("/", 2)
            if k.startswith("prev/") or (len(component) == 3 and component[1] in ("state", "out")):
                v = np.asarray(v)
                picked[k] = np.repeat(v[row:row + 1], copies, axis=0) if v.ndim and v.shape[0] == batch else v
        return Checkpoint(picked)

    def save(self, path: Path) -> None:
        atomic_savez(path, self.arrays)

    @classmethod
    def load(cls, path: Path) -> Checkpoint:
        return cls(load_npz(path))


class Part:
    """A finished job's rows: metric columns ``col/<name>`` and probes ``probe/<port>``."""

    @staticmethod
    def save(path: Path, columns: dict[str, np.ndarray], probes: dict[str, np.ndarray]) -> None:
        arrays = {f"col/{k}": v for k, v in columns.items()}
        arrays.update({f"probe/{k}": v for k, v in probes.items()})
        atomic_savez(path, arrays)

    @staticmethod
    def load(path: Path) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
        c = Checkpoint(load_npz(path))
        return c.group("col"), c.group("probe")


# ----------------------------------------------------------------------------- the directory


class RunDir:
    """Paths and readers of one run directory (see the module docstring for its layout)."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self._lock_fd: int | None = None

    def __fspath__(self) -> str:
        return str(self.path)

    def __str__(self) -> str:
        return str(self.path)

    scenario_yaml = property(lambda self: self.path / "scenario.yaml")
    source_yaml = property(lambda self: self.path / "source.yaml")
    run_json = property(lambda self: self.path / "run.json")
    metrics_csv = property(lambda self: self.path / "metrics.csv")
    summary_json = property(lambda self: self.path / "summary.json")
    probes_npz = property(lambda self: self.path / "probes.npz")
    figures = property(lambda self: self.path / "figures")

    def checkpoint(self, job: Job | int) -> Path:
        if isinstance(job, Job) and job.members:  # a merged job's own (its members have none until it ends)
            return self.path / CHECKPOINTS / f"group-{job.index:04d}.npz"
        return self.path / CHECKPOINTS / f"job-{_index(job):04d}.npz"

    def part(self, job: Job | int) -> Path:
        return self.path / PARTS / f"job-{_index(job):04d}.npz"

    def checkpoints(self) -> list[Path]:
        return sorted((self.path / CHECKPOINTS).glob("job-*.npz"))

    # what it was made from --------------------------------------------------------
    def source(self) -> dict:
        """``{"file", "sets", "quick", "batch", "text"}``: what ``--resume`` rebuilds the scenario from.
        ``FileNotFoundError`` when it is not a run directory; :class:`RunDirError` when damaged."""
        if not self.path.is_dir():
            raise FileNotFoundError(errno.ENOENT, "no such directory", str(self.path))
        try:
            meta = json.loads(self.run_json.read_bytes().decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise RunDirError(f"{self.run_json}: not valid JSON ({exc}); it records the --set values and "
                              "--quick of the run: restore it, or re-run the scenario") from None
        if not (isinstance(meta, dict) and isinstance(meta.get("file"), str)
                and isinstance(meta.get("sets", []), list) and all(isinstance(s, str) for s in meta.get("sets", []))
                and isinstance(meta.get("quick", False), bool)
                and (meta.get("batch") is None or (isinstance(meta["batch"], int) and meta["batch"] >= 1))):
            raise RunDirError(f"{self.run_json}: expected {{file: str, sets: [str], quick: bool, batch: int|null}}; "
                              "restore it, or re-run the scenario")
        meta.setdefault("sets", [])
        meta.setdefault("quick", False)
        meta.setdefault("batch", None)
        try:
            meta["text"] = self.source_yaml.read_bytes().decode("utf-8")
        except UnicodeDecodeError as exc:
            raise RunDirError(f"{self.source_yaml}: not UTF-8 text (byte {exc.start}); it is the scenario the "
                              "run was made from: restore it, or re-run the scenario") from None
        return meta

    def scenario(self, source: dict | None = None):
        """The scenario the directory was made from (its saved text, --set values and --quick).
        Raises :class:`~animat.dsl.ScenarioError` when it no longer validates."""
        from .dsl.loader import load_text
        from .dsl.validate import prepare

        source = source or self.source()
        return prepare(load_text(source["text"], source["file"]), source["sets"], source["quick"])

    def jobs(self, scenario, batch: int | None = None) -> list[Job]:
        return plan_jobs(scenario, batch)

    def job_of(self, scenario, run: int, cell: int = 0, batch: int | None = None) -> Job:
        """The job that holds run ``run`` of cell ``cell``."""
        return next(j for j in plan_jobs(scenario, batch) if j.cell == cell and run in j.runs)

    def read_checkpoint(self, job: Job | int) -> Checkpoint:
        return Checkpoint.load(self.checkpoint(job))

    # the lock ---------------------------------------------------------------------
    def lock(self) -> RunDir:
        """Hold the directory's lock (released when this process ends, however it ends); a
        directory another process is running is a :class:`RunDirError`."""
        if self._lock_fd is not None:
            return self
        try:
            import fcntl
        except ImportError:  # pragma: no cover - not POSIX: no lock
            return self
        path = self.path / LOCK
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666 & ~_UMASK)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            holder = os.read(fd, 32).decode("ascii", "replace").strip()
            os.close(fd)
            raise RunDirError(f"{self.path}: another animat process{f' (pid {holder})' if holder else ''} is "
                              "running this directory; wait for it to finish (or stop it) before "
                              "--resume") from None
        os.ftruncate(fd, 0)
        os.write(fd, str(os.getpid()).encode())
        self._lock_fd = fd
        return self

    def unlock(self) -> None:
        if self._lock_fd is not None:
            os.close(self._lock_fd)  # closing releases the flock
            self._lock_fd = None

    def __enter__(self) -> RunDir:
        return self.lock()

    def __exit__(self, *exc) -> bool:
        self.unlock()
        return False


def _index(job: Job | int) -> int:
    return job.index if isinstance(job, Job) else int(job)
