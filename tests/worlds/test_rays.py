"""The vectorised ray caster against pymunk's own segment queries (animat.worlds.rays)."""

import math

import numpy as np
import pymunk
import pytest

from animat.checks import example_world
from animat.worlds.rays import StaticRays

SKIP_ROBOT = pymunk.ShapeFilter(group=1)


def _space(rng: np.random.Generator) -> pymunk.Space:
    """Rounded walls, bare and rounded segments, circles, boxes, a hull of 6 random points, a rounded
    polygon, and a robot the queries must skip."""
    space = pymunk.Space()
    st = space.static_body
    shapes = [pymunk.Segment(st, a, b, 0.05) for a, b in (((0, 0), (5, 0)), ((5, 0), (5, 5)), ((5, 5), (0, 5)),
                                                          ((0, 5), (0, 0)))]
    shapes.append(pymunk.Segment(st, tuple(rng.uniform(0, 5, 2)), tuple(rng.uniform(0, 5, 2)), 0.0))
    shapes.append(pymunk.Segment(st, tuple(rng.uniform(0, 5, 2)), tuple(rng.uniform(0, 5, 2)), 0.1))
    for _ in range(3):
        shapes.append(pymunk.Circle(st, rng.uniform(0.1, 0.5), tuple(rng.uniform(0.5, 4.5, 2))))
    for _ in range(3):
        (x, y), (w, h) = rng.uniform(0.5, 4.5, 2), rng.uniform(0.2, 1.0, 2) / 2
        shapes.append(pymunk.Poly(st, [(x - w, y - h), (x + w, y - h), (x + w, y + h), (x - w, y + h)]))
    shapes.append(pymunk.Poly(st, [tuple(p) for p in rng.uniform(0.5, 4.5, (6, 2))]))
    shapes.append(pymunk.Poly(st, [tuple(p) for p in rng.uniform(0.5, 4.5, (5, 2))], radius=0.07))
    body = pymunk.Body(1.0, 1.0)
    body.position = (2.5, 2.5)
    robot = pymunk.Circle(body, 0.15)
    robot.filter = SKIP_ROBOT
    space.add(*shapes, body, robot)
    return space


def _pymunk(space: pymunk.Space, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    out = np.ones(len(b))
    for j, end in enumerate(b):
        hit = space.segment_query_first(tuple(a), tuple(end), 0.0, SKIP_ROBOT)
        out[j] = 1.0 if hit is None else hit.alpha
    return out


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_every_shape_kind_gives_pymunks_alpha(seed):
    rng = np.random.default_rng(seed)
    B, N = 6, 64
    spaces = [_space(rng) for _ in range(B)]
    rays = StaticRays(B)
    for row, space in enumerate(spaces):
        rays.load(row, space)
    a = rng.uniform(-0.2, 5.2, (B, 2))  # some starts outside the walls, some inside shapes
    angle, length = rng.uniform(-math.pi, math.pi, (B, N)), rng.uniform(0.1, 4.0, (B, N))
    b = a[:, None, :] + np.stack([length * np.cos(angle), length * np.sin(angle)], axis=-1)
    want = np.array([_pymunk(spaces[i], a[i], b[i]) for i in range(B)])
    got = rays.cast(np.arange(B), a, b)
    assert 0.3 < (want < 1.0).mean() < 0.95 and (want == 0.0).any()  # hits, misses and starts inside
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)
    # a subset of rows, in another order
    rows = np.array([4, 1])
    np.testing.assert_allclose(rays.cast(rows, a[rows], b[rows]), want[rows], rtol=0, atol=1e-12)


def test_a_rebuilt_space_is_read_again_and_the_view_agrees_with_its_raycast():
    spec = {"type": "arena", "size": [5.0, 5.0], "layout": {"random": {"count": 7, "size": [0.2, 0.5],
            "clearance": 0.45}, "seed": 0, "per": "trial"}, "start": {"clearance": 0.1}}
    w = example_world(spec, np.arange(3), 0)
    view = w.view()
    angles = np.linspace(-math.pi, math.pi, 24, endpoint=False)
    for _ in range(2):  # the second reset builds new spaces with new layouts
        w.reset(np.ones(3, bool))
        pose = w.out["pose"]
        ends = pose[:, None, :2] + 2.0 * np.stack([np.cos(pose[:, 2:3] + angles),
                                                   np.sin(pose[:, 2:3] + angles)], axis=-1)
        rows = np.arange(3)
        got = view.raycast_rows(rows, pose[:, :2], ends)
        want = np.array([[view.raycast(b, *pose[b, :2], *ends[b, j]) for j in range(len(angles))] for b in rows])
        assert (want < 1.0).any()
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)
