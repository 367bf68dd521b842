"""The associative search element against the 1983 equations and pole.c, by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from animat.behaviours.learners.ase import ASE
from animat.behaviours.learners.td_critic import TDCritic
from animat.checks import check_module, standalone, step_context


def ase(n: int = 2, batch: int = 1, **params) -> ASE:
    return standalone(ASE, params, {"features": (n,), "error": ()}, batch=batch, name="ase")


class Draws:
    """Stands in for the module's random streams: serves given uniforms, one per row per call."""

    def __init__(self, values):
        self.values = list(values)

    def uniform(self, k=1, mask=None):
        return np.array([[self.values.pop(0)]])


def play(mod: ASE, ticks, c=None):
    c = c or step_context()
    seen = []
    for phi, err in ticks:
        mod.step({"features": np.array([phi], float), "error": np.array([err], float)}, c)
        seen.append((mod.out["action"][0], mod.out["push"][0], mod.w[0].copy(), mod.trace[0].copy()))
    return seen


# Three ticks: box 0, box 0 again, box 1; r̂ arrives at ticks 1 and 2 (judging the actions of 0 and 1).
TICKS = [([1, 0], 0.0), ([1, 0], -0.2), ([0, 1], 0.4)]


def test_learn_then_act_by_hand():
    # α = 2, δ = 0.5, w = (0.1, 0.1), no noise.
    # tick 0: nothing to learn (no action yet); s = 0.1 ≥ 0 → y = +1
    #         e = 0.5·0 + 0.5·(+1)·(1, 0) = (0.5, 0)
    # tick 1: w += α r̂ e = 2·(−0.2)·(0.5, 0) = (−0.2, 0) → w = (−0.1, 0.1)
    #         s = w·(1, 0) = −0.1 < 0 → y = −1;  e = 0.5·(0.5, 0) + 0.5·(−1)·(1, 0) = (−0.25, 0)
    # tick 2: w += 2·0.4·(−0.25, 0) = (−0.2, 0) → w = (−0.3, 0.1)
    #         s = w·(0, 1) = 0.1 → y = +1;  e = 0.5·(−0.25, 0) + 0.5·(0, 1) = (−0.125, 0.5)
    seen = play(ase(lr=2.0, trace=0.5, noise=0.0, initial=0.1), TICKS)
    assert [s[0] for s in seen] == [1.0, -1.0, 1.0]
    assert [s[1] for s in seen] == [1.0, 0.0, 1.0]  # push = (y + 1)/2
    np.testing.assert_allclose([s[2] for s in seen], [[0.1, 0.1], [-0.1, 0.1], [-0.3, 0.1]])
    np.testing.assert_allclose([s[3] for s in seen], [[0.5, 0.0], [-0.25, 0.0], [-0.125, 0.5]])


def test_act_then_learn_is_the_1983_equations_as_printed():
    # y(t) = f(w(t)·x(t)),  w(t+1) = w(t) + α r̂(t) e(t),  e(t+1) = δ e(t) + (1 − δ) y(t) x(t);
    # α = 2, δ = 0.5, w(0) = (0.1, 0.1), e(0) = 0, r̂(0) = 0, r̂(1) = −0.2, r̂(2) = 0.4.
    # t = 0: y(0) = f(0.1) = +1;  w(1) = w(0);  e(1) = 0.5·(1, 0) = (0.5, 0)
    # t = 1: y(1) = f(w(1)·(1, 0)) = f(0.1) = +1   (the weights before r̂(1))
    #        w(2) = (0.1, 0.1) + 2·(−0.2)·(0.5, 0) = (−0.1, 0.1);  e(2) = 0.5·(0.5, 0) + 0.5·(1, 0) = (0.75, 0)
    # t = 2: y(2) = f(w(2)·(0, 1)) = f(0.1) = +1
    #        w(3) = (−0.1, 0.1) + 2·0.4·(0.75, 0) = (0.5, 0.1);  e(3) = 0.5·(0.75, 0) + 0.5·(0, 1) = (0.375, 0.5)
    seen = play(ase(lr=2.0, trace=0.5, noise=0.0, initial=0.1, order="act_then_learn"), TICKS)
    assert [s[0] for s in seen] == [1.0, 1.0, 1.0]
    np.testing.assert_allclose([s[2] for s in seen], [[0.1, 0.1], [-0.1, 0.1], [0.5, 0.1]])
    np.testing.assert_allclose([s[3] for s in seen], [[0.5, 0.0], [0.75, 0.0], [0.375, 0.5]])


def test_logistic_variant_by_hand():
    # pole.c: p = 1/(1 + exp(−clip(s, ±50))), push = u < p, e += (1 − δ)(push − ½) x.  α = 10, δ = 0.9, w = 0.
    # tick 0: s = 0, p = 0.5, u = 0.3 → push = 1, y = +1;  e = 0.1·0.5·(1, 0) = (0.05, 0)
    # tick 1: w += 10·1·(0.05, 0) → w = (0.5, 0);  s = 0.5, p = σ(0.5) = 0.6225, u = 0.7 → push = 0, y = −1
    #         e = 0.9·(0.05, 0) + 0.1·(−0.5)·(1, 0) = (−0.005, 0)
    # tick 2: w += 10·(−2)·(−0.005, 0) = (0.1, 0) → w = (0.6, 0);  s = 0 (box 1), p = 0.5, u = 0.5 → push = 0
    #         e = 0.9·(−0.005, 0) + 0.1·(−0.5)·(0, 1) = (−0.0045, −0.05)
    mod = ase(lr=10.0, trace=0.9, variant="logistic")
    mod.rng = Draws([0.3, 0.7, 0.5])
    seen = play(mod, [([1, 0], 0.0), ([1, 0], 1.0), ([0, 1], -2.0)])
    assert [s[1] for s in seen] == [1.0, 0.0, 0.0]
    assert [s[0] for s in seen] == [1.0, -1.0, -1.0]
    np.testing.assert_allclose([s[2] for s in seen], [[0.0, 0.0], [0.5, 0.0], [0.6, 0.0]])
    np.testing.assert_allclose([s[3] for s in seen], [[0.05, 0.0], [-0.005, 0.0], [-0.0045, -0.05]])
    np.testing.assert_allclose(mod.out["credit"][0], -0.5 * mod.w[0])  # (push − ½) w


def test_logistic_variant_clips_like_pole_c():
    mod = ase(n=1, lr=1.0, variant="logistic", initial=1e6)
    mod.rng = Draws([1 - 1e-16])
    with np.errstate(all="raise"):  # exp(−clip(s)) never overflows
        mod.step({"features": np.ones((1, 1)), "error": np.zeros(1)}, step_context())
    assert mod.out["push"][0] == (1 - 1e-16 < 1 / (1 + math.exp(-50)))


def test_deterministic_mode_drops_the_noise():
    mod = ase(n=3, batch=4, noise=100.0, initial=0.0)
    mod.w[:] = [[0.2, -0.3, 0.0], [-1.0, 0.5, 0.1], [0.0, 0.0, 0.0], [0.3, 0.3, -1.0]]
    phi = np.eye(3)[[0, 1, 2, 2]]
    before = mod.rng.state_dict()
    mod.step({"features": phi, "error": np.zeros(4)}, step_context(4, deterministic=True))
    np.testing.assert_array_equal(mod.out["action"], [1.0, 1.0, 1.0, -1.0])  # f(s): s = 0.2, 0.5, 0, −1
    np.testing.assert_array_equal(mod.out["push"], [1.0, 1.0, 1.0, 0.0])
    np.testing.assert_array_equal(mod.out["activation"], [0.2, 0.5, 0.0, -1.0])  # w·x, without the noise
    after = mod.rng.state_dict()
    for k in ("normal_pos", "gens"):  # no noise drawn
        assert np.array_equal(before[k], after[k])
    logistic = ase(n=3, batch=4, variant="logistic")
    logistic.w[:] = mod.w
    logistic.step({"features": phi, "error": np.zeros(4)}, step_context(4, deterministic=True))
    np.testing.assert_array_equal(logistic.out["action"], mod.out["action"])  # p ≥ ½ ⇔ s ≥ 0


def test_noise_is_gaussian_with_the_given_sd():
    # P(y = +1) = P(s + σ n ≥ 0) = Φ(s/σ); s = 0.5σ → Φ(0.5) = 0.6915
    B, sigma = 20000, 0.2
    mod = ase(n=1, batch=B, noise=sigma, initial=0.5 * sigma)
    mod.step({"features": np.ones((B, 1)), "error": np.zeros(B)}, step_context(B))
    assert mod.out["push"].mean() == pytest.approx(0.5 * (1 + math.erf(0.5 / math.sqrt(2))), abs=0.01)


def test_learning_is_off_when_learn_is_false():
    seen = play(ase(lr=2.0, trace=0.5, noise=0.0, initial=0.1), TICKS, step_context(learn=False))
    # the weights stay at 0.1, so y = +1 throughout; the traces still follow the actions:
    # e = (0.5, 0) → 0.5·(0.5, 0) + 0.5·(1, 0) = (0.75, 0) → 0.5·(0.75, 0) + 0.5·(0, 1) = (0.375, 0.5)
    assert [s[0] for s in seen] == [1.0, 1.0, 1.0]
    np.testing.assert_array_equal(seen[-1][2], [0.1, 0.1])
    np.testing.assert_allclose(seen[-1][3], [0.375, 0.5])


def test_reset_clears_traces_and_the_pending_action():
    mod = ase(lr=2.0, trace=0.5, noise=0.0, initial=0.1)
    play(mod, TICKS[:1])
    mod.reset(np.ones(1, bool))
    play(mod, [([1, 0], 5.0)])  # a new trial: its first error judges nothing
    np.testing.assert_array_equal(mod.w[0], [0.1, 0.1])


def pole_c(boxes, failed, draws, n, alpha=1000.0, beta=0.5, gamma=0.95, lam_w=0.9, lam_v=0.8):
    """pole.c's learning loop, transliterated (its cart replaced by a given sequence of boxes).

    ``boxes[k]`` is the box the cart-pole is in before step k; ``failed[k]`` says step k failed
    (the next box is then the start box ``boxes[k + 1]``)."""
    w, v, e, xbar = (np.zeros(n) for _ in range(4))
    ys, ws = [], []
    for k in range(len(failed)):
        box = boxes[k]
        y = int(draws[k] < 1.0 / (1.0 + math.exp(-max(-50.0, min(w[box], 50.0)))))
        e[box] += (1.0 - lam_w) * (y - 0.5)
        xbar[box] += 1.0 - lam_v
        oldp = v[box]
        r, p = (-1.0, 0.0) if failed[k] else (0.0, v[boxes[k + 1]])
        rhat = r + gamma * p - oldp
        w += alpha * rhat * e
        v += beta * rhat * xbar
        if failed[k]:
            e[:] = 0.0
            xbar[:] = 0.0
        else:
            e *= lam_w
            xbar *= lam_v
        ys.append(y)
        ws.append((w.copy(), v.copy()))
    return ys, ws


@pytest.mark.parametrize("ace", [
    {"gamma": 0.95, "lam": 0.8, "lr": 0.5, "trace_kind": "exponential"},  # x̄ ← λ x̄ + (1 − λ) x, β = 0.5
    {"gamma": 0.95, "lam": 0.8 / 0.95, "lr": 0.1},  # accumulating: γλ' = 0.8 and lr = β(1 − λ) = 0.1
])
def test_ase_and_td_critic_reproduce_pole_c(ace):
    n, rng = 5, np.random.default_rng(3)
    trials = [list(rng.integers(0, n, size=k)) for k in (6, 3, 8)]  # each ends in a failure
    boxes, failed = [], []
    for t in trials:
        boxes += t
        failed += [False] * (len(t) - 1) + [True]
    boxes.append(0)
    draws = list(rng.random(len(failed)))
    ys, ws = pole_c(boxes, failed, draws, n)

    actor = standalone(ASE, {"variant": "logistic"}, {"features": (n,), "error": ()}, name="ase")
    critic = standalone(TDCritic, ace,
                        {"features": (n,), "reward": (), "done": ()}, name="critic")
    served = []  # one draw per tick; the terminal tick's action is never used
    k = 0
    for t in trials:
        served += draws[k:k + len(t)] + [0.5]
        k += len(t)
    actor.rng = Draws(served)
    c, one = step_context(), np.ones(1, bool)
    k, got_y, got_w = 0, [], []
    for t in trials:
        for j in range(len(t) + 1):  # the trial's boxes, then the terminal tick (the failed state: no box)
            terminal = j == len(t)
            phi = np.zeros((1, n)) if terminal else np.eye(n)[[t[j]]]
            critic.step({"features": phi, "reward": np.array([-1.0 if terminal else 0.0]),
                         "done": np.array([terminal])}, c)
            actor.step({"features": phi, "error": critic.out["td_error"]}, c)
            if j:  # the weights after the update that judged step k − 1
                got_w.append((actor.w[0].copy(), critic.w[0].copy()))
            if not terminal:
                got_y.append(actor.out["push"][0])
        actor.reset(one)
        critic.reset(one)
    assert got_y == ys
    for (w, v), (w_ref, v_ref) in zip(got_w, ws, strict=True):
        np.testing.assert_allclose(w, w_ref, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(v, v_ref, rtol=1e-9, atol=1e-12)


def test_conforms():
    check_module(ASE)


def test_noise_given_to_the_logistic_variant_is_an_error():
    assert ASE("a", ASE.Params.model_validate({"variant": "logistic", "noise": 0.1})).check({"n": 2})
    assert not ASE("a", ASE.Params.model_validate({"variant": "logistic"})).check({"n": 2})
