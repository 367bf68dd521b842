"""``location_error``: how far a way-finder's estimate of a goal place is from the truth the world gives.

The true position comes from the arena (``world.goal_ego``: each goal place's centre
in the robot's frame), never from the way-finder, so a scenario scores a model
without the model seeing what it is scored against.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from pydantic import Field

from animat.module import In, Module, Out, Params, module


class LocationErrorParams(Params):
    goal: int = Field(0, ge=0, description="which goal place (index in world.goal_ego)")
    radius: float = Field(0.0, ge=0.0, description="an error at most this is a success (output within)")


@module("location_error")
class LocationError(Module):
    """error = ‖estimate − truth[goal]‖ (m) where the way-finder located the goal, NaN where it did not
    (so a ``nanmean`` or ``nanmedian`` summary averages over located queries; ``located`` counts them).
    Without an ``estimate`` it scores where the robot is, [0, 0] in its own frame: the distance to the goal
    place (a homing robot's error where it stopped)."""

    Params = LocationErrorParams
    inputs: ClassVar = {
        "estimate": In((2,), optional=True, doc="the estimated egocentric position [ahead, left] (m; default: "
                       "the robot's own position)"),
        "located": In((), np.bool_, optional=True, doc="the way-finder has an estimate (default: yes)"),
        "truth": In(("goals", 2), doc="every goal place in the robot's frame (world.goal_ego)"),
    }
    outputs: ClassVar = {
        "error": Out((), doc="distance between the estimate and the goal's true position (m); NaN: not located",
                     finite=False),
        "located": Out((), doc="1.0 where located, else 0.0 (a mean is the located fraction)"),
        "within": Out((), doc="1.0 where located with an error at most radius, else 0.0 (a mean: the success share)"),
    }
    example: ClassVar = {"params": {}, "inputs": {"estimate": (2,), "located": (), "truth": (1, 2)}}

    def check(self, dims: dict[str, int]) -> list[str]:
        if "goals" in dims and self.params.goal >= dims["goals"]:
            return [f"goal {self.params.goal} does not exist (the world has {dims['goals']} goal places)"]
        return []

    def step(self, x, ctx):
        out, active = self.out, ctx.active
        truth = x["truth"][:, self.params.goal]
        d = x["estimate"] - truth if "estimate" in x else -truth
        located = x["located"] if "located" in x else np.ones(len(truth), bool)
        err = np.where(located, np.hypot(d[:, 0], d[:, 1]), np.nan)
        np.copyto(out["error"], err, where=active)
        np.copyto(out["located"], located.astype(np.float64), where=active)
        np.copyto(out["within"], (located & (err <= self.params.radius)).astype(np.float64), where=active)
        return out
