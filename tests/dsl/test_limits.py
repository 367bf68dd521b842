"""Validation refuses non-finite numbers and sizes beyond the stated bounds (animat/dsl/limits.py)."""

import textwrap
import time

import pytest

from animat.dsl import ScenarioError, load_scenario_text
from animat.dsl.limits import MAX_CELLS

BASE = textwrap.dedent("""\
    name: small
    runs: 3
    world: {type: random_walk, states: 5}
    agent:
      modules:
        code: {type: onehot, inputs: {index: world.state}, size: 5}
        critic: {type: td_critic, inputs: {features: code.out, reward: world.reward, done: world.done}, lam: 0.5}
    schedule: {trials: 5}
    """)


def problems(text: str, sets=()) -> list[str]:
    with pytest.raises(ScenarioError) as info:
        load_scenario_text(text, "s.yaml", list(sets))
    return [str(p) for p in info.value.problems]


@pytest.mark.parametrize("text, expected", [
    (BASE.replace("lam: 0.5", "lam: .nan"), "s.yaml:7:106: agent.modules.critic.lam: Input should be less than or "
     "equal to 1 (got nan)"),
    (BASE.replace("states: 5}", "states: 5, right: .nan}"),
     "s.yaml:3:46: world.right: expected a finite number (got nan)"),
    (BASE.replace("states: 5}", "states: 5, right: nan}"),  # a string 'nan' that pydantic reads as a float
     "s.yaml:3:46: world.right: expected a finite number (got nan)"),
    (BASE.replace("states: 5}", "states: 5, left: -.inf}"),
     "s.yaml:3:45: world.left: expected a finite number (got -inf)"),
    (BASE + "sweep: {agent.modules.critic.lam: [0.1, .nan]}\n",
     "s.yaml:9:41: sweep.agent.modules.critic.lam[1]: expected a finite number (got nan)"),
    (BASE.replace("runs: 3", "runs: 3\nseed: 1e999"), "s.yaml:3:7: seed: Input should be a finite number (got inf)"),
])
def test_non_finite_numbers_are_validation_errors(text, expected):
    assert problems(text) == [expected]


def test_runs_beyond_the_limit():
    assert problems(BASE.replace("runs: 3", "runs: 1000000000")) == [
        "s.yaml:2:7: runs: 1,000,000,000 runs; the limit is 1,000,000"]


def test_jobs_beyond_the_limit():
    text = BASE.replace("runs: 3", "runs: 900000").replace("{trials: 5}", "{trials: 5, batch: 5}")
    assert problems(text) == ["s.yaml:2:7: runs: 180,000 jobs (1 cells × 180,000 batches of 5 runs); the limit is "
                              "100,000: use a larger schedule.batch"]


def test_a_batch_too_large_for_memory():
    text = BASE.replace("runs: 3", "runs: 1000000").replace("size: 5}", "size: 5}\n    big: {type: onehot, "
                                                              "inputs: {index: world.state}, size: 1000}")
    assert problems(text) == [
        "s.yaml:2:7: runs: a batch of 1,000,000 runs holds 1,000,000 × 1,022 port values = 8.18 GB; the limit is "
        "4.29 GB: set schedule.batch to run them in smaller batches"]
    ok = load_scenario_text(text.replace("{trials: 5}", "{trials: 5, batch: 100000}"))
    assert ok.spec.runs == 1_000_000


def test_a_sweep_of_a_million_cells_is_refused_at_once():
    a = ", ".join(str(i / 1000) for i in range(1000))
    b = ", ".join(str(i) for i in range(1000))
    t0 = time.perf_counter()
    assert problems(BASE + f"sweep: {{agent.modules.critic.lam: [{a}], seed: [{b}]}}\n") == [
        f"s.yaml:9:1: sweep: 1,000 × 1,000 = 1,000,000 sweep cells; the limit is {MAX_CELLS:,}"]
    assert time.perf_counter() - t0 < 5.0  # it took 38 s to validate every value


def test_a_sweep_of_too_many_values_is_refused():
    a = ", ".join(str(i / 2000) for i in range(1001))
    assert problems(BASE + f"sweep: {{agent.modules.critic.lam: [{a}]}}\n") == [
        "s.yaml:9:1: sweep: 1,001 sweep values; the limit is 1,000 (each is validated as its own scenario)"]


def test_a_sweep_within_the_limit_is_kept():
    s = load_scenario_text(BASE + "sweep: {agent.modules.critic.lam: [0.1, 0.5], seed: [1, 2, 3]}\n")
    assert len(s.cells) == 6


def test_limits_name_the_set_that_caused_them():
    assert problems(BASE, ["runs=2000000"]) == ["--set:1:6: runs: 2,000,000 runs; the limit is 1,000,000"]
