"""The grid maze's cliff cells (S&B 2018 example 6.6): −100 and back to the start, a hazard event."""

import textwrap

import numpy as np

from animat.dsl import load_scenario_text
from animat.scheduler import Simulation

TEXT = textwrap.dedent("""\
    name: cliff
    world:
      type: grid_maze
      layout: [". . .", "A C G"]
      rewards: {goal: 0.0, step: -1.0}
    agent:
      modules:
        walk: {type: preference_actor, inputs: {context: world.cell, error: world.reward}, actions: 4, contexts: 6,
               lr: 0.0}
      commands: {action: walk.action}
    schedule: {trials: 1}
    """)


def move(w, action):
    w.cmd["action"] = np.array([action])
    w.step(np.ones(1, bool))
    return {k: v[0].copy() for k, v in w.out.items()}


def world():
    sim = Simulation(load_scenario_text(TEXT), np.arange(1))
    sim.world.reset(np.ones(1, bool))
    return sim.world


def test_a_step_into_the_cliff_costs_100_and_returns_to_the_start():
    w = world()  # cells: 0 . 1 . 2 . / 3 A 4 C 5 G
    assert w.out["cell"][0] == 3
    out = move(w, 1)  # east into the cliff
    assert out["cell"] == 3 and out["reward"] == -100.0 and out["hazard"] and not out["done"]
    np.testing.assert_array_equal(out["onehot"], np.eye(6)[3])
    out = move(w, 0)  # north: an ordinary step
    assert out["cell"] == 0 and out["reward"] == -1.0 and not out["hazard"]
    for a in (1, 1):
        out = move(w, a)
    assert out["cell"] == 2
    out = move(w, 2)  # south into the goal
    assert out["cell"] == 5 and out["done"] and out["reward"] == 0.0


def test_the_cliff_reward_is_a_param():
    sim = Simulation(load_scenario_text(TEXT.replace("step: -1.0}", "step: -1.0, cliff: -7.5}")), np.arange(1))
    sim.world.reset(np.ones(1, bool))
    assert move(sim.world, 1)["reward"] == -7.5
