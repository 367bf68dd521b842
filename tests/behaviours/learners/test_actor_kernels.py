"""The ASE's, the Bernoulli unit's and the Gaussian unit's compiled ticks against the same arithmetic in
numpy, to the bit (what the numbers of chapters 3 to 6 were computed with)."""

from __future__ import annotations

import numpy as np
import pytest

from animat.behaviours.learners import (
    ase_kernels,
    bernoulli_actor_kernels,
    gaussian_actor_kernels,
    trace_update_kernels,
)

B, A, N = 300, 2, 29


def masks(rng):
    return rng.uniform(size=B) < 0.8, rng.uniform(size=B) < 0.9


def test_the_shared_trace_update():
    rng = np.random.default_rng(3)
    w, trace, lr, err = rng.normal(size=(B, N)), rng.normal(size=(B, N)), rng.uniform(size=B), rng.normal(size=B)
    active, has = masks(rng)
    got = w.copy()
    trace_update_kernels.learn(got, trace, lr, err, active, has)
    assert np.array_equal(got, w + ((lr * err) * (active & has))[:, None] * trace)


@pytest.mark.parametrize("rule", [0, 1, 2, 3])
def test_ase_act(rule):
    rng = np.random.default_rng(rule)
    s, x, w, trace = rng.normal(size=B), rng.normal(size=(B, N)), rng.normal(size=(B, N)), rng.normal(size=(B, N))
    prob, draw = rng.uniform(size=B), rng.normal(size=B) if rule == 1 else rng.uniform(size=B)
    active, _ = masks(rng)
    outs = [np.full(B, 9.0), np.full(B, 9.0), np.full(B, 9.0), np.full((B, N), 9.0)]
    tr, has = trace.copy(), np.zeros(B, bool)
    ase_kernels.act(s, prob, draw, rule, 0.3, 0.9, 1.0 - 0.9, x, w, active, tr, has, *outs)
    up = [s >= 0.0, s + 0.3 * draw >= 0.0, draw < prob, prob >= 0.5][rule]
    push = up.astype(float)
    y = 2.0 * push - 1.0
    c = y if rule <= 1 else push - 0.5
    want = trace.copy()
    want[active] = want[active] * 0.9 + ((1.0 - 0.9) * c)[active, None] * x[active]
    assert np.array_equal(tr, want) and np.array_equal(has, active)
    for got, value in zip(outs, (y, push, s, c[:, None] * w)):
        assert np.array_equal(got[active], value[active]) and (got[~active] == 9.0).all()


@pytest.mark.parametrize("learn_sigma", [True, False])
def test_gaussian_learn(learn_sigma):
    rng = np.random.default_rng(5)
    w, s = rng.normal(size=(B, A, N)), rng.uniform(0.0, 1.0, size=(B, A, N))
    tmu, tsig = rng.normal(size=(B, A, N)), rng.normal(size=(B, A, N))
    e, lm, ls = rng.normal(size=B), rng.uniform(size=B), rng.uniform(size=B)
    active, has = masks(rng)
    gw, gs = w.copy(), s.copy()
    gaussian_actor_kernels.learn(gw, gs, tmu, tsig, e, 0.01, lm, ls, learn_sigma, 0.1, 0.8, active, has)
    live = active & has
    err = (e - 0.01) * live
    assert np.array_equal(gw, w + tmu * (lm * err)[:, None, None])
    want = s + tsig * (ls * err)[:, None, None] if learn_sigma else s
    if learn_sigma:
        want[live] = np.clip(want[live], 0.1, 0.8)
    assert np.array_equal(gs, want)


@pytest.mark.parametrize("stochastic", [True, False])
def test_gaussian_act(stochastic):
    rng = np.random.default_rng(7)
    mu, sig, draw = rng.normal(size=(B, A)), rng.uniform(-0.2, 1.5, size=(B, A)), rng.normal(size=(B, A))
    phi, tmu, tsig = rng.normal(size=(B, N)), rng.normal(size=(B, A, N)), rng.normal(size=(B, A, N))
    active, _ = masks(rng)
    gsig, gmu, gsg, d = sig.copy(), tmu.copy(), tsig.copy(), np.zeros((B, A))
    outs = [np.full((B, A), 9.0) for _ in range(3)]
    gaussian_actor_kernels.act(mu, gsig, draw, stochastic, 0.1, 1.0, 0.7, phi, active, gmu, gsg, d, *outs)
    sd = np.clip(sig, 0.1, 1.0)
    y = draw * sd + mu if stochastic else mu.copy()
    dev = y - mu
    g = dev * dev
    g -= sd * sd
    g /= sd
    assert np.array_equal(gsig, sd)
    for got, trace, coef in ((gmu, tmu, dev), (gsg, tsig, g)):
        want = trace.copy()
        want[active] = want[active] * 0.7 + (coef[:, :, None] * phi[:, None, :])[active]
        assert np.array_equal(got, want)
    assert np.array_equal(d[active], (dev / (sd * sd))[active])
    for got, value in zip(outs, (mu, sd, y)):
        assert np.array_equal(got[active], value[active]) and (got[~active] == 9.0).all()


@pytest.mark.parametrize("stochastic", [True, False])
def test_bernoulli_act(stochastic):
    rng = np.random.default_rng(9)
    s, draw = rng.normal(size=B) * 3, rng.uniform(size=B)
    phi, w, trace = rng.normal(size=(B, N)), rng.normal(size=(B, N)), rng.normal(size=(B, N))
    active, _ = masks(rng)
    tr, has, outs = trace.copy(), np.zeros(B, bool), [np.full(B, 9.0), np.full(B, 9.0), np.full((B, N), 9.0)]
    bernoulli_actor_kernels.act(np.exp(-s), draw, stochastic, 0.6, phi, w, active, tr, has, *outs)
    p = 1.0 / (1.0 + np.exp(-s))
    y = ((draw < p) if stochastic else (p >= 0.5)).astype(float)
    want = trace * np.where(active, 0.6, 1.0)[:, None]
    np.add(want, (y - p)[:, None] * phi, out=want, where=active[:, None])
    assert np.array_equal(tr, want) and np.array_equal(has, active)
    for got, value in zip(outs, (y, p, (y - p)[:, None] * w)):
        assert np.array_equal(got[active], value[active]) and (got[~active] == 9.0).all()
