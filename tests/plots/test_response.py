"""response_map: the trained agent evaluated over a grid of one input, from the final checkpoint."""

import textwrap

import numpy as np
import pytest

from animat.dsl import ScenarioError, load_scenario
from animat.plots.response import ResponseMap, evaluate_grid
from animat.runs import load_npz, new_run_dir, run_scenario

SCENARIO = textwrap.dedent("""\
    name: response
    seed: 5
    runs: 3
    world: {type: cartpole, start: {mode: uniform, scale: 0.05}}
    agent:
      modules:
        state: {type: scale, inputs: {x: world.state}, by: [2.4, 1.5, 0.2094, 2.01]}
        critic: {type: td_critic, inputs: {features: state.out, reward: world.reward, done: world.done},
                 gamma: 0.9, lam: 0.5, lr: 0.05}
        actor: {type: bernoulli_actor, inputs: {features: state.out, error: critic.td_error}, lr: 0.5}
      commands: {force: actor.action}
    schedule: {trials: 8, max_steps: 200}
    figures:
      - {kind: response_map, input: world.state, dims: [2, 3], ranges: [[-0.2, 0.2], [-2, 2]],
         output: critic.value, run: 1, grid: 5, file: value.png}
    """)


def test_the_grid_is_the_trained_linear_function(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(SCENARIO)
    scenario = load_scenario(str(path))
    out = new_run_dir(scenario, tmp_path / "runs")
    outcome = run_scenario(scenario, {"file": str(path), "text": SCENARIO}, out, workers=1)
    assert outcome.status == "complete"
    assert (out / "figures" / "value.png").stat().st_size > 0
    f = scenario.figures[0]
    xs, ys, v = evaluate_grid(scenario, out, f)
    state = load_npz(out / "checkpoints" / "job-0000.npz")
    w = state["critic/state/v"][1] if "critic/state/v" in state else state["critic/out/weights"][1]
    assert np.abs(w).max() > 0  # it learned something to evaluate
    gx, gy = np.meshgrid(xs, ys)
    by = np.array([2.4, 1.5, 0.2094, 2.01])
    expected = (gx / by[2]) * w[2] + (gy / by[3]) * w[3]  # x = ẋ = 0
    np.testing.assert_allclose(v, expected, rtol=0, atol=1e-12)
    # learning was off: the checkpoint is untouched and a second evaluation is the same
    np.testing.assert_array_equal(evaluate_grid(scenario, out, f)[2], v)


def test_bad_ports_and_dims_are_located(tmp_path):
    bad = SCENARIO.replace("output: critic.value", "output: critic.valu").replace("dims: [2, 3]", "dims: [2, 4]")
    path = tmp_path / "s.yaml"
    path.write_text(bad)
    with pytest.raises(ScenarioError) as info:
        load_scenario(str(path))
    assert [str(p).replace(str(path), "s.yaml") for p in info.value.problems] == [
        "s.yaml:14:52: figures[0].dims: 'world.state' has shape (4,): dims must index its one axis",
        "s.yaml:15:14: figures[0].output: unknown port 'critic.valu'; did you mean 'critic.value'?",
    ]


def test_needs_two_ranges():
    with pytest.raises(ValueError, match="two dims and two"):
        ResponseMap(kind="response_map", input="world.state", dims=[2], ranges=[[0, 1]], output="a.b")
