"""Sarsa(λ): on-policy TD control, linear in any coder's features (Sutton & Barto 2018, eq. 6.7,
sec. 10.1 and fig. 12.10; Rummery & Niranjan 1994).

The TD error bootstraps from the action the learner takes next:

    δ(t+1) = r(t+1) + γ Q(t+1, a_{t+1}) − Q(t, a_t)        (Q(t+1, ·) = 0 at a terminal state)
    w ← w + α δ(t+1) z(t),   z(t+1) = γλ z(t) + φ(t+1) 1[a = a_{t+1}]   (or replacing traces)

so the values it learns are those of its own exploring policy: on the cliff walk (S&B example 6.6)
it learns the safe path away from the edge. Features, traces, action selection (ε-greedy or
softmax, with schedules), optimistic initial values and commands: see
:mod:`animat.behaviours.learners.action_value`.

Ports
    in:  features (n,), reward (), done () bool [optional], allowed (actions,) bool [optional]
    out: action () int, command (d,), q (actions,), value (), td_error (), greedy () bool,
         weights (n, actions)
"""

from __future__ import annotations

from typing import ClassVar

from animat.behaviours.learners.action_value import TARGET_SARSA, ActionValue
from animat.module import module


@module("sarsa")
class Sarsa(ActionValue):
    """Sarsa(λ): Q(t, a_t) moves toward r + γ Q(t+1, a_{t+1}) along eligibility traces (S&B fig. 12.10)."""

    target: ClassVar[str] = TARGET_SARSA
