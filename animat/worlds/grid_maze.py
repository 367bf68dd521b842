"""A maze of intersections drawn as a picture (thesis section 3.1, fig. 3.2).

Description
    Each token of ``layout`` is a cell (an intersection); neighbouring open cells
    are joined by paths. At each tick the agent takes one path: north, east, south
    or west (actions 0–3). ``A`` is the start, ``G`` a goal (entering it ends the
    trial), ``H`` a hazard (entering it is punished; the trial goes on), ``C`` a
    cliff (entering it is punished with ``rewards.cliff`` and sends the agent back
    to the start; counted as a ``hazard`` event: the cliff walk of Sutton & Barto
    2018, example 6.6), ``#`` a wall (no paths lead into it) and ``.`` an open cell::

        layout:
          - "A . . . . ."
          - ". . . H . ."
          - ". H . . . ."
          - ". . . . H ."
          - ". . H . . ."
          - ". . . . . G"

Commands
    ``action`` (int): 0 north, 1 east, 2 south, 3 west. A move along no path leaves
    the agent where it is (the ``allowed`` output tells which paths exist).

Outputs
    ============  ===========  ===============================================
    cell          int          row·cols + col of the current cell (the start after a cliff)
    onehot        (cells,)     one-hot code of ``cell``
    allowed       (4,) bool    which of N, E, S, W lead somewhere
    reward        float        ``rewards.goal`` / ``.hazard`` / ``.cliff`` on entering, else ``.step``
    done          bool         a goal was entered
    truncated     bool         ``limit`` transitions without reaching a goal
    goal, hazard, timeout      events of this tick (counted per trial)
    move_variance float        variance, over every path of the maze, of how often
                               it was taken so far in this trial (``count_moves``)
    ============  ===========  ===============================================
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator

from ..module import In, Out, Params, world
from .base import World

SYMBOLS = {".": "open", "A": "start", "G": "goal", "H": "hazard", "C": "cliff", "#": "wall"}
STEPS = ((-1, 0), (0, 1), (1, 0), (0, -1))  # N, E, S, W as (row, col)


class MazeRewards(BaseModel):
    model_config = ConfigDict(extra="forbid")
    goal: float = Field(1.0, description="reward for entering a goal")
    hazard: float = Field(-1.0, description="reward for entering a hazard")
    step: float = Field(0.0, description="reward for any other transition")
    cliff: float = Field(-100.0, description="reward for entering a cliff (which sends the agent to the start)")


class GridMazeParams(Params):
    layout: list[str] = Field(description="rows of cell symbols separated by spaces: A start, G goal, "
                              "H hazard, C cliff (back to the start), # wall, . open")
    rewards: MazeRewards = Field(default_factory=MazeRewards)
    limit: int | None = Field(None, ge=1, description="transitions per trial before a timeout")
    count_moves: bool = Field(False, description="publish move_variance (costs a little per tick)")

    @field_validator("layout")
    @classmethod
    def _picture(cls, rows: list[str]) -> list[str]:
        grid = [r.split() for r in rows]
        if not grid or not grid[0]:
            raise ValueError("layout needs at least one row of cells")
        if any(len(r) != len(grid[0]) for r in grid):
            raise ValueError(f"every row needs {len(grid[0])} cells (as the first)")
        bad = sorted({s for r in grid for s in r} - set(SYMBOLS))
        if bad:
            raise ValueError(f"unknown cell symbol {bad[0]!r}; use {' '.join(SYMBOLS)}")
        if sum(s == "A" for r in grid for s in r) != 1:
            raise ValueError("the layout needs exactly one start cell A")
        return rows


@world("grid_maze")
class GridMaze(World):
    """A grid of intersections with a start, goals, hazards and walls (thesis fig. 3.2)."""

    Params = GridMazeParams
    example: ClassVar = {"layout": ["A . H", ". . .", ". . G"], "limit": 20}
    inputs: ClassVar = {"action": In((), np.int64, doc="0 north, 1 east, 2 south, 3 west")}
    outputs: ClassVar = {
        "cell": Out((), np.int64, "current cell (row·cols + col)"),
        "onehot": Out(("cells",), np.float64, "one-hot code of the cell"),
        "allowed": Out((4,), np.bool_, "paths N, E, S, W exist"),
        "reward": Out((), np.float64, "reward of the last transition"),
        "done": Out((), np.bool_, "a goal was entered"),
        "truncated": Out((), np.bool_, "the transition limit was reached"),
        "goal": Out((), np.bool_, "entered a goal this tick"),
        "hazard": Out((), np.bool_, "entered a hazard this tick"),
        "timeout": Out((), np.bool_, "the limit was reached this tick"),
        "move_variance": Out((), np.float64, "variance of the per-path move counts in this trial"),
    }
    events: ClassVar = ("goal", "hazard", "timeout")
    capabilities: ClassVar = frozenset({"maze_policy"})
    state: ClassVar = ("pos", "t", "counts")

    def dims(self, in_shapes):
        grid = [r.split() for r in self.params.layout]
        return {"cells": len(grid) * len(grid[0])}

    def build(self, ctx) -> None:
        grid = [r.split() for r in self.params.layout]
        self.rows_, self.cols = len(grid), len(grid[0])
        kinds = np.array([s for r in grid for s in r])
        n = kinds.size
        self.next = np.full((n, 4), -1, np.int64)  # the cell each path leads to, -1 for none
        for i in range(n):
            r, c = divmod(i, self.cols)
            for a, (dr, dc) in enumerate(STEPS):
                rr, cc = r + dr, c + dc
                if kinds[i] != "#" and 0 <= rr < self.rows_ and 0 <= cc < self.cols and grid[rr][cc] != "#":
                    self.next[i, a] = rr * self.cols + cc
        self.kinds = kinds
        self.start = int(np.flatnonzero(kinds == "A")[0])
        self.is_goal, self.is_cliff = kinds == "G", kinds == "C"
        self.is_hazard = (kinds == "H") | self.is_cliff  # a fall from the cliff counts as a hazard event
        self._landing = np.where(self.is_cliff, self.start, np.arange(n))  # where entering a cell leaves the agent
        self.paths = self.next >= 0
        self._eye = np.eye(n)
        B = ctx.batch
        self.pos = np.full(B, self.start, np.int64)
        self.t = np.zeros(B, np.int64)
        self.counts = np.zeros((B, n, 4))
        self._rows = np.arange(B)

    def derive(self) -> None:
        r = self.params.rewards
        self._enter = np.where(self.is_goal, r.goal, np.where(self.is_cliff, r.cliff,
                                                              np.where(self.is_hazard, r.hazard, r.step)))

    def reset(self, mask: np.ndarray) -> None:
        self.pos[mask] = self.start
        self.t[mask] = 0
        self.counts[mask] = 0.0
        out = self.out
        out["reward"][mask] = 0.0
        for k in ("done", "truncated", "goal", "hazard", "timeout"):
            out[k][mask] = False
        out["move_variance"][mask] = 0.0
        self._publish(mask)

    def step(self, mask: np.ndarray) -> None:
        a = np.clip(self.cmd["action"], 0, 3)
        target = self.next[self.pos, a]
        moved = mask & (target >= 0)
        if self.params.count_moves:
            self.counts[self._rows[moved], self.pos[moved], a[moved]] += 1.0
        new = np.where(moved, target, self.pos)
        self.pos[mask] = self._landing[new][mask]
        self.t[mask] += 1
        out = self.out
        out["reward"][mask] = np.where(moved, self._enter[new], self.params.rewards.step)[mask]
        out["goal"][mask] = (moved & self.is_goal[new])[mask]
        out["hazard"][mask] = (moved & self.is_hazard[new])[mask]
        out["done"][mask] = out["goal"][mask]
        limit = self.params.limit
        cut = (self.t >= limit) & ~out["done"] if limit else np.zeros_like(mask)
        out["truncated"][mask] = cut[mask]
        out["timeout"][mask] = cut[mask]
        if self.params.count_moves:
            out["move_variance"][mask] = self.counts[mask][:, self.paths].var(axis=1)
        self._publish(mask)

    def _publish(self, mask: np.ndarray) -> None:
        pos, out = self.pos[mask], self.out
        out["cell"][mask] = pos
        out["onehot"][mask] = self._eye[pos]
        out["allowed"][mask] = self.paths[pos]
