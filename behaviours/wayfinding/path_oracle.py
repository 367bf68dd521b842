"""``path_oracle``: the shortest collision-free path from a trial's start to a goal place, for the metrics.

``path_ratio`` of a trial that reached its goal is the distance the robot drove over the shortest path
it could have driven. The shortest path is the arena's business, not the agent's: this module reads
the arena's view (the trial's obstacles, the robot's radius, the start pose once the world has reset)
and computes, at the start of every trial, the length of the shortest collision-free path from the
start to the edge of the goal region — the path to the goal's centre less its radius — by the
visibility graph of animat/worlds/arena/shortest_path.py (the view's ``shortest_path``). Nothing an
agent module reads comes from here: wire it only to metrics.

``shortest`` is NaN where the goal cannot be reached (or is reached at the start); ``ratio`` is the
leg's distance so far over ``shortest`` (so its value at the trial's end is the path ratio). A trial's
*leg* is the whole trial, or, with a ``start`` input, what follows the first tick it is true: a homing
test starts the robot on the goal, drives it out on an excursion, and measures the way back.
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
from pydantic import Field

from animat.module import In, Module, Out, Params

from .sensors import ARENA


class PathOracleParams(Params):
    goal: int = Field(0, ge=0, description="which goal place (index in world.goals)")
    fail_ratio: float = Field(4.0, gt=1.0, description="ratio_all: the least path ratio a test that never "
                              "reaches the goal scores (a failure counts as a path at least this long)")
    arc: int = Field(24, ge=8, le=256, description="sides of the polygon that stands for each rounded corner "
                     "(the path is at most 1/cos(π/arc) longer than the exact one on arcs)")


class PathOracle(Module):
    """The shortest collision-free path length from the start of a trial's leg to the goal region
    (visibility graph over obstacles grown by the robot's radius), and the leg's path ratio, time and
    collisions per metre.

    Without a ``start`` input the leg is the whole trial. With it, the leg begins at the first tick
    ``start`` is true (e.g. ``timer.after``, once an outbound excursion is over): the shortest path is
    computed from the pose at that tick and distance, time and collisions count from there. With a
    ``reached`` input (``world.goal``), ``ratio`` and ``time`` are NaN on a trial that has not reached
    the goal, so their ``nanmean``/``nanmedian`` are over successful trials only. A trial that ends before
    its leg begins (an excursion that came back to the goal by itself) tested nothing: every output but
    ``distance`` is NaN there."""

    Params = PathOracleParams
    inputs: ClassVar = {
        "travelled": In((), doc="metres driven this trial (world.trial_distance)"),
        "start": In((), np.bool_, optional=True, doc="the leg starts at the first tick this is true "
                    "(default: at the trial's start)"),
        "reached": In((), np.bool_, optional=True, doc="the goal is reached (world.goal)"),
        "collisions": In((), optional=True, doc="collisions this trial (world.trial_collisions)"),
    }
    outputs: ClassVar = {
        "shortest": Out((), doc="shortest collision-free path from the leg's start to the goal region (m); "
                        "NaN: none, or the leg has not begun", finite=False),
        "ratio": Out((), doc="leg distance / shortest (the path ratio at the trial's end); NaN without a path "
                     "or, with reached connected, before the goal is reached", finite=False),
        "ratio_all": Out((), doc="the path ratio of every test, failures scored: ratio once the goal is reached, "
                         "else max(distance / shortest, fail_ratio); NaN before the leg begins or without a path",
                         finite=False),
        "distance": Out((), doc="metres driven since the leg began"),
        "time": Out((), doc="seconds since the leg began; NaN, with reached connected, before the goal is "
                    "reached (so at the trial's end: the time to the goal of a successful trial)", finite=False),
        "collisions_per_m": Out((), doc="collisions since the leg began per metre driven since (at least the "
                                "arena's min_distance); NaN before it begins", finite=False),
        "success": Out((), doc="1.0 once the goal is reached on the leg, else 0.0, NaN before the leg begins (a "
                       "trial that ended first is no test: nanmean is the success rate); 0.0 without a reached "
                       "input", finite=False),
    }
    state: ClassVar = ("length", "begun", "d0", "c0", "ticks")
    example: ClassVar = {"params": {}, "inputs": {"travelled": (), "start": (), "reached": (), "collisions": ()},
                         "world": ARENA}

    def build(self, ctx) -> None:
        view = ctx.world
        if view is None or not hasattr(view, "shortest_path"):
            raise ValueError("path_oracle reads an arena: it needs world type 'arena' (this world gives it no view)")
        if self.params.goal >= len(view.goals):
            raise ValueError(f"path_oracle: goal {self.params.goal} does not exist "
                             f"(the arena has {len(view.goals)} goal places)")
        self.view = view
        B = ctx.batch
        self.length = np.full(B, np.nan)
        self.begun = np.zeros(B, bool)
        self.d0, self.c0 = np.zeros(B), np.zeros(B)
        self.ticks = np.zeros(B, np.int64)

    def _plan(self, rows: np.ndarray) -> None:
        v, g = self.view, self.params.goal
        goal, radius = v.goals[g], float(v.goal_radius[g])
        for b in rows:
            length, _ = v.shortest_path(b, v.pose[b, :2], goal, self.params.arc)
            edge = length - radius
            self.length[b] = edge if math.isfinite(length) and edge > 0.0 else np.nan

    def reset(self, mask: np.ndarray) -> None:
        self.begun[mask] = False
        self.length[mask] = np.nan
        self.d0[mask] = 0.0
        self.c0[mask] = 0.0
        self.ticks[mask] = 0

    def step(self, x, ctx):
        out, active = self.out, ctx.active
        travelled = x["travelled"]
        collisions = x.get("collisions")
        start = x.get("start")
        begin = active & ~self.begun if start is None else active & ~self.begun & start.astype(bool)
        if begin.any():
            rows = np.flatnonzero(begin)
            self._plan(rows)
            self.d0[rows] = travelled[rows]
            if collisions is not None:
                self.c0[rows] = collisions[rows]
            self.begun |= begin
        on = active & self.begun
        self.ticks += on
        dist = np.where(self.begun, travelled - self.d0, 0.0)
        reached = x.get("reached")
        got = self.begun if reached is None else self.begun & reached.astype(bool)
        with np.errstate(invalid="ignore", divide="ignore"):
            ratio = dist / self.length
        scored = np.where(got, ratio, np.maximum(ratio, self.params.fail_ratio))
        scored = np.where(self.begun & np.isfinite(self.length), scored, np.nan)
        time = self.ticks * self.view.dt
        if reached is not None:
            ratio = np.where(got, ratio, np.nan)
            time = np.where(got, time, np.nan)
        hits = np.zeros_like(dist) if collisions is None else np.where(self.begun, collisions - self.c0, 0.0)
        cpm = np.where(self.begun, hits / np.maximum(dist, self.view.min_distance), np.nan)
        success = np.where(self.begun, got.astype(float), np.nan) if reached is not None else np.zeros_like(dist)
        np.copyto(out["shortest"], self.length, where=active)
        np.copyto(out["ratio"], ratio, where=active)
        np.copyto(out["ratio_all"], scored, where=active)
        np.copyto(out["distance"], dist, where=active)
        np.copyto(out["time"], time, where=active)
        np.copyto(out["collisions_per_m"], cpm, where=active)
        np.copyto(out["success"], success, where=active)
        return out
