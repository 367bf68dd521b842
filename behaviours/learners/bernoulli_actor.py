"""Bernoulli logistic output unit trained by REINFORCE (thesis section 2.2.2; Williams 1992).

With features φ and weights w the unit fires (y = 1) with probability
p = σ(s), s = w·φ. Its eligibility is ∂ln π(y)/∂w = (y − p) φ, kept as a trace
that decays by ``trace`` per tick, and the weights climb the reinforcement:

    Δw = α · error(t+1) · ē(t),      ē(t) = (y(t) − p(t)) φ(t) + λ ē(t−1)

It also outputs its ``credit``, ∂ln π(y)/∂φ = (y − p) w, the gradient a coder
upstream needs (``prev(actor.credit)``) to adapt its features (thesis eqs.
4.3.1–4.3.12: with this credit a GBF coder's β_i = e φ_i (credit_i − credit·φ) is
e (y − p)(w_i − s) φ_i, eq. 4.3.10). With ``ctx.deterministic`` it emits the most
likely output, y = [p ≥ 0.5].

Ports
    in:  features (n,), error ()
    out: action () (0 or 1), p (), credit (n,)
"""

from __future__ import annotations

from types import SimpleNamespace
from typing import ClassVar

import numpy as np
from pydantic import Field

from animat.behaviours.fuzzy.seed import RuleInit
from animat.behaviours.learner import Learner, seed_field
from animat.dsl.schedules import Rate
from animat.module import In, Out, Params, module


class BernoulliActorParams(Params):
    lr: Rate = Field(0.1, description="learning rate α (may be a schedule)")
    trace: float = Field(0.0, ge=0.0, le=1.0, description="eligibility trace decay λ")
    initial: float = Field(0.0, description="initial weight of every feature")
    init: RuleInit = seed_field("initial", note=", logits of P(y = 1)")


@module("bernoulli_actor")
class BernoulliActor(Learner):
    """Stochastic binary output p = σ(w·φ), REINFORCE, and the credit ∂ln π/∂φ for its coder."""

    Params = BernoulliActorParams
    inputs: ClassVar = {
        "features": In(("n",), doc="features φ(t)"),
        "error": In((), doc="reinforcement error judging the previous action"),
    }
    outputs: ClassVar = {
        "action": Out((), doc="y(t) ∈ {0, 1}"),
        "p": Out((), doc="P(y = 1) = σ(w·φ)"),
        "credit": Out(("n",), doc="∂ln π(y)/∂φ = (y − p) w"),
        "weights": Out(("n",), doc="the weights w"),
    }
    state: ClassVar = ("w", "trace", "has_prev")
    row_params: ClassVar = ("lr",)  # used only elementwise: one value per row works alike
    example: ClassVar = {"params": {"lr": 0.3, "trace": 0.5}, "inputs": {"features": (3,), "error": ()}}

    def build(self, ctx) -> None:
        B, n = ctx.batch, ctx.dims["n"]
        self.w = self.out["weights"]
        self.seed_weights(self.w, self.params.initial)  # or s = w·φ = the rules' Sugeno output (thesis 4.3)
        self.trace = np.zeros((B, n))
        self.has_prev = np.zeros(B, bool)
        self._lr, self._none, self._e = np.zeros(B), np.zeros(B), np.zeros(B)
        from .bernoulli_actor_kernels import act  # numba's import only once a unit is built (not to validate)
        from .trace_update_kernels import learn

        self._kernels = SimpleNamespace(learn=learn, act=act)  # functions: a module cannot be deep-copied

    def step(self, x, ctx):
        phi, out, active = x["features"], self.out, ctx.active
        if ctx.learn:
            self.rate("lr", ctx, self._lr)
            self._kernels.learn(self.w, self.trace, self._lr, x["error"], active, self.has_prev)
        e = np.einsum("bi,bi->b", self.w, phi, out=self._e)
        np.negative(e, out=e)
        np.exp(e, out=e)  # p = σ(w·φ) = 1 / (1 + e), in the kernel
        stochastic = not ctx.deterministic
        draw = self.rng.uniform(1, active)[:, 0] if stochastic else self._none
        # y ~ Bernoulli(p); ē ← λ ē + (y − p) φ; the outputs and credit (y − p) w, in the active rows
        self._kernels.act(e, draw, stochastic, self.params.trace, phi, self.w, active, self.trace, self.has_prev,
                          out["action"], out["p"], out["credit"])
        return out
