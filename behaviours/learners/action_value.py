"""What the action-value learners share: ``sarsa``, ``q_learning`` and ``expected_sarsa``
(Sutton & Barto 2018, ch. 6, 10 and 12; Watkins 1989).

Each is linear in the features of any coder (one-hot, boxes, CMAC, RBF, GBF): with features
φ(t) (n,) and weights w (n, actions),

    Q(t, a) = Σ_i φ_i(t) w[i, a]

and the three differ only in the value U(t+1) that the TD error bootstraps from:

    δ(t+1) = r(t+1) + γ U(t+1) − Q(t, a_t)          (U(t+1) = 0 at a terminal state)

    sarsa           U = Q(t+1, a_{t+1}), the action taken next (S&B eq. 6.7, 10.1, fig. 12.10)
    q_learning      U = max_a Q(t+1, a) (Watkins 1989; S&B eq. 6.8)
    expected_sarsa  U = Σ_a π(a | t+1) Q(t+1, a), π the learner's own policy (S&B eq. 6.9)

The weights move along one eligibility trace per weight (S&B eq. 12.5 and fig. 12.10):

    w ← w + α δ(t+1) z(t)
    z(t+1) = γλ z(t) + φ(t+1) 1[a = a_{t+1}]        accumulating
    z(t+1)[i, a_{t+1}] = φ_i(t+1) where φ_i(t+1) ≠ 0   replacing (after the decay γλ)

and ``q_learning`` is Watkins's Q(λ): the trace is cut (z ← 0, before φ is added) whenever the
action taken is exploratory, i.e. not among the greedy ones (S&B 2018 sec. 12.10). With λ = 0 the
three are one-step Sarsa, Q-learning and expected Sarsa.

Timing, as for every learner here: at tick t+1 the learner reads φ(t+1), r(t+1) and ``done``,
chooses a_{t+1} with the weights of time t, forms δ(t+1), updates w, then decays the trace and adds
the new pair. Q(t, a_t) is the value with the weights after the previous update (recomputed, as
in S&B's fig. 12.10), and the first tick of a trial learns nothing.

Action selection, among the actions ``allowed`` (all when that input is not connected):

- ``epsilon_greedy``: with probability ε an allowed action uniformly, else a greedy one
  (the largest Q; ties broken uniformly);
- ``softmax`` (Boltzmann): π(a) ∝ exp((Q(a) − max Q)/τ) over the allowed actions;
- with ``ctx.deterministic`` (a ``deterministic: true`` phase): greedy, ties broken uniformly.

ε and τ may be schedules. Every tick draws ``actions + 1`` uniforms per active row whatever the
policy chooses, so the numbers of a run depend only on its own stream.

``initial_value`` fills every weight: Q0 = ``initial_value`` per unit of Σφ (Q0 itself for a
one-hot coder or a CMAC, whose features sum to one). An optimistic Q0, above any return the world
can give, makes a greedy learner try every action in turn until each is disappointed (S&B sec.
2.6) — the point of the thesis's chapter 3 for an actor/critic's V0, carried over to action values.

``commands`` gives each action a command vector (``command`` output): the arena's (v, ω) pairs or
cart-pole's pushes; without it ``command`` is the action index as a float (d = 1).
"""

from __future__ import annotations

from typing import ClassVar, Literal

import numpy as np
from pydantic import Field, model_validator

from animat.behaviours.learner import Learner
from animat.dsl.schedules import Rate, rate
from animat.module import In, Out, Params, per_row

TARGET_SARSA, TARGET_MAX, TARGET_EXPECTED = "sarsa", "max", "expected"


class ActionValueParams(Params):
    actions: int = Field(ge=2, description="number of discrete actions (0..actions−1)")
    gamma: float = Field(1.0, ge=0.0, le=1.0, description="discount factor γ")
    lam: float = Field(0.0, ge=0.0, le=1.0, description="trace decay λ")
    lr: Rate = Field(0.1, description="step size α (may be a schedule); a CMAC's features are 1/T, so S&B's "
                     "c/T on binary tiles (fig. 10.2's 0.5/8) is lr = T·c here (docs/modules.md)")
    trace: Literal["accumulating", "replacing"] = Field(
        "accumulating", description="accumulating: z ← γλz + φ; replacing: z[i, a] ← φ_i where φ_i ≠ 0")
    policy: Literal["epsilon_greedy", "softmax"] = Field("epsilon_greedy", description="how actions are chosen")
    epsilon: rate(ge=0.0, le=1.0) = Field(0.1, description="ε of epsilon_greedy (may be a schedule)")
    temperature: rate(ge=1e-6) = Field(1.0, description="τ of softmax (may be a schedule)")
    initial_value: float = Field(0.0, description="initial value of every weight (optimistic when above "
                                 "every return)")
    commands: list[list[float]] | None = Field(None, description="one command vector per action, "
                                               "published as command (default: the action index)")

    @model_validator(mode="after")
    def _commands_fit(self) -> ActionValueParams:
        c = self.commands
        if c is not None:
            if len(c) != self.actions:
                raise ValueError(f"commands: {len(c)} vectors for {self.actions} actions")
            if not c[0] or any(len(v) != len(c[0]) for v in c):
                raise ValueError(f"commands: every vector needs {len(c[0])} numbers (as the first), at least one")
        return self


class ActionValue(Learner):
    """Base of the linear action-value learners (see the module docstring); a subclass names its
    bootstrap ``target`` and whether exploratory actions cut the trace (``cut_on_explore``)."""

    target: ClassVar[str] = TARGET_SARSA
    cut_on_explore: ClassVar[bool] = False

    Params = ActionValueParams
    inputs: ClassVar = {
        "features": In(("n",), doc="feature vector φ(t) of any coder"),
        "reward": In((), doc="reward r(t) of the transition into this state"),
        "done": In((), np.bool_, optional=True, doc="the current state is terminal"),
        "allowed": In(("actions",), np.bool_, optional=True, doc="which actions may be chosen (default all)"),
    }
    outputs: ClassVar = {
        "action": Out((), np.int64, "the action chosen, 0..actions−1"),
        "command": Out(("d",), np.float64, "commands[action] (the action index when commands is not given)"),
        "q": Out(("actions",), np.float64, "Q(t, ·) with the weights after this tick's update"),
        "value": Out((), np.float64, "Q(t, a_t), the value of the action chosen"),
        "td_error": Out((), np.float64, "δ(t), the TD error formed this tick (0 on a trial's first tick)"),
        "greedy": Out((), np.bool_, "the action chosen is a greedy one"),
        "weights": Out(("n", "actions"), np.float64, "the weights w[i, a] (for a one-hot coder: the table Q[s, a])"),
    }
    state: ClassVar = ("w", "trace", "prev_q", "has_prev")
    row_params: ClassVar = ("lr", "lam", "initial_value", "epsilon", "temperature")
    example: ClassVar = {"params": {"actions": 3, "lam": 0.5, "lr": 0.1, "gamma": 0.9, "epsilon": 0.3},
                         "inputs": {"features": (4,), "reward": (), "done": (), "allowed": (3,)}}

    def dims(self, in_shapes):
        c = self.params.commands
        return {"actions": self.params.actions, "d": len(c[0]) if c else 1}

    def build(self, ctx) -> None:
        B, n, A = ctx.batch, ctx.dims["n"], self.params.actions
        p = self.params
        self.w = self.out["weights"]  # the output port is the weight array itself
        self.seed_weights(self.w, p.initial_value)
        self.trace = np.zeros((B, n, A))
        self.prev_q = np.zeros(B)
        self.has_prev = np.zeros(B, bool)
        lam = np.broadcast_to(per_row(p.lam, 2), (B, 1))[:, 0]
        self._decay = np.ascontiguousarray(p.gamma * lam, dtype=np.float64)  # γλ per row
        table = np.asarray(p.commands, np.float64) if p.commands else np.arange(A, dtype=np.float64)[:, None]
        self._table = table
        self._rows = np.arange(B)
        self._all = np.ones((B, A), bool)
        self._never = np.zeros(B, bool)
        self._lr, self._eps, self._tau = np.zeros(B), np.zeros(B), np.zeros(B)
        self._q = np.zeros((B, A))

    # ----------------------------------------------------------------- choosing

    def _choose(self, q: np.ndarray, allowed: np.ndarray, ctx) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The action of every row, whether it is greedy, and the policy π(· | t) (B, A) it was drawn from."""
        p, active, A = self.params, ctx.active, self.params.actions
        u = self.rng.uniform(A + 1, active)  # u[:, 0] decides, u[:, 1:] break ties / pick uniformly
        qm = np.where(allowed, q, -np.inf)
        best = qm.max(axis=1)
        is_best = qm == best[:, None]
        pick_best = np.where(is_best, u[:, 1:], -1.0).argmax(axis=1)
        n_best = is_best.sum(axis=1)
        if ctx.deterministic:
            action = pick_best
            pi = is_best / n_best[:, None]
        elif p.policy == "epsilon_greedy":
            eps = self.rate("epsilon", ctx, self._eps)
            pick_any = np.where(allowed, u[:, 1:], -1.0).argmax(axis=1)
            action = np.where(u[:, 0] < eps, pick_any, pick_best)
            n_allowed = np.maximum(allowed.sum(axis=1), 1)
            pi = allowed * (eps / n_allowed)[:, None] + is_best * ((1.0 - eps) / n_best)[:, None]
        else:  # softmax
            tau = self.rate("temperature", ctx, self._tau)
            z = np.where(allowed, np.exp((qm - best[:, None]) / tau[:, None]), 0.0)
            cdf = np.cumsum(z, axis=1)
            total = cdf[:, -1]
            action = (cdf > (u[:, 0] * total)[:, None]).argmax(axis=1)
            pi = z / total[:, None]
        greedy = is_best[self._rows, action]
        return action, greedy, pi

    def _bootstrap(self, q: np.ndarray, action: np.ndarray, pi: np.ndarray, allowed: np.ndarray) -> np.ndarray:
        """U(t+1): the value the TD error bootstraps from (module docstring)."""
        if self.target == TARGET_SARSA:
            return q[self._rows, action]
        if self.target == TARGET_MAX:
            return np.where(allowed, q, -np.inf).max(axis=1)
        return np.einsum("ba,ba->b", pi, np.where(allowed, q, 0.0))

    # ----------------------------------------------------------------- the tick

    def step(self, x, ctx):
        p, out, active = self.params, self.out, ctx.active
        phi, r = x["features"], x["reward"]
        done = x.get("done", self._never)
        allowed = x.get("allowed")
        if allowed is None:
            allowed = self._all
        else:  # a row where no action is allowed chooses among all of them
            allowed = allowed | ~allowed.any(axis=1)[:, None]
        q = np.einsum("bn,bna->ba", phi, self.w, out=self._q)  # Q(t+1, ·) with the weights of time t
        action, greedy, pi = self._choose(q, allowed, ctx)
        live = active & self.has_prev
        u = np.where(done, 0.0, self._bootstrap(q, action, pi, allowed))
        delta = (r + p.gamma * u - self.prev_q) * live  # δ(t+1) = r + γU − Q(t, a_t)
        if ctx.learn:
            step = self.rate("lr", ctx, self._lr) * delta
            self.w += step[:, None, None] * self.trace  # w ← w + α δ z(t)
            q = np.einsum("bn,bna->ba", phi, self.w)  # Q(t+1, ·) with the new weights
        # z(t+1): decay by γλ (0 after an exploratory action for Watkins's Q(λ), and at a terminal state)
        factor = np.where(done, 0.0, self._decay)
        if self.cut_on_explore:
            factor = np.where(greedy, factor, 0.0)
        self.trace *= np.where(active, factor, 1.0)[:, None, None]
        go = np.flatnonzero(active & ~done)
        a = action[go]
        if p.trace == "accumulating":
            self.trace[go, :, a] += phi[go]
        else:
            self.trace[go, :, a] = np.where(phi[go] != 0.0, phi[go], self.trace[go, :, a])
        value = np.where(done, 0.0, q[self._rows, action])
        np.copyto(self.prev_q, value, where=active)
        self.has_prev |= active
        np.copyto(out["action"], action, where=active)
        np.copyto(out["command"], self._table[action], where=active[:, None])
        np.copyto(out["q"], q, where=active[:, None])
        np.copyto(out["value"], value, where=active)
        np.copyto(out["td_error"], delta, where=active)
        np.copyto(out["greedy"], greedy, where=active)
        return out
