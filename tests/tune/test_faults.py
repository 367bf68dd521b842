"""animat tune under faults outside the scenario: a disk that fills (ENOSPC injected where every file of a
run directory is made, and a real small tmpfs where this machine lets a test mount one), read-only
folders, a damaged or missing study.db, a damaged tune.json, a second process on the directory, a study
of the same name with another space, a copied directory, budgets past their bounds, and kill -9 at
random points. None of it is a traceback; a setting that failed for such a reason is queued again and
never counted, so a resumed study ends as the uninterrupted one ends."""

from __future__ import annotations

import errno
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

optuna = pytest.importorskip("optuna")

from conftest import cpu_seconds, wait_until  # noqa: E402
from test_tune import write  # noqa: E402

from animat import rundir  # noqa: E402
from animat.tune import load_plan, tune  # noqa: E402
from animat.tune.study import StudyError, counted, storage_url  # noqa: E402

SETTINGS = 8


def tune_file(tmp: Path, settings: int = SETTINGS, sampler: str = "random", trials: int = 30) -> Path:
    return write(tmp, settings=settings, sampler=sampler, trials=trials)


def start(path: Path, out: Path, sets: tuple[str, ...] = (), resume: bool = False, storage: str | None = None):
    """tune() in this process (jobs in this process too, so a fault injected here reaches them)."""
    text = path.read_text()
    plan, subjects = load_plan(str(path), text, list(sets), [])
    source = {"file": str(path), "text": text, "sets": list(sets), "variants": []}
    if resume:
        source = {**json.loads((out / "tune.json").read_text()), "sets": list(sets)}
    else:
        out.mkdir(parents=True)
    return tune(plan, subjects, source, out, progress=False, echo=lambda _: None, resume=resume, storage=storage)


def study_of(out: Path, name: str = "walk"):
    return optuna.load_study(study_name=name, storage=storage_url(out))


def result(out: Path) -> tuple[list, list, list]:
    """The counted settings (params, value), the confirmation's values and the best setting."""
    study = study_of(out)
    kept = [(tuple(sorted(t.params.items())), t.value) for t in counted(study, SETTINGS)]
    confirmed = json.loads((out / "confirm" / "summary.json").read_text())["metrics"]["rms_error"]["values"]
    best = (out / "best.yaml").read_text()
    return kept, confirmed, best


def cli(*args: str, timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "animat.cli.main", "tune", *args], capture_output=True, text=True,
                          timeout=timeout)


class Disk:
    """A disk that fills after ``room`` more files: every later file of a run directory raises ENOSPC
    (or ``code``) where it is made, until :meth:`free` is called."""

    def __init__(self, room: int, code: int = errno.ENOSPC, under: str = ""):
        self.room, self.code, self.under, self.refused = room, code, under, 0
        self.real = rundir._open_temp

    def __call__(self, path: Path):
        if self.under in str(path):
            if self.room <= 0:
                self.refused += 1
                raise OSError(self.code, os.strerror(self.code), str(path))
            self.room -= 1
        return self.real(path)

    def free(self) -> None:
        self.room = 10**9


@pytest.fixture(scope="module")
def straight(tmp_path_factory) -> tuple[Path, tuple]:
    """The uninterrupted study every faulty one must end as."""
    tmp = tmp_path_factory.mktemp("straight")
    path = tune_file(tmp)
    outcome = start(path, tmp / "out")
    assert outcome.status == "complete"
    return path, result(tmp / "out")


@pytest.mark.parametrize("room", [3, 9, 17])
def test_a_full_disk_halts_with_exit_2_counts_nothing_and_resumes_to_the_uninterrupted_study(
        tmp_path, monkeypatch, straight, room):
    path, uninterrupted = straight
    path = Path(shutil.copy(path, tmp_path / "walk.yaml"))
    disk = Disk(room, under=str(tmp_path / "out"))
    monkeypatch.setattr(rundir, "_open_temp", disk)
    out = tmp_path / "out"
    outcome = start(path, out)
    assert (outcome.status, outcome.exit_code) == ("halted", 2), outcome
    assert "No space left on device" in outcome.why and "animat run" not in outcome.why
    assert disk.refused >= 1
    study = study_of(out)
    assert not [t for t in study.trials if t.user_attrs.get("error")]  # no setting failed "of its own"
    stopped = [t for t in study.trials if t.user_attrs.get("outside")]
    assert stopped and all("No space left on device" in t.user_attrs["outside"] for t in stopped)
    assert len(counted(study, SETTINGS)) < SETTINGS
    assert [t.state.name for t in study.trials][-1] == "WAITING"  # the stopped setting, queued again
    disk.free()
    again = start(path, out, resume=True)
    assert again.status == "complete", again
    assert result(out) == uninterrupted
    assert again.rows[0].settings == SETTINGS


def test_a_full_disk_at_the_confirmation_halts_and_resumes_it(tmp_path, monkeypatch, straight):
    path, uninterrupted = straight
    path = Path(shutil.copy(path, tmp_path / "walk.yaml"))
    disk = Disk(0, under=str(tmp_path / "out" / "confirm"))
    monkeypatch.setattr(rundir, "_open_temp", disk)
    outcome = start(path, tmp_path / "out")
    assert outcome.status == "halted" and "confirm" in outcome.why and "No space left" in outcome.why
    disk.free()
    assert start(path, tmp_path / "out", resume=True).status == "complete"
    assert result(tmp_path / "out") == uninterrupted


def test_a_read_only_folder_mid_study_halts_with_exit_2(tmp_path, monkeypatch):
    path = tune_file(tmp_path, settings=3)
    disk = Disk(2, code=errno.EROFS, under=str(tmp_path / "out"))
    monkeypatch.setattr(rundir, "_open_temp", disk)
    outcome = start(path, tmp_path / "out")
    assert outcome.exit_code == 2 and "Read-only file system" in outcome.why


def test_the_cli_says_what_stopped_it_and_how_to_resume(tmp_path):
    """The disk-full message of the command line, through a real tmpfs where this machine allows mounting one."""
    mnt = tmp_path / "small"
    mnt.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=600k", "tmpfs", str(mnt)], capture_output=True).returncode:
        pytest.skip("no tmpfs can be mounted here (the injected ENOSPC tests cover the full disk)")
    try:
        path = tune_file(tmp_path, settings=12)
        r = cli(str(path), "--out", str(mnt), "-q")
        assert r.returncode == 2, r.stderr
        assert "Traceback" not in r.stderr
        (run_dir,) = mnt.glob("walk/*")
        assert "tuning stopped: " in r.stderr and "No space left on device" in r.stderr
        assert f"continue with  animat tune --resume {run_dir}" in r.stderr
        assert subprocess.run(["mount", "-o", "remount,size=20m", str(mnt)]).returncode == 0
        r = cli("--resume", str(run_dir), "-q")
        assert r.returncode == 0, r.stderr
        study = study_of(run_dir)
        assert len(counted(study, 12)) == 12
        assert not [t for t in counted(study, 12) if t.state.name != "COMPLETE"]
        assert "| walk |" not in (run_dir / "trials.csv").read_text()
    finally:
        subprocess.run(["umount", "-l", str(mnt)])


def test_a_read_only_out_is_exit_2(tmp_path):
    path = tune_file(tmp_path, settings=2)
    blocker = tmp_path / "afile"
    blocker.write_text("")
    r = cli(str(path), "--out", str(blocker), "-q")
    assert r.returncode == 2 and "cannot make the tuning run directory" in r.stderr, r.stderr
    assert "Traceback" not in r.stderr


@pytest.mark.parametrize("damage", ["garbage", "empty", "missing"])
def test_a_damaged_empty_or_missing_study_db_on_resume_is_exit_2(tmp_path, damage):
    path = tune_file(tmp_path, settings=2)
    start(path, tmp_path / "out")
    db = tmp_path / "out" / "study.db"
    if damage == "garbage":
        db.write_bytes(b"this is not a database" * 200)
    elif damage == "empty":
        db.write_bytes(b"")
    else:
        db.unlink()
    r = cli("--resume", str(tmp_path / "out"), "-q")
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr
    expected = {"garbage": "the study's database cannot be used (file is not a database)",
                "empty": "study.db: empty (0 bytes)", "missing": "study.db: missing"}[damage]
    assert expected in r.stderr
    assert db.exists() == (damage != "missing")  # nothing was made in its place


@pytest.mark.parametrize("text, says", [("{not json", "not valid JSON"), ('{"file": 3, "text": []}', "expected {file"),
                                        ("[]", "expected {file"), (None, "no tune.json")])
def test_a_damaged_tune_json_is_exit_2(tmp_path, text, says):
    path = tune_file(tmp_path, settings=2)
    start(path, tmp_path / "out")
    if text is None:
        (tmp_path / "out" / "tune.json").unlink()
    else:
        (tmp_path / "out" / "tune.json").write_text(text)
    r = cli("--resume", str(tmp_path / "out"), "-q")
    assert r.returncode == 2 and says in r.stderr, r.stderr


def test_tune_json_stores_its_storage_relative_and_a_copy_resumes_on_its_own(tmp_path):
    path = tune_file(tmp_path, settings=2)
    start(path, tmp_path / "out")
    assert json.loads((tmp_path / "out" / "tune.json").read_text())["storage"] == "study.db"
    before = (tmp_path / "out" / "study.db").read_bytes()
    shutil.copytree(tmp_path / "out", tmp_path / "copy")
    r = cli("--resume", str(tmp_path / "copy"), "--set", "tune.settings=3", "-q")
    assert r.returncode == 0, r.stderr
    assert len(study_of(tmp_path / "copy").trials) == 3
    assert (tmp_path / "out" / "study.db").read_bytes() == before  # the original is untouched
    shutil.rmtree(tmp_path / "out")  # a moved directory whose original is gone
    shutil.move(tmp_path / "copy", tmp_path / "moved")
    r = cli("--resume", str(tmp_path / "moved"), "--set", "tune.settings=4", "-q")
    assert r.returncode == 0, r.stderr
    assert len(study_of(tmp_path / "moved").trials) == 4


def test_an_old_absolute_storage_of_a_copied_directory_is_its_own_study_db(tmp_path):
    path = tune_file(tmp_path, settings=2)
    start(path, tmp_path / "out")
    meta = json.loads((tmp_path / "out" / "tune.json").read_text())
    (tmp_path / "out" / "tune.json").write_text(json.dumps({**meta, "storage": storage_url(tmp_path / "out")}))
    shutil.copytree(tmp_path / "out", tmp_path / "copy")
    before = (tmp_path / "out" / "study.db").read_bytes()
    r = cli("--resume", str(tmp_path / "copy"), "--set", "tune.settings=3", "-q")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "out" / "study.db").read_bytes() == before
    assert json.loads((tmp_path / "copy" / "tune.json").read_text())["storage"] == "study.db"


def test_a_study_of_the_same_name_with_another_space_is_refused_naming_both(tmp_path):
    path = tune_file(tmp_path, settings=2)
    start(path, tmp_path / "out")
    r = cli("--resume", str(tmp_path / "out"), "--set",
            "tune.space={agent.modules.critic.lr: {log: [0.001, 0.5]}, agent.modules.critic.initial_value: "
            "{uniform: [0.0, 1.0]}}", "-q")
    assert r.returncode == 2, r.stderr
    assert "a study named 'walk' was made with another space" in r.stderr
    assert "stored space: agent.modules.critic.initial_value: uniform [0.0, 1.0]; agent.modules.critic.lr: log " \
           "[0.01, 0.5]" in r.stderr
    assert "this space: agent.modules.critic.initial_value: uniform [0.0, 1.0]; agent.modules.critic.lr: log " \
           "[0.001, 0.5]" in r.stderr
    assert len(study_of(tmp_path / "out").trials) == 2
    with pytest.raises(StudyError, match="another objective"):  # a shared --storage, another objective
        other = write(tmp_path / "out", settings=2, sampler="random",
                      extra="  pruner: none\n").read_text().replace("direction: minimize", "direction: maximize")
        (tmp_path / "other.yaml").write_text(other)
        start(tmp_path / "other.yaml", tmp_path / "out2", storage=storage_url(tmp_path / "out"))


def test_tune_resume_takes_the_run_lock(tmp_path):
    path = tune_file(tmp_path, settings=2)
    start(path, tmp_path / "out")
    with rundir.RunDir(tmp_path / "out"):  # another process holds it (flock is per open file)
        r = cli("--resume", str(tmp_path / "out"), "--set", "tune.settings=3", "-q")
    assert r.returncode == 2, r.stderr
    assert f"another animat process (pid {os.getpid()}) is running this directory" in r.stderr
    assert len(study_of(tmp_path / "out").trials) == 2


@pytest.mark.parametrize("sets, where", [
    ("tune.settings=1000000000", "--set:1:15: tune.settings: 1,000,000,000 settings (× 4 tuning seeds"),
    ("tune.runs=1e9", "--set:1:11: tune.runs: 1,000,000,000 tuning seeds per setting; the limit is 1,000,000"),
    ("tune.confirm.runs=1e9", "--set:1:19: tune.confirm.runs: 1,000,000,000 confirmation runs; the limit is"),
])
def test_budgets_past_their_bounds_are_located_errors_before_anything_runs(tmp_path, sets, where):
    path = tune_file(tmp_path)
    t0 = time.perf_counter()
    r = cli(str(path), "--set", sets, "--out", str(tmp_path / "out"), "-q")
    assert r.returncode == 2 and where in r.stderr, r.stderr
    assert time.perf_counter() - t0 < 30 and not (tmp_path / "out").exists()


def kill_and_resume(tmp: Path, path: Path, delay: float) -> str:
    """Start a tune, SIGKILL it after ``delay`` CPU s, then --resume until it completes; what happened."""
    out = tmp / "out"
    proc = subprocess.Popen([sys.executable, "-m", "animat.cli.main", "tune", str(path), "--out", str(out), "-q"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # the delay is the child's own CPU time, from its first file on: wall time on a loaded machine says nothing
    assert wait_until(lambda: out.exists() or proc.poll() is not None)
    assert wait_until(lambda: cpu_seconds(proc.pid) >= delay or proc.poll() is not None)
    proc.send_signal(signal.SIGKILL)
    _, err = proc.communicate(timeout=60)
    assert "Traceback" not in err
    found = list(out.glob("walk/*"))
    if not found:
        return "killed before its directory"
    (run_dir,) = found
    r = cli("--resume", str(run_dir), "-q")
    assert "Traceback" not in r.stderr
    if not (run_dir / "tune.json").exists():
        assert r.returncode == 2 and "not a tuning run directory (no tune.json)" in r.stderr, r.stderr
        return "killed before tune.json"
    assert r.returncode == 0, r.stderr
    assert len(list(run_dir.glob(".tune.json.*"))) == 0
    return "resumed"


def _kill_cases(n: int, tmp_path_factory, straight) -> None:
    path, uninterrupted = straight
    rng = random.Random(26)
    outcomes = []
    for k in range(n):
        tmp = tmp_path_factory.mktemp(f"kill{k}")
        copy = Path(shutil.copy(path, tmp / "walk.yaml"))
        what = kill_and_resume(tmp, copy, rng.uniform(0.5, 4.0))
        outcomes.append(what)
        if what == "resumed":
            (run_dir,) = (tmp / "out").glob("walk/*")
            assert result(run_dir) == uninterrupted, (k, what)
    assert outcomes.count("resumed") >= n // 2, outcomes


def test_kill_9_at_random_points_then_resume_ends_as_the_uninterrupted_study(tmp_path_factory, straight):
    _kill_cases(4, tmp_path_factory, straight)


@pytest.mark.slow
def test_kill_9_at_twenty_random_points(tmp_path_factory, straight):
    _kill_cases(20, tmp_path_factory, straight)


def test_a_setting_left_running_by_a_dead_process_is_queued_again_even_if_it_was_never_tagged(tmp_path):
    """A tune killed between asking Optuna for a setting and tagging it with its host and pid left it
    RUNNING with no owner: --resume waited for it forever. Now: a dead owner's setting at once, an
    untagged one once it is older than a live process could leave it."""
    import socket

    from optuna.trial import TrialState

    from animat.tune.study import recover

    study = optuna.create_study(storage=f"sqlite:///{tmp_path / 'study.db'}", study_name="s")
    dist = {"x": optuna.distributions.FloatDistribution(0.0, 1.0)}
    mine = study.ask(dist)  # a live process's (this one's)
    for k, v in (("host", socket.gethostname()), ("pid", os.getpid())):
        mine.set_user_attr(k, v)
    dead = study.ask(dist)
    proc = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    for k, v in (("host", socket.gethostname()), ("pid", int(proc.stdout))):  # a pid that has exited
        dead.set_user_attr(k, v)
    untagged = study.ask(dist)  # killed before it could tag it
    assert recover(study, untagged_after=3600.0) == 1  # the dead process's; the untagged one is too young
    assert recover(study, untagged_after=0.0) == 1  # now the untagged one too
    states = {t.number: t.state for t in study.get_trials(deepcopy=False)}
    assert states[mine.number] == TrialState.RUNNING
    assert states[dead.number] == TrialState.FAIL and states[untagged.number] == TrialState.FAIL
    queued = [t for t in study.get_trials(deepcopy=False) if t.state == TrialState.WAITING]
    assert sorted(t.user_attrs["resumes"] for t in queued) == [dead.number, untagged.number]
