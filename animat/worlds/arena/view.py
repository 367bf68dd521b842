"""The read-only view of the arena that sensors are handed at build (``ctx.world``)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .params import ArenaParams
from .physics import ROBOT_FILTER

if TYPE_CHECKING:
    from .world import Arena


class ArenaView:
    """What sensors may see of the arena: read-only arrays and queries, no way to change it.

    ``pose`` (B, 3), ``collision`` (B,), ``contact`` (B, 2), ``contact_bearing`` (B,) are read-only views of the
    world's outputs (current after every tick); ``goals`` (G, 2) and ``goal_radius`` (G,),
    ``landmarks`` (B, L, 2) with ``landmark_ids`` (L,) and ``landmark_kinds`` (B, L); ``robot_radius``; ``size``;
    ``dt``.
    """

    def __init__(self, arena: Arena):
        self._arena = arena
        self.pose = _readonly(arena.out["pose"])
        self.collision = _readonly(arena.out["collision"])
        self.contact = _readonly(arena.out["contact"])
        self.contact_bearing = _readonly(arena.out["contact_bearing"])
        self.batch = arena.batch
        self._rays = None  # animat.worlds.rays.StaticRays, on the first raycast_rows
        self._spaces: dict = {}  # (row, arc) -> (obstacles, params, FreeSpace): one visibility graph per layout

    @property
    def params(self) -> ArenaParams:
        return self._arena.params

    @property
    def robot_radius(self) -> float:
        return self._arena.params.robot.radius

    @property
    def size(self) -> tuple[float, float]:
        return tuple(self._arena.params.size)

    @property
    def min_distance(self) -> float:
        """The least distance (m) a collisions-per-metre figure divides by (the arena's ``min_distance``)."""
        return self._arena.params.min_distance

    @property
    def dt(self) -> float:
        return self._arena.params.dt

    @property
    def goals(self) -> np.ndarray:
        return self._arena.goal_xy

    @property
    def goal_radius(self) -> np.ndarray:
        return self._arena.goal_r

    @property
    def landmarks(self) -> np.ndarray:
        """(B, L, 2): every landmark's position in each row's current layout (fixed ones first)."""
        return _readonly(self._arena.landmark_xy)

    @property
    def landmark_ids(self) -> np.ndarray:
        """(L,): the identity of each landmark (the same in every row)."""
        return self._arena.landmark_ids

    @property
    def landmark_kinds(self) -> np.ndarray:
        """(B, L): what each landmark looks like (its id unless the layout gives it a kind)."""
        return _readonly(self._arena.landmark_kind)

    def raycast(self, row: int, x0: float, y0: float, x1: float, y1: float) -> float:
        """The fraction in [0, 1] of the segment (x0, y0)→(x1, y1) before the first shape that is
        not the robot (``segment_query_first`` with a filter that skips the robot); 1.0 on a miss."""
        hit = self._arena.rows[row].space.segment_query_first((x0, y0), (x1, y1), 0.0, ROBOT_FILTER)
        return 1.0 if hit is None else hit.alpha

    def raycast_rows(self, rows: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """:meth:`raycast` of many segments at once, from ``a[i]`` (n, 2) to each ``b[i, j]`` (n, N, 2) in
        row ``rows[i]``: (n, N). Vectorised against the static shapes (:mod:`animat.worlds.rays`, which
        gives pymunk's own answer); the robot is the only other shape and is skipped anyway."""
        if self._rays is None:
            from ..rays import StaticRays  # numba's import (about 0.5 s) only where rays are cast

            self._rays = StaticRays(self.batch)
        for row in rows:
            self._rays.load(row, self._arena.rows[row].space)  # a new space (a reset) is read again
        return self._rays.cast(rows, a, b)

    def shortest_path(self, row: int, start, goal, arc: int = 24) -> tuple[float, np.ndarray]:
        """(length, corner points) of the shortest collision-free path of the robot from ``start`` to
        ``goal`` among ``row``'s current obstacles (:mod:`animat.worlds.arena.shortest_path`); the length
        is ``inf`` when there is none."""
        from .shortest_path import FreeSpace

        p = self._arena.params
        obstacles = self._arena.rows[row].obstacles
        cached = self._spaces.get((row, arc))
        if cached is None or cached[0] is not obstacles or cached[1] is not p:  # a new layout or new params
            cached = (obstacles, p, FreeSpace(list(obstacles), p.size, p.robot.radius, p.walls, p.wall_radius, arc))
            self._spaces[(row, arc)] = cached
        return cached[2].shortest_path(start, goal)

    def obstacles(self, row: int) -> list:
        """The obstacle specs (fixed and random) of ``row``'s current trial."""
        return list(self._arena.rows[row].obstacles)


def _readonly(a: np.ndarray) -> np.ndarray:
    v = a.view()
    v.flags.writeable = False
    return v
