"""The shortest-path oracle against lengths worked out by hand on drawn layouts."""

import math

import numpy as np
import pytest

from animat.worlds.arena.params import ArenaParams, BoxObstacle, CircleObstacle, SegmentObstacle
from animat.worlds.arena.shortest_path import FreeSpace, grow, shortest_path_length


def box(at, size, angle=0.0):
    return BoxObstacle(shape="box", at=at, size=size, angle=angle)


def test_an_empty_arena_is_the_straight_line():
    space = FreeSpace([], [10.0, 10.0], radius=0.2)
    length, path = space.shortest_path([1.0, 1.0], [7.0, 9.0])
    assert length == pytest.approx(10.0, abs=1e-12)
    np.testing.assert_allclose(path, [[1.0, 1.0], [7.0, 9.0]])


def test_a_point_robot_goes_round_the_corners_of_a_box():
    # s = (1, 5), g = (9, 5); the box [4, 6] × [2, 8] is in the way: over the top corners (4, 8), (6, 8)
    space = FreeSpace([box([5.0, 5.0], [2.0, 6.0])], [10.0, 10.0], radius=0.0, walls=False)
    length, path = space.shortest_path([1.0, 5.0], [9.0, 5.0])
    assert length == pytest.approx(2.0 + 6.0 * math.sqrt(2.0), abs=1e-12)
    assert len(path) == 4


def test_a_disc_robot_round_a_circle_is_tangent_arc_tangent():
    # s and g 3 m either side of a circle of radius 1; the robot's radius 0.25 makes it ρ = 1.25:
    # L = 2·sqrt(d² − ρ²) + ρ·(π − 2·acos(ρ/d))
    d, rho = 3.0, 1.25
    exact = 2 * math.sqrt(d * d - rho * rho) + rho * (math.pi - 2 * math.acos(rho / d))
    circle = CircleObstacle(shape="circle", at=[5.0, 5.0], radius=1.0)
    length, _ = FreeSpace([circle], [10.0, 10.0], radius=0.25).shortest_path([2.0, 5.0], [8.0, 5.0])
    assert exact <= length <= exact * 1.0 / math.cos(math.pi / 24)  # never shorter; at most the arc factor
    assert length == pytest.approx(exact, rel=3e-3)
    fine, _ = FreeSpace([circle], [10.0, 10.0], radius=0.25, arc=256).shortest_path([2.0, 5.0], [8.0, 5.0])
    assert fine == pytest.approx(exact, rel=1e-4)


def test_a_gap_wide_enough_is_taken_and_one_too_narrow_is_not():
    # a wall across the arena at x = 5 with a gap between y = 4.5 and y = 5.5 (1 m wide)
    def wall(gap_low, gap_high):
        return [SegmentObstacle(shape="segment", a=[5.0, 0.0], b=[5.0, gap_low], radius=0.05),
                SegmentObstacle(shape="segment", a=[5.0, gap_high], b=[5.0, 10.0], radius=0.05)]

    through = FreeSpace(wall(4.5, 5.5), [10.0, 10.0], radius=0.2)
    length, path = through.shortest_path([2.0, 5.0], [8.0, 5.0])
    assert length == pytest.approx(6.0, abs=1e-9)  # straight through the middle of the gap
    blocked = FreeSpace(wall(4.85, 5.15), [10.0, 10.0], radius=0.2)  # 0.3 m less two wall radii: too narrow
    assert blocked.shortest_path([2.0, 5.0], [8.0, 5.0])[0] == math.inf


def test_a_goal_boxed_in_is_unreachable_and_a_start_in_an_obstacle_is_not_free():
    walls = [SegmentObstacle(shape="segment", a=a, b=b, radius=0.05)
             for a, b in (([6, 6], [9, 6]), ([9, 6], [9, 9]), ([9, 9], [6, 9]), ([6, 9], [6, 6]))]
    space = FreeSpace(walls, [10.0, 10.0], radius=0.2)
    assert space.shortest_path([1.0, 1.0], [7.5, 7.5])[0] == math.inf
    assert space.shortest_path([6.0, 7.0], [1.0, 1.0])[0] == math.inf  # the start is on a wall


def test_the_border_walls_keep_the_path_off_them():
    # a box against the bottom wall leaves only the way over it; walls shrink the arena by w + r
    space = FreeSpace([box([5.0, 1.0], [1.0, 2.0])], [10.0, 10.0], radius=0.0, walls=True, wall_radius=0.1)
    length, path = space.shortest_path([3.0, 0.5], [7.0, 0.5])
    hand = math.dist([3.0, 0.5], [4.5, 2.0]) + 1.0 + math.dist([5.5, 2.0], [7.0, 0.5])
    assert length == pytest.approx(hand, abs=1e-12)
    assert np.all(path[:, 1] >= 0.1 - 1e-12)


def test_grown_polygons_contain_the_true_grown_shape():
    rng = np.random.default_rng(0)
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    poly = grow(square, 0.3)
    # every point within 0.3 of the square is inside the grown polygon
    pts = rng.uniform(-0.4, 1.4, (4000, 2))
    near = np.hypot(np.clip(pts[:, 0], 0, 1) - pts[:, 0], np.clip(pts[:, 1], 0, 1) - pts[:, 1]) <= 0.3
    d = np.roll(poly, -1, axis=0) - poly
    n = np.stack([d[:, 1], -d[:, 0]], axis=1)
    inside = np.all(np.einsum("ek,pek->pe", n, pts[:, None, :] - poly[None]) <= 1e-12, axis=1)
    assert inside[near].all()


def test_the_arena_params_give_the_robot_radius_and_walls():
    p = ArenaParams(size=[10.0, 10.0], robot={"radius": 0.25})
    circle = CircleObstacle(shape="circle", at=[5.0, 5.0], radius=1.0)
    a = shortest_path_length(p, [circle], [2.0, 5.0], [8.0, 5.0])
    b = FreeSpace([circle], [10.0, 10.0], 0.25, True, 0.05).shortest_path([2.0, 5.0], [8.0, 5.0])[0]
    assert a == b
