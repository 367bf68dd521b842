"""Sensors, actuators and arbiters of the arena (thesis ch. 6): values worked out by hand."""

import math

import numpy as np
import pytest

from animat.checks import example_world, standalone, step_context
from animat.module import BuildContext
from animat.registry import MODULES
from animat.seeds import RunStreams

OPEN = {"type": "arena", "size": [10.0, 10.0], "start": {"pose": [5.0, 5.0, 30.0]},
        "goals": [{"at": [6.0, 6.0], "radius": 0.2}]}


def sensor(name: str, params: dict, w, batch: int = 1):
    cls = MODULES[name]
    mod = cls("s", cls.Params.model_validate(params))
    runs = np.arange(batch)
    dims = mod.dims({})
    mod.setup(BuildContext(batch, 0, runs, {}, dims, RunStreams(0, runs, "module:s"), w.view()))
    mod.reset(np.ones(batch, bool))
    return mod


def go(w, cmd, ticks=1):
    w.cmd["drive"] = np.asarray([cmd], float)
    for _ in range(ticks):
        w.step(np.ones(1, bool))


def test_compass_and_goal_sensor():
    w = example_world(OPEN, np.arange(1), 0)
    comp, goal = sensor("compass", {}, w), sensor("goal_sensor", {}, w)
    ctx = step_context()
    comp.step({}, ctx)
    goal.step({}, ctx)
    assert comp.out["heading"][0] == pytest.approx(math.radians(30))
    np.testing.assert_allclose(comp.out["sincos"][0], [math.cos(math.pi / 6), math.sin(math.pi / 6)])
    assert goal.out["distance"][0] == pytest.approx(math.sqrt(2))
    assert goal.out["bearing"][0] == pytest.approx(math.radians(45 - 30))


def test_odometry_without_noise_follows_the_robot_and_drift_bends_it():
    w = example_world(OPEN, np.arange(1), 0)
    odo = sensor("odometry", {}, w)
    bent = sensor("odometry", {"drift": 0.1}, w)
    ctx = step_context()
    for cmd in ([0.5, 0.0], [0.3, 1.0], [0.5, -0.5]):
        for _ in range(5):
            go(w, cmd)
            odo.step({}, ctx)
            bent.step({}, ctx)
    np.testing.assert_allclose(odo.out["pose"][0, :2], w.out["pose"][0, :2], atol=1e-9)
    assert odo.out["error"][0] < 1e-9
    # 0.1 rad per metre over 0.65 m of travel: the estimate has wandered off
    assert bent.out["pose"][0, 2] - w.out["pose"][0, 2] == pytest.approx(0.1 * w.out["trial_distance"][0], rel=1e-2)
    assert 0.01 < bent.out["error"][0] < 0.05


def test_a_compass_heading_keeps_drift_out_of_odometry_and_carried_odometry_feels_no_transport():
    w = example_world(OPEN, np.arange(1), 0)
    comp = sensor("compass", {}, w)
    aided = sensor("odometry", {"drift": 0.1, "noise_turn": 0.5}, w)
    ctx = step_context()
    for cmd in ([0.5, 0.0], [0.3, 1.0], [0.5, -0.5]):
        for _ in range(5):
            go(w, cmd)
            comp.step({}, ctx)  # the heading now; odometry integrates the tick along the last reading
            aided.step({"heading": comp.out["heading"]}, ctx)
    # straight segments are integrated exactly along the compass heading; the arcs' chords are along the
    # heading at each tick's start, so only the turns' curvature costs (a few mm over 0.65 m)
    assert aided.out["error"][0] < 0.01
    assert aided.out["pose"][0, 2] == pytest.approx(w.out["pose"][0, 2], abs=1e-9)  # the heading is the compass's
    carried = sensor("odometry", {"carried": True}, w)
    fresh = sensor("odometry", {}, w)
    for _ in range(5):
        go(w, [0.5, 0.0])
        carried.step({}, ctx)
        fresh.step({}, ctx)
    before = carried.out["pose"][0].copy()
    w.reset(np.ones(1, bool))  # a new trial: the robot is put back at its start pose
    carried.reset(np.ones(1, bool))
    fresh.reset(np.ones(1, bool))
    carried.step({}, ctx)
    fresh.step({}, ctx)
    np.testing.assert_allclose(carried.out["pose"][0], before)  # it kept the estimate: the move went unfelt
    assert carried.out["error"][0] > 0.2 and carried.out["travelled"][0] == pytest.approx(0.25)
    assert fresh.out["error"][0] < 1e-9 and fresh.out["travelled"][0] == 0.0


def test_bumper_reports_the_side_of_the_contact():
    spec = {"type": "arena", "size": [4.0, 4.0], "start": {"pose": [3.0, 2.0, -20.0]}}
    w = example_world(spec, np.arange(1), 0)
    bump = sensor("bumper", {}, w)
    ctx = step_context()
    bump.step({}, ctx)
    assert not bump.out["bump"][0] and bump.out["side"][0] == 0
    for _ in range(20):
        go(w, [1.0, 0.0])
        if w.out["collision"][0]:
            break
    bump.step({}, ctx)
    # heading −20° into the wall at x = 4: the contact point lies 20° to the left of the heading
    assert bump.out["bump"][0] and bump.out["side"][0] == 1.0
    assert bump.out["angle"][0] == pytest.approx(math.radians(20), abs=1e-6)


def test_unicycle_and_differential_saturate():
    uni = standalone(MODULES["unicycle"], {"cruise": 0.3, "turn_scale": 2.0, "max_turn": 1.0}, {"u": (1,)})
    uni.step({"u": np.array([[0.25]])}, step_context())
    np.testing.assert_allclose(uni.out["out"][0], [0.3, 0.5])
    uni.step({"u": np.array([[-3.0]])}, step_context())
    np.testing.assert_allclose(uni.out["out"][0], [0.3, -1.0])
    assert uni.out["saturated"][0]
    diff = standalone(MODULES["differential"], {"mode": "unicycle", "wheel_base": 0.4, "max_wheel": 0.5},
                      {"u": (2,)})
    diff.step({"u": np.array([[0.3, 1.0]])}, step_context())
    np.testing.assert_allclose(diff.out["out"][0], [0.1, 0.5])
    diff.step({"u": np.array([[0.5, 1.0]])}, step_context())
    np.testing.assert_allclose(diff.out["out"][0], [0.3, 0.5])
    assert diff.out["saturated"][0]


def test_priority_lets_the_highest_active_behaviour_win():
    pri = standalone(MODULES["priority"], {}, {"cmd_1": (2,), "active_1": (), "cmd_2": (2,), "active_2": (),
                                                "cmd_3": (2,)}, batch=3)
    a1 = np.array([True, False, False])
    a2 = np.array([True, True, False])
    c = [np.full((3, 2), float(i)) for i in (1, 2, 3)]
    pri.step({"cmd_1": c[0], "active_1": a1, "cmd_2": c[1], "active_2": a2, "cmd_3": c[2]}, step_context(3))
    np.testing.assert_array_equal(pri.out["winner"], [1, 2, 3])
    np.testing.assert_array_equal(pri.out["command"][:, 0], [1.0, 2.0, 3.0])


def test_blend_weights_by_confidence():
    bl = standalone(MODULES["blend"], {}, {"cmd_1": (2,), "confidence_1": (), "cmd_2": (2,), "confidence_2": ()},
                    batch=2)
    bl.step({"cmd_1": np.array([[1.0, 0.0], [1.0, 0.0]]), "confidence_1": np.array([3.0, 0.0]),
             "cmd_2": np.array([[0.0, 1.0], [0.0, 1.0]]), "confidence_2": np.array([1.0, 0.0])}, step_context(2))
    np.testing.assert_allclose(bl.out["command"], [[0.75, 0.25], [0.0, 0.0]])
    np.testing.assert_allclose(bl.out["confidence"], [3.0, 0.0])


def test_escape_backs_off_and_turns_away_for_its_duration():
    esc = standalone(MODULES["escape"], {"duration": 2, "reverse": -0.2, "turn": 1.5, "cruise": 0.4},
                     {"bump": (), "side": ()})
    ctx = step_context()
    seq = [(True, 1.0), (False, 0.0), (False, 0.0), (True, -1.0)]
    got = []
    for bump, side in seq:
        esc.step({"bump": np.array([bump]), "side": np.array([side])}, ctx)
        got.append((bool(esc.out["active"][0]), *esc.out["command"][0]))
    assert got == [(True, -0.2, -1.5), (True, -0.2, -1.5), (False, 0.4, 0.0), (True, -0.2, 1.5)]


def test_wander_holds_its_turn_and_is_straight_when_deterministic():
    wan = standalone(MODULES["wander"], {"hold": 3, "max_turn": 1.0, "cruise": 0.4})
    ctx = step_context()
    turns = []
    for _ in range(6):
        wan.step({}, ctx)
        turns.append(wan.out["command"][0, 1])
    assert turns[0] == turns[1] == turns[2] != turns[3] == turns[4] == turns[5]
    assert all(abs(t) <= 1.0 for t in turns)
    wan.step({}, step_context(deterministic=True))
    np.testing.assert_array_equal(wan.out["command"][0], [0.4, 0.0])
