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


LEG = textwrap.dedent("""\
    name: leg
    runs: 1
    world:
      type: arena
      size: [10.0, 10.0]
      robot: {radius: 0.25}
      goals: [{at: [2.0, 5.0], radius: 0.5}]
      start: {pose: [2.0, 5.0, 0.0]}
    agent:
      modules:
        clock: {type: timer, ticks: 30}
        out: {type: wander, cruise: 0.5, max_turn: 0.0}
        back: {type: wander, cruise: -0.5, max_turn: 0.0}
        drive: {type: priority, inputs: {cmd_1: out.command, active_1: clock.before, cmd_2: back.command}}
        oracle:
          type: path_oracle
          inputs: {travelled: world.trial_distance, start: clock.after, reached: world.goal,
                   collisions: world.trial_collisions}
      commands: {drive: drive.command}
    schedule: {trials: 1, max_steps: 200}
    """)


def test_a_leg_starts_when_its_input_rises_and_ends_on_the_goal_it_began_in():
    # out 30 ticks at 0.5 m/s (1.5 m ahead of the goal's centre), then back in reverse to the goal's edge
    sim = Simulation(load_scenario_text(LEG), np.arange(1))
    sim.run()
    out = sim.modules["oracle"].out
    assert bool(sim.world.out["done"][0])  # the goal it started in ended the trial once it came back
    assert out["shortest"][0] == pytest.approx(1.5 - 0.5, abs=1e-9)  # to the region's edge
    assert out["success"][0] == 1.0
    assert out["distance"][0] == pytest.approx(1.0, abs=0.05 + 1e-9)  # a tick's travel past the edge at most
    assert out["ratio"][0] == pytest.approx(out["distance"][0] / out["shortest"][0])
    assert out["ratio_all"][0] == out["ratio"][0]  # a success scores its own ratio
    assert out["time"][0] == pytest.approx(sim.steps[0] * 0.1 - 3.0, abs=0.11)
    assert out["collisions_per_m"][0] == 0.0


def test_a_leg_that_misses_the_goal_has_no_ratio_and_no_time():
    text = LEG.replace("cruise: -0.5", "cruise: 0.5")  # drives on, away from the goal
    sim = Simulation(load_scenario_text(text), np.arange(1))
    sim.run()
    out = sim.modules["oracle"].out
    assert out["success"][0] == 0.0
    assert np.isnan(out["ratio"][0]) and np.isnan(out["time"][0])
    assert out["collisions_per_m"][0] > 0.0  # it drove into the wall
    # ratio_all scores the failure: at least fail_ratio (4), more if it drove farther
    assert out["ratio_all"][0] == max(out["distance"][0] / out["shortest"][0], 4.0)


def test_a_trial_that_ends_before_its_leg_begins_tested_nothing():
    # back into the goal after 10 ticks out, before the leg's 30th tick: no success, no failure
    text = LEG.replace("cmd_1: out.command, active_1: clock.before, cmd_2: back.command",
                       "cmd_1: out.command, active_1: early.before, cmd_2: back.command").replace(
        "clock: {type: timer, ticks: 30}", "clock: {type: timer, ticks: 30}\n    early: {type: timer, ticks: 10}")
    sim = Simulation(load_scenario_text(text), np.arange(1))
    sim.run()
    out = sim.modules["oracle"].out
    assert bool(sim.world.out["done"][0]) and sim.steps[0] < 30
    assert np.isnan(out["success"][0]) and np.isnan(out["collisions_per_m"][0]) and np.isnan(out["shortest"][0])
