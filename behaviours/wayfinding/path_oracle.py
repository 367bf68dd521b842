"""``path_oracle``: the shortest collision-free path from a trial's start to a goal place, for the metrics.

``path_ratio`` of a trial that reached its goal is the distance the robot drove over the shortest path
it could have driven. The shortest path is the arena's business, not the agent's: this module reads
the arena's view (the trial's obstacles, the robot's radius, the start pose once the world has reset)
and computes, at the start of every trial, the length of the shortest collision-free path from the
start to the edge of the goal region — the path to the goal's centre less its radius — by the
visibility graph of animat/worlds/arena/shortest_path.py (the view's ``shortest_path``). Nothing an
agent module reads comes from here: wire it only to metrics.

``shortest`` is NaN where the goal cannot be reached (or is reached at the start); ``ratio`` is the
trial's distance so far over ``shortest`` (so its value at the trial's end is the path ratio).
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
    arc: int = Field(24, ge=8, le=256, description="sides of the polygon that stands for each rounded corner "
                     "(the path is at most 1/cos(π/arc) longer than the exact one on arcs)")


class PathOracle(Module):
    """The shortest collision-free path length from the trial's start to the goal region (visibility graph
    over obstacles grown by the robot's radius), and the distance driven over it."""

    Params = PathOracleParams
    inputs: ClassVar = {
        "travelled": In((), doc="metres driven this trial (world.trial_distance)"),
    }
    outputs: ClassVar = {
        "shortest": Out((), doc="shortest collision-free path from the start to the goal region (m); NaN: none",
                        finite=False),
        "ratio": Out((), doc="travelled / shortest (the trial's path ratio at its end); NaN without a path",
                     finite=False),
    }
    state: ClassVar = ("length",)
    example: ClassVar = {"params": {}, "inputs": {"travelled": ()}, "world": ARENA}

    def build(self, ctx) -> None:
        view = ctx.world
        if view is None or not hasattr(view, "shortest_path"):
            raise ValueError("path_oracle reads an arena: it needs world type 'arena' (this world gives it no view)")
        if self.params.goal >= len(view.goals):
            raise ValueError(f"path_oracle: goal {self.params.goal} does not exist "
                             f"(the arena has {len(view.goals)} goal places)")
        self.view = view
        self.length = np.full(ctx.batch, np.nan)

    def reset(self, mask: np.ndarray) -> None:
        v, g = self.view, self.params.goal
        goal, radius = v.goals[g], float(v.goal_radius[g])
        for b in np.flatnonzero(mask):
            length, _ = v.shortest_path(b, v.pose[b, :2], goal, self.params.arc)
            edge = length - radius
            self.length[b] = edge if math.isfinite(length) and edge > 0.0 else np.nan

    def step(self, x, ctx):
        out, active = self.out, ctx.active
        np.copyto(out["shortest"], self.length, where=active)
        with np.errstate(invalid="ignore", divide="ignore"):
            np.copyto(out["ratio"], x["travelled"] / self.length, where=active)
        return out
