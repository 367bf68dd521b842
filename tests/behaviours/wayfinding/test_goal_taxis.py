"""goal_taxis: a proportional turn towards the goal, giving way near obstacles and without a goal."""

import numpy as np

from animat.checks import check_module, standalone, step_context
from animat.registry import MODULES


def test_it_turns_towards_the_goal_and_gives_way_when_something_is_near():
    taxis = standalone(MODULES["goal_taxis"], {"gain": 2.0, "max_turn": 1.5, "cruise": 0.4, "turn_speed": 0.1,
                                                "clear": 0.5}, {"goal": (2,), "located": (), "depth": (3,)}, batch=4)
    goal = np.array([[1.0, 0.0], [1.0, 0.2], [-1.0, 0.1], [0.0, -3.0]])
    depth = np.array([[1.0, 1.0, 1.0], [0.9, 0.6, 1.0], [1.0, 1.0, 1.0], [0.3, 1.0, 1.0]])
    located = np.array([True, True, False, True])
    taxis.step({"goal": goal, "located": located, "depth": depth}, step_context(4))
    bearing = np.arctan2(goal[:, 1], goal[:, 0])
    np.testing.assert_allclose(taxis.out["command"][:, 1], np.clip(2.0 * bearing, -1.5, 1.5))
    np.testing.assert_allclose(taxis.out["command"][:, 0], [0.4, 0.4, 0.1, 0.1])  # behind (±90° or more): slow
    np.testing.assert_array_equal(taxis.out["active"], [True, True, False, False])  # no goal; an obstacle near


def test_conformance():
    check_module(MODULES["goal_taxis"])
