"""A hidden layer trained by its consumer's credit: Anderson's (1989) two-layer networks as a coder.

One layer of ``units`` hidden units (Anderson 1989, IEEE Control Systems 9(3):31–37:
5 each for the action and the evaluation network; docs/literature.md chapter 5)

    h = σ(W x + b)        σ the logistic 1/(1 + e^−a) (``activation: sigmoid``) or tanh
    φ = (h, 1)            with ``bias_feature: true`` (the default): a constant last feature, so
                          a linear consumer on φ has an offset; φ = h without it

feeds a linear consumer (an actor or a critic), which is the network's output
layer. The hidden layer climbs the consumer's error times the consumer's output
linearised in φ, as the GBF coder's reinforcement mode does (thesis 4.3.10–4.3.12):
with the consumer's ``credit`` c = ∂(its output)/∂φ, the eligibility of the
parameters θ = (W, b) is

    ∂(c·φ)/∂b_j  = c_j σ'(a_j) =: g_j,      ∂(c·φ)/∂W_jk = g_j x_k,      a = W x + b

(σ' = h(1 − h) for the logistic, 1 − h² for tanh; the bias feature does not depend
on θ), kept as a trace ē ← λ ē + ∂(c·φ)/∂θ, and θ ← θ + α · error · ē. That is
backpropagation of the consumer's rule through one layer:

actor   ``credit: prev(actor.credit)``, ``error: prev(critic.td_error)``. With a
        ``bernoulli_actor`` the credit is ∂ln π/∂φ = (y − p) w, so the layer follows
        REINFORCE's gradient of ln π (Anderson's action network).
critic  ``credit: prev(critic.weights)``, ``error: prev(critic.td_error)``. ``td_critic``
        has no credit port: V = v·φ, so ∂V/∂φ is its weight vector v, and the layer
        follows TD's gradient of V (Anderson's evaluation network).

Timing (as in ``gbf``: the error and credit arrive one tick late through
``prev(...)``). At tick t the coder applies ``error`` (δ(t−1), judging the action of
t−2) to the eligibility it built at tick t−1, then builds the eligibility of the
action of t−1 from the credit now arriving (the consumer's, of t−1) and the pieces
it stored at t−1 (x(t−1), σ'(a(t−1))), with trace decay λ; then it codes x(t) and
stores its pieces. The last error of a trial is applied in ``end_trial``, where the
delayed buffers already hold it. Without ``credit`` and ``error`` connected the
layer stays at its random initial weights.

Weights and biases start uniform in ±``init_scale``, drawn per run at build (a run
starts the same batched or alone). Input scaling (Anderson's 2.4 m, 1.5 m/s,
0.2094 rad, 2.01 rad/s) is the scenario's business, not this coder's.

Ports
    in:  x (N,), credit (features,) [optional], error () [optional]
    out: phi (features,) = units + bias_feature, hidden (units,) = h,
         weights (units, N) = W, bias (units,) = b
"""

from __future__ import annotations

from typing import ClassVar, Literal

import numpy as np
from pydantic import Field

from animat.behaviours.learner import Learner
from animat.dsl.schedules import Rate
from animat.module import In, Out, Params, module


class MLPParams(Params):
    units: int = Field(5, ge=1, description="hidden units (Anderson 1989: 5)")
    activation: Literal["sigmoid", "tanh"] = Field("sigmoid", description="hidden nonlinearity σ")
    bias_feature: bool = Field(True, description="append a constant 1 to φ, so a linear consumer has an offset")
    lr: Rate = Field(0.1, description="learning rate α of W and b (may be a schedule)")
    trace: float = Field(0.0, ge=0.0, le=1.0, description="eligibility trace decay λ (delayed tasks)")
    init_scale: float = Field(0.5, ge=0.0, description="W and b start uniform in ±init_scale (ours)")


@module("mlp")
class MLP(Learner):
    """One hidden layer h = σ(Wx + b), trained by the consumer's credit and error (backprop through one layer)."""

    Params = MLPParams
    inputs: ClassVar = {
        "x": In(("N",), doc="the input (scaled by the scenario)"),
        "credit": In(("features",), optional=True, doc="∂(consumer output)/∂φ: prev(actor.credit) or "
                     "prev(critic.weights)"),
        "error": In((), optional=True, doc="the consumer's error, delayed: prev(critic.td_error)"),
    }
    outputs: ClassVar = {
        "phi": Out(("features",), doc="features φ = (h, 1), or h without the bias feature"),
        "hidden": Out(("units",), doc="hidden activations h"),
        "weights": Out(("units", "N"), doc="input weights W"),
        "bias": Out(("units",), doc="hidden biases b"),
    }
    state: ClassVar = ("W", "b", "elig_W", "elig_b", "elig_valid", "stored_x", "stored_dh", "has_stored")
    row_params: ClassVar = ("lr",)  # used only elementwise: one value per row works alike
    per_trial: ClassVar = ("elig_W", "elig_b", "elig_valid", "has_stored")
    example: ClassVar = {"params": {"units": 3, "lr": 0.5, "trace": 0.5, "init_scale": 1.0},
                         "inputs": {"x": (2,), "credit": (4,), "error": ()}}

    def dims(self, in_shapes):
        p = self.params
        return {"units": p.units, "features": p.units + int(p.bias_feature)}

    def check_inputs(self, connected: set[str]) -> list[str]:
        if len({"credit", "error"} & connected) == 1:
            return ["mlp: connect both credit and error (e.g. prev(actor.credit) or prev(critic.weights), "
                    "and prev(critic.td_error)), or neither for a fixed random layer"]
        return []

    def build(self, ctx) -> None:
        p, B, H, N = self.params, ctx.batch, self.params.units, ctx.dims["N"]
        self.W, self.b = self.out["weights"], self.out["bias"]  # the output ports are the parameters
        s = p.init_scale
        for row in range(B):  # per-run stream: a run starts the same batched or alone
            g = self.rng.generator(row)
            self.W[row] = s * (2.0 * g.random((H, N)) - 1.0)
            self.b[row] = s * (2.0 * g.random(H) - 1.0)
        self.elig_W, self.elig_b = np.zeros((B, H, N)), np.zeros((B, H))
        self.elig_valid = np.zeros(B, bool)
        self.stored_x, self.stored_dh = np.zeros((B, N)), np.zeros((B, H))
        self.has_stored = np.zeros(B, bool)
        if p.bias_feature:
            self.out["phi"][:, H] = 1.0
        self._x = None
        self._a = np.zeros((B, H))

    # ------------------------------------------------------------------ the layer

    def forward(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """h = σ(Wx + b) and σ'(Wx + b) at ``x`` (B, N), both (B, H)."""
        a = np.einsum("bhn,bn->bh", self.W, x, out=self._a)
        a += self.b
        if self.params.activation == "tanh":
            h = np.tanh(a)
            return h, 1.0 - h * h
        h = 1.0 / (1.0 + np.exp(-a))
        return h, h * (1.0 - h)

    # ------------------------------------------------------------------ learning

    def _apply(self, e: np.ndarray, ctx) -> None:
        """θ ← θ + α e ē (e is zero in the rows that must not move)."""
        lr = self.rate("lr", ctx)
        k = lr * e
        self.W += k[:, None, None] * self.elig_W
        self.b += k[:, None] * self.elig_b

    def _eligibility(self, credit: np.ndarray, rows: np.ndarray) -> None:
        """ē ← λ ē + ∂(credit·φ)/∂θ at the stored input, for ``rows``."""
        H = self.params.units
        g = credit[:, :H] * self.stored_dh  # ∂(c·φ)/∂b = c σ'(a)
        lam = np.where(rows, self.params.trace, 1.0)
        self.elig_b *= lam[:, None]
        np.add(self.elig_b, g, out=self.elig_b, where=rows[:, None])
        self.elig_W *= lam[:, None, None]
        np.add(self.elig_W, g[:, :, None] * self.stored_x[:, None, :], out=self.elig_W,
               where=rows[:, None, None])  # ∂(c·φ)/∂W = g xᵀ

    def step(self, x, ctx):
        active, out, H = ctx.active, self.out, self.params.units
        self._x = x
        if ctx.learn and "error" in x and "credit" in x:
            self._apply(x["error"] * (active & self.elig_valid), ctx)
            self._eligibility(x["credit"], active & self.has_stored)
            self.elig_valid |= active & self.has_stored
        point = x["x"]
        h, dh = self.forward(point)
        rows = active[:, None]
        np.copyto(out["hidden"], h, where=rows)
        np.copyto(out["phi"][:, :H], h, where=rows)
        np.copyto(self.stored_x, point, where=rows)
        np.copyto(self.stored_dh, dh, where=rows)
        self.has_stored |= active
        return out

    def end_trial(self, mask: np.ndarray, ctx) -> None:
        """Apply the trial's last error (already in the delayed buffer) to the last eligibility."""
        x = self._x
        if not ctx.learn or x is None or "error" not in x or "credit" not in x:
            return
        self._apply(x["error"] * (mask & self.elig_valid), ctx)
