"""path_oracle: the shortest path of a trial, from the arena's own layout and start pose."""

import math
import textwrap

import numpy as np
import pytest

from animat.dsl.validate import load_scenario_text
from animat.scheduler import Simulation

SCENARIO = textwrap.dedent("""\
    name: oracle
    runs: 2
    world:
      type: arena
      size: [10.0, 10.0]
      robot: {radius: 0.25}
      obstacles: [{shape: circle, at: [5.0, 5.0], radius: 1.0}]
      goals: [{at: [8.0, 5.0], radius: 0.5}]
      start: {pose: [2.0, 5.0, 0.0]}
      limit: 50
    agent:
      modules:
        oracle: {type: path_oracle, inputs: {travelled: world.trial_distance}}
        go: {type: wander, cruise: 0.5, max_turn: 0.0}
      commands: {drive: go.command}
    schedule: {trials: 1, max_steps: 50}
    """)


def test_the_shortest_path_round_a_disc_is_tangent_arc_tangent_less_the_goal_radius():
    sim = Simulation(load_scenario_text(SCENARIO), np.arange(2))
    sim._start_phase()
    for step, x, ctx in sim.plan:
        step(x, ctx)
    d, rho = 3.0, 1.25  # start and goal 3 m from the disc's centre; radius 1 + the robot's 0.25
    exact = 2 * math.sqrt(d * d - rho * rho) + rho * (math.pi - 2 * math.acos(rho / d)) - 0.5
    shortest = sim.modules["oracle"].out["shortest"]
    assert shortest == pytest.approx([exact, exact], rel=3e-3)
    assert np.all(shortest >= exact)


def test_the_ratio_at_the_trial_end_is_the_distance_driven_over_the_shortest_path():
    sim = Simulation(load_scenario_text(SCENARIO), np.arange(2))
    sim.run()
    out = sim.modules["oracle"].out
    travelled = sim.world.out["trial_distance"]
    np.testing.assert_allclose(out["ratio"], travelled / out["shortest"])
