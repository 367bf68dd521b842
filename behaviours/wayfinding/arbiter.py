"""``wayfinding_arbiter``: several partial spatial models, combined at run time (thesis ch. 1 and 8).

The thesis's heterarchy keeps several partial models of space — landmark frames, topological routes,
path integration — and lets an arbiter choose among their proposals at run time instead of merging them
into one global map. Each way-finder here proposes an egocentric goal vector ``goal_i`` = [ahead, left]
(m), whether it has one (``located_i``) and a confidence c_i in [0, 1] (its own estimate of how far it
is to be trusted: each way-finder's docstring says how it is computed).

The rule is a param (ours, documented here; the thesis names the arbiter, not its rule):

- ``rule: max`` (default): the located proposal with the largest confidence drives, ties going to the
  lower index (so list the models from the most to the least trusted). ``winner`` is its index.
- ``rule: weighted``: the confidence-weighted mean of the located proposals' vectors,
  Σ c_i g_i / Σ c_i; ``winner`` is the index of the largest weight.
- ``rule: consensus`` (ours): cross-schema consistency, so that one schema whose cue has failed cannot
  out-bid the others by its own confidence. Proposals i and j *agree* when their bearings differ by at
  most ``agree_angle`` or both vectors are shorter than ``near`` (m); the bearing, not the point, because
  a route proposes its next place, not the goal. Each located proposal's support is
  s_i = Σ_j c_j [i agrees with j] (itself included), and the proposal of the largest support drives (ties to
  the larger own confidence, then to the lower index). A schema that is wrong and confident (a home
  vector after passive transport) is outvoted when the other two agree; with one proposal, or none
  agreeing, it is ``max``. It assumes the schemata fail independently: two that share a cue (frames and
  routes both read landmarks) can outvote a third that is right.

A proposal whose confidence is below ``threshold`` counts as not located. With no proposal left the
arbiter reports ``located`` false, ``winner`` 0 and a zero vector: the behaviour below it (local
navigation, a wander) keeps the body moving until a model has an estimate.
"""

from __future__ import annotations

from typing import ClassVar, Literal

import numpy as np
from pydantic import Field

from animat.module import In, Module, Out, Params

SLOTS = 4  # way-finders an arbiter takes


class WayfindingArbiterParams(Params):
    rule: Literal["max", "weighted", "consensus"] = Field(
        "max", description="max: the most confident located model drives; weighted: the confidence-weighted "
        "mean of their vectors; consensus: the model the others' confidence agrees with most (module docstring)")
    agree_angle: float = Field(45.0, gt=0.0, le=180.0, description="consensus: two proposals agree when their "
                               "bearings differ by at most this (degrees)")
    near: float = Field(0.5, ge=0.0, description="consensus: two proposals both shorter than this (m) agree "
                        "whatever their bearings (at the goal, bearings say nothing)")
    threshold: float = Field(0.0, ge=0.0, le=1.0, description="a proposal less confident than this is ignored")


class WayfindingArbiter(Module):
    """The goal vector of the most confident located way-finder (or their confidence-weighted mean), and
    which model drove each tick (thesis ch. 8's heterarchy of partial models)."""

    Params = WayfindingArbiterParams
    inputs: ClassVar = {
        **{f"goal_{i}": In((2,), optional=i > 1, doc=f"way-finder {i}'s goal vector [ahead, left] (m)")
           for i in range(1, SLOTS + 1)},
        **{f"located_{i}": In((), np.bool_, optional=True, doc=f"way-finder {i} has an estimate (default: yes)")
           for i in range(1, SLOTS + 1)},
        **{f"confidence_{i}": In((), optional=True, doc=f"way-finder {i}'s confidence in [0, 1] (default 1)")
           for i in range(1, SLOTS + 1)},
    }
    outputs: ClassVar = {
        "goal": Out((2,), doc="the chosen goal vector [ahead, left] (m); zeros when none is located"),
        "bearing": Out((), doc="its bearing (rad, anticlockwise from ahead)"),
        "distance": Out((), doc="its length (m)"),
        "located": Out((), np.bool_, doc="some way-finder has an estimate"),
        "confidence": Out((), doc="the driving model's confidence (weighted: the largest); 0 when none"),
        "winner": Out((), np.int64, doc="the model that drove this tick (1-based; 0 for none)"),
    }
    example: ClassVar = {"params": {"rule": "weighted"},
                         "inputs": {"goal_1": (2,), "located_1": (), "confidence_1": (), "goal_2": (2,)}}

    def check_inputs(self, connected):
        problems = []
        for i in range(1, SLOTS + 1):
            for extra in (f"located_{i}", f"confidence_{i}"):
                if extra in connected and f"goal_{i}" not in connected:
                    problems.append(f"{extra}: connected without goal_{i}")
        return problems

    def build(self, ctx) -> None:
        B = ctx.batch
        self._slots = [i for i in range(1, SLOTS + 1) if f"goal_{i}" in ctx.in_shapes]
        K = len(self._slots)
        self._c = np.zeros((B, K))
        self._g = np.zeros((B, K, 2))
        self._goal = np.zeros((B, 2))

    def step(self, x, ctx):
        p, out, active = self.params, self.out, ctx.active
        c, g = self._c, self._g
        for k, i in enumerate(self._slots):
            g[:, k] = x[f"goal_{i}"]
            conf = x.get(f"confidence_{i}")
            c[:, k] = 1.0 if conf is None else conf
            loc = x.get(f"located_{i}")
            if loc is not None:
                c[:, k] *= loc
        c[c < p.threshold] = 0.0
        c[c <= 0.0] = 0.0  # a located model of confidence 0 carries no weight
        if p.rule == "consensus":
            best = self._consensus(c, g)
        else:
            best = np.argmax(c, axis=1)  # the first of equal confidences: the lower index
        top = c[np.arange(len(c)), best]
        located = top > 0.0
        if p.rule != "weighted":
            goal = g[np.arange(len(g)), best]
        else:
            total = c.sum(axis=1)
            goal = np.einsum("bk,bkd->bd", c, g) / np.where(total > 0.0, total, 1.0)[:, None]
        goal = np.where(located[:, None], goal, 0.0)
        winner = np.where(located, np.asarray(self._slots)[best], 0)
        m = active[:, None]
        np.copyto(out["goal"], goal, where=m)
        np.copyto(out["bearing"], np.arctan2(goal[:, 1], goal[:, 0]), where=active)
        np.copyto(out["distance"], np.hypot(goal[:, 0], goal[:, 1]), where=active)
        np.copyto(out["located"], located, where=active)
        np.copyto(out["confidence"], np.where(located, top, 0.0), where=active)
        np.copyto(out["winner"], winner, where=active)
        return out

    def _consensus(self, c: np.ndarray, g: np.ndarray) -> np.ndarray:
        """Per row, the index of the located proposal of the largest support Σ_j c_j [agree(i, j)]."""
        p = self.params
        bearing = np.arctan2(g[..., 1], g[..., 0])
        diff = np.abs(np.angle(np.exp(1j * (bearing[:, :, None] - bearing[:, None, :]))))
        short = np.hypot(g[..., 0], g[..., 1]) < p.near
        agree = (diff <= np.radians(p.agree_angle)) | (short[:, :, None] & short[:, None, :])
        support = np.einsum("bij,bj->bi", agree, c)
        support = np.where(c > 0.0, support, -1.0)
        # the largest support, then the larger own confidence, then (argmax) the lower index
        tied = support >= support.max(axis=1, keepdims=True)
        return np.argmax(np.where(tied, c, -1.0), axis=1)
