"""The arena's geometry is checked at validation, located (issue 31: a goal outside the arena, a fixed
obstacle on the goal, a start region reaching x = 9.5 and an obstacle covering the start region were
accepted silently; the last failed only at run time)."""

import pytest

from animat.dsl import ScenarioError
from animat.dsl.validate import load_scenario_text

ARENA = """\
name: task
world:
  type: arena
  size: [6.0, 6.0]
  robot: {radius: 0.2}
  goals: [{at: [5.0, 5.0], radius: 0.5}]
  start: {region: [[0.5, 0.5], [2.0, 2.0]]}
  obstacles:
    - {shape: box, at: [3.0, 3.0], size: [0.5, 0.5]}
agent:
  modules:
    wander: {type: wander}
  commands: {drive: wander.command}
schedule: {trials: 1, max_steps: 5}
"""


def problems(text: str) -> list[str]:
    with pytest.raises(ScenarioError) as err:
        load_scenario_text(text, "task.yaml")
    return str(err.value).splitlines()


def test_the_base_task_is_valid():
    load_scenario_text(ARENA, "task.yaml")


def test_a_goal_outside_the_arena():
    assert problems(ARENA.replace("at: [5.0, 5.0]", "at: [7.2, 5.2]")) == [
        "task.yaml:6:16: world.goals[0].at: goal at [7.2, 5.2] is outside the 6 × 6 m arena (x in [0, 6], "
        "y in [0, 6])"]


def test_a_fixed_obstacle_on_the_goal():
    assert problems(ARENA.replace("at: [3.0, 3.0], size: [0.5, 0.5]", "at: [5.0, 5.0], size: [1.6, 1.6]")) == [
        "task.yaml:6:11: world.goals[0]: no point of the goal at [5, 5] (radius 0.5 m) can be reached: "
        "obstacles[0] (the 1.6 × 1.6 m box at [5, 5]) covers it; the robot's centre keeps 0.2 m from every shape"]


def test_a_start_region_reaching_past_the_wall():
    assert problems(ARENA.replace("[[0.5, 0.5], [2.0, 2.0]]", "[[0.5, 0.5], [9.5, 2.0]]")) == [
        "task.yaml:7:19: world.start.region: the start region reaches x = 9.5, outside the 6 × 6 m arena "
        "(x in [0, 6], y in [0, 6])"]


def test_an_obstacle_covering_the_start_region():
    text = ARENA.replace("at: [3.0, 3.0], size: [0.5, 0.5]", "at: [1.25, 1.25], size: [2.0, 2.0]")
    assert problems(text) == [
        "task.yaml:7:19: world.start.region: no start pose in the region [0.5, 0.5]–[2, 2] is free: obstacles[0] "
        "(the 2 × 2 m box at [1.25, 1.25]) covers it; a drawn pose keeps robot.radius + start.clearance = 0.3 m "
        "from every shape"]


def test_an_obstacle_covering_part_of_the_start_region_is_fine():
    load_scenario_text(ARENA.replace("at: [3.0, 3.0], size: [0.5, 0.5]", "at: [1.0, 1.0], size: [0.6, 0.6]"),
                       "task.yaml")


def test_an_obstacle_outside_and_a_fixed_pose_on_an_obstacle():
    text = ARENA.replace("start: {region: [[0.5, 0.5], [2.0, 2.0]]}", "start: {pose: [3.1, 3.0, 0]}")
    text = text.replace("    - {shape: box,", "    - {shape: circle, at: [8.0, 1.0], radius: 0.3}\n    - {shape: box,")
    assert problems(text) == [
        "task.yaml:7:17: world.start.pose: the robot (radius 0.2 m) does not fit at the start pose [3.1, 3]: "
        "obstacles[1] (the 0.5 × 0.5 m box at [3, 3]) covers it; move the pose or the obstacle",
        "task.yaml:9:7: world.obstacles[0]: the circle of radius 0.3 m at [8, 1] is outside the 6 × 6 m arena "
        "(x in [0, 6], y in [0, 6])"]


def test_a_phase_that_moves_the_goal_outside_is_located_at_the_phase():
    text = ARENA.replace("schedule: {trials: 1, max_steps: 5}",
                         "schedule:\n  max_steps: 5\n  phases:\n    - {name: a, trials: 1}\n"
                         "    - {name: b, trials: 1, world: {goals: [{at: [6.5, 1.0]}]}}")
    assert problems(text) == [
        "task.yaml:18:49: schedule.phases[1].world.goals[0].at: goal at [6.5, 1] is outside the 6 × 6 m arena "
        "(x in [0, 6], y in [0, 6])"]
