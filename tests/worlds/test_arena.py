"""The pymunk arena: geometry by hand, collisions, drives, layouts, determinism (thesis ch. 6)."""

import math

import numpy as np
import pytest

from animat.checks import example_world, standalone, step_context
from animat.registry import MODULES

# walls of radius 0.05 round a 10 × 6 arena; a circle right of the robot; a box turned 45° below it
GEOMETRY = {"type": "arena", "size": [10.0, 6.0], "wall_radius": 0.05,
            "obstacles": [{"shape": "circle", "at": [6.0, 3.0], "radius": 0.5},
                          {"shape": "box", "at": [2.0, 1.0], "size": [1.0, 1.0], "angle": 45.0}],
            "start": {"pose": [2.0, 3.0, 0.0]}}


def world(spec: dict, batch: int = 1, seed: int = 0, runs=None):
    return example_world(spec, np.arange(batch) if runs is None else np.asarray(runs), seed)


def drive(w, cmd, ticks: int, mask=None):
    w.cmd["drive"] = np.tile(np.asarray(cmd, float), (w.batch, 1))
    m = np.ones(w.batch, bool) if mask is None else mask
    for _ in range(ticks):
        w.step(m)


def test_rays_meet_the_geometry_worked_out_by_hand():
    angles = [0.0, 90.0, 180.0, -90.0, -45.0]
    eyes = standalone(MODULES["range_finder"], {"angles": angles, "range": 10.0}, world=GEOMETRY)
    eyes.step({}, step_context())
    want = [
        6.0 - 0.5 - 2.0,                  # the circle's near side at x = 5.5
        6.0 - 0.05 - 3.0,                 # the top wall (its inner face at y = 5.95)
        2.0 - 0.05,                       # the left wall
        3.0 - (1.0 + math.sqrt(0.5)),     # the top corner of the diamond at y = 1 + √½
        (3.0 - 0.05) * math.sqrt(2.0),    # down-right misses both: the bottom wall's face at y = 0.05
    ]
    np.testing.assert_allclose(eyes.out["ranges"][0], want, atol=1e-9)
    np.testing.assert_allclose(eyes.out["depth"][0], np.array(want) / 10.0, atol=1e-9)


def test_rays_turn_with_the_heading_and_are_capped_at_range():
    spec = {**GEOMETRY, "start": {"pose": [2.0, 3.0, 90.0]}}
    eyes = standalone(MODULES["range_finder"], {"angles": [0.0, 90.0, -90.0], "range": 2.5}, world=spec)
    eyes.step({}, step_context())
    # ahead is now up (2.95 away, capped at 2.5); left is the left wall (1.95); right is the circle (3.5 → 2.5)
    np.testing.assert_allclose(eyes.out["ranges"][0], [2.5, 1.95, 2.5], atol=1e-9)


def test_rays_skip_the_robot_and_see_a_polygon_obstacle():
    spec = {"type": "arena", "size": [4.0, 4.0], "robot": {"shape": "polygon", "radius": 0.3,
                                                           "points": [[0.3, 0.0], [-0.2, 0.2], [-0.2, -0.2]]},
            "obstacles": [{"shape": "polygon", "at": [3.0, 2.0], "points": [[0, -1], [0.5, 0], [0, 1]],
                           "angle": 180.0}],  # turned half round: its point (−0.5, 0) faces the robot
            "start": {"pose": [1.0, 2.0, 0.0]}}
    eyes = standalone(MODULES["range_finder"], {"angles": [0.0], "range": 5.0}, world=spec)
    eyes.step({}, step_context())
    assert eyes.out["ranges"][0, 0] == pytest.approx(3.0 - 0.5 - 1.0)


def test_noise_and_dropout_come_from_the_sensor_stream():
    eyes = standalone(MODULES["range_finder"], {"angles": [0.0] * 200, "range": 10.0, "noise": 0.1,
                                                "dropout": 0.25}, world=GEOMETRY)
    eyes.step({}, step_context())
    r = eyes.out["ranges"][0]
    dropped = r == 10.0
    assert 0.15 < dropped.mean() < 0.35
    assert abs(r[~dropped].mean() - 3.5) < 0.05 and 0.07 < r[~dropped].std() < 0.13


def test_unicycle_moves_by_hand_and_turns():
    w = world({"type": "arena", "size": [10.0, 10.0], "start": {"pose": [2.0, 5.0, 0.0]}, "substeps": 4})
    drive(w, [0.5, 0.0], 10)  # 1 s at 0.5 m/s
    np.testing.assert_allclose(w.out["pose"][0], [2.5, 5.0, 0.0], atol=1e-9)
    assert w.out["trial_distance"][0] == pytest.approx(0.5)
    assert w.out["speed"][0] == pytest.approx(0.5)
    drive(w, [0.0, math.pi / 2], 10)  # a quarter turn on the spot
    np.testing.assert_allclose(w.out["pose"][0], [2.5, 5.0, math.pi / 2], atol=1e-9)
    drive(w, [9.0, 0.0], 10)  # the limit is max_speed 1 m/s
    np.testing.assert_allclose(w.out["pose"][0], [2.5, 6.0, math.pi / 2], atol=1e-9)


def test_differential_drive_limits_and_spins():
    spec = {"type": "arena", "size": [10.0, 10.0], "start": {"pose": [5.0, 5.0, 0.0]},
            "drive": {"kind": "differential", "wheel_base": 0.5, "max_wheel": 0.4}}
    w = world(spec)
    drive(w, [1.0, 1.0], 10)  # both wheels saturate at 0.4 m/s
    np.testing.assert_allclose(w.out["pose"][0], [5.4, 5.0, 0.0], atol=1e-9)
    drive(w, [-0.25, 0.25], 10)  # ω = 0.5/0.5 = 1 rad/s for 1 s, on the spot
    np.testing.assert_allclose(w.out["pose"][0], [5.4, 5.0, 1.0], atol=1e-9)
    assert w.out["turn"][0] == pytest.approx(1.0)


def test_a_collision_is_an_event_with_its_contact_point_then_stop_and_back_off():
    spec = {"type": "arena", "size": [4.0, 4.0], "wall_radius": 0.05, "robot": {"radius": 0.2},
            "start": {"pose": [3.0, 2.0, 0.0]}, "backoff": 0.1, "rewards": {"collision": -2.0}}
    w = world(spec)
    hits = []
    w.cmd["drive"] = np.array([[1.0, 0.0]])
    for _ in range(20):
        w.step(np.ones(1, bool))
        hits.append(bool(w.out["collision"][0]))
        if hits[-1]:
            break
    assert hits[-1] and not any(hits[:-1])
    # the contact is on the right wall's face, level with the robot
    assert w.out["contact"][0, 0] == pytest.approx(3.95, abs=0.02)
    assert w.out["contact"][0, 1] == pytest.approx(2.0, abs=1e-6)
    # back at the tick's start, then 0.1 m back
    x = w.out["pose"][0, 0]
    assert x < 3.95 - 0.2 - 0.05 and x == pytest.approx(3.0 + 0.1 * (len(hits) - 1) - 0.1, abs=1e-9)
    assert w.out["reward"][0] == -2.0 and w.out["reward_collision"][0] == -2.0
    assert not w.out["done"][0]
    assert w.out["trial_collisions"][0] == 1.0


def test_on_collision_end_ends_the_trial_and_a_goal_is_reached():
    spec = {"type": "arena", "size": [4.0, 4.0], "start": {"pose": [3.0, 2.0, 0.0]}, "on_collision": "end"}
    w = world(spec)
    drive(w, [1.0, 0.0], 12)
    assert w.out["done"][0] and w.out["collision"][0]
    spec = {"type": "arena", "size": [4.0, 4.0], "start": {"pose": [1.0, 2.0, 0.0]},
            "goals": [{"at": [2.0, 2.0], "radius": 0.25}], "rewards": {"goal": 5.0}}
    w = world(spec)
    drive(w, [1.0, 0.0], 7)  # 0.7 m: the centre is 0.3 from the goal's centre, outside
    assert not w.out["goal"][0]
    drive(w, [1.0, 0.0], 1)
    assert w.out["goal"][0] and w.out["done"][0] and w.out["reward_goal"][0] == 5.0


def test_reward_terms_add_up():
    spec = {"type": "arena", "size": [10.0, 10.0], "start": {"pose": [5.0, 5.0, 0.0]},
            "rewards": {"speed": 2.0, "turn": -0.5, "step": -0.1}}
    w = world(spec)
    drive(w, [0.5, 1.0], 1)
    out = w.out
    speed = out["speed"][0]
    assert out["reward_speed"][0] == pytest.approx(2.0 * speed)
    assert out["reward_turn"][0] == pytest.approx(-0.5)
    assert out["reward"][0] == pytest.approx(2.0 * speed - 0.5 - 0.1)
    drive(w, [0.5, 1.0], 2)
    assert out["return_turn"][0] == pytest.approx(-1.5)


RANDOM = {"type": "arena", "size": [6.0, 6.0],
          "layout": {"random": {"count": 8, "size": [0.2, 0.5], "clearance": 0.4}, "seed": 0, "per": "run"}}


def test_random_layouts_keep_their_clearance_and_differ_by_layout_seed():
    from animat.worlds.arena import _bounding

    w = world(RANDOM, batch=2)
    a, b = w.layout(0, 0), w.layout(1, 0)
    assert len(a) == 8 and [o.model_dump() for o in a] != [o.model_dump() for o in b]  # one layout per run
    assert [o.model_dump() for o in w.layout(0, 5)] == [o.model_dump() for o in a]  # per: run → every trial
    for i, p in enumerate(a):
        x, y, r = _bounding(p)
        assert 0.4 + r <= x <= 6.0 - 0.4 - r and 0.4 + r <= y <= 6.0 - 0.4 - r
        for q in a[i + 1:]:
            x2, y2, r2 = _bounding(q)
            assert math.hypot(x - x2, y - y2) >= r + r2 + 0.4
    unseen = world({**RANDOM, "layout": {**RANDOM["layout"], "seed": 1, "per": "trial"}}, batch=2)
    c0, c1 = unseen.layout(0, 0), unseen.layout(0, 1)
    dumps = [[o.model_dump() for o in lay] for lay in (a, c0, c1)]
    assert dumps[0] != dumps[1] and dumps[1] != dumps[2]


def test_start_poses_are_free_and_drawn_per_trial():
    w = world({**RANDOM, "start": {"clearance": 0.2}}, batch=3)
    first = w.out["pose"].copy()
    for b in range(3):
        r = w.rows[b]
        assert not r.space.shape_query(r.shape)
    w.reset(np.ones(3, bool))
    assert not np.array_equal(first, w.out["pose"])


def _trace(runs, seed=5, ticks=150):
    w = world({**RANDOM, "robot": {"radius": 0.2}}, runs=runs, seed=seed)
    cmds = np.random.default_rng(0).uniform([0.0, -2.0], [1.0, 2.0], size=(ticks, 1, 2))
    poses, hits = [], []
    for t in range(ticks):
        w.cmd["drive"] = np.repeat(cmds[t], len(runs), axis=0)
        w.step(np.ones(len(runs), bool))
        poses.append(w.out["pose"].copy())
        hits.append(w.out["collision"].copy())
        if t == ticks // 2:  # a trial boundary: the space is built afresh
            w.reset(np.ones(len(runs), bool))
    return np.array(poses), np.array(hits)


def test_same_seed_replays_bit_for_bit_batched_or_one_by_one():
    poses, hits = _trace([0, 1, 2])
    again, hits2 = _trace([0, 1, 2])
    assert np.array_equal(poses, again) and np.array_equal(hits, hits2)
    assert hits.sum() > 0  # the trace includes collisions
    for r in range(3):
        alone, _ = _trace([r])
        assert np.array_equal(alone[:, 0], poses[:, r])
    other, _ = _trace([0, 1, 2], seed=6)
    assert not np.array_equal(other, poses)


def test_a_sensor_in_a_world_without_a_view_is_refused():
    with pytest.raises(ValueError, match="range_finder reads an arena: it needs world type 'arena'"):
        standalone(MODULES["range_finder"], {"rays": 3})


def test_the_view_is_read_only():
    w = world(GEOMETRY)
    v = w.view()
    with pytest.raises(ValueError):
        v.pose[0, 0] = 1.0
    assert v.raycast(0, 2.0, 3.0, 7.0, 3.0) == pytest.approx(3.5 / 5.0)


def test_a_robot_pinned_in_a_corner_can_still_turn_out_of_it():
    # 3 cm from the right wall's face, 2 mm from the bottom one, heading 21° into the corner: every move
    # collides, and the turn of each tick must survive being put back, or the robot is trapped for good
    spec = {"type": "arena", "size": [5.0, 5.0], "robot": {"radius": 0.15},
            "start": {"pose": [4.77, 0.202, 21.0]}, "substeps": 2, "drive": {"max_speed": 0.5}}
    w = world(spec)
    hits, away = [], []
    for _ in range(40):
        drive(w, [0.4, 1.4], 1)
        hits.append(bool(w.out["collision"][0]))
        away.append(math.hypot(w.out["pose"][0, 0] - 4.77, w.out["pose"][0, 1] - 0.202))
    assert hits[0] and not all(hits[-10:])
    assert max(away) > 0.2


def test_limit_truncates_and_a_polygon_robot_collides_with_its_corners():
    spec = {"type": "arena", "size": [4.0, 4.0], "limit": 5, "start": {"pose": [2.0, 2.0, 0.0]},
            "robot": {"shape": "polygon", "radius": 0.3, "points": [[0.3, 0.0], [-0.2, 0.2], [-0.2, -0.2]]}}
    w = world(spec)
    drive(w, [0.5, 0.0], 4)
    assert not w.out["truncated"][0]
    drive(w, [0.5, 0.0], 1)
    assert w.out["truncated"][0] and not w.out["done"][0]
    w.reset(np.ones(1, bool))
    hit_at = None
    for t in range(40):  # the nose (0.3 m ahead) meets the wall's face at x = 3.95 after 1.65 m
        drive(w, [0.5, 0.0], 1)
        if w.out["collision"][0]:
            hit_at = t
            break
    assert hit_at is not None and w.out["contact"][0, 0] == pytest.approx(3.95, abs=0.03)
    assert 2.0 + 0.05 * hit_at + 0.3 < 3.95 + 0.05
