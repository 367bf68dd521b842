"""Expected Sarsa(λ): TD control toward the policy's expected value, linear in any coder's
features (van Seijen, van Hasselt, Whiteson & Wiering 2009; Sutton & Barto 2018, eq. 6.9).

The TD error bootstraps from the mean of Q(t+1, ·) under the learner's own policy π (ε-greedy or
softmax, at this tick's ε or τ, over the allowed actions):

    δ(t+1) = r(t+1) + γ Σ_a π(a | t+1) Q(t+1, a) − Q(t, a_t)      (0 for the sum at a terminal state)
    w ← w + α δ(t+1) z(t),   z(t+1) = γλ z(t) + φ(t+1) 1[a = a_{t+1}]   (or replacing traces)

which removes the variance that the random choice of a_{t+1} adds to Sarsa's target. With λ = 0 it
is S&B's one-step expected Sarsa; for λ > 0 the trace is Sarsa(λ)'s. Features, traces, action
selection, optimistic initial values and commands: see
:mod:`animat.behaviours.learners.action_value`.

Ports
    in:  features (n,), reward (), done () bool [optional], allowed (actions,) bool [optional]
    out: action () int, command (d,), q (actions,), value (), td_error (), greedy () bool,
         weights (n, actions)
"""

from __future__ import annotations

from typing import ClassVar

from animat.behaviours.learners.action_value import TARGET_EXPECTED, ActionValue
from animat.module import module


@module("expected_sarsa")
class ExpectedSarsa(ActionValue):
    """Expected Sarsa: Q(t, a_t) moves toward r + γ Σ_a π(a | t+1) Q(t+1, a) (S&B eq. 6.9)."""

    target: ClassVar[str] = TARGET_EXPECTED
