"""pymunk plumbing of the arena: collision types, the robot's shape filter, one row's space."""

from __future__ import annotations

import math

import pymunk

ROBOT, OBSTACLE = 1, 2  # collision types
ROBOT_GROUP = 1  # shapes of the robot share this group: queries with ROBOT_FILTER skip them
ROBOT_FILTER = pymunk.ShapeFilter(group=ROBOT_GROUP)


class _Row:
    """One batch row's pymunk space, robot and collision record."""

    __slots__ = ("space", "body", "shape", "hit", "contact", "bearing", "obstacles")

    def __init__(self):
        self.space: pymunk.Space | None = None
        self.hit = False
        self.contact = (math.nan, math.nan)
        self.bearing = 0.0
        self.obstacles: list = []


def _on_contact(arbiter: pymunk.Arbiter, space: pymunk.Space, row: _Row) -> None:
    """pre_solve handler (every substep in contact): note the collision and its point."""
    if not row.hit:
        pts = arbiter.contact_point_set.points
        if pts:
            q = pts[0].point_b  # on the obstacle's surface (shape b: the handler is ROBOT, OBSTACLE)
            row.contact = (q.x, q.y)
            p, a = row.body.position, row.body.angle
            row.bearing = (math.atan2(q.y - p.y, q.x - p.x) - a + math.pi) % (2 * math.pi) - math.pi
    row.hit = True

