"""A NaN or inf in an output port stops the run: the module, port, run and tick named, a checkpoint
written, ``status: failed`` and exit 1 (animat/scheduler.py, ``Simulation._finite``)."""

import json
import subprocess
import sys
import textwrap

import numpy as np

from animat.dsl import load_scenario_text
from animat.rundir import Checkpoint
from animat.runs import new_run_dir, run_scenario
from animat.scheduler import GUARD_EVERY, Simulation

# a learning rate of 1e300 is finite, valid, and overflows the critic's weights within a few trials
BLOWUP = textwrap.dedent("""\
    name: blowup
    runs: 3
    world: {type: random_walk, states: 5}
    agent:
      modules:
        code: {type: onehot, inputs: {index: world.state}, size: 5}
        critic: {type: td_critic, inputs: {features: code.out, reward: world.reward, done: world.done}, lam: 0.5,
                 lr: 1e300, gamma: 1.0}
    schedule: {trials: 50}
    """)

MESSAGE = ("NaN in critic.value of run 0 at tick 64 (phase main, trial 4); output ports are checked every 64 ticks "
           "and at the end of each phase, so it appeared after tick 0")


def test_the_guard_names_module_port_run_and_tick():
    scenario = load_scenario_text(BLOWUP.replace("lr: 1e300", "lr: 0.1"))
    sim = Simulation(scenario, np.arange(3))
    assert sim._finite()
    sim.modules["code"].out["out"][2, 1] = np.inf
    assert not sim._finite()
    assert sim.failure.startswith("inf in code.out of run 2 at tick 0 (phase main, trial 1)")
    assert not sim.run()  # a failed simulation does not go on


def test_ports_declared_non_finite_are_not_guarded():
    scenario = load_scenario_text(BLOWUP.replace("lr: 1e300", "lr: 0.1"))
    sim = Simulation(scenario, np.arange(3))
    assert np.isinf(sim.modules["critic"].out["update_size"]).all()  # "no update yet"
    assert sim._finite()
    assert ("critic", "update_size") not in [(c, p) for c, p, _ in sim._guarded]


def test_an_overflowing_sum_of_finite_values_is_not_a_failure():
    scenario = load_scenario_text(BLOWUP.replace("lr: 1e300", "lr: 0.1"))
    sim = Simulation(scenario, np.arange(3))
    sim.modules["critic"].out["weights"][:] = 1e308
    assert sim._finite()


def test_a_run_that_blows_up_fails_with_a_checkpoint(tmp_path):
    scenario = load_scenario_text(BLOWUP, str(tmp_path / "s.yaml"))
    out = new_run_dir(scenario, tmp_path)
    with np.errstate(all="ignore"):
        outcome = run_scenario(scenario, {"file": str(tmp_path / "s.yaml"), "text": BLOWUP}, out, workers=1,
                               progress=False, figures=False)
    assert outcome.status == "failed" and outcome.exit_code == 1
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "failed"
    assert [(f["job"], f["error"]) for f in summary["failures"]] == [(0, f"NonFiniteError: {MESSAGE}")]
    ck = Checkpoint.load(out / "checkpoints" / "job-0000.npz")
    assert (ck.status, ck.failure) == ("failed", MESSAGE)
    assert int(ck.item("sched", "counters")[2]) == GUARD_EVERY  # the state at the tick it was found
    assert np.isnan(ck.get("critic", "out", "value")[0])
    assert not (out / "parts" / "job-0000.npz").exists()


def test_the_cli_exits_1_and_says_why(tmp_path):
    (tmp_path / "s.yaml").write_text(BLOWUP)
    proc = subprocess.run([sys.executable, "-W", "ignore", "-m", "animat.cli.main", "run", str(tmp_path / "s.yaml"),
                           "--out", str(tmp_path / "runs"), "--quiet", "--no-figures"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 1, proc.stderr
    (run_dir,) = (tmp_path / "runs" / "blowup").iterdir()
    ckpt = run_dir / "checkpoints" / "job-0000.npz"
    assert f"failed: {MESSAGE}; the state at that tick is in {ckpt}\n" in proc.stderr
    assert "Traceback" not in proc.stderr and "Traceback" not in proc.stdout
    assert f"status: failed (see {run_dir / 'summary.json'})" in proc.stdout
