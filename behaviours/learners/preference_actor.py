"""Preference actor: one weight per action per discrete context (thesis eq. 3.1).

In context x the actor chooses the action a with the largest w[x, a] + η_a,
η_a ~ N(0, noise²) (eq. 3.1), among the actions ``allowed`` (all when that input is
not connected). With ``ctx.deterministic`` it chooses the largest w[x, a], ties
broken at random. The eligibility of an action is 1 for the one chosen in its
context and 0 elsewhere; its trace decays by ``trace`` per tick (eqs. 2.3.13–14):

    ē(t) = e(t) + λ_a ē(t−1),      Δw = α · error(t+1) · ē(t)

where ``error`` is the critic's TD error (actor/critic) or r − b (reinforcement
comparison with a fixed baseline, the four-arm maze of section 3.1). As every
actor here, it first learns from the error that judges its previous action, then
chooses.

Ports
    in:  context () int, error (), allowed (actions,) bool [optional]
    out: action () int, choice (actions,) one-hot, preferences (contexts, actions) = w
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from pydantic import Field

from animat.behaviours.learner import Learner
from animat.dsl.schedules import Rate
from animat.module import In, Out, Params, module


class PreferenceActorParams(Params):
    actions: int = Field(ge=2, description="number of actions")
    contexts: int = Field(1, ge=1, description="number of discrete contexts (e.g. maze cells)")
    lr: Rate = Field(0.1, description="learning rate α (may be a schedule)")
    noise: float = Field(0.1, ge=0.0, description="sd of the gaussian noise added to each preference (eq. 3.1)")
    trace: float = Field(0.0, ge=0.0, le=1.0, description="decay λ of the eligibility trace")
    initial: float = Field(0.0, description="initial preference of every action")


@module("preference_actor")
class PreferenceActor(Learner):
    """Choose the action with the largest preference plus gaussian noise (thesis eq. 3.1)."""

    Params = PreferenceActorParams
    inputs: ClassVar = {
        "context": In((), np.int64, doc="the discrete context (state index)"),
        "error": In((), doc="reinforcement error judging the previous action"),
        "allowed": In(("actions",), np.bool_, optional=True, doc="which actions may be chosen"),
    }
    outputs: ClassVar = {
        "action": Out((), np.int64, "the action chosen"),
        "choice": Out(("actions",), np.float64, "one-hot code of the action chosen"),
        "preferences": Out(("contexts", "actions"), np.float64, "the weights w[x, a]"),
    }
    state: ClassVar = ("w", "trace", "has_prev")
    example: ClassVar = {"params": {"actions": 3, "contexts": 4, "trace": 0.5, "noise": 0.2},
                         "inputs": {"context": (), "error": (), "allowed": (3,)}}

    def dims(self, in_shapes):
        return {"actions": self.params.actions, "contexts": self.params.contexts}

    def build(self, ctx) -> None:
        B, p = ctx.batch, self.params
        self.w = self.out["preferences"]
        self.seed_weights(self.w, p.initial)
        self.trace = np.zeros((B, p.contexts, p.actions))
        self.has_prev = np.zeros(B, bool)
        self._rows = np.arange(B)
        self._eye = np.eye(p.actions)

    def step(self, x, ctx):
        p, out, active = self.params, self.out, ctx.active
        ctxt = np.clip(x["context"], 0, p.contexts - 1)
        if ctx.learn:
            live = active & self.has_prev
            lr = self.rate("lr", ctx)
            step = lr * x["error"] * live
            self.w += step[:, None, None] * self.trace
        # choose: largest preference + noise (or greedy with a random tie-break)
        pref = self.w[self._rows, ctxt]
        if ctx.deterministic:
            best = pref.max(axis=1, keepdims=True) if "allowed" not in x else \
                np.where(x["allowed"], pref, -np.inf).max(axis=1, keepdims=True)
            score = np.where(pref == best, self.rng.uniform(p.actions, active), -np.inf)
        else:
            score = pref + p.noise * self.rng.normal(p.actions, active)
        if "allowed" in x:
            score = np.where(x["allowed"], score, -np.inf)
        action = score.argmax(axis=1)
        np.copyto(out["action"], action, where=active)
        np.copyto(out["choice"], self._eye[action], where=active[:, None])
        # eligibility of the new choice
        decay = np.where(active, p.trace, 1.0)
        self.trace *= decay[:, None, None]
        rows = self._rows[active]
        self.trace[rows, ctxt[active], action[active]] += 1.0
        self.has_prev |= active
        return out
