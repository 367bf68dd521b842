"""The arena for way-finding: random landmark layouts (identities, kinds, a landmark moved), goal places
(``place``, ``goal_ego``), and arena params that cannot work refused by ``animat validate``."""

import math

import numpy as np
import pytest
from typer.testing import CliRunner

from animat.checks import example_world
from animat.cli.main import app

runner = CliRunner()

BIG = {"type": "arena", "size": [50.0, 50.0],
       "landmarks": [{"id": 7, "at": [1.0, 1.0]}],
       "layout": {"random": {"count": 20, "size": [0.3, 1.0], "clearance": 0.5},
                  "landmarks": {"count": 200, "clearance": 0.3, "spacing": 1.0, "kinds": 5}, "seed": 0, "per": "run"},
       "goals": [{"at": [25.0, 25.0], "radius": 0.5, "ends": False}]}


def world(spec, batch=1, runs=None):
    return example_world(spec, np.arange(batch) if runs is None else np.asarray(runs), 0)


def test_random_landmarks_over_a_50_m_arena_keep_clear_of_obstacles_and_each_other():
    from animat.worlds.arena import _bounding

    w = world(BIG, batch=2)
    view = w.view()
    xy, ids = view.landmarks, view.landmark_ids
    assert xy.shape == (2, 201, 2) and ids.tolist() == [7] + list(range(8, 208))  # numbered after the fixed one
    assert (xy[0, 0] == [1.0, 1.0]).all() and not np.array_equal(xy[0], xy[1])  # one layout per run
    for b in range(2):
        obstacles = w.layout(b, 0)
        for x, y in xy[b, 1:]:
            assert 0.3 <= x <= 49.7 and 0.3 <= y <= 49.7
            assert all(math.hypot(x - ox, y - oy) >= r + 0.3 for ox, oy, r in map(_bounding, obstacles))
        d = np.hypot(*(xy[b, :, None] - xy[b, None, :]).transpose(2, 0, 1))
        assert d[~np.eye(201, dtype=bool)].min() >= 1.0
        ox, oy, r = zip(*map(_bounding, obstacles))  # the goal place stays free of obstacles
        assert min(math.hypot(25.0 - a, 25.0 - c) - q for a, c, q in zip(ox, oy, r)) >= 0.5 + 0.5
    kinds = view.landmark_kinds
    assert kinds[0, 0] == 7 and set(kinds[0, 1:].tolist()) <= set(range(5))  # look-alikes: 5 kinds


def test_a_moved_landmark_is_drawn_again_and_the_rest_stay():
    spec = {**BIG, "layout": {**BIG["layout"], "landmarks": {**BIG["layout"]["landmarks"], "moved": 1}}}
    a, b = world(BIG).view().landmarks[0], world(spec).view().landmarks[0]
    assert not np.array_equal(a[1], b[1]) and np.array_equal(a[2:], b[2:]) and np.array_equal(a[0], b[0])


def test_place_and_goal_ego_come_from_the_world():
    spec = {"type": "arena", "size": [10.0, 10.0], "start": {"pose": [5.0, 5.0, 90.0]},
            "goals": [{"at": [5.0, 5.2], "radius": 0.3, "ends": False}, {"at": [8.0, 5.0], "radius": 0.5}]}
    w = world(spec)
    assert w.out["place"][0] == 0  # the centre is 0.2 m from goal 0's centre
    # heading +y: goal 1 at +3 m in x is 3 m to the right (left −3), 0 ahead
    assert np.allclose(w.out["goal_ego"][0], [[0.2, 0.0], [0.0, -3.0]], atol=1e-12)
    w.cmd["drive"] = np.array([[1.0, 0.0]])
    for _ in range(5):
        w.step(np.ones(1, bool))
    assert w.out["place"][0] == -1 and w.out["goal_ego"][0, 0] == pytest.approx([-0.3, 0.0], abs=1e-9)


def _validate(tmp_path, world_yaml: str):
    f = tmp_path / "s.yaml"
    f.write_text(f"name: t\nworld: {world_yaml}\nagent:\n  modules:\n    w: {{type: wander}}\n"
                 "  commands: {drive: w.command}\nschedule: {trials: 1, max_steps: 2}\n")
    res = runner.invoke(app, ["validate", str(f)])
    return res.exit_code, res.output


@pytest.mark.parametrize("world_yaml, message", [
    ("{type: arena, size: [5, 5e-324]}",
     "s.yaml:2:8: world: size [5.0, 5e-324]: the arena is too small for the robot: each side must exceed "
     "2 × (robot.radius 0.2 + wall_radius 0.05) = 0.5 m"),
    ("{type: arena, size: [0.4, 5]}",
     "s.yaml:2:8: world: size [0.4, 5.0]: the arena is too small for the robot: each side must exceed "
     "2 × (robot.radius 0.2 + wall_radius 0.05) = 0.5 m"),
    ("{type: arena, size: [5, -5]}", "s.yaml:2:32: world.size[1]: Input should be greater than 0 (got -5)"),
    ("{type: arena, obstacles: [{shape: box, at: [1, 1], size: [.nan, 1]}]}",
     "s.yaml:2:34: world.obstacles[0].box.size[0]: Input should be a finite number (got nan)"),
    ("{type: arena, obstacles: [{shape: circle, at: [1, .inf], radius: 1}]}",
     "s.yaml:2:34: world.obstacles[0].circle.at[1]: Input should be a finite number (got inf)"),
])
def test_arena_params_that_cannot_work_are_validation_errors(tmp_path, world_yaml, message):
    code, out = _validate(tmp_path, world_yaml)
    assert code == 2, out
    assert message in out, out


def test_a_phase_that_starts_the_robot_on_a_goal_sees_the_same_layout():
    # seed 7, run 4 of ch8_landmark_frames: before goal places kept the robot's radius free, the phase on
    # the goal drew other obstacles (the start rule rejected one), hence other landmarks
    spec = {"type": "arena", "size": [20.0, 20.0], "robot": {"radius": 0.15},
            "layout": {"random": {"count": 8, "size": [0.3, 0.8], "clearance": 0.5},
                       "landmarks": {"count": 40, "clearance": 0.3, "spacing": 1.5}, "seed": 0, "per": "run"},
            "goals": [{"at": [3.0, 3.0], "radius": 0.01, "ends": False}], "start": {"clearance": 0.1}}
    tour = example_world(spec, np.array([4]), 7)
    on_goal = example_world({**spec, "start": {"pose": [3.0, 3.0, 0.0], "clearance": 0.0}}, np.array([4]), 7)
    assert [o.model_dump() for o in tour.layout(0, 0)] == [o.model_dump() for o in on_goal.layout(0, 0)]
    assert np.array_equal(tour.view().landmarks, on_goal.view().landmarks)
