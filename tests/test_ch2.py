"""Chapter 2: Sutton's random-walk claims, short in the default suite, in full under slow."""

from pathlib import Path

import pytest

from animat.dsl import load_scenario
from animat.runs import new_run_dir, run_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"


def verdicts(tmp_path, name, quick, sets=()):
    path = SCENARIOS / name
    scenario = load_scenario(str(path), list(sets), quick=quick)
    out = new_run_dir(scenario, tmp_path)
    outcome = run_scenario(scenario, {"file": str(path), "text": path.read_text(), "sets": list(sets)}, out,
                           workers=2, progress=False, figures=False)
    assert outcome.status == "complete"
    return outcome.summary


def curve(summary, rule):
    (e,) = [e for e in summary["expect"] if e["rule"] == rule]
    return e


def test_repeated_presentation_error_rises_with_lambda(tmp_path):
    s = verdicts(tmp_path, "ch2_random_walk_repeated.yaml", quick=True)  # 20 of the 100 training sets
    rise = curve(s, "mean increasing")
    assert rise["pass"], rise
    errors = rise["observed"]
    assert 0.10 <= errors[0] <= 0.20  # λ = 0 (docs/literature.md bands)
    assert 0.15 <= errors[-1] <= 0.26  # λ = 1
    assert all(e["pass"] for e in s["expect"])


def test_single_presentation_intermediate_lambda_is_best(tmp_path):
    s = verdicts(tmp_path, "ch2_random_walk_single.yaml", quick=True)
    best = curve(s, "argmin in (0, 1)")
    assert best["pass"] and 0.0 < best["observed"] < 1.0
    assert curve(s, "argmax == 1")["pass"]  # λ = 1 is worst at its best α


@pytest.mark.slow
@pytest.mark.parametrize("name", ["ch2_random_walk_repeated.yaml", "ch2_random_walk_single.yaml"])
def test_full_chapter2_reproduction(tmp_path, name):
    s = verdicts(tmp_path, name, quick=False)
    failed = [e for e in s["expect"] if not e["pass"]]
    assert not failed, failed
