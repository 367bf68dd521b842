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
  Dijkstra) from the current place to the goal node, planned again only when the place or the graph
  changes; the output is the heading to the *next* place on the route. With ``steer: odometry`` it is
  the edge's displacement turned into the robot's frame; with ``steer: view`` (the ``xy`` input
  connected) it is the way to the next place's *view*: each place keeps the mean, over the ticks spent
  in it while learning, of each landmark's position turned into the pose's heading frame (a snapshot of
  the place, as the goal's below), and the robot homes on that snapshot — a route as a chain of views
  (Cartwright & Collett's snapshot, place by place). The route is kept once planned: entering a place
  further along it moves the target on, a detour through a place off the route keeps the target, and
  the route is planned again only when the target's view is out of sight or a trial starts (replanning
  at every place change made the robot cycle among neighbouring places); in a view never seen while
  learning the target is kept while its view is in sight. A target whose view is already within
  ``reach`` is passed over for the next one. Both need a heading that does not drift (odometry with
  a ``compass``); with no landmark of the view in sight, the edge's displacement.
- **Final approach** (``approach: snapshot``, the ``xy`` input connected): inside the goal's own place
  the route says nothing (no next place), so the module homes on a snapshot (Cartwright & Collett 1983,
  J. Comp. Physiol. 151:521–543: a view stored at the goal, matched to the current one). While the robot
  stands on the goal place it stores each landmark's position turned into the pose's heading frame,
  s_i = R(θ̂) x_i (a running mean over the ticks there); later, in the goal's place, each landmark seen
  that the snapshot holds estimates the goal as g_i = R(θ̂) x_i − s_i (in that frame: (L_i − p) − (L_i − g)
  = g − p), and the output is their mean ḡ turned back into the robot's frame. It needs a heading that
  does not drift (odometry with a ``compass``). Its confidence is 1 / (1 + e) with e the standard error
  of the estimates, e = √((Σ|g_i − ḡ|² / n + σ²) / n), σ = ``snapshot_sd`` (ours). With no landmark of the
  snapshot in view, or ``approach: none``, the goal's place offers nothing (``located`` false), so an
  arbiter hands the last metres to another model.

Memory: fixed capacity with alive masks (``places`` nodes, ``edges`` edges, each a param; the
defaults are 6 × and 24 × the arena's landmark identities). Exceeding one stops the run with a
:class:`~animat.errors.CapacityError` naming the module, the param, the run and trial and a value to
set (twice the capacity, or the default if that is more).
"""

from __future__ import annotations

from typing import ClassVar, Literal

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
    steer: Literal["odometry", "view"] = Field("odometry", description="odometry: towards the next place by the "
                                               "edge's displacement; view: towards the landmarks that place adds")
    approach: Literal["none", "snapshot", "stay"] = Field(
        "stay", description="in the goal's own place — stay: located with a zero vector (confidence 1); "
        "snapshot: home on the view stored at the goal; none: offer nothing")
    reach: float = Field(0.3, gt=0.0, description="steer: view: a place's view within this distance (m) is "
                         "reached, and the route steers on to the next one")
    snapshot_sd: float = Field(0.1, gt=0.0, description="snapshot: the error of one landmark's estimate assumed "
                               "when the estimates agree (m), for the confidence")


@module("topological_map")
class TopologicalMap(Module):
    """A place graph from view signatures and experienced transitions, routes by shortest path (thesis ch. 7)."""

    Params = TopologicalMapParams
    inputs: ClassVar = {
        "ids": In(("slots",), np.int64, doc="identities in view, nearest first (landmark_sensor.ids)"),
        "xy": In(("slots", 2), optional=True, doc="their egocentric positions [ahead, left] (landmark_sensor.xy): "
                 "steer: view and approach: snapshot"),
        "pose": In((3,), doc="a dead-reckoned pose [x, y, heading] (odometry.pose)"),
        "place": In((), np.int64, optional=True, doc="the goal place the robot stands on (world.place)"),
    }
    outputs: ClassVar = {
        "goal": Out((2,), doc="displacement to the next place on the route, in the robot's frame [ahead, left] (m)"),
        "bearing": Out((), doc="its bearing (rad): the heading to steer"),
        "distance": Out((), doc="its length (m)"),
        "located": Out((), np.bool_, doc="a route to the goal exists from the place recognised now"),
        "confidence": Out((), doc="1 / (1 + hops); in the goal's place (snapshot) 1 / (1 + e); 0 without a route"),
        "hops": Out((), doc="edges on the route (0: at the goal's place; −1: no route)"),
        "recognised": Out((), np.bool_, doc="the view is a known place"),
        "places": Out((), doc="places stored"),
        "edges": Out((), doc="edges stored"),
    }
    build_params: ClassVar = ("places", "edges", "steer")
    state: ClassVar = ("sig", "e_from", "e_to", "e_disp", "e_n", "goal_node", "last", "entry", "snap", "snap_n",
                       "view", "view_n")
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
        ident_max = int(max(np.max(view.landmark_ids, initial=0), np.max(view.landmark_kinds, initial=0)))
        self.snap = np.zeros((B, ident_max + 1, 2))  # the goal's snapshot: per identity, s_i
        self.snap_n = np.zeros((B, ident_max + 1))  # ticks averaged into s_i (0: not in the snapshot)
        views = self.N if p.steer == "view" else 0
        self.view = np.zeros((B, views, ident_max + 1, 2))  # steer: view: each place's snapshot
        self.view_n = np.zeros((B, views, ident_max + 1))
        self._graphs: dict[int, tuple[int, nx.DiGraph]] = {}  # a cache, rebuilt from the state
        self._routes: dict[int, tuple[int, int, list | None]] = {}  # row -> (node, edges, route): a cache
        self._kept: dict[int, tuple[list, int]] = {}  # steer: view: row -> (the route kept, its target's index)

    def reset(self, mask: np.ndarray) -> None:
        self.last[mask] = -1  # no edge across trials: the robot did not travel between them
        for b in np.flatnonzero(mask):
            self._kept.pop(int(b), None)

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
        self._routes.clear()
        self._kept.clear()

    def check_inputs(self, connected):
        p = self.params
        need = [what for what, on in (("steer: view", p.steer == "view"), ("approach: snapshot",
                                       p.approach == "snapshot")) if on]
        return [f"{what} needs the xy input (landmark_sensor.xy)" for what in need if "xy" not in connected]

    def _route(self, b: int, node: int, goal: int) -> list | None:
        """The shortest route from ``node`` to ``goal`` (None: none), planned again only when the place or
        the graph has changed since the last plan of row ``b``."""
        n_edges = int((self.e_from[b] >= 0).sum())
        cached = self._routes.get(b)
        if cached is not None and cached[0] == node and cached[1] == n_edges:
            return cached[2]
        g = self._graph(b)
        route = nx.shortest_path(g, node, goal, weight="length") if (
            node in g and goal in g and nx.has_path(g, node, goal)) else None
        self._routes[b] = (node, n_edges, route)
        return route

    def _seen(self, ids: np.ndarray, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The identities in view (valid for the snapshot) and their egocentric positions."""
        ok = (ids >= 0) & (ids < self.snap.shape[1])
        return ids[ok], xy[ok]

    def _snapshot(self, snap: np.ndarray, count: np.ndarray, ids: np.ndarray, xy: np.ndarray,
                  heading: float) -> None:
        """Add this view, turned into the pose's heading frame, to a snapshot (a running mean per identity)."""
        ids, xy = self._seen(ids, xy)
        c, s = np.cos(heading), np.sin(heading)
        world = np.stack([c * xy[:, 0] - s * xy[:, 1], s * xy[:, 0] + c * xy[:, 1]], axis=1)
        for i, w in zip(ids, world, strict=True):
            count[i] += 1.0
            snap[i] += (w - snap[i]) / count[i]

    def _approach(self, snap: np.ndarray, count: np.ndarray, ids: np.ndarray, xy: np.ndarray,
                  heading: float) -> tuple[np.ndarray, float] | None:
        """The way to a snapshot's viewpoint in the robot's frame and its predicted error (m), or None."""
        ids, xy = self._seen(ids, xy)
        keep = count[ids] > 0
        if not keep.any():
            return None
        ids, xy = ids[keep], xy[keep]
        c, s = np.cos(heading), np.sin(heading)
        est = np.stack([c * xy[:, 0] - s * xy[:, 1], s * xy[:, 0] + c * xy[:, 1]], axis=1) - snap[ids]
        mean = est.mean(axis=0)
        n = len(est)
        err = float(np.sqrt((((est - mean) ** 2).sum() / n + self.params.snapshot_sd ** 2) / n))
        return np.array([c * mean[0] + s * mean[1], -s * mean[0] + c * mean[1]]), err

    def _follow(self, b: int, node: int, goal: int, ids: np.ndarray, xy: np.ndarray,
                heading: float) -> tuple[int, np.ndarray | None]:
        """steer: view: the hops left on the route kept and the way to its target place's view (None: the
        view is out of sight); (−1, None) without a route."""
        kept = self._kept.get(b)
        if kept is not None and node in kept[0][kept[1]:]:  # further along the route: the target moves on
            kept = (kept[0], kept[0].index(node) + 1)
        for attempt in range(2):
            if kept is None or attempt == 1:
                route = self._route(b, node, goal)
                if route is None:
                    self._kept.pop(b, None)
                    return -1, None
                kept = (route, 1)
            route, k = kept
            got = None
            while k < len(route):
                got = self._approach(self.view[b, route[k]], self.view_n[b, route[k]], ids, xy, heading)
                if got is None or np.hypot(*got[0]) > self.params.reach or k == len(route) - 1:
                    break
                k += 1
            self._kept[b] = (route, k)
            if got is not None:
                return len(route) - k, got[0]
        return len(kept[0]) - kept[1], None

    def _edge_vector(self, b: int, node: int, goal: int, pose: np.ndarray) -> np.ndarray:
        """The displacement of the first edge of the route from ``node``, in the robot's frame (zero: none)."""
        route = self._route(b, node, goal)
        if route is None:
            return np.zeros(2)
        edge = self._graph(b).edges[route[0], route[1]]
        d = edge["sign"] * self.e_disp[b, edge["k"]]
        c, s = np.cos(pose[2]), np.sin(pose[2])
        return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])

    def step(self, x, ctx):
        p, out, active = self.params, self.out, ctx.active
        ids, pose = x["ids"], x["pose"]
        xy = x.get("xy")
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
            if ctx.learn and xy is not None:
                if node >= 0 and p.steer == "view":
                    self._snapshot(self.view[b, node], self.view_n[b, node], ids[b], xy[b], float(pose[b, 2]))
                if place is not None and place[b] == p.goal:
                    self._snapshot(self.snap[b], self.snap_n[b], ids[b], xy[b], float(pose[b, 2]))
            if ctx.learn:
                self.last[b] = node
            hops, vec, conf = -1, np.zeros(2), 0.0
            goal = int(self.goal_node[b])
            if node < 0 and goal >= 0 and p.steer == "view" and b in self._kept:
                # a view never seen while learning: keep steering to the kept route's target while it is in sight
                hops, toward = self._follow(b, node, goal, ids[b], xy[b], float(pose[b, 2]))
                if toward is not None:
                    vec, conf = toward, 1.0 / (1.0 + hops)
                else:
                    hops = -1
            elif node >= 0 and goal >= 0:
                if node == goal:
                    hops, conf = 0, 1.0
                    if p.approach == "snapshot":
                        got = self._approach(self.snap[b], self.snap_n[b], ids[b], xy[b], float(pose[b, 2]))
                        if got is None:
                            hops, conf = -1, 0.0
                        else:
                            vec, err = got
                            conf = 1.0 / (1.0 + err)
                    elif p.approach == "none":
                        hops, conf = -1, 0.0
                elif p.steer == "view":
                    hops, toward = self._follow(b, node, goal, ids[b], xy[b], float(pose[b, 2]))
                    if hops >= 0:
                        conf = 1.0 / (1.0 + hops)
                        vec = toward if toward is not None else self._edge_vector(b, node, goal, pose[b])
                else:
                    route = self._route(b, node, goal)
                    if route is not None:
                        hops = len(route) - 1
                        conf = 1.0 / (1.0 + hops)
                        vec = self._edge_vector(b, node, goal, pose[b])
            out["goal"][b] = vec
            out["bearing"][b] = np.arctan2(vec[1], vec[0]) if hops >= 0 and vec.any() else 0.0
            out["distance"][b] = np.hypot(*vec)
            out["located"][b] = hops >= 0
            out["confidence"][b] = conf
            out["hops"][b] = hops
            out["recognised"][b] = node >= 0
            out["places"][b] = (self.sig[b, :, 0] >= 0).sum()
            out["edges"][b] = (self.e_from[b] >= 0).sum()
        return out
