"""The Ray backend, on a real local Ray of 2 CPUs: a sweep on Ray, in the local pool and in
one process gives byte-identical metrics.csv; a job that raises is a failed cell; a lost
worker's job runs once more; Ctrl-C stops the tasks and --resume (on Ray) reaches the same bytes."""

import os
import signal

import numpy as np
import pytest
from kit import run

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
    # the driver wrote every job's checkpoint and part into the one run directory
    assert sorted(p.name for p in (on_ray.path / "parts").iterdir()) == [f"job-000{i}.npz" for i in range(4)]
    assert sorted(p.name for p in (on_ray.path / "checkpoints").iterdir()) == [f"job-000{i}.npz" for i in range(4)]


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
    sets = ["schedule.trials=1000", "sweep.agent.modules.critic.lam=[0.0, 1.0]"]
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
