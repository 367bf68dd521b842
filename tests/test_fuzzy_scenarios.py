"""Fuzzy seeding scenarios (thesis 4.3): a short comparison in the default suite, the full run under slow."""

from pathlib import Path

import pytest

from animat.dsl import load_scenario
from animat.runs import new_run_dir, run_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
SEEDED = "agent.modules.code.init.rules", "agent.modules.out.init.rules"


def summary(tmp_path, name, quick, sets=()):
    path = SCENARIOS / name
    scenario = load_scenario(str(path), list(sets), quick=quick)
    out = new_run_dir(scenario, tmp_path)
    outcome = run_scenario(scenario, {"file": str(path), "text": path.read_text()}, out, workers=1,
                           progress=False, figures=False)
    assert outcome.status == "complete"
    return outcome.summary


def test_x_task_from_rules_learns_where_random_centres_have_not_started(tmp_path):
    """5,000 annealed inputs: the rules alone score well above chance and the seeded net improves
    on them, while the same net from random centres still gives one constant output."""
    seeded = summary(tmp_path, "ch4_x_task_seeded.yaml", quick=True)["cells"][0]["metrics"]
    random = summary(tmp_path, "ch4_x_task_seeded.yaml", quick=True,
                     sets=[f"sweep.{k}=[null]" for k in SEEDED])["cells"][0]["metrics"]
    assert seeded["score_0"]["mean"] > 0.8  # the rules alone, learning off
    assert random["score_0"]["mean"] < 0.55  # chance: the best constant output scores 0.514
    assert seeded["score"]["mean"] > max(seeded["score_0"]["mean"], random["score"]["mean"] + 0.2)


# the full ch4_x_task_seeded run is tests/test_ch4.py's (it runs every ch4_*.yaml)


def test_pole_actor_from_rules_balances_at_once_where_the_gbf_learner_must_fail_first(tmp_path):
    """ch5_pole_fuzzy_seeded --quick (3 runs, a 2,000-step criterion): the four pole rules alone
    (learning off) balance every test trial to the 2,000-step cap while the zero-weight ASE, a coin
    flip, drops the pole within tens of steps; trained, the seeded actor balances in its first
    trial, ch5_pole_gbf's agent only after failing."""
    cells = summary(tmp_path, "ch5_pole_fuzzy_seeded.yaml", quick=True)["cells"]
    seeded, gbf = (c["metrics"] for c in cells)
    assert seeded["alone"]["values"] == [2000.0] * 3
    assert gbf["alone"]["mean"] < 100
    assert seeded["trials_to_balance"]["values"] == [1.0] * 3
    assert min(gbf["trials_to_balance"]["values"]) > 1


@pytest.mark.slow
def test_pole_fuzzy_seeded_full(tmp_path):
    s = summary(tmp_path, "ch5_pole_fuzzy_seeded.yaml", quick=False)
    assert s["expect"]
    failed = [e for e in s["expect"] if not e["pass"]]
    assert not failed, failed
