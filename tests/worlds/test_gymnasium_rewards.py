"""The gymnasium world's ``rewards`` option: −1 on termination, 0 otherwise (the 1983 failure signal)."""

from __future__ import annotations

import textwrap

import numpy as np
import pytest

from animat.dsl import ScenarioError, load_scenario_text
from animat.scheduler import Simulation

pytest.importorskip("gymnasium")


def scenario(world: str, trials: int = 8) -> str:
    return textwrap.dedent(f"""\
        name: gym-rewards
        seed: 5
        world: {world}
        agent:
          modules:
            critic: {{type: td_critic, inputs: {{features: world.obs, reward: world.reward, done: world.done}}}}
            actor: {{type: bernoulli_actor, inputs: {{features: world.obs, error: critic.td_error}}}}
          commands: {{action: actor.action}}
        schedule: {{trials: {trials}}}
        """)


def table(world: str, runs: int = 2) -> dict[str, np.ndarray]:
    sim = Simulation(load_scenario_text(scenario(world)), np.arange(runs))
    assert sim.run()
    return sim.recorder.table()


def test_default_keeps_the_environments_reward():
    t = table("{type: gymnasium, id: CartPole-v1}")
    np.testing.assert_array_equal(t["trial_return"], t["trial_steps"])  # CartPole-v1: +1 on every step


def test_minus_one_on_termination_zero_otherwise():
    t = table("{type: gymnasium, id: CartPole-v1, rewards: {terminated: -1.0, step: 0.0}}")
    assert not t["truncated"].any()  # an untrained actor fails well before 500 steps
    np.testing.assert_array_equal(t["trial_return"], -1.0)
    assert np.all(t["trial_steps"] >= 8)


def test_a_truncated_transition_gets_the_step_reward():
    # 5 transitions are too few to fail from Gymnasium's start (|θ| ≤ 0.05, the limit is 0.21 rad)
    t = table("{type: gymnasium, id: CartPole-v1, kwargs: {max_episode_steps: 5}, "
              "rewards: {terminated: -1.0, step: 0.25}}")
    assert t["truncated"].all()
    np.testing.assert_array_equal(t["trial_steps"], 5)
    np.testing.assert_allclose(t["trial_return"], 5 * 0.25)


def test_the_world_publishes_the_replaced_reward_each_step():
    s = load_scenario_text(scenario("{type: gymnasium, id: CartPole-v1, rewards: {terminated: -1.0}}"))
    w = Simulation(s, np.arange(1)).world
    w.cmd["action"] = np.ones(1, np.int64)  # always push right: the pole falls left within ~10 steps
    w.reset(np.ones(1, bool))
    seen = []
    for _ in range(100):
        w.step(np.ones(1, bool))
        seen.append(float(w.out["reward"][0]))
        if w.out["done"][0]:
            break
    assert w.out["done"][0] and seen[-1] == -1.0 and set(seen[:-1]) == {0.0}


def test_rewards_needs_terminated_and_refuses_unknown_keys():
    with pytest.raises(ScenarioError, match="terminated"):
        load_scenario_text(scenario("{type: gymnasium, id: CartPole-v1, rewards: {step: 0.0}}"))
    with pytest.raises(ScenarioError, match="failure"):
        load_scenario_text(scenario("{type: gymnasium, id: CartPole-v1, rewards: {terminated: -1, failure: 1}}"))
