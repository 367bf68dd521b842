"""Watkins's Q(λ): off-policy TD control, linear in any coder's features (Watkins 1989;
Sutton & Barto 2018, eq. 6.8 and sec. 12.10).

The TD error bootstraps from the greedy value, whatever the learner does next:

    δ(t+1) = r(t+1) + γ max_a Q(t+1, a) − Q(t, a_t)        (0 for the max at a terminal state)
    w ← w + α δ(t+1) z(t)
    z(t+1) = γλ z(t) + φ(t+1) 1[a = a_{t+1}]   if a_{t+1} is greedy,
             φ(t+1) 1[a = a_{t+1}]             if it is exploratory (the trace is cut)

(or replacing traces), so the values it learns are those of the greedy policy: on the cliff walk
(S&B example 6.6) its greedy path runs along the edge, and its exploring online return is worse than
Sarsa's. With λ = 0 it is one-step Q-learning. Features, traces, action selection, optimistic
initial values and commands: see :mod:`animat.behaviours.learners.action_value`.

Ports
    in:  features (n,), reward (), done () bool [optional], allowed (actions,) bool [optional]
    out: action () int, command (d,), q (actions,), value (), td_error (), greedy () bool,
         weights (n, actions)
"""

from __future__ import annotations

from typing import ClassVar

from animat.behaviours.learners.action_value import TARGET_MAX, ActionValue
from animat.module import module


@module("q_learning")
class QLearning(ActionValue):
    """Watkins's Q(λ): Q(t, a_t) moves toward r + γ max_a Q(t+1, a); exploratory actions cut the trace."""

    target: ClassVar[str] = TARGET_MAX
    cut_on_explore: ClassVar[bool] = True
