"""TD(λ) critic: a linear predictor of the discounted return (thesis 2.3.5–2.3.11).

With features φ(t) and weights v, the prediction is V(t) = v·φ(t). At each tick
the critic forms the TD error with both predictions computed from the same
weights (eq. 2.3.8)

    e_TD(t+1) = r(t+1) + γ V(t|t+1) − V(t|t)        (V(t|t+1) = 0 at a terminal state)

and moves the weights along the activity trace (eqs. 2.3.10–2.3.11)

    Δv = α e_TD(t+1) ē(t),   ē(t) = φ(t) + γλ ē(t−1)

(Sutton's trace decays by λ; the thesis's Watkins form by γλ; they agree for γ = 1).
Traces accumulate; ``trace_kind: exponential`` gives instead the ACE's
ē(t+1) = λ ē(t) + (1 − λ) φ(t) of Barto, Sutton & Anderson (1983).
``update`` says when Δv is applied: every ``step`` (on-line), at the end of each
``trial``, or summed over a ``set`` of ``set_size`` trials (Sutton's repeated-presentation
experiment). With deferred updates the weights,
and so both predictions of eq. 2.3.8, stay fixed until the update is applied.

``initial_value`` is V0 for every feature, ``initial_values`` its exceptions
(thesis ch. 3: an optimistic V0 = 1 everywhere but the goal). With ``baseline: b``
the critic does not learn and predicts b: its error is Sutton's reinforcement
comparison r − b of an immediate task (thesis eq. 2.2.x and section 3.1).

Ports
    in:  features (n,), reward (), done () bool [optional: never terminal]
    out: value V(t+1|t+1), td_error e_TD(t+1), weights v (n,), update_size max|Δv| last applied
"""

from __future__ import annotations

from types import SimpleNamespace
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field

from animat.behaviours.fuzzy.seed import RuleInit
from animat.behaviours.learner import Learner, seed_field
from animat.dsl.schedules import Rate
from animat.module import In, Out, Params, module, per_row


class TDCriticParams(Params):
    gamma: float = Field(1.0, ge=0.0, le=1.0, description="discount factor γ")
    lam: float = Field(0.0, ge=0.0, le=1.0, description="trace decay λ")
    lr: Rate = Field(0.1, description="learning rate α (may be a schedule)")
    initial_value: float = Field(0.0, description="initial weight of every feature (V0 for one-hot states)")
    initial_values: dict[int, float] = Field(default_factory=dict,
                                             description="exceptions: feature index -> initial weight")
    baseline: float | None = Field(None, description="reinforcement comparison with a fixed baseline b: "
                                   "V ≡ b, no learning, so td_error = r − b at a terminal tick")
    update: Literal["step", "trial", "set"] = Field("step", description="when Δv is applied")
    trace_kind: Literal["accumulating", "exponential"] = Field(
        "accumulating", description="accumulating: ē = φ + γλ ē (Sutton 1988); exponential: ē = λ ē + (1 − λ) φ, "
        "the ACE of Barto, Sutton & Anderson 1983")
    set_size: int = Field(10, ge=1, description="trials per set when update: set")
    init: RuleInit = seed_field("initial_value")


@module("td_critic")
class TDCritic(Learner):
    """Linear TD(λ) prediction with accumulating traces (thesis eqs. 2.3.8, 2.3.10, 2.3.11)."""

    Params = TDCriticParams
    inputs: ClassVar = {
        "features": In(("n",), doc="feature vector φ(t)"),
        "reward": In((), doc="reward r(t)"),
        "done": In((), np.bool_, optional=True, doc="the current state is terminal"),
    }
    outputs: ClassVar = {
        "value": Out((), doc="V(t|t), the prediction for the current features"),
        "td_error": Out((), doc="e_TD(t), the TD error formed this tick"),
        "weights": Out(("n",), doc="the weight vector v"),
        "update_size": Out((), doc="largest |Δv| of the last applied update (inf before the first)", finite=False),
    }
    state: ClassVar = ("w", "trace", "pending", "prev_value", "has_prev", "trials_in_set")
    row_params: ClassVar = ("lr", "initial_value", "lam")  # elementwise uses only: one value per row works alike
    example: ClassVar = {"params": {"lam": 0.5, "lr": 0.1, "gamma": 0.9},
                         "inputs": {"features": (4,), "reward": (), "done": ()}}

    def build(self, ctx) -> None:
        B, n = ctx.batch, ctx.dims["n"]
        p = self.params
        self.w = self.out["weights"]  # the output port is the weight array itself
        self.seed_weights(self.w, p.initial_value, p.initial_values)  # or V(x) = the rules' Sugeno output
        self.trace = np.zeros((B, n))
        self.pending = np.zeros((B, n))
        self.prev_value = np.zeros(B)
        self.has_prev = np.zeros(B, bool)
        self.trials_in_set = np.zeros(B, np.int64)
        self.out["update_size"][:] = np.inf  # nothing applied yet: no stop criterion may fire
        # numba's import and the kernels' cached machine code only once a critic is built (not to validate)
        from . import td_critic_kernels as k

        # the functions, not the module, so that a critic can still be deep-copied or pickled
        self._kernels = SimpleNamespace(LEARN_NONE=k.LEARN_NONE, LEARN_STEP=k.LEARN_STEP, LEARN_DEFER=k.LEARN_DEFER,
                                        td_error_and_update=k.td_error_and_update,
                                        trace_and_outputs=k.trace_and_outputs, apply_pending=k.apply_pending)
        lam = np.broadcast_to(per_row(p.lam, 2), (B, 1))[:, 0]  # one number, or one per row
        accumulating = p.trace_kind == "accumulating"
        self._decay = np.ascontiguousarray(p.gamma * lam if accumulating else lam, dtype=np.float64)
        self._gain = np.ascontiguousarray(1.0 - lam if not accumulating else np.ones(B))
        # scratch buffers, so that a tick allocates nothing
        self._v, self._lr = np.zeros(B), np.zeros(B)
        self._never = np.zeros(B, bool)  # ``done`` when nothing is connected to it

    def check(self, dims):
        n = dims["n"]
        return [f"initial_values: feature {i} is outside 0..{n - 1}" for i in self.params.initial_values
                if not 0 <= i < n] + super().check(dims)

    def _predict(self, phi: np.ndarray) -> np.ndarray:
        """V = v·φ (or the fixed baseline); the kernels set it to 0 at a terminal state."""
        if self.params.baseline is not None:
            self._v[:] = self.params.baseline
        else:
            np.einsum("bi,bi->b", self.w, phi, out=self._v)
        return self._v

    def step(self, x, ctx):
        phi, done = x["features"], x.get("done")
        if done is None:
            done = self._never
        p, out, k = self.params, self.out, self._kernels
        v = self._predict(phi)  # V(t|t+1): the weights of time t
        if not ctx.learn or p.baseline is not None:
            mode = k.LEARN_NONE
        else:
            mode = k.LEARN_STEP if p.update == "step" else k.LEARN_DEFER
            self.rate("lr", ctx, self._lr)
        # e_TD(t+1) = r(t+1) + γV(t|t+1) − V(t|t) (eq. 2.3.8); Δv = α e_TD ē(t) (eq. 2.3.11)
        k.td_error_and_update(v, x["reward"], done, ctx.active, self.has_prev, self.prev_value, p.gamma,
                              self._lr, mode, self.trace, self.w, self.pending, out["td_error"],
                              out["update_size"])
        if mode == k.LEARN_STEP:
            v = self._predict(phi)  # V(t+1|t+1) with the new weights
        # ē(t+1) = φ(t+1) + γλ ē(t) (eq. 2.3.10); a terminal state leaves no trace
        k.trace_and_outputs(v, phi, done, ctx.active, self._decay, self._gain, self.trace,
                            self.prev_value, self.has_prev, out["value"])
        return out

    def end_trial(self, mask: np.ndarray, ctx) -> None:
        p = self.params
        if p.update == "step" or not ctx.learn:
            return
        self._kernels.apply_pending(mask, p.set_size if p.update == "set" else 0, self.trials_in_set, self.pending,
                                    self.w, self.out["update_size"])
