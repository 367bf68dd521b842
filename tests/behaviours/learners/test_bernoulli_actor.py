"""The Bernoulli logistic unit (thesis 2.2.2; Williams 1992) against values worked out by hand."""

import math

import numpy as np
import pytest

from animat.behaviours.learners.bernoulli_actor import BernoulliActor
from animat.checks import standalone, step_context


def actor(B=1, n=2, **params):
    return standalone(BernoulliActor, params, {"features": (n,), "error": ()}, batch=B)


def sigmoid(s: float) -> float:
    return 1.0 / (1.0 + math.exp(-s))


def test_deterministic_output_is_the_more_likely_action():
    mod = actor(initial=0.5)
    c = step_context(deterministic=True)
    mod.step({"features": np.array([[1.0, 0.0]]), "error": np.zeros(1)}, c)
    assert mod.out["p"][0] == pytest.approx(sigmoid(0.5))
    assert mod.out["action"][0] == 1.0  # p = 0.62 >= 0.5
    mod.w[0] = [-0.5, 0.0]
    mod.step({"features": np.array([[1.0, 0.0]]), "error": np.zeros(1)}, c)
    assert mod.out["action"][0] == 0.0


def test_update_and_credit_follow_the_trace_by_hand():
    # α = 0.5, λ = 0.5, w = (0, 0): p = 0.5 whatever the features; deterministic gives y = 1
    mod = actor(lr=0.5, trace=0.5)
    c = step_context(deterministic=True)
    phi1 = np.array([[1.0, 2.0]])
    mod.step({"features": phi1, "error": np.array([9.0])}, c)  # the first tick of a trial learns nothing
    np.testing.assert_array_equal(mod.w[0], [0.0, 0.0])
    np.testing.assert_allclose(mod.trace[0], [0.5, 1.0])  # (y − p) φ = 0.5 φ
    np.testing.assert_allclose(mod.out["credit"][0], [0.0, 0.0])  # (y − p) w, w = 0
    # Δw = α · error · ē = 0.5 · 2 · (0.5, 1) = (0.5, 1)
    phi2 = np.array([[0.0, 1.0]])
    mod.step({"features": phi2, "error": np.array([2.0])}, c)
    np.testing.assert_allclose(mod.w[0], [0.5, 1.0])
    p2 = sigmoid(1.0)  # s = w·φ2 = 1
    assert mod.out["p"][0] == pytest.approx(p2)
    assert mod.out["action"][0] == 1.0
    np.testing.assert_allclose(mod.trace[0], [0.25, 0.5 + (1 - p2)])  # λ ē + (y − p) φ2
    np.testing.assert_allclose(mod.out["credit"][0], (1 - p2) * np.array([0.5, 1.0]))


def test_no_learning_when_learn_is_off_and_a_reset_clears_the_trace():
    mod = actor(lr=1.0, trace=0.9)
    x = {"features": np.array([[1.0, 1.0]]), "error": np.array([1.0])}
    mod.step(x, step_context())
    mod.step(x, step_context(learn=False))
    np.testing.assert_array_equal(mod.w[0], [0.0, 0.0])
    mod.reset(np.ones(1, bool))
    np.testing.assert_array_equal(mod.trace[0], [0.0, 0.0])
    mod.step(x, step_context())  # a trial's first tick again: no update from the cleared trace
    np.testing.assert_array_equal(mod.w[0], [0.0, 0.0])


def test_firing_rate_matches_p():
    # 4000 rows at p = σ(1) = 0.731: the share of y = 1 is within 3 sd (0.021) of p
    mod = actor(B=4000, initial=0.5)
    mod.step({"features": np.ones((4000, 2)), "error": np.zeros(4000)}, step_context(4000))
    share = mod.out["action"].mean()
    assert abs(share - sigmoid(1.0)) < 3 * math.sqrt(sigmoid(1.0) * (1 - sigmoid(1.0)) / 4000)


def test_reinforce_climbs_towards_the_rewarded_action():
    # immediate reward 1 for y = 1, 0 for y = 0, error = r − 0.5 judged the tick after (λ = 0): p rises
    B = 200
    mod = actor(B=B, n=1, lr=0.5)
    phi = np.ones((B, 1))
    error = np.zeros(B)
    for _ in range(60):
        mod.step({"features": phi, "error": error}, step_context(B))
        error = mod.out["action"] - 0.5
    assert np.mean(mod.out["p"]) > 0.9
