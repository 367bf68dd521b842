"""landmark_sensor and path_integrator: readings worked out by hand, occlusion, noise, misidentification."""

import math

import numpy as np
import pytest

from animat.checks import check_module, standalone, step_context
from animat.registry import MODULES

# robot at (2, 2) facing +y; landmark 0 ahead 3 m, 1 behind a disc, 2 to the right 1 m, 3 out of range
ROOM = {"type": "arena", "size": [10.0, 10.0], "start": {"pose": [2.0, 2.0, 90.0]},
        "obstacles": [{"shape": "circle", "at": [4.0, 2.0], "radius": 0.5}],
        "landmarks": [{"id": 0, "at": [2.0, 5.0]}, {"id": 1, "at": [6.0, 2.0]}, {"id": 2, "at": [3.0, 2.0], "kind": 9},
                      {"id": 3, "at": [9.0, 9.0]}]}


def eyes(**params):
    return standalone(MODULES["landmark_sensor"], {"range": 6.0, "slots": 4, **params}, world=ROOM)


def test_landmarks_in_view_by_hand_nearest_first_and_occluded_ones_hidden():
    out = eyes().step({}, step_context())
    assert out["ids"][0].tolist() == [2, 0, -1, -1] and out["count"][0] == 2
    assert np.allclose(out["xy"][0, :2], [[0.0, -1.0], [3.0, 0.0]], atol=1e-12)  # [ahead, left]
    assert out["seen"][0].tolist() == [True, True, False, False]
    seen_through = eyes(occlusion=False).step({}, step_context())
    assert seen_through["ids"][0].tolist() == [2, 0, 1, -1]  # 1 is 4 m away behind the disc
    ahead = eyes(fov=90.0).step({}, step_context())
    assert ahead["ids"][0].tolist() == [0, -1, -1, -1]  # 2 is at −90°: outside ±45°
    assert eyes(report="kind").step({}, step_context())["ids"][0].tolist() == [9, 0, -1, -1]
    assert eyes(slots=1).step({}, step_context())["ids"][0].tolist() == [2]


def test_the_vectorised_occlusion_test_agrees_with_pymunk_ray_by_ray():
    world = {"type": "arena", "size": [12.0, 12.0], "start": {"clearance": 0.1},
             "layout": {"random": {"count": 12, "size": [0.3, 1.0], "clearance": 0.3},
                        "landmarks": {"count": 30, "clearance": 0.3}, "seed": 0, "per": "run"}}
    mod = standalone(MODULES["landmark_sensor"], {"range": 8.0, "slots": 30}, world=world, batch=20)
    out = mod.step({}, step_context(20))
    view, hidden = mod.view, 0
    for b in range(20):  # the reference: pymunk's segment query for each landmark in range, nearest first
        x, y = view.pose[b, :2]
        d = np.hypot(*(view.landmarks[b] - [x, y]).T)
        near = [j for j in np.argsort(d, kind="stable") if d[j] <= 8.0]
        seen = [int(view.landmark_ids[j]) for j in near if view.raycast(b, x, y, *view.landmarks[b, j]) >= 1.0]
        hidden += len(near) - len(seen)
        assert out["ids"][b, :len(seen)].tolist() == seen and (out["ids"][b, len(seen):] == -1).all()
    assert hidden > 20  # the layout hides landmarks: the test tests occlusion


def test_noise_scales_with_distance_and_misidentification_swaps_identities():
    out = standalone(MODULES["landmark_sensor"], {"range": 6.0, "slots": 2, "noise_distance": 0.1},
                     world=ROOM, batch=400).step({}, step_context(400))
    d = np.hypot(out["xy"][:, 1, 0], out["xy"][:, 1, 1])  # landmark 0 at 3 m
    assert d.mean() == pytest.approx(3.0, abs=0.05) and d.std() == pytest.approx(0.3, rel=0.15)
    wrong = standalone(MODULES["landmark_sensor"], {"range": 6.0, "slots": 2, "misidentify": 0.5},
                       world=ROOM, batch=400).step({}, step_context(400))
    share = (wrong["ids"][:, 1] != 0).mean()
    assert share == pytest.approx(0.5, abs=0.08) and set(wrong["ids"][:, 1].tolist()) <= {0, 1, 2, 3}


@pytest.mark.parametrize("order", ["measured", "truth"])
def test_slots_are_ordered_by_the_measured_distance_unless_asked_for_the_true_order(order):
    out = standalone(MODULES["landmark_sensor"], {"range": 6.0, "slots": 2, "noise_distance": 0.4, "order": order},
                     world=ROOM, batch=400).step({}, step_context(400))
    d = np.hypot(out["xy"][..., 0], out["xy"][..., 1])  # landmark 2 at 1 m, landmark 0 at 3 m
    swapped = d[:, 0] > d[:, 1]
    if order == "measured":  # the nearer reading first: sometimes landmark 0 (its noise is 3× as large)
        assert not swapped.any() and 5 <= (out["ids"][:, 0] == 0).sum() <= 60
    else:  # the true order carries no noise: 2 first always, even where it reads farther
        assert (out["ids"][:, 0] == 2).all() and 5 <= swapped.sum() <= 60


def test_path_integrator_dead_reckons_the_commanded_motion_and_resets_at_home():
    pi = standalone(MODULES["path_integrator"], {"home": 0}, {"command": (2,), "place": ()}, world=ROOM)
    ctx = step_context()
    for _ in range(10):  # 1 m/s for 1 s: 1 m ahead
        out = pi.step({"command": np.array([[1.0, 0.0]]), "place": np.array([-1])}, ctx)
    assert np.allclose(out["pose"][0], [1.0, 0.0, 0.0]) and np.allclose(out["home"][0], [-1.0, 0.0])
    for _ in range(10):  # a quarter turn left on the spot: the start is now 1 m to the left
        out = pi.step({"command": np.array([[0.0, math.pi / 2]]), "place": np.array([-1])}, ctx)
    assert np.allclose(out["home"][0], [0.0, 1.0], atol=1e-12) and out["travelled"][0] == pytest.approx(1.0)
    out = pi.step({"command": np.array([[0.0, 0.0]]), "place": np.array([0])}, ctx)
    assert np.allclose(out["pose"][0], 0.0) and out["travelled"][0] == 0.0


@pytest.mark.parametrize("name", ["landmark_sensor", "path_integrator", "location_error"])
def test_conformance(name):
    check_module(MODULES[name])
