"""The Ray backend, on a real local Ray of 2 CPUs: a sweep on Ray, in the local pool and in
one process gives byte-identical metrics.csv; a job that raises is a failed cell; a lost
worker's job runs once more; Ctrl-C stops the tasks and --resume (on Ray) reaches the same bytes;
a random-search tuning on Ray (2 settings at once) finds the settings and objectives it finds in one
process; a SIGKILLed driver leaves no process of its local Ray behind."""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from kit import run

os.environ.setdefault("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "0")  # the local Ray on 127.0.0.1 (docs/scaling.md)
os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
ray = pytest.importorskip("ray")

from animat import parallel  # noqa: E402
from animat.backends import make_backend  # noqa: E402
from animat.backends.ray import RayBackend  # noqa: E402
from animat.dsl import load_scenario  # noqa: E402
from animat.runs import run_scenario  # noqa: E402


@pytest.fixture(scope="module")
def local_ray():
    """One local Ray for the module (it takes seconds to start); the testkit on its workers' path."""
    from conftest import TESTKIT

    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("PYTHONPATH", os.pathsep.join(p for p in (str(TESTKIT), os.environ.get("PYTHONPATH")) if p))
        backend = RayBackend(num_cpus=2)
        backend.connect()
        assert ray.cluster_resources()["CPU"] == 2
        assert {n["NodeManagerAddress"] for n in ray.nodes()} == {"127.0.0.1"}
        yield backend
        backend.close()
    assert not ray.is_initialized()


def csv(outcome) -> str:
    return (outcome.path / "metrics.csv").read_text()


def test_ray_pool_and_one_process_give_the_same_bytes(tmp_path, testkit, local_ray):
    sets = ["sweep.agent.modules.critic.lam=[0.0, 0.3, 0.6, 1.0]"]
    on_ray = run(tmp_path, "ray", sets, backend=make_backend("ray", workers=2))
    pooled = run(tmp_path, "pool", sets, backend=make_backend("local", workers=2))
    alone = run(tmp_path, "alone", sets, backend=make_backend("local", workers=1))
    assert on_ray.status == pooled.status == alone.status == "complete"
    assert len(csv(alone).splitlines()) == 1 + 4 * 3 * 100  # 4 cells × 3 runs × 100 trials
    assert csv(on_ray) == csv(pooled) == csv(alone)
    # the driver wrote every job's checkpoint and part into the one run directory (the cells, a sweep over a
    # rate, ran as rows of merged jobs: each merged job's checkpoint is a group-*.npz beside its cells' own)
    assert sorted(p.name for p in (on_ray.path / "parts").iterdir()) == [f"job-000{i}.npz" for i in range(4)]
    names = sorted(p.name for p in (on_ray.path / "checkpoints").iterdir())
    assert [n for n in names if n.startswith("job-")] == [f"job-000{i}.npz" for i in range(4)]
    assert all(n.startswith("group-") for n in names if not n.startswith("job-"))


def test_a_job_that_raises_on_ray_is_a_failed_cell(tmp_path, testkit, local_ray):
    sets = ["sweep.agent.modules.relay.fail_at=[-1, 40]", "sweep.agent.modules.critic.lam=[0.5]"]
    outcome = run(tmp_path, "faulty", sets, backend=local_ray)
    assert [c["status"] for c in outcome.summary["cells"]] == ["complete", "failed"]
    (f,) = outcome.summary["failures"]
    assert (f["module"], f["type"], f["error"]) == ("relay", "Pass", "ZeroDivisionError: relay fails at step 40 "
                                                    "on purpose")
    assert "in run_task" in f["traceback"] and 'modules.py", line' in f["traceback"] and outcome.exit_code == 1


def test_a_lost_ray_worker_s_task_runs_once_more(tmp_path, testkit, local_ray):
    whole = run(tmp_path, "whole", backend=make_backend("local", workers=1))
    marker = tmp_path / "died-once"
    lost = run(tmp_path, "lost", [f"agent.modules.relay.die_once={marker}"], backend=local_ray)
    assert marker.exists() and lost.status == "complete"
    assert csv(lost) == csv(whole)
    sets = ["sweep.agent.modules.relay.die_always=[false, true]", "sweep.agent.modules.critic.lam=[0.5]"]
    dies = run(tmp_path, "dies", sets, backend=local_ray)
    assert [c["status"] for c in dies.summary["cells"]] == ["complete", "failed"]
    assert dies.summary["failures"][0]["error"].startswith("WorkerCrashedError")


def test_ctrl_c_stops_the_tasks_and_resume_on_ray_reaches_the_same_bytes(tmp_path, testkit, local_ray,
                                                                         monkeypatch):
    # long enough that no task can end before the Ctrl-C reaches it, even on a loaded machine
    sets = ["schedule.trials=4000", "sweep.agent.modules.critic.lam=[0.0, 1.0]"]
    whole = run(tmp_path, "whole", sets, backend=make_backend("local", workers=1))
    seen = []

    def advance(self, trials, ticks):  # the first progress from a task: Ctrl-C (the resumed run: none)
        seen.append(ticks)
        if len(seen) == 1:
            os.kill(os.getpid(), signal.SIGINT)

    monkeypatch.setattr(parallel._Progress, "advance", advance)
    cut = run(tmp_path, "cut", sets, backend=local_ray)
    assert cut.status == "interrupted" and cut.exit_code == 130
    # a running task stopped at a tick and sent its checkpoint back; one not started yet returned at once
    states = [str(np.load(p)["meta/status"]) for p in (cut.path / "checkpoints").iterdir()]
    assert states and set(states) == {"interrupted"}
    assert not (cut.path / "parts").exists() or not any((cut.path / "parts").iterdir())
    scenario = load_scenario(str(tmp_path / "cut.yaml"), sets)
    source = {"file": str(tmp_path / "cut.yaml"), "text": (tmp_path / "cut.yaml").read_text(), "sets": sets}
    resumed = run_scenario(scenario, source, cut.path, progress=False, figures=False, backend=local_ray)
    assert resumed.status == "complete"
    assert csv(resumed) == csv(whole)


TUNED_WALK = """\
name: walk
seed: 7
runs: 4
world: {type: random_walk, states: 5}
agent:
  modules:
    code: {type: onehot, inputs: {index: world.state}, size: 5}
    critic:
      type: td_critic
      inputs: {features: code.out, reward: world.reward, done: world.done}
      lam: 0.3
      lr: {linear: [0.1, 0.0], over: 300}
schedule: {trials: 30}
metrics:
  - {name: rms_error, rms: [critic.weights, world.ideal], summary: last}
tune:
  space:
    agent.modules.critic.lr: {log: [0.01, 0.5]}
    agent.modules.critic.lam: {uniform: [0.0, 1.0]}
  objective: {metric: rms_error, direction: minimize}
  settings: 4
  sampler: random
"""


def test_random_search_on_ray_finds_the_settings_and_objectives_of_one_process(tmp_path, local_ray):
    optuna = pytest.importorskip("optuna")
    from animat.tune import load_plan, tune
    from animat.tune.study import storage_url

    path = tmp_path / "walk.yaml"
    path.write_text(TUNED_WALK)
    found = {}
    for name, backend, workers in [("alone", make_backend("local", workers=1), 1), ("ray", local_ray, 2)]:
        plan, subjects = load_plan(str(path), TUNED_WALK, [], [])
        out = tmp_path / name
        out.mkdir()
        source = {"file": str(path), "text": TUNED_WALK, "sets": [], "variants": []}
        outcome = tune(plan, subjects, source, out, progress=False, echo=lambda _: None, workers=workers,
                       backend=backend)
        assert outcome.status == "complete"
        trials = optuna.load_study(study_name="walk", storage=storage_url(out)).trials
        found[name] = ([(t.number, t.state.name, t.params, t.value) for t in trials],
                       list(outcome.rows[0].confirmed["values"]))
    assert len(found["ray"][0]) == 4 and {t[1] for t in found["ray"][0]} == {"COMPLETE"}
    assert found["ray"] == found["alone"]  # every setting's objective, and the confirmation (run on Ray too)
    assert sorted(p.name for p in (tmp_path / "ray" / "confirm" / "parts").iterdir()) == ["job-0000.npz"]


def _tree(pid: int) -> list[int]:
    from animat.backends import janitor

    out, stack = [], [pid]
    while stack:
        p = stack.pop()
        out.append(p)
        stack += janitor.children(p)
    return out


def _name(pid: int) -> str:
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as fh:
            return fh.read().split(b"\0")[0].decode(errors="replace")
    except OSError:
        return ""


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_a_sigkilled_driver_leaves_no_process_of_its_local_ray(tmp_path):
    """Without the janitor the raylet's two agents outlived a SIGKILLed driver by about a minute
    (animat.backends.janitor); with it, every process of the driver's Ray is gone within seconds."""
    code = ("import os, time\nfrom animat.backends.ray import RayBackend\n"
            "RayBackend(num_cpus=1).connect()\nprint(os.getpid(), flush=True)\ntime.sleep(300)\n")
    driver = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    pid, tree = int(driver.stdout.readline()), []
    try:
        agents = ("ray::DashboardAgent", "ray::RuntimeEnvAgent")
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not all(a in map(_name, _tree(pid)) for a in agents):
            time.sleep(0.2)
        tree = [p for p in _tree(pid) if p != pid]
        names = [_name(p) for p in tree]
        assert all(a in names for a in agents) and any("raylet" in n for n in names), names
        time.sleep(2.0)  # the janitor's next look at the tree
        driver.kill()
        driver.wait(timeout=10)
        deadline = time.monotonic() + 15
        while time.monotonic() < deadline and any(_alive(p) for p in tree):
            time.sleep(0.2)
        assert [n for p, n in zip(tree, names) if _alive(p)] == []
    finally:
        driver.kill()
        for p in tree:  # nothing, if the test passed
            if _alive(p):
                os.kill(p, signal.SIGKILL)
