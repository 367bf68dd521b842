"""Gaussian action unit with learned mean and standard deviation (Williams 1992; thesis 3.2, docs/literature.md ch. 3).

Williams (1992, Machine Learning 8:229–256) gives, for an action y drawn from a
Gaussian N(μ, σ²), the REINFORCE eligibilities ∂ln π/∂μ = (y − μ)/σ² and
∂ln π/∂σ = ((y − μ)² − σ²)/σ³. Scaled by σ² (his recommended step sizes
α ∝ σ²) they give the rules the thesis uses for adaptive exploration
(section 3.2, fig. 3.6; docs/literature.md chapter 3)

    Δμ = α_μ (e − b) (y − μ)
    Δσ = α_σ (e − b) ((y − μ)² − σ²) / σ

with e the reinforcement error judging y (a TD error, or r − r̄ of
reinforcement comparison) and b ≥ 0 Williams' permanent negative bias, which
penalises every action that does no better than expected and so keeps the unit
exploring. σ widens when the mean sits in a trough of the reward landscape and
narrows on a peak.

Parameterisation (vector actions y ∈ R^A, context φ ∈ R^n, one unit per
action dimension):

    μ_a = Σ_i W[a, i] φ_i          σ_a = clip(Σ_i S[a, i] φ_i, σ_min, σ_max)

W starts at ``initial_mean`` and S at ``sigma.init`` on every feature, so that
μ = initial_mean and σ = sigma.init exactly for any code with Σφ = 1 (a constant
[1] for a context-free unit, a one-hot code, a normalised RBF/GBF code); for an
unnormalised code they start at initial_mean·Σφ and init·Σφ. The rules reach
the weights through φ, with eligibility traces that decay by λ (``trace``)

    ē_μ(t) = (y(t) − μ(t)) φ(t) + λ ē_μ(t−1)                          (A, n)
    ē_σ(t) = ((y(t) − μ(t))² − σ(t)²) / σ(t) · φ(t) + λ ē_σ(t−1)       (A, n)
    ΔW = α_μ (e(t+1) − b) ē_μ(t)      ΔS = α_σ (e(t+1) − b) ē_σ(t)

After every update each weight of S is clipped to [σ_min, σ_max]; for a
non-negative code with Σφ = 1 the σ it gives is then a convex combination of
weights in range, and the clip of σ itself (always applied when σ is formed)
only matters for other codes. Keeping S in range stops a weight drifting past
a bound, where σ could not follow it and would be slow to come back.

Timing (see :mod:`animat.scheduler`): at tick t+1 the unit first learns from
``error`` = e(t+1), which judges y(t), with the traces left by tick t (nothing is
learned at the first tick of a trial), then forms μ(t+1), σ(t+1) with the new
weights and samples y(t+1) = μ + σ·N(0, 1), one normal per action dimension per
active row. With ``ctx.deterministic`` it emits y = μ and draws nothing (σ's
eligibility is then −σ φ: learning in a deterministic phase shrinks σ). With
``ctx.learn`` false W and S do not change (the traces still follow the actions,
as td_critic's do). Rows outside ``ctx.active`` never change.

``credit`` is ∂ln π(y)/∂φ through the mean only, for the action just emitted:

    credit_i = Σ_a W[a, i] (y_a − μ_a) / σ_a²

the direction in which moving the features would make y more likely (Williams'
back-propagated eligibility). A coder that adapts its features by reinforcement
(e.g. a GBF layer, thesis 4.3) reads it as ``prev(actor.credit)`` together with
the error of the next tick, which judges the same action; it ignores the path
through σ.

Ports
    in:  features φ (n,), error e () — the reinforcement error judging the previous action
    out: action y (A,), mu μ (A,), sigma σ (A,), credit ∂ln π/∂φ through μ (n,)
"""

from __future__ import annotations

from types import SimpleNamespace
from typing import ClassVar

import numpy as np
from pydantic import Field, model_validator

from animat.behaviours.fuzzy.seed import RuleInit
from animat.behaviours.learner import Learner, seed_field
from animat.dsl.schedules import Rate
from animat.module import In, Out, Params, StepContext, module


class GaussianSigmaParams(Params):
    init: float = Field(0.5, gt=0.0, description="initial standard deviation σ (for a code with Σφ = 1)")
    min: float = Field(0.01, gt=0.0, description="lower bound on σ (and on every σ weight)")
    max: float = Field(5.0, gt=0.0, description="upper bound on σ (and on every σ weight)")
    learn: bool = Field(True, description="adapt σ (false: σ stays at init)")

    @model_validator(mode="after")
    def _ordered(self) -> GaussianSigmaParams:
        if not self.min <= self.init <= self.max:
            raise ValueError(f"need min <= init <= max, got min={self.min}, init={self.init}, max={self.max}")
        return self


class GaussianActorParams(Params):
    actions: int = Field(1, ge=1, description="action dimension A (one Gaussian unit per dimension)")
    lr_mean: Rate = Field(0.1, description="learning rate α_μ of the mean weights (may be a schedule)")
    lr_sigma: Rate = Field(0.05, description="learning rate α_σ of the standard-deviation weights (may be a schedule)")
    sigma: GaussianSigmaParams = Field(default_factory=GaussianSigmaParams,
                                       description="standard deviation σ: init, bounds, learn")
    initial_mean: float = Field(0.0, description="initial weight of every feature in the mean")
    trace: float = Field(0.0, ge=0.0, le=1.0, description="eligibility trace decay λ")
    bias: float = Field(0.0, ge=0.0, description="Williams' permanent negative bias b: the error used is e − b")
    init: RuleInit = seed_field("initial_mean", weights="the mean weights W", output="[one NAME per action]")


@module("gaussian_actor")
class GaussianActor(Learner):
    """Williams' Gaussian unit: REINFORCE on a learned mean and standard deviation (thesis 3.2)."""

    Params = GaussianActorParams
    inputs: ClassVar = {
        "features": In(("n",), doc="context φ(t) (e.g. a constant [1.0] for a context-free unit)"),
        "error": In((), doc="reinforcement error e(t) judging the previous action (TD error, or r − b)"),
    }
    outputs: ClassVar = {
        "action": Out(("actions",), doc="y(t) = μ + σ·N(0, 1), or μ when deterministic"),
        "mu": Out(("actions",), doc="the mean μ(t) = W φ(t)"),
        "sigma": Out(("actions",), doc="the standard deviation σ(t) = clip(S φ(t))"),
        "credit": Out(("n",), doc="∂ln π(y)/∂φ through the mean: Σ_a W[a,:] (y_a − μ_a)/σ_a²"),
    }
    state: ClassVar = ("w", "s", "trace_mu", "trace_sigma", "has_prev")
    per_trial: ClassVar = ("trace_mu", "trace_sigma", "has_prev")
    example: ClassVar = {"params": {"actions": 2, "lr_mean": 0.1, "lr_sigma": 0.05, "trace": 0.5, "bias": 0.01,
                                    "sigma": {"init": 0.5, "min": 0.1, "max": 2.0}},
                         "inputs": {"features": (3,), "error": ()}}

    def dims(self, in_shapes):
        return {"actions": self.params.actions}

    @property
    def seed_rows(self) -> int:
        return self.params.actions  # one rule output per action dimension

    def build(self, ctx) -> None:
        B, n, A = ctx.batch, ctx.dims["n"], self.params.actions
        p = self.params
        self.w = np.empty((B, A, n))  # mean weights W
        self.seed_weights(self.w, p.initial_mean)  # or μ = Wφ = the rules' Sugeno output (thesis 4.3)
        self.s = np.full((B, A, n), p.sigma.init)  # standard-deviation weights S
        self.trace_mu = np.zeros((B, A, n))  # ē_μ
        self.trace_sigma = np.zeros((B, A, n))  # ē_σ
        self.has_prev = np.zeros(B, bool)
        # scratch buffers, so that a tick allocates little
        self._mu, self._sig, self._d = np.zeros((B, A)), np.zeros((B, A)), np.zeros((B, A))
        self._credit = np.zeros((B, n))
        self._lr_mean, self._lr_sigma = np.zeros(B), np.zeros(B)
        from . import gaussian_actor_kernels as k  # numba's import only once a unit is built (not to validate)

        self._kernels = SimpleNamespace(learn=k.learn, act=k.act)  # functions: a module cannot be deep-copied

    def _learn(self, e: np.ndarray, ctx: StepContext) -> None:
        """W += α_μ (e − b) ē_μ,  S += α_σ (e − b) ē_σ, in the active rows that acted last tick."""
        p = self.params
        self.rate("lr_mean", ctx, self._lr_mean)
        if p.sigma.learn:
            self.rate("lr_sigma", ctx, self._lr_sigma)
        self._kernels.learn(self.w, self.s, self.trace_mu, self.trace_sigma, e, p.bias, self._lr_mean,
                            self._lr_sigma, p.sigma.learn, p.sigma.min, p.sigma.max, ctx.active, self.has_prev)

    def step(self, x, ctx):
        phi, p, out, active = x["features"], self.params, self.out, ctx.active
        if ctx.learn:
            self._learn(x["error"], ctx)
        # act with the (new) weights: μ = W φ, σ = clip(S φ)
        mu = np.einsum("ban,bn->ba", self.w, phi, out=self._mu)
        sig = np.einsum("ban,bn->ba", self.s, phi, out=self._sig)
        stochastic = not ctx.deterministic
        draw = self.rng.normal(p.actions, mask=active) if stochastic else self._d  # rows outside active draw nothing
        # y = μ + σ·N(0, 1), the outputs, the eligibilities of y accumulated into the traces, d = (y − μ)/σ²
        self._kernels.act(mu, sig, draw, stochastic, p.sigma.min, p.sigma.max, p.trace, phi, active, self.trace_mu,
                          self.trace_sigma, self._d, out["mu"], out["sigma"], out["action"])
        # credit = Σ_a W[a, :] (y_a − μ_a)/σ_a²
        if np.count_nonzero(active) == len(active):
            np.einsum("ban,ba->bn", self.w, self._d, out=out["credit"])
        else:
            np.einsum("ban,ba->bn", self.w, self._d, out=self._credit)
            np.copyto(out["credit"], self._credit, where=active[:, None])
        self.has_prev |= active
        return out
