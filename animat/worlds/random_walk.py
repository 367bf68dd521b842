"""Sutton's bounded random walk (Sutton 1988; thesis section 2.3).

Description
    A chain of ``states`` non-terminal states between two terminal ones
    (A B C D E F G for ``states: 5``). Each walk starts in the middle and moves
    left or right with probability 1/2 until it reaches an end. The walk takes no
    commands: it is a prediction task.

Outputs
    ========  =====  ======================================================
    state     int    index of the non-terminal state (0..states-1); -1 at an end
    position  int    0..states+1 along the chain (0 and states+1 are the ends)
    reward    float  ``right`` on reaching the right end, ``left`` on the left, else 0
    done      bool   at an end
    ideal     float  (states,) ideal predictions: left + (right-left) i/(states+1)
    ========  =====  ======================================================

Training sets
    With ``training_set: K`` every run draws K walks once, at build, from its own
    stream, and presents them in order, again and again (Sutton's repeated
    presentation); trial n shows walk n mod K. Without it every trial is a fresh walk.
"""

from __future__ import annotations

from types import SimpleNamespace
from typing import ClassVar

import numpy as np
from pydantic import Field

from ..module import Out, Params, world
from .base import World


class RandomWalkParams(Params):
    states: int = Field(5, ge=1, le=1001, description="number of non-terminal states")
    left: float = Field(0.0, description="outcome (reward) at the left end")
    right: float = Field(1.0, description="outcome (reward) at the right end")
    training_set: int | None = Field(None, ge=1, description="walks per fixed training set, or none")
    max_walk: int = Field(100_000, ge=1, description="cap on the length of a pre-drawn walk")


@world("random_walk")
class RandomWalk(World):
    """Sutton's bounded random walk: a prediction task (Sutton 1988, thesis section 2.3)."""

    Params = RandomWalkParams
    outputs: ClassVar = {
        "state": Out((), np.int64, "non-terminal state index, -1 at an end"),
        "position": Out((), np.int64, "position 0..states+1"),
        "reward": Out((), np.float64, "outcome on reaching an end"),
        "done": Out((), np.bool_, "an end was reached"),
        "ideal": Out(("states",), np.float64, "ideal predictions of the non-terminal states"),
    }
    state: ClassVar = ("pos", "walk", "t")

    def dims(self, in_shapes):
        return {"states": self.params.states}

    def build(self, ctx) -> None:
        p, B = self.params, ctx.batch
        self.pos = np.zeros(B, np.int64)
        self.walk = np.zeros(B, np.int64)  # which walk of the training set the trial shows
        self.t = np.zeros(B, np.int64)  # transitions within the trial
        self._compiled = None
        self._no_draw, self._no_moves = np.zeros(B, np.int64), np.zeros((B, 1, 1), np.int64)
        self.moves = None
        if p.training_set:
            walks = [[self._draw_walk(self.rng.generator(b)) for _ in range(p.training_set)] for b in range(B)]
            longest = max(len(w) for row in walks for w in row)
            # one zero column past the longest walk, so every row can be gathered every tick
            self.moves = np.zeros((B, p.training_set, longest + 1), np.int64)
            for b, row in enumerate(walks):
                for k, w in enumerate(row):
                    self.moves[b, k, : len(w)] = w
            self.walk[:] = -1  # the first reset advances to walk 0

    def derive(self) -> None:
        """What each position publishes: outputs are functions of the position alone."""
        p = self.params
        pos = np.arange(p.states + 2)
        end = (pos == 0) | (pos == p.states + 1)
        self._state_of = np.where(end, -1, pos - 1)
        self._done_of = end
        self._reward_of = np.where(pos == 0, p.left, np.where(pos == p.states + 1, p.right, 0.0))
        self.out["ideal"][:] = p.left + (p.right - p.left) * np.arange(1, p.states + 1) / (p.states + 1)

    def _draw_walk(self, gen: np.random.Generator) -> np.ndarray:
        n, mid = self.params.states, (self.params.states + 1) // 2
        moves = np.empty(0, np.int64)
        while True:
            steps = np.where(gen.random(64) < 0.5, -1, 1)
            path = mid + np.cumsum(np.concatenate([moves, steps]))
            ends = np.flatnonzero((path <= 0) | (path >= n + 1))
            moves = np.concatenate([moves, steps])
            if ends.size:
                return moves[: ends[0] + 1]
            if moves.size >= self.params.max_walk:
                raise RuntimeError("random walk exceeded max_walk")

    def reset(self, mask: np.ndarray) -> None:
        k = self._kernels()
        k.reset(mask, (self.params.states + 1) // 2, self.params.training_set if self.moves is not None else 0,
                self.pos, self.t, self.walk)
        self._publish()

    def step(self, mask: np.ndarray) -> None:
        k = self._kernels()
        if self.moves is not None:
            k.step(self.moves, self._no_draw, True, self.walk, self.t, self.pos, mask)
        else:
            drawn = np.where(self.rng.uniform(1, mask)[:, 0] < 0.5, -1, 1)
            k.step(self._no_moves, drawn, False, self.walk, self.t, self.pos, mask)
        self._publish()

    def _publish(self) -> None:
        out = self.out
        self._kernels().publish(self.pos, self._state_of, self._done_of, self._reward_of, out["state"],
                                out["position"], out["done"], out["reward"])

    def _kernels(self):
        """The compiled transitions (numba's import on the first tick, not to validate)."""
        if self._compiled is None:
            from . import random_walk_kernels as k

            self._compiled = SimpleNamespace(step=k.step, reset=k.reset, publish=k.publish)  # deep-copyable
        return self._compiled
