"""The local backend: a job that raises is a failed cell while the others complete; a job whose
worker process dies runs once more on a new worker; in this process or in the pool."""

import pytest
from kit import run
from typer.testing import CliRunner

from animat.backends import make_backend
from animat.cli.main import app

FAILING = ["sweep.agent.modules.relay.fail_at=[-1, 40]", "sweep.agent.modules.critic.lam=[0.0, 1.0]"]


@pytest.mark.parametrize("workers", [1, 2])
def test_a_job_that_raises_is_a_failed_cell_and_the_others_complete(tmp_path, testkit, workers):
    outcome = run(tmp_path, "faulty", FAILING, backend=make_backend("local", workers=workers))
    s = outcome.summary
    assert outcome.status == "failed" and s["status"] == "failed" and outcome.exit_code == 1
    fails = {c["params"]["agent.modules.relay.fail_at"]: c for c in s["cells"]}
    # cells: λ (the file's axis) outer, fail_at inner
    assert [c["status"] for c in s["cells"]] == ["complete", "failed", "complete", "failed"]
    assert all(c["error"] == "ZeroDivisionError: relay fails at step 40 on purpose" for c in s["cells"][1::2])
    assert len(fails[-1]["metrics"]["trial_steps"]["values"]) == 3  # 3 runs measured in each good cell
    assert [(f["job"], f["cell"], f["module"], f["type"]) for f in s["failures"]] == [(1, 1, "relay", "Pass"),
                                                                                      (3, 3, "relay", "Pass")]
    assert 'modules.py", line' in s["failures"][0]["traceback"]
    assert s["failures"][0]["traceback"].rstrip().endswith("ZeroDivisionError: relay fails at step 40 on purpose")
    rows = (outcome.path / "metrics.csv").read_text().splitlines()[1:]
    assert {r.split(",")[0] for r in rows} == {"0", "2"}  # the failed cells have no rows


def test_the_cli_names_the_failed_job_and_its_module(tmp_path, testkit):
    from kit import KIT

    f = tmp_path / "kit.yaml"
    f.write_text(KIT)
    res = CliRunner().invoke(app, ["sweep", str(f), "--out", str(tmp_path), "--quiet", "--no-figures",
                                   "--workers", "1", "--set", "schedule.trials=5",
                                   "--grid", "agent.modules.relay.fail_at=-1,3"])
    assert res.exit_code == 1
    assert ("job 5 (cell 5) failed in module 'relay' (Pass): ZeroDivisionError: relay fails at step 3 on purpose"
            in res.output)


def test_a_lost_worker_s_job_runs_again_to_the_same_numbers(tmp_path, testkit):
    whole = run(tmp_path, "whole", backend=make_backend("local", workers=1))
    marker = tmp_path / "died-once"
    lost = run(tmp_path, "lost", [f"agent.modules.relay.die_once={marker}"], backend=make_backend("local", workers=2))
    assert marker.exists()  # a worker did die (os._exit at its 5th step)
    assert lost.status == "complete" and lost.exit_code == 0
    assert (lost.path / "metrics.csv").read_text() == (whole.path / "metrics.csv").read_text()


def test_a_job_that_kills_its_worker_twice_fails_alone(tmp_path, testkit):
    sets = ["sweep.agent.modules.relay.die_always=[false, true]", "sweep.agent.modules.critic.lam=[0.5]"]
    outcome = run(tmp_path, "dies", sets, backend=make_backend("local", workers=2))
    assert [c["status"] for c in outcome.summary["cells"]] == ["complete", "failed"]
    assert outcome.summary["failures"][0]["error"] == ("the worker process running this job died (exit code 7), "
                                                       "2 times")
    assert outcome.exit_code == 1


def test_an_address_needs_the_ray_backend():
    from animat.backends import BackendError

    with pytest.raises(BackendError, match="--address names a Ray cluster: use it with --backend ray"):
        make_backend("local", address="127.0.0.1:6379")
    with pytest.raises(BackendError, match=r"unknown backend 'dask' \(expected one of: local, ray\)"):
        make_backend("dask")
