"""The shortest collision-free path of a disc robot through an arena layout: the oracle of ``path_ratio``.

The robot is a disc of radius r (a polygon robot is taken by its bounding radius, ``robot.radius``).
In its configuration space every obstacle grows by r: a circle of radius R becomes a disc of radius
R + r, a box or polygon its Minkowski sum with a disc of radius r, a segment of half-thickness ρ a
capsule of radius ρ + r; the border walls shrink the arena to the rectangle
[w + r, W − w − r] × [w + r, H − w − r] (w the walls' half-thickness).

Each grown obstacle is replaced by a convex polygon that contains it: the convex hull of an
``arc``-gon *circumscribed* about the growing disc at each vertex (a circle is one vertex). A path
around such a polygon is never shorter than around the true shape, and longer by at most a factor
1 / cos(π / arc) on the arcs (0.86 % at the default 24; straight parts are exact). The shortest path
through polygons runs along straight segments between polygon vertices, so it is the shortest path in
the *visibility graph* whose nodes are the start, the goal and every hull vertex inside the free
rectangle, and whose edges join nodes that see each other (the segment enters no polygon's interior).
Dijkstra's algorithm over that graph gives the length (``math.inf`` when the goal cannot be reached)
and the corner points of the path. Overlapping obstacles are handled as they come: a segment must
avoid the interior of each.

The choice of a visibility graph over an occupancy grid is ours: a grid's 8-connected paths are up to
8 % longer than the straight line, which would bias every path ratio; the visibility graph is exact
up to the stated arc factor (tested on hand-drawn layouts in tests/worlds/test_shortest_path.py).
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence

import numpy as np

EPS = 1e-9  # a point this far inside an edge's line counts as on the boundary, not in the interior


def _hull(points: np.ndarray) -> np.ndarray:
    """The convex hull (Andrew's monotone chain), anticlockwise, without repeated points."""
    pts = sorted({(float(x), float(y)) for x, y in points})
    if len(pts) <= 2:
        return np.array(pts, dtype=np.float64)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1], dtype=np.float64)


def grow(vertices: np.ndarray, radius: float, arc: int = 24) -> np.ndarray:
    """A convex polygon holding the Minkowski sum of the convex hull of ``vertices`` with a disc of
    ``radius``: the hull of an ``arc``-gon circumscribed about that disc at each vertex."""
    vertices = np.asarray(vertices, dtype=np.float64).reshape(-1, 2)
    if radius <= 0.0:
        return _hull(vertices)
    phi = 2 * math.pi * (np.arange(arc) + 0.5) / arc
    reach = radius / math.cos(math.pi / arc)  # the circumscribed polygon's corner distance
    ring = reach * np.stack([np.cos(phi), np.sin(phi)], axis=1)
    return _hull((vertices[:, None, :] + ring[None, :, :]).reshape(-1, 2))


def obstacle_vertices(ob) -> tuple[np.ndarray, float]:
    """(the obstacle's convex vertices, its own rounding radius) from an obstacle spec."""
    from .layouts import obstacle_outline

    kind, pts = obstacle_outline(ob)
    if kind == "circle":
        return pts[:, :2], float(pts[0, 2])
    if kind == "segment":
        return pts[:2], float(pts[2, 0])
    return pts, 0.0


class FreeSpace:
    """The configuration space of a disc robot of ``radius`` among ``obstacles`` (specs of
    :mod:`animat.worlds.arena.params`) in a ``size`` arena (see the module docstring)."""

    def __init__(self, obstacles: Sequence, size: Sequence[float], radius: float, walls: bool = True,
                 wall_radius: float = 0.05, arc: int = 24):
        W, H = float(size[0]), float(size[1])
        inset = (wall_radius + radius) if walls else radius
        self.bounds = (inset, inset, W - inset, H - inset)
        self.radius = float(radius)
        self.polygons: list[np.ndarray] = []
        for ob in obstacles:
            verts, own = obstacle_vertices(ob)
            self.polygons.append(grow(verts, own + radius, arc))
        # each polygon's edges as (start point, outward normal): interior is n·(x − a) < 0 for every edge
        self._edges = []
        for poly in self.polygons:
            if len(poly) < 3:
                continue
            a = poly
            d = np.roll(poly, -1, axis=0) - poly
            n = np.stack([d[:, 1], -d[:, 0]], axis=1)  # outward for an anticlockwise polygon
            n /= np.linalg.norm(n, axis=1, keepdims=True)
            self._edges.append((a, n))
        self._nodes: np.ndarray | None = None
        self._between: np.ndarray | None = None

    def inside_bounds(self, p: np.ndarray) -> np.ndarray:
        x0, y0, x1, y1 = self.bounds
        p = np.asarray(p, dtype=np.float64).reshape(-1, 2)
        return (p[:, 0] >= x0 - EPS) & (p[:, 0] <= x1 + EPS) & (p[:, 1] >= y0 - EPS) & (p[:, 1] <= y1 + EPS)

    def free(self, p: np.ndarray) -> np.ndarray:
        """Which points (n, 2) the robot's centre may occupy."""
        p = np.asarray(p, dtype=np.float64).reshape(-1, 2)
        ok = self.inside_bounds(p)
        for a, n in self._edges:
            depth = np.einsum("ek,pek->pe", n, p[:, None, :] - a[None, :, :])  # signed distance to each edge
            ok &= ~np.all(depth < -EPS, axis=1)
        return ok

    def visible(self, p: np.ndarray, q: np.ndarray) -> np.ndarray:
        """Whether each segment p[i]→q[i] stays out of every polygon's interior (Cyrus–Beck clipping:
        the part of the segment inside all of a polygon's edge half-planes must be empty)."""
        p = np.asarray(p, dtype=np.float64).reshape(-1, 2)
        q = np.asarray(q, dtype=np.float64).reshape(-1, 2)
        ok = np.ones(len(p), bool)
        d = q - p
        for a, n in self._edges:
            num = np.einsum("ek,pek->pe", n, p[:, None, :] - a[None, :, :])  # n·(p − a): > 0 outside
            den = d @ n.T  # n·d: < 0 entering, > 0 leaving
            with np.errstate(divide="ignore", invalid="ignore"):
                t = -num / den
            enter = np.where(den < 0, t, -np.inf).max(axis=1, initial=0.0)
            leave = np.where(den > 0, t, np.inf).min(axis=1, initial=1.0)
            parallel_out = np.any((np.abs(den) <= 1e-15) & (num >= -EPS), axis=1)  # runs along or outside an edge
            length = np.linalg.norm(d, axis=1)
            ok &= parallel_out | ((leave - enter) * np.maximum(length, 1e-300) <= EPS)
        return ok

    def nodes(self) -> np.ndarray:
        """The hull vertices a shortest path may turn at: those inside the free rectangle and inside no
        other polygon."""
        if not self.polygons:
            return np.zeros((0, 2))
        pts = np.concatenate([poly for poly in self.polygons if len(poly)])
        return pts[self.free(pts)]

    def _graph(self) -> tuple[np.ndarray, np.ndarray]:
        """The nodes and the lengths of the edges between them (inf: no line of sight), computed once:
        a query adds only its start and goal."""
        if self._between is None:
            nodes = self.nodes()
            m = len(nodes)
            i, j = np.triu_indices(m, k=1)
            see = self.visible(nodes[i], nodes[j])
            w = np.full((m, m), math.inf)
            lengths = np.linalg.norm(nodes[j] - nodes[i], axis=1)
            w[i[see], j[see]] = lengths[see]
            w[j[see], i[see]] = lengths[see]
            self._nodes, self._between = nodes, w
        return self._nodes, self._between

    def shortest_path(self, start: Sequence[float], goal: Sequence[float]) -> tuple[float, np.ndarray]:
        """(length, the path's points from start to goal) of the shortest collision-free path, by
        Dijkstra over the visibility graph; ``(inf, start only)`` when the goal cannot be reached or
        either end is not free."""
        s = np.asarray(start, dtype=np.float64)[:2]
        g = np.asarray(goal, dtype=np.float64)[:2]
        if not (self.free(s)[0] and self.free(g)[0]):
            return math.inf, s[None, :]
        nodes, between = self._graph()
        m = len(nodes)
        pts = np.concatenate([s[None, :], g[None, :], nodes])
        n = m + 2
        w = np.full((n, n), math.inf)
        w[2:, 2:] = between
        ends = np.repeat(pts[:2], n, axis=0)  # start and goal to every point
        see = self.visible(ends, np.tile(pts, (2, 1))).reshape(2, n)
        lengths = np.linalg.norm(np.tile(pts, (2, 1)) - ends, axis=1).reshape(2, n)
        w[:2] = np.where(see, lengths, math.inf)
        w[:, :2] = w[:2].T
        np.fill_diagonal(w, math.inf)
        dist = np.full(n, math.inf)
        back = np.full(n, -1)
        dist[0] = 0.0
        heap = [(0.0, 0)]
        done = np.zeros(n, bool)
        while heap:
            du, u = heapq.heappop(heap)
            if done[u]:
                continue
            done[u] = True
            if u == 1:
                break
            alt = du + w[u]
            better = (alt < dist) & ~done
            for v in np.flatnonzero(better):
                dist[v] = alt[v]
                back[v] = u
                heapq.heappush(heap, (float(alt[v]), int(v)))
        if not math.isfinite(dist[1]):
            return math.inf, s[None, :]
        path, k = [1], 1
        while k != 0:
            k = int(back[k])
            path.append(k)
        return float(dist[1]), pts[path[::-1]]


def shortest_path_length(params, obstacles: Sequence, start: Sequence[float], goal: Sequence[float],
                         arc: int = 24) -> float:
    """The shortest collision-free path length (m) from ``start`` to ``goal`` for the arena ``params``'s
    robot among ``obstacles`` (the layout of a trial); ``inf`` when there is none."""
    space = FreeSpace(obstacles, params.size, params.robot.radius, params.walls, params.wall_radius, arc)
    return space.shortest_path(start, goal)[0]
