"""Only root causes are reported: a shape error is not followed by errors about the modules that read
the module it broke (issue 31: a scalar wired into a vector input gave the real error and three false
"cannot infer the shapes of critic's ports (its inputs depend on its own outputs)")."""

from pathlib import Path

import pytest

from animat.dsl import ScenarioError
from animat.dsl.validate import load_scenario, load_scenario_text

ROOT = Path(__file__).resolve().parents[2]

CHAIN = """\
name: shapes
world: {type: random_walk, states: 5}
agent:
  modules:
    code: {type: onehot, inputs: {index: world.state}, size: 5}
    critic: {type: td_critic, inputs: {features: world.reward, reward: world.reward, done: world.done}}
    other: {type: td_critic, inputs: {features: code.out, reward: critic.td_error, done: world.done}}
    third: {type: td_critic, inputs: {features: code.out, reward: other.td_error, done: world.done}}
"""


def test_a_scalar_into_a_vector_input_is_one_error_not_four():
    with pytest.raises(ScenarioError) as err:
        load_scenario_text(CHAIN, "s.yaml")
    assert str(err.value) == ("s.yaml:6:50: agent.modules.critic.inputs.features: shape mismatch: critic.features "
                              "expects (n,) but world.reward gives ()")


def test_the_actor_critic_of_the_pole_reports_only_the_wiring_error():
    with pytest.raises(ScenarioError) as err:
        load_scenario(str(ROOT / "scenarios" / "ch5_pole_boxes.yaml"),
                      ["agent.modules.ace.inputs.features=world.reward"])
    assert str(err.value) == ("--set:1:35: agent.modules.ace.inputs.features: shape mismatch: ace.features expects "
                              "(n,) but world.reward gives ()")
