"""S&B 2018 example 6.6 on 50 seeds: Sarsa's online return beats Q-learning's, Q-learning's greedy
path is the cliff path (13 moves) and Sarsa's a longer, safer one — on the file's seed (66, the one
it was designed on) and on two others it was not (2018 and 1989)."""

from pathlib import Path

import pytest

from animat.dsl import load_scenario
from animat.runs import new_run_dir, run_scenario

FILE = Path(__file__).resolve().parents[1] / "scenarios" / "sb_cliff_walking.yaml"


def verdicts(tmp_path, seed):
    scenario = load_scenario(str(FILE), sets=[f"seed={seed}"])
    out = new_run_dir(scenario, tmp_path)
    outcome = run_scenario(scenario, {"file": str(FILE), "text": FILE.read_text()}, out, workers=1,
                           progress=False, figures=False)
    assert outcome.status == "complete"
    return outcome.summary


@pytest.mark.parametrize("seed", [66, pytest.param(2018, marks=pytest.mark.slow), 1989])
def test_sarsa_walks_safe_and_q_learning_walks_the_edge(tmp_path, seed):
    s = verdicts(tmp_path, seed)
    cells = {c["params"]["agent.commands.action"]: c["metrics"] for c in s["cells"]}
    sarsa, q = cells["sarsa.action"], cells["q.action"]
    assert len(q["greedy_steps"]["values"]) == 50
    assert q["greedy_steps"]["values"] == [13.0] * 50  # every seed's greedy path runs along the edge
    assert min(sarsa["greedy_steps"]["values"]) >= 15
    assert sarsa["online_return"]["mean"] > -32 > -45 > q["online_return"]["mean"]  # S&B: about −25 and −50
    assert all(v["pass"] for v in s["expect"]), s["expect"]
