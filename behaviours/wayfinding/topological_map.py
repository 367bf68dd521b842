"""``topological_map``: places recognised by view, joined by experienced transitions (thesis chapter 7's
route baseline).

Chapter 7 argues that route-like, sequential knowledge is cheap to build but hard to join into a
layout. This module is that baseline; every choice in it is ours (chapters 7–8 are lost):

- A **place** is recognised by a coarse view signature: the set of the ``signature`` nearest
  landmark identities in view (order-k Voronoi cells of the landmarks, so the number of places
  grows with landmarks, not with the arena's area). Fewer identities in view: no place.
- An **edge** A → B is made when the robot, within one trial, passes from place A to place B on
  consecutive ticks; it carries the displacement between the dead-reckoned positions where the
  robot entered A and where it entered B (the running mean over traversals), in the frame of the
  ``pose`` input (``odometry`` with ``origin: start`` gives a world-aligned frame).
- The **goal** node is the place recognised while the robot stands on goal place ``goal``.
- An edge walked only one way is also walkable backwards, with the displacement negated.
- **Route planning**: the shortest path by summed displacement length (networkx ``shortest_path``,
  Dijkstra) from the current place to the goal node; the output is the heading to the *next* place
  on the route: its edge displacement turned into the robot's frame.

Memory: fixed capacity with alive masks (``places`` nodes, ``edges`` edges, each a param; the
defaults are 6 × and 24 × the arena's landmark identities). Exceeding one stops the run with a
:class:`~animat.errors.CapacityError` naming the module, the param, the run and trial and a value to
set (twice the capacity, or the default if that is more).
"""

from __future__ import annotations

from typing import ClassVar

import networkx as nx
import numpy as np
from pydantic import Field

from animat.module import In, Module, Out, Params, module

from .capacity import capacity_error, ordinal
from .sensors import ARENA, arena_view


class TopologicalMapParams(Params):
    signature: int = Field(3, ge=1, le=8, description="a place is the set of this many nearest identities in view")
    places: int | None = Field(None, ge=1, description="place capacity (default 6 × the arena's identities)")
    edges: int | None = Field(None, ge=1, description="edge capacity (default 24 × the arena's identities)")
    goal: int = Field(0, ge=0, description="the goal place (world.place index) routes are planned to")


@module("topological_map")
class TopologicalMap(Module):
    """A place graph from view signatures and experienced transitions, routes by shortest path (thesis ch. 7)."""

    Params = TopologicalMapParams
    inputs: ClassVar = {
        "ids": In(("slots",), np.int64, doc="identities in view, nearest first (landmark_sensor.ids)"),
        "pose": In((3,), doc="a dead-reckoned pose [x, y, heading] (odometry.pose)"),
        "place": In((), np.int64, optional=True, doc="the goal place the robot stands on (world.place)"),
    }
    outputs: ClassVar = {
        "goal": Out((2,), doc="displacement to the next place on the route, in the robot's frame [ahead, left] (m)"),
        "bearing": Out((), doc="its bearing (rad): the heading to steer"),
        "distance": Out((), doc="its length (m)"),
        "located": Out((), np.bool_, doc="a route to the goal exists from the place recognised now"),
        "confidence": Out((), doc="1 / (1 + hops); 0 without a route"),
        "hops": Out((), doc="edges on the route (0: at the goal's place; −1: no route)"),
        "recognised": Out((), np.bool_, doc="the view is a known place"),
        "places": Out((), doc="places stored"),
        "edges": Out((), doc="edges stored"),
    }
    state: ClassVar = ("sig", "e_from", "e_to", "e_disp", "e_n", "goal_node", "last", "entry")
    example: ClassVar = {"params": {"signature": 2, "places": 40, "edges": 200},
                         "inputs": {"ids": (4,), "pose": (3,), "place": ()}, "world": ARENA}

    def build(self, ctx) -> None:
        view = arena_view(ctx, "topological_map")
        p = self.params
        idents = max(len(np.union1d(view.landmark_ids, np.asarray(view.landmark_kinds).ravel())), 1)
        self.idents = idents
        self.N = p.places or 6 * idents
        self.E = p.edges or 24 * idents
        B = ctx.batch
        self.run_ids = np.asarray(ctx.runs, np.int64)
        self.trial = np.zeros(B, np.int64)  # replaced by the step context's trial counts (for errors)
        self.sig = np.full((B, self.N, p.signature), -1, np.int64)  # −1 in column 0: not alive
        self.e_from = np.full((B, self.E), -1, np.int64)  # −1: not alive
        self.e_to = np.full((B, self.E), -1, np.int64)
        self.e_disp = np.zeros((B, self.E, 2))
        self.e_n = np.zeros((B, self.E))
        self.goal_node = np.full(B, -1, np.int64)
        self.last = np.full(B, -1, np.int64)  # place of the last tick in this trial
        self.entry = np.zeros((B, 2))  # where the robot entered it
        self._graphs: dict[int, tuple[int, nx.DiGraph]] = {}  # a cache, rebuilt from the state

    def reset(self, mask: np.ndarray) -> None:
        self.last[mask] = -1  # no edge across trials: the robot did not travel between them

    def _signature(self, ids: np.ndarray) -> np.ndarray | None:
        seen = ids[ids >= 0]
        _, first = np.unique(seen, return_index=True)
        seen = seen[np.sort(first)]  # distinct, nearest first
        k = self.params.signature
        return np.sort(seen[:k]) if len(seen) >= k else None

    def _node(self, b: int, sig: np.ndarray, create: bool) -> int:
        hit = np.flatnonzero((self.sig[b] == sig).all(axis=1))
        if len(hit):
            return int(hit[0])
        if not create:
            return -1
        free = np.flatnonzero(self.sig[b, :, 0] < 0)
        if not len(free):
            raise self._full(b, "places", self.N, f"recognised a {ordinal(self.N + 1)} place", 6)
        self.sig[b, free[0]] = sig
        return int(free[0])

    def _full(self, b: int, param: str, capacity: int, what: str, per_identity: int):
        """The error of a full memory: it suggests twice the capacity, or the default if that is more."""
        default = per_identity * self.idents
        suggest = max(2 * capacity, default)
        why = (f"twice {capacity}" if suggest > default else
               f"the default for this arena: {per_identity} × its {self.idents} landmark identities")
        return capacity_error(self, param, capacity, what, int(self.run_ids[b]), int(self.trial[b]), suggest, why)

    def _edge(self, b: int, a: int, c: int, disp: np.ndarray) -> None:
        e = np.flatnonzero((self.e_from[b] == a) & (self.e_to[b] == c))
        if not len(e):
            free = np.flatnonzero(self.e_from[b] < 0)
            if not len(free):
                raise self._full(b, "edges", self.E, f"made a {ordinal(self.E + 1)} edge", 24)
            e = free[:1]
            self.e_from[b, e], self.e_to[b, e] = a, c
        k = int(e[0])
        self.e_n[b, k] += 1.0
        self.e_disp[b, k] += (disp - self.e_disp[b, k]) / self.e_n[b, k]

    def _graph(self, b: int) -> nx.DiGraph:
        n_edges = int((self.e_from[b] >= 0).sum())
        cached = self._graphs.get(b)
        if cached is None or cached[0] != n_edges:
            g = nx.DiGraph()
            stored = np.flatnonzero(self.e_from[b] >= 0)
            for k in stored:
                g.add_edge(int(self.e_from[b, k]), int(self.e_to[b, k]), k=int(k), sign=1.0,
                           length=float(np.hypot(*self.e_disp[b, k])))
            for k in stored:  # a transition is walkable backwards where it was not walked (ours)
                a, c = int(self.e_to[b, k]), int(self.e_from[b, k])
                if not g.has_edge(a, c):
                    g.add_edge(a, c, k=int(k), sign=-1.0, length=float(np.hypot(*self.e_disp[b, k])))
            cached = (n_edges, g)
            self._graphs[b] = cached
        return cached[1]

    def load_state_dict(self, d: dict[str, np.ndarray]) -> None:
        super().load_state_dict(d)
        self._graphs.clear()

    def step(self, x, ctx):
        p, out, active = self.params, self.out, ctx.active
        ids, pose = x["ids"], x["pose"]
        place = x["place"] if "place" in x else None
        self.trial = ctx.trial
        for b in np.flatnonzero(active):
            sig = self._signature(ids[b])
            node = -1 if sig is None else self._node(b, sig, create=ctx.learn)
            if ctx.learn and node >= 0:
                if self.last[b] >= 0 and node != self.last[b]:
                    self._edge(b, int(self.last[b]), node, pose[b, :2] - self.entry[b])
                if node != self.last[b]:
                    self.entry[b] = pose[b, :2]
                if place is not None and place[b] == p.goal:
                    self.goal_node[b] = node
            if ctx.learn:
                self.last[b] = node
            hops, vec = -1, np.zeros(2)
            goal = int(self.goal_node[b])
            if node >= 0 and goal >= 0:
                if node == goal:
                    hops = 0
                else:
                    g = self._graph(b)
                    if node in g and goal in g and nx.has_path(g, node, goal):
                        route = nx.shortest_path(g, node, goal, weight="length")
                        hops = len(route) - 1
                        edge = g.edges[route[0], route[1]]
                        d = edge["sign"] * self.e_disp[b, edge["k"]]
                        c, s = np.cos(pose[b, 2]), np.sin(pose[b, 2])
                        vec = np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])
            out["goal"][b] = vec
            out["bearing"][b] = np.arctan2(vec[1], vec[0]) if hops > 0 else 0.0
            out["distance"][b] = np.hypot(*vec)
            out["located"][b] = hops >= 0
            out["confidence"][b] = 1.0 / (1.0 + hops) if hops >= 0 else 0.0
            out["hops"][b] = hops
            out["recognised"][b] = node >= 0
            out["places"][b] = (self.sig[b, :, 0] >= 0).sum()
            out["edges"][b] = (self.e_from[b] >= 0).sum()
        return out
