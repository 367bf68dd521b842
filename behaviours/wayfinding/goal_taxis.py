"""``goal_taxis``: steer towards a way-finder's goal vector, and give way to obstacle avoidance.

How the goal enters local navigation (ours; the thesis splits navigation into tactical local navigation
and strategic way-finding, chapter 1): as a *separate steering unit combined by an arbiter*, not as an
extra input to the obstacle-avoidance CMAC. The learned avoidance of chapter 6 then needs no retraining
for each goal and can be reused frozen (``load:``/``frozen:``), the strategic and the tactical parts stay
separable (the heterarchy of chapter 8), and a goal vector of any accuracy drives the same controller.

The unit is a taxis: turn rate ω = clip(gain · bearing, ±max_turn) towards the goal's bearing, forward
speed ``cruise`` while the goal is within ±90° of ahead and ``turn_speed`` otherwise (turning on the spot
towards a goal behind). It wants control (``active``) while a way-finder has located the goal and no
range reading is nearer than ``clear`` × range (``depth`` input, optional): near an obstacle a priority
arbiter hands the body to the avoidance behaviour below it, which has learned what to do there.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from pydantic import Field

from animat.module import In, Module, Out, Params


class GoalTaxisParams(Params):
    gain: float = Field(2.0, gt=0.0, description="turn rate per radian of bearing (1/s)")
    max_turn: float = Field(2.0, gt=0.0, description="largest |turn rate| (rad/s)")
    cruise: float = Field(0.4, ge=0.0, description="forward speed towards a goal ahead (m/s)")
    turn_speed: float = Field(0.05, ge=0.0, description="forward speed while turning to a goal behind (m/s)")
    clear: float = Field(0.5, ge=0.0, le=1.0, description="gives way when a depth reading is below this "
                         "(fraction of the range finder's range)")


class GoalTaxis(Module):
    """Steer to the goal's bearing (ω = clip(gain·bearing)), active while the goal is located and the way
    ahead is clear; a [v, ω] command for a unicycle drive under a priority arbiter."""

    Params = GoalTaxisParams
    inputs: ClassVar = {
        "goal": In((2,), doc="the goal's position in the robot's frame [ahead, left] (m)"),
        "located": In((), np.bool_, optional=True, doc="a way-finder has located the goal (default: yes)"),
        "depth": In(("rays",), optional=True, doc="range readings / range (range_finder.depth): near ones "
                    "hand control to obstacle avoidance"),
    }
    outputs: ClassVar = {
        "command": Out((2,), doc="[forward speed (m/s), turn rate (rad/s)]"),
        "active": Out((), np.bool_, doc="the taxis wants control"),
    }
    example: ClassVar = {"params": {"clear": 0.4}, "inputs": {"goal": (2,), "located": (), "depth": (3,)}}

    def build(self, ctx) -> None:
        self._cmd = np.zeros((ctx.batch, 2))

    def step(self, x, ctx):
        p, out, active = self.params, self.out, ctx.active
        g = x["goal"]
        bearing = np.arctan2(g[:, 1], g[:, 0])
        cmd = self._cmd
        np.clip(p.gain * bearing, -p.max_turn, p.max_turn, out=cmd[:, 1])
        cmd[:, 0] = np.where(np.abs(bearing) < np.pi / 2, p.cruise, p.turn_speed)
        wants = np.ones(len(g), bool) if x.get("located") is None else x["located"].astype(bool)
        depth = x.get("depth")
        if depth is not None:
            wants = wants & (depth.min(axis=1) >= p.clear)
        np.copyto(out["command"], cmd, where=active[:, None])
        np.copyto(out["active"], wants, where=active)
        return out
