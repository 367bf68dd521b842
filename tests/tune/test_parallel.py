"""animat tune with several settings in flight (--workers N): the random sampler gives the same settings
and objectives at 1 and 2 workers; a setting whose job raises is a failed trial and the study goes on;
Ctrl-C with two settings in flight exits 130 and --resume finishes both."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

optuna = pytest.importorskip("optuna")

from test_tune import trials_csv, write  # noqa: E402

from animat.backends import make_backend  # noqa: E402
from animat.tune import load_plan, tune  # noqa: E402
from animat.tune.study import evaluate_setting, storage_url  # noqa: E402


def tune_with(path: Path, out: Path, workers: int, backend=None, sets: tuple[str, ...] = ()):
    text = path.read_text()
    plan, subjects = load_plan(str(path), text, list(sets), [])
    source = {"file": str(path), "text": text, "sets": list(sets), "variants": []}
    out.mkdir(parents=True)
    engine = backend or make_backend("local", workers=workers)
    try:
        return tune(plan, subjects, source, out, progress=False, echo=lambda _: None, workers=workers, backend=engine)
    finally:
        engine.close()


def settings_and_objectives(out: Path, name: str = "walk") -> list[tuple]:
    trials = optuna.load_study(study_name=name, storage=storage_url(out)).trials
    return [(t.number, t.state.name, tuple(sorted(t.params.items())), t.value) for t in trials]


def test_random_search_gives_the_same_settings_and_objectives_at_one_and_two_workers(tmp_path):
    path = write(tmp_path, settings=5, sampler="random")
    one = tune_with(path, tmp_path / "one", workers=1)
    two = tune_with(path, tmp_path / "two", workers=2)
    assert one.status == two.status == "complete"
    pairs = settings_and_objectives(one.path)
    assert len(pairs) == 5 and {p[1] for p in pairs} == {"COMPLETE"}
    assert len({p[2] for p in pairs}) == 5  # five different settings ...
    assert settings_and_objectives(two.path) == pairs  # ... each with the same number at 2 workers
    # two settings were in flight at once: the second began before the first was told
    trials = optuna.load_study(study_name="walk", storage=storage_url(two.path)).trials
    assert trials[1].datetime_start < trials[0].datetime_complete
    # the same best setting, confirmed to the same numbers
    assert one.rows[0].setting == two.rows[0].setting
    assert list(one.rows[0].confirmed["values"]) == list(two.rows[0].confirmed["values"])


RELAY = "    relay: {type: \"animat_testkit.modules:Pass\", inputs: {x: code.out}, fail_at: -1}\n"


@pytest.mark.parametrize("workers", [1, 2])
def test_a_setting_whose_job_raises_is_a_failed_trial_and_the_study_goes_on(tmp_path, testkit, workers):
    path = write(tmp_path, settings=6, sampler="random", extra="  baseline: false\n")
    text = path.read_text().replace("world: {type: random_walk, states: 5}\n",
                                    "world: {type: random_walk, states: 5}\nplugins: [animat_testkit]\n")
    text = text.replace("    critic:\n", RELAY + "    critic:\n").replace("features: code.out", "features: relay.out")
    text = text.replace("  space:\n", "  space:\n    agent.modules.relay.fail_at: {choice: [-1, 12]}\n")
    path.write_text(text)
    outcome = tune_with(path, tmp_path / "out", workers=workers)
    assert outcome.status == "complete"
    trials = optuna.load_study(study_name="walk", storage=storage_url(outcome.path)).trials
    assert len(trials) == 6  # a failed setting counts against the budget: no seventh is drawn
    failing = [t for t in trials if t.params["agent.modules.relay.fail_at"] == 12]
    assert failing and len(failing) < 6, [t.params for t in trials]
    for t in trials:
        if t in failing:
            assert t.state.name == "FAIL" and t.value is None
            assert t.user_attrs["error"] == "ZeroDivisionError: relay fails at step 12 on purpose"
            assert (t.user_attrs["module"], t.user_attrs["type"]) == ("relay", "Pass")
        else:
            assert t.state.name == "COMPLETE" and t.value > 0
    rows = trials_csv(outcome.path / "trials.csv")
    assert [r["error"] for r in rows] == [t.user_attrs.get("error", "") for t in trials]
    assert outcome.rows[0].setting["agent.modules.relay.fail_at"] == -1  # the best is a finished one


def test_ctrl_c_with_two_settings_in_flight_resumes_both(tmp_path):
    """SIGINT while two workers evaluate two settings: exit 130, each one stopped (a setting at its last
    tick may finish instead) failed and queued again with its params; --resume --workers 2 finishes them
    from their checkpoints to the numbers an uninterrupted evaluation gives."""
    path = write(tmp_path, trials=3000, settings=6, sampler="random")  # ~1.5 s a setting, compiled critic
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "animat.cli.main", "tune", str(path), "--out", str(out), "-q", "--workers", "2"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 300
    found = []
    while time.monotonic() < deadline and not found:  # both workers have begun a setting
        found = [p.parent.parent for p in out.glob("walk/*/settings/*")]
        found = found if len(found) == 2 else []
        time.sleep(0.1)
    run_dir = found[0]
    time.sleep(1.0)  # a setting takes seconds: stopped in the middle (an earlier one may have ended: fine)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    assert f"animat tune --resume {run_dir}" in stdout
    trials = optuna.load_study(study_name="walk", storage=storage_url(run_dir)).trials
    states = [t.state.name for t in trials]
    assert states.count("FAIL") == states.count("WAITING") in (1, 2), states
    stopped = [t for t in trials if t.state.name == "FAIL"]

    r = subprocess.run([sys.executable, "-m", "animat.cli.main", "tune", "--resume", str(run_dir), "-q",
                        "--workers", "2"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    trials = optuna.load_study(study_name="walk", storage=storage_url(run_dir)).trials
    resumed = {t.user_attrs["resumes"]: t for t in trials if "resumes" in t.user_attrs}
    assert sorted(resumed) == sorted(t.number for t in stopped)
    assert sum(t.state.name == "COMPLETE" for t in trials) == 6
    plan, subjects = load_plan(str(path), path.read_text(), [], [])
    for t in stopped:
        again = resumed[t.number]
        assert again.state.name == "COMPLETE" and again.params == t.params
        fresh = evaluate_setting(plan, subjects[0], again.params, tmp_path / "fresh", {"interrupt": False, "sim": None})
        assert fresh.value == again.value


def test_tune_on_the_local_backend_rejects_an_address(tmp_path):
    path = write(tmp_path, settings=2)
    r = subprocess.run([sys.executable, "-m", "animat.cli.main", "tune", str(path), "--out", str(tmp_path / "o"),
                        "--address", "127.0.0.1:6379"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2
    assert "--address names a Ray cluster: use it with --backend ray" in r.stderr
