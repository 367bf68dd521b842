"""Sarsa(λ), Watkins's Q(λ) and expected Sarsa against updates worked out by hand on a 3-state chain
(S&B 2018 eqs. 6.7–6.9, fig. 12.10), and their conformance in every policy and trace variant."""

import numpy as np
import pytest
from pydantic import ValidationError

from animat.behaviours.learners.expected_sarsa import ExpectedSarsa
from animat.behaviours.learners.q_learning import QLearning
from animat.behaviours.learners.sarsa import Sarsa
from animat.checks import check_module
from animat.module import BuildContext, StepContext
from animat.seeds import RunStreams

# The chain: s0 → s1 → terminal, one-hot features over 3 cells (the terminal one is never coded),
# two actions; reward 1 on entering s1 and −1 on entering the terminal state.
CHAIN = [([1.0, 0.0, 0.0], 0.0, False), ([0.0, 1.0, 0.0], 1.0, False), ([0.0, 0.0, 0.0], -1.0, True)]
W0 = [[0.5, 0.2], [0.1, 0.4], [0.0, 0.0]]  # w[state, action]: greedy a0 in s0, a1 in s1


def learner(cls, seed=0, **params):
    params = {"actions": 2, "gamma": 0.9, "lam": 0.8, "lr": 0.5, **params}
    mod = cls("m", cls.Params.model_validate(params))
    runs = np.arange(1)
    mod.setup(BuildContext(1, seed, runs, {"features": (3,)}, {"n": 3, **mod.dims({})},
                           RunStreams(seed, runs, "module:m")))
    mod.reset(np.ones(1, bool))
    mod.w[0] = W0
    return mod


def ctx(deterministic=False):
    return StepContext(True, deterministic, np.ones(1, bool), np.zeros(1, np.int64), np.zeros(1, np.int64))


def play(mod):
    actions, deltas = [], []
    for phi, r, done in CHAIN:
        mod.step({"features": np.array([phi]), "reward": np.array([r]), "done": np.array([done])}, ctx())
        actions.append(int(mod.out["action"][0]))
        deltas.append(float(mod.out["td_error"][0]))
    return actions, deltas


@pytest.mark.parametrize("cls", [Sarsa, QLearning, ExpectedSarsa])
def test_greedy_update_by_hand(cls):
    # ε = 0: every learner takes a0 in s0 and a1 in s1, and its target there is Q(s1, a1) = 0.4.
    # tick 0: no previous value, δ = 0; z[0, 0] = 1; Q(s0, a0) = 0.5
    # tick 1: δ = 1 + 0.9·0.4 − 0.5 = 0.86; w[0, 0] = 0.5 + 0.5·0.86 = 0.93
    #         z = 0.72 at [0, 0], 1 at [1, 1]; Q(s1, a1) = 0.4
    # tick 2: terminal, δ = −1 − 0.4 = −1.4; w[0, 0] = 0.93 − 0.7·0.72 = 0.426, w[1, 1] = 0.4 − 0.7 = −0.3
    mod = learner(cls, epsilon=0.0)
    actions, deltas = play(mod)
    assert actions[:2] == [0, 1]
    np.testing.assert_allclose(deltas, [0.0, 0.86, -1.4], rtol=0, atol=1e-12)
    np.testing.assert_allclose(mod.w[0], [[0.426, 0.2], [0.1, -0.3], [0.0, 0.0]], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(mod.trace, 0.0)  # no trace survives a terminal state


def explored(cls):
    """ε = 1; seed 0 draws a0 in s0 and the exploratory a0 in s1 (asserted)."""
    mod = learner(cls, seed=0, epsilon=1.0)
    actions, deltas = play(mod)
    assert actions[:2] == [0, 0]
    return mod, deltas


def test_sarsa_bootstraps_from_the_action_taken():
    # tick 1: δ = 1 + 0.9·Q(s1, a0) − 0.5 = 1 + 0.09 − 0.5 = 0.59; w[0, 0] = 0.5 + 0.295 = 0.795
    #         z = 0.72 at [0, 0], 1 at [1, 0]; Q(s1, a0) = 0.1
    # tick 2: δ = −1 − 0.1 = −1.1; w[0, 0] = 0.795 − 0.55·0.72 = 0.399; w[1, 0] = 0.1 − 0.55 = −0.45
    mod, deltas = explored(Sarsa)
    np.testing.assert_allclose(deltas, [0.0, 0.59, -1.1], rtol=0, atol=1e-12)
    np.testing.assert_allclose(mod.w[0], [[0.399, 0.2], [-0.45, 0.4], [0.0, 0.0]], rtol=0, atol=1e-12)


def test_watkins_q_bootstraps_from_the_max_and_cuts_the_trace_on_exploring():
    # tick 1: δ = 1 + 0.9·max(0.1, 0.4) − 0.5 = 0.86; w[0, 0] = 0.93; a0 is exploratory: z ← 0,
    #         then z[1, 0] = 1; Q(s1, a0) = 0.1
    # tick 2: δ = −1 − 0.1 = −1.1; w[1, 0] = 0.1 − 0.55 = −0.45; w[0, 0] stays 0.93 (its trace was cut)
    mod, deltas = explored(QLearning)
    np.testing.assert_allclose(deltas, [0.0, 0.86, -1.1], rtol=0, atol=1e-12)
    np.testing.assert_allclose(mod.w[0], [[0.93, 0.2], [-0.45, 0.4], [0.0, 0.0]], rtol=0, atol=1e-12)


def test_expected_sarsa_bootstraps_from_the_policys_mean():
    # ε = 1: π is uniform, U = (0.1 + 0.4)/2 = 0.25
    # tick 1: δ = 1 + 0.9·0.25 − 0.5 = 0.725; w[0, 0] = 0.5 + 0.3625 = 0.8625; z = 0.72 at [0, 0], 1 at [1, 0]
    # tick 2: δ = −1 − 0.1 = −1.1; w[0, 0] = 0.8625 − 0.55·0.72 = 0.4665; w[1, 0] = −0.45
    mod, deltas = explored(ExpectedSarsa)
    np.testing.assert_allclose(deltas, [0.0, 0.725, -1.1], rtol=0, atol=1e-12)
    np.testing.assert_allclose(mod.w[0], [[0.4665, 0.2], [-0.45, 0.4], [0.0, 0.0]], rtol=0, atol=1e-12)


def test_expected_sarsa_under_epsilon_greedy():
    # ε = 0.2 in s1: π(a1) = 0.1 + 0.8 = 0.9, π(a0) = 0.1: U = 0.01 + 0.36 = 0.37
    # δ(1) = 1 + 0.9·0.37 − 0.5 = 0.833, whichever action was drawn
    mod = learner(ExpectedSarsa, epsilon=0.2)
    _, deltas = play(mod)
    assert deltas[1] == pytest.approx(0.833, abs=1e-12)


def test_replacing_traces_reset_to_the_feature():
    mod = learner(Sarsa, epsilon=0.0, lam=1.0, gamma=1.0, lr=0.0, trace="replacing")
    phi = np.array([[1.0, 0.0, 0.0]])
    for _ in range(3):  # the same state and action again: an accumulating trace would reach 3
        mod.step({"features": phi, "reward": np.zeros(1), "done": np.zeros(1, bool)}, ctx())
    assert mod.trace[0, 0, 0] == 1.0
    acc = learner(Sarsa, epsilon=0.0, lam=1.0, gamma=1.0, lr=0.0)
    for _ in range(3):
        acc.step({"features": phi, "reward": np.zeros(1), "done": np.zeros(1, bool)}, ctx())
    assert acc.trace[0, 0, 0] == 3.0


def test_softmax_chooses_in_proportion_to_exp_q_over_tau():
    mod = learner(Sarsa, policy="softmax", temperature=0.5, lr=0.0)
    phi = np.array([[0.0, 1.0, 0.0]])  # s1: Q = (0.1, 0.4)
    picks = []
    for _ in range(4000):
        mod.step({"features": phi, "reward": np.zeros(1), "done": np.zeros(1, bool)}, ctx())
        picks.append(int(mod.out["action"][0]))
    p1 = np.exp(0.4 / 0.5) / (np.exp(0.1 / 0.5) + np.exp(0.4 / 0.5))  # 0.646
    assert np.mean(picks) == pytest.approx(p1, abs=0.025)


def test_deterministic_is_greedy_and_honours_allowed():
    mod = learner(Sarsa, epsilon=1.0, lr=0.0)
    x = {"features": np.array([[0.0, 1.0, 0.0]]), "reward": np.zeros(1), "done": np.zeros(1, bool)}
    for _ in range(20):
        mod.step(x, ctx(deterministic=True))
        assert mod.out["action"][0] == 1 and mod.out["greedy"][0]
    for _ in range(20):  # only a0 allowed: ε = 1 cannot pick a1, and a0 is then the greedy one
        mod.step({**x, "allowed": np.array([[True, False]])}, ctx())
        assert mod.out["action"][0] == 0 and mod.out["greedy"][0]


def test_commands_are_published_per_action():
    mod = learner(Sarsa, epsilon=0.0, commands=[[-10.0], [10.0]])
    mod.step({"features": np.array([[0.0, 1.0, 0.0]]), "reward": np.zeros(1), "done": np.zeros(1, bool)}, ctx())
    assert mod.out["action"][0] == 1 and mod.out["command"][0, 0] == 10.0


def test_commands_must_fit_the_actions():
    with pytest.raises(ValidationError, match="commands: 3 vectors for 2 actions"):
        Sarsa.Params.model_validate({"actions": 2, "commands": [[0.0], [1.0], [2.0]]})
    with pytest.raises(ValidationError, match=r"commands: every vector needs 2 numbers"):
        Sarsa.Params.model_validate({"actions": 2, "commands": [[0.0, 1.0], [2.0]]})


VARIANTS = [
    (Sarsa, {"policy": "softmax", "temperature": {"linear": [2.0, 0.1], "over": 6}, "trace": "replacing"}),
    (QLearning, {"policy": "softmax", "temperature": 0.3, "lam": 0.9}),
    (QLearning, {"epsilon": {"linear": [1.0, 0.0], "over": 8}, "trace": "replacing", "initial_value": 1.0}),
    (ExpectedSarsa, {"policy": "softmax", "temperature": 0.5, "lam": 0.7}),
    (Sarsa, {"commands": [[0.5, 1.0], [0.5, -1.0], [0.0, 0.0]]}),
]


@pytest.mark.parametrize("cls,params", VARIANTS)
def test_every_variant_conforms(cls, params):
    # check_module: batched equals sequential to the bit, masked rows unchanged, determinism, state round trip
    example = {**cls.example, "params": {**cls.example["params"], **params}}
    check_module(type(cls.__name__, (cls,), {"example": example}))
