"""topological_map (thesis ch. 7's route baseline) and homing (ch. 1's path integration): by hand."""

import math

import numpy as np
import pytest

from animat.checks import check_module, standalone, step_context
from animat.errors import CapacityError
from animat.registry import MODULES

WORLD = {"type": "arena", "size": [20.0, 10.0], "landmarks": [{"id": i, "at": [1.0 + i, 1.0]} for i in range(8)]}


def topo(**params):
    return standalone(MODULES["topological_map"], {"signature": 2, **params},
                      {"ids": (4,), "pose": (3,), "place": ()}, world=WORLD)


def see(mod, ids, pose, place=-1, learn=True):
    x = {"ids": np.array([ids + [-1] * (4 - len(ids))]), "pose": np.array([pose]), "place": np.array([place])}
    return mod.step(x, step_context(learn=learn))


def test_places_edges_and_the_heading_to_the_next_place_on_the_route():
    m = topo()
    # a walk east: place {0,1} at x=0, {1,2} at x=2, {2,3} at x=5 (the goal), signature = 2 nearest ids
    see(m, [0, 1, 5], (0.0, 0.0, 0.0))
    see(m, [1, 2], (2.0, 0.0, 0.0))
    see(m, [2, 3], (5.0, 0.0, 0.0), place=0)
    m.reset(np.ones(1, bool))
    out = see(m, [1, 0], (0.3, 0.0, math.pi / 2), learn=False)  # back at {0,1}, facing north
    assert out["located"][0] and out["hops"][0] == 2 and out["confidence"][0] == pytest.approx(1 / 3)
    # the next place {1,2} was entered 2 m east of {0,1}'s entry: facing north, that is 2 m to the right
    assert np.allclose(out["goal"][0], [0.0, -2.0]) and out["bearing"][0] == pytest.approx(-math.pi / 2)
    back = see(m, [3, 2], (5.0, 0.0, 0.0), learn=False)
    assert back["hops"][0] == 0 and back["located"][0]
    unknown = see(m, [6, 7], (9.0, 0.0, 0.0), learn=False)
    assert not unknown["recognised"][0] and not unknown["located"][0] and unknown["hops"][0] == -1
    assert out["places"][0] == 3 and out["edges"][0] == 2


def test_inside_the_goals_place_the_snapshot_approach_homes_on_the_view_stored_at_the_goal():
    """Cartwright & Collett 1983: g_i = R(θ) x_i − s_i per landmark seen; their mean, in the robot's frame."""
    m = standalone(MODULES["topological_map"], {"signature": 2, "approach": "snapshot"},
                   {"ids": (4,), "xy": (4, 2), "pose": (3,), "place": ()}, world=WORLD)
    where = {i: np.array([1.0 + i, 1.0]) for i in range(8)}

    def look(ids, pose, place=-1, learn=True):
        x, y, h = pose
        c, s = math.cos(h), math.sin(h)
        xy = np.zeros((1, 4, 2))
        for k, i in enumerate(ids):  # the landmarks' egocentric positions [ahead, left]
            dx, dy = where[i] - [x, y]
            xy[0, k] = (c * dx + s * dy, -s * dx + c * dy)
        x_in = {"ids": np.array([ids + [-1] * (4 - len(ids))]), "xy": xy, "pose": np.array([pose]),
                "place": np.array([place])}
        return m.step(x_in, step_context(learn=learn))

    look([2, 3], (5.0, 0.0, 0.0), place=0)  # standing on the goal at (5, 0): the snapshot is stored
    pose = (5.4, 0.3, 0.5)  # later, in the goal's place (the same two nearest identities), off the goal
    out = look([2, 3], pose, learn=False)
    c, s = math.cos(pose[2]), math.sin(pose[2])
    dx, dy = 5.0 - pose[0], 0.0 - pose[1]
    assert out["located"][0]
    np.testing.assert_allclose(out["goal"][0], [c * dx + s * dy, -s * dx + c * dy], atol=1e-12)
    assert out["confidence"][0] == pytest.approx(1 / (1 + 0.1 / math.sqrt(2)))  # e = √(σ² / n), σ = snapshot_sd
    none = standalone(MODULES["topological_map"], {"signature": 2, "approach": "none"},
                      {"ids": (4,), "xy": (4, 2), "pose": (3,), "place": ()}, world=WORLD)
    m = none
    look([2, 3], (5.0, 0.0, 0.0), place=0)
    assert not look([2, 3], pose, learn=False)["located"][0]  # no approach: the goal's place offers nothing


def test_a_route_is_walked_backwards_with_the_displacement_negated():
    m = topo()
    see(m, [2, 3], (5.0, 0.0, 0.0), place=0)  # the goal first, then west
    see(m, [1, 2], (2.0, 0.0, 0.0))
    out = see(m, [1, 2], (2.0, 0.0, 0.0), learn=False)
    assert out["hops"][0] == 1 and np.allclose(out["goal"][0], [3.0, 0.0])


def test_no_edge_across_trials_and_capacity_errors_name_the_module():
    m = topo()
    see(m, [0, 1], (0.0, 0.0, 0.0))
    m.reset(np.ones(1, bool))
    see(m, [1, 2], (2.0, 0.0, 0.0))
    assert m.out["edges"][0] == 0
    small = topo(places=1)
    see(small, [0, 1], (0.0, 0.0, 0.0))
    with pytest.raises(CapacityError) as exc:
        see(small, [1, 2], (2.0, 0.0, 0.0))
    assert str(exc.value) == ("topological_map 'm': places: 1 is too small: run 0 recognised a 2nd place in its 1st "
                              "trial; set agent.modules.m.places to 48 or more (the default for this arena: 6 × its 8 "
                              "landmark identities)")
    few = topo(edges=1)
    see(few, [0, 1], (0.0, 0.0, 0.0))
    see(few, [1, 2], (2.0, 0.0, 0.0))  # the one edge
    with pytest.raises(CapacityError) as exc:
        see(few, [2, 3], (4.0, 0.0, 0.0))
    assert str(exc.value).startswith("topological_map 'm': edges: 1 is too small: run 0 made a 2nd edge in its 1st "
                                     "trial; set agent.modules.m.edges to 192 or more (the default for this arena: "
                                     "24 × its 8")


def test_homing_points_back_to_the_origin_and_on_to_a_remembered_place():
    home = standalone(MODULES["homing"], {"error_per_m": 0.1}, {"pose": (3,), "travelled": ()})
    out = home.step({"pose": np.array([[3.0, 4.0, math.pi]]), "travelled": np.array([10.0])}, step_context())
    assert np.allclose(out["goal"][0], [3.0, 4.0]) and out["distance"][0] == pytest.approx(5.0)
    assert out["confidence"][0] == pytest.approx(0.5)  # 1 / (1 + 0.1 × 10 m)
    on = standalone(MODULES["homing"], {"remember": 0}, {"pose": (3,), "travelled": (), "place": ()})
    x = {"pose": np.array([[1.0, 1.0, 0.0]]), "travelled": np.array([2.0]), "place": np.array([-1])}
    assert not on.step(x, step_context())["located"][0]
    on.step({**x, "place": np.array([0])}, step_context())  # standing on place 0 at (1, 1)
    out = on.step({**x, "pose": np.array([[1.0, 3.0, math.pi / 2]]), "travelled": np.array([4.0])}, step_context())
    assert out["located"][0] and np.allclose(out["goal"][0], [-2.0, 0.0])  # 2 m straight behind
    assert out["confidence"][0] == pytest.approx(1 / (1 + 0.05 * 2.0))


def test_homing_waits_for_the_excursion_and_says_when_it_believes_it_is_home():
    home = standalone(MODULES["homing"], {"after": 5.0, "arrive": 0.5}, {"pose": (3,), "travelled": ()})
    home.reset(np.ones(1, bool))

    def at(x, y, heading, travelled):
        return home.step({"pose": np.array([[x, y, heading]]), "travelled": np.array([travelled])}, step_context())

    out = at(3.0, 0.0, 0.0, 4.0)  # 4 m out: still the excursion
    assert not out["located"][0] and not out["arrived"][0] and np.array_equal(out["goal"][0], [0.0, 0.0])
    out = at(3.0, 0.0, 0.0, 6.0)  # 6 m: the way back, the origin 3 m behind
    assert out["located"][0] and np.allclose(out["goal"][0], [-3.0, 0.0]) and not out["arrived"][0]
    out = at(0.3, 0.4, math.pi, 9.0)  # 0.5 m from the origin: home
    assert out["arrived"][0] and out["distance"][0] == pytest.approx(0.5)
    assert at(2.0, 0.0, 0.0, 11.0)["arrived"][0]  # it stays home for the rest of the trial
    home.reset(np.ones(1, bool))
    assert not at(0.0, 0.0, 0.0, 0.0)["arrived"][0]  # a new trial


def test_a_spent_home_vector_starts_a_spiral_search_of_growing_loops_about_the_point():
    """Wehner & Srinivasan 1981: the waypoint walks out along r = search · φ / 2π about the remembered point."""
    home = standalone(MODULES["homing"], {"search": 0.4, "spent": 0.3}, {"pose": (3,), "travelled": ()})
    home.reset(np.ones(1, bool))

    def at(x, y, travelled):
        return home.step({"pose": np.array([[x, y, 0.0]]), "travelled": np.array([travelled])}, step_context())

    out = at(3.0, 0.0, 5.0)
    assert not out["searching"][0] and np.allclose(out["goal"][0], [-3.0, 0.0])  # the vector to the origin
    radii, pose = [], np.array([0.1, 0.0])  # the vector is spent (0.1 m < 0.3 m): search
    for _ in range(12):
        out = at(*pose, 6.0)
        assert out["searching"][0] and out["located"][0]
        waypoint = pose + out["goal"][0]  # heading 0: the robot's frame is the world's
        phi = float(home.phi[0])
        assert np.hypot(*waypoint) == pytest.approx(0.4 * phi / (2 * math.pi), abs=1e-12)  # on the spiral
        assert out["distance"][0] > 0.3  # the next waypoint out of reach, so the robot must drive
        radii.append(np.hypot(*waypoint))
        pose = waypoint  # the robot gets there
    assert radii == sorted(radii) and radii[-1] > 0.4  # loops of growing size: past the first loop's gap
    home.reset(np.ones(1, bool))
    assert not at(3.0, 0.0, 0.0)["searching"][0]  # a new trial ends the search


def test_location_error_without_an_estimate_scores_where_the_robot_is():
    score = standalone(MODULES["location_error"], {"radius": 0.5}, {"truth": (1, 2)}, batch=2)
    out = score.step({"truth": np.array([[[0.3, -0.4]], [[3.0, 4.0]]])}, step_context(batch=2))
    assert np.allclose(out["error"], [0.5, 5.0]) and np.array_equal(out["within"], [1.0, 0.0])
    assert np.array_equal(out["located"], [1.0, 1.0])


@pytest.mark.parametrize("name", ["topological_map", "homing"])
def test_conformance(name):
    check_module(MODULES[name])
