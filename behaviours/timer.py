"""``timer``: which part of a trial the robot is in, by the tick count.

A trial with two legs — an outbound excursion driven by one behaviour, then a task driven by another —
needs a switch a priority arbiter can read: ``before`` is true for the first ``ticks`` ticks of every
trial, ``after`` from then on. Nothing is learned and nothing is random.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from pydantic import Field

from animat.module import Module, Out, Params


class TimerParams(Params):
    ticks: int = Field(ge=0, description="length of the first leg (ticks of every trial)")


class Timer(Module):
    """``before`` = (tick < ticks), ``after`` = not before, ``tick`` the trial's tick count (0 at its start)."""

    Params = TimerParams
    outputs: ClassVar = {
        "before": Out((), np.bool_, doc="the trial is in its first ticks ticks"),
        "after": Out((), np.bool_, doc="the first leg is over"),
        "tick": Out((), np.int64, doc="ticks since the trial began (0 on its first)"),
    }
    state: ClassVar = ("t",)
    example: ClassVar = {"params": {"ticks": 3}, "inputs": {}}

    def build(self, ctx) -> None:
        self.t = np.zeros(ctx.batch, np.int64)

    def reset(self, mask: np.ndarray) -> None:
        self.t[mask] = 0

    def step(self, x, ctx):
        out, active = self.out, ctx.active
        np.copyto(out["tick"], self.t, where=active)
        np.copyto(out["before"], self.t < self.params.ticks, where=active)
        np.copyto(out["after"], self.t >= self.params.ticks, where=active)
        self.t += active
        return out
