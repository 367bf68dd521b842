"""Associative search element (ASE) of Barto, Sutton & Anderson (1983, IEEE SMC 13:834–846).

The 1983 pole balancer's actor. With input features x (the one-hot BOXES code)
and weights w, the output and its learning are (the paper's eqs. 1–3, with the
ACE's internal reinforcement r̂ in place of r)

    y(t)     = f(Σ_i w_i x_i(t) + noise(t)),   f(s) = +1 if s ≥ 0 else −1,   noise ~ N(0, σ²)
    e_i(t+1) = δ e_i(t) + (1 − δ) y(t) x_i(t)
    w_i(t+1) = w_i(t) + α r̂(t) e_i(t)

r̂ comes in on ``error``: wire it from the ACE, a ``td_critic`` on the same
features (``error: critic.td_error``; the critic steps first, so at tick t it is
r̂(t) = r(t) + γ p(t) − p(t−1), judging the action of t−1). The ACE of 1983 is

    p(t) = Σ_i v_i x_i(t),   r̂(t) = r(t) + γ p(t) − p(t−1),
    v_i(t+1) = v_i(t) + β r̂(t) x̄_i(t),   x̄_i(t+1) = λ x̄_i(t) + (1 − λ) x_i(t)

(docs/literature.md, chapter 5: α = 1000, β = 0.5, γ = 0.95, δ = 0.9, λ = 0.8, r = −1 on
failure, p = 0 at failure). ``td_critic`` is that ACE with ``trace_kind: exponential,
gamma: 0.95, lam: 0.8, lr: 0.5``; with its default accumulating trace ē ← φ + γλ' ē
the same numbers need ``lam: 0.8/0.95, lr: 0.5 × (1 − 0.8) = 0.1``. σ (``noise``) defaults to 0.01,
a value that docs/literature.md does not list (the 1983 paper's σ is not available to
us), so it is to be checked against the paper. It decides the action only where w·x is near 0
(a box not yet visited: there it makes the push a coin flip, where without noise
f(0) = +1 always pushes right); with α = 1000 the weights of visited boxes soon
dwarf it.

The order within a tick (``order``)

``learn_then_act`` (default: the module contract and Sutton & Anderson's pole.c).
    At tick t: w ← w + α r̂(t) e, with e the trace whose newest term is
    (1 − δ) y(t−1) x(t−1) — exactly eq. 3's e(t); then act, y(t) = f(w·x(t) + noise);
    then e ← δ e + (1 − δ) y(t) x(t), which is eq. 3's e(t+1). The weights and
    traces follow eqs. 2–3 term for term; the one difference from the printed
    equations is that y(t) is formed from w(t+1), the weights that already hold
    r̂(t) — as pole.c does (its loop chooses y with the weights updated at the end
    of the previous pass).
``act_then_learn`` (the equations exactly as printed).
    At tick t: act first with w(t), then w ← w + α r̂(t) e(t), then e ← e(t+1).
    The action lags the newest reinforcement by one tick.

With ``ctx.deterministic`` (or ``noise: 0``) no noise is drawn: y = f(w·x).

``variant: logistic`` is pole.c's stochastic unit instead of the noisy threshold::

    p      = prob_push_right(s) = 1 / (1 + exp(−max(−50, min(s, 50)))),   s = w·x
    push   = 1 if uniform < p else 0                y = 2·push − 1
    e_i   += (1 − δ) (push − 0.5) x_i               (pole.c: e[box] += (1.0 − LAMBDAw) * (y − 0.5))

The eligibility is what pole.c computes, (push − ½) = y/2 — not the REINFORCE
score (push − p): pole.c centres the output at ½, not at its probability. (For
the (push − p) rule use ``bernoulli_actor`` with ``trace: δ`` and lr α(1 − δ).)
``noise`` is not used by this variant (its noise is the logistic draw), and
deterministic mode pushes right when p ≥ ½, i.e. s ≥ 0, as the threshold does.

``credit`` is the ASE's own correlation term differentiated by its input,
∂(c·s)/∂x = c w with c = y (threshold) or push − ½ (logistic) — the term whose
gradient in w is the eligibility increment, so a coder trained by it climbs the
same objective as the ASE (it is not ∂ln π/∂x: the threshold unit has none). It is
formed with the weights after this tick's update. tests/behaviours/learners/test_ase.py checks
the ASE and td_critic step for step against pole.c's learning loop.

Ports
    in:  features (n,), error () = r̂
    out: action () y ∈ {−1, +1}; push () ∈ {0, 1} (1 = right: wire it to a bang-bang force command
         that reads ≥ 0.5 as +force); weights (n,) w; credit (n,) c w
"""

from __future__ import annotations

from types import SimpleNamespace
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field

from animat.behaviours.fuzzy.seed import RuleInit
from animat.behaviours.learner import Learner, seed_field
from animat.dsl.schedules import Rate
from animat.module import In, Out, Params, module


class ASEParams(Params):
    lr: Rate = Field(1000.0, description="learning rate α (1983: 1000; may be a schedule)")
    trace: float = Field(0.9, ge=0.0, le=1.0, description="eligibility trace decay δ (1983: 0.9)")
    noise: float = Field(0.01, ge=0.0, description="sd σ of the gaussian noise added to w·x (threshold variant)")
    variant: Literal["threshold", "logistic"] = Field(
        "threshold", description="threshold: y = f(w·x + noise) (1983 paper); logistic: pole.c's "
        "P(right) = σ(clip(w·x, ±50)), eligibility (push − ½) x")
    order: Literal["learn_then_act", "act_then_learn"] = Field(
        "learn_then_act", description="learn_then_act: the action uses the weights that already hold the "
        "error of this tick (pole.c); act_then_learn: the 1983 equations as printed")
    initial: float = Field(0.0, description="initial weight of every feature")
    init: RuleInit = seed_field("initial")


@module("ase")
class ASE(Learner):
    """Barto, Sutton & Anderson's (1983) associative search element: thresholded w·x plus noise, eligibility traces."""

    Params = ASEParams
    inputs: ClassVar = {
        "features": In(("n",), doc="features x(t) (the one-hot BOXES code)"),
        "error": In((), doc="internal reinforcement r̂ judging the previous action (the ACE's td_error)"),
    }
    outputs: ClassVar = {
        "action": Out((), doc="y(t) ∈ {−1, +1}"),
        "push": Out((), doc="(y + 1)/2 ∈ {0, 1}: 1 pushes right (a force command ≥ 0.5)"),
        "activation": Out((), doc="s = w·x, the sum the threshold (or the logistic) acts on, before noise"),
        "weights": Out(("n",), doc="the weights w"),
        "credit": Out(("n",), doc="c w, c = y (threshold) or push − ½ (logistic): ∂(c w·x)/∂x"),
    }
    state: ClassVar = ("w", "trace", "has_prev")
    row_params: ClassVar = ("lr",)  # used only elementwise: one value per row works alike
    example: ClassVar = {"params": {"lr": 2.0, "trace": 0.5, "noise": 0.5},
                         "inputs": {"features": (4,), "error": ()}}

    def build(self, ctx) -> None:
        B, n = ctx.batch, ctx.dims["n"]
        self.w = self.out["weights"]  # the output port is the weight array itself
        self.seed_weights(self.w, self.params.initial)  # or w·x = the rules' Sugeno output (thesis 4.3)
        self.trace = np.zeros((B, n))
        self.has_prev = np.zeros(B, bool)
        self._s, self._lr, self._none = np.zeros(B), np.zeros(B), np.zeros(B)
        from .ase_kernels import act  # numba's import only once an ASE is built (not to validate)
        from .trace_update_kernels import learn

        self._kernels = SimpleNamespace(learn=learn, act=act)  # functions: a module cannot be deep-copied

    def check(self, dims):
        p = self.params
        out = super().check(dims)
        if p.variant == "logistic" and "noise" in p.model_fields_set:
            out.append("noise: not used by variant: logistic (its noise is the logistic draw)")
        return out

    def _learn(self, error: np.ndarray, ctx) -> None:
        """w ← w + α r̂ e on the active rows that have acted in this trial (eq. 2)."""
        self.rate("lr", ctx, self._lr)
        self._kernels.learn(self.w, self.trace, self._lr, error, ctx.active, self.has_prev)

    def step(self, x, ctx):
        x_t, out, active, p = x["features"], self.out, ctx.active, self.params
        first = p.order == "act_then_learn"
        if first:
            np.einsum("bi,bi->b", self.w, x_t, out=self._s)  # s = w(t)·x(t), before r̂(t)
        if ctx.learn:
            self._learn(x["error"], ctx)
        if not first:
            np.einsum("bi,bi->b", self.w, x_t, out=self._s)  # s = w·x(t) with r̂(t) already applied
        s, prob, draw = self._s, self._none, self._none
        if p.variant == "threshold":
            rule = 1 if p.noise > 0.0 and not ctx.deterministic else 0  # f(s + noise), f(s) = +1 if s ≥ 0
            if rule:
                draw = self.rng.normal(1, active)[:, 0]
        else:
            prob = 1.0 / (1.0 + np.exp(-np.clip(s, -50.0, 50.0)))  # pole.c's prob_push_right
            rule = 3 if ctx.deterministic else 2
            if rule == 2:
                draw = self.rng.uniform(1, active)[:, 0]
        # y, then e ← δ e + (1 − δ) c x(t) (eq. 3) and the outputs, on the active rows
        self._kernels.act(s, prob, draw, rule, p.noise, p.trace, 1.0 - p.trace, x_t, self.w, active, self.trace,
                          self.has_prev, out["action"], out["push"], out["activation"], out["credit"])
        return out
