"""Chapter 5: the pole balancer. A short BOXES run in the default suite, the full one under slow."""

from pathlib import Path

import numpy as np
import pytest

from animat.dsl import load_scenario
from animat.runs import new_run_dir, run_scenario
from animat.scheduler import Simulation

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"


def test_boxes_ase_ace_balance_time_grows_in_a_short_run():
    scenario = load_scenario(str(SCENARIOS / "ch5_pole_boxes.yaml"), quick=True)  # 2 runs, 20 trials
    sim = Simulation(scenario, np.arange(2))
    assert sim.run()
    t = sim.recorder.table()
    for r in range(2):
        steps = t["trial_steps"][t["run"] == r]
        assert len(steps) == 20
        assert steps[-5:].mean() > 3 * steps[:5].mean()  # measured: 4.3x and 8.6x


@pytest.mark.slow
def test_full_boxes_reproduction(tmp_path):
    path = SCENARIOS / "ch5_pole_boxes.yaml"
    scenario = load_scenario(str(path))
    out = new_run_dir(scenario, tmp_path)
    outcome = run_scenario(scenario, {"file": str(path), "text": path.read_text()}, out, workers=1,
                           progress=False, figures=True)
    assert outcome.status == "complete"
    assert all(e["pass"] for e in outcome.summary["expect"]), outcome.summary["expect"]


def test_gbf_actor_critic_balances_in_a_short_run():
    # 3 runs, a 2,000-step criterion; measured: balanced after 10, 8 and 16 trials
    scenario = load_scenario(str(SCENARIOS / "ch5_pole_gbf.yaml"), quick=True)
    sim = Simulation(scenario, np.arange(3))
    assert sim.run()
    t = sim.recorder.table()
    for r in range(3):
        steps = t["trial_steps"][t["run"] == r]
        assert steps[-1] == 2000 and len(steps) <= 25, (r, len(steps))


def _full(tmp_path, name):
    path = SCENARIOS / name
    scenario = load_scenario(str(path))
    out = new_run_dir(scenario, tmp_path)
    outcome = run_scenario(scenario, {"file": str(path), "text": path.read_text()}, out, workers=1,
                           progress=False, figures=True)
    assert outcome.status == "complete"
    assert all(e["pass"] for e in outcome.summary["expect"]), outcome.summary["expect"]
    return out


@pytest.mark.slow
def test_full_gbf_reproduction(tmp_path):
    out = _full(tmp_path, "ch5_pole_gbf.yaml")
    figs = {p.name for p in (out / "figures").iterdir()}
    assert {"balance-time.png", "actor-fields-theta.png", "actor-fields-x.png", "learned-force.png"} <= figs


def test_gbf_agent_on_gymnasium_cartpole_in_a_short_run():
    pytest.importorskip("gymnasium")
    # 2 runs, 15 episodes; measured: the first 500-step episode is the 7th and the 6th
    scenario = load_scenario(str(SCENARIOS / "ch5_pole_gym.yaml"), quick=True)
    sim = Simulation(scenario, np.arange(2))
    assert sim.run()
    t = sim.recorder.table()
    for r in range(2):
        steps = t["trial_steps"][t["run"] == r]
        assert steps.max() == 500 and np.argmax(steps == 500) < 10, steps


@pytest.mark.slow
def test_full_gym_reproduction(tmp_path):
    pytest.importorskip("gymnasium")
    _full(tmp_path, "ch5_pole_gym.yaml")


def test_two_layer_networks_learn_in_a_short_run():
    # runs 1 and 3 of the full scenario (both balance 100,000 steps there); measured: a 2,000-step
    # trial after 227 and 277 trials, from 10–16 steps over the first ten
    scenario = load_scenario(str(SCENARIOS / "ch5_pole_mlp.yaml"), quick=True)
    sim = Simulation(scenario, np.array([1, 3]))
    assert sim.run()
    t = sim.recorder.table()
    for r in (1, 3):
        steps = t["trial_steps"][t["run"] == r]
        assert steps[-1] == 2000 and len(steps) <= 300, (r, len(steps))
        assert steps[:10].mean() < 20


@pytest.mark.slow
def test_full_mlp_reproduction(tmp_path):
    _full(tmp_path, "ch5_pole_mlp.yaml")
