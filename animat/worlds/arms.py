"""N-armed choice: the four-arm maze of thesis fig. 3.1, an immediate task.

Description
    Each trial the agent chooses one arm and receives that arm's reward (fixed, or
    with gaussian noise of sd ``noise``); the trial then ends.

Commands
    ``action`` (int): the arm, 0..arms−1 (the four-arm maze: N, S, E, W).

Outputs
    ========  ==========  ============================================
    context   int         always 0 (a single context)
    reward    float       the chosen arm's reward
    done      bool        after the choice
    chosen    (arms,)     one-hot code of the arm chosen this trial
    ========  ==========  ============================================
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from pydantic import Field

from ..module import In, Out, Params, world
from .base import World


class ArmsParams(Params):
    rewards: list[float] = Field(min_length=2, description="reward of each arm")
    noise: float = Field(0.0, ge=0.0, description="sd of gaussian noise added to a reward")


@world("arms")
class Arms(World):
    """Choose one of N arms; the reward is the arm's (thesis fig. 3.1)."""

    Params = ArmsParams
    example: ClassVar = {"rewards": [0.0, 0.2, 0.4, 0.6]}
    inputs: ClassVar = {"action": In((), np.int64, doc="the arm chosen")}
    outputs: ClassVar = {
        "context": Out((), np.int64, "always 0"),
        "reward": Out((), np.float64, "the chosen arm's reward"),
        "done": Out((), np.bool_, "the choice was made"),
        "chosen": Out(("arms",), np.float64, "one-hot code of the chosen arm"),
    }

    def dims(self, in_shapes):
        return {"arms": len(self.params.rewards)}

    def build(self, ctx) -> None:
        self._eye = np.eye(len(self.params.rewards))

    def derive(self) -> None:
        self._r = np.array(self.params.rewards)

    def reset(self, mask: np.ndarray) -> None:
        out = self.out
        out["reward"][mask] = 0.0
        out["done"][mask] = False
        out["chosen"][mask] = 0.0

    def step(self, mask: np.ndarray) -> None:
        arm = np.clip(self.cmd["action"], 0, len(self._r) - 1)
        r = self._r[arm]
        if self.params.noise:
            r = r + self.params.noise * self.rng.normal(1, mask)[:, 0]
        out = self.out
        out["reward"][mask] = r[mask]
        out["done"][mask] = True
        out["chosen"][mask] = self._eye[arm[mask]]
