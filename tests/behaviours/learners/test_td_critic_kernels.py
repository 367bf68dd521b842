"""The critic's compiled tick against the same arithmetic written in numpy, to the bit.

The kernels replaced numpy code that the reference numbers were computed with; a compiler that
reassociated or fused a multiply and an add (fast-math, FMA contraction) would move them."""

from __future__ import annotations

import numpy as np
import pytest

from animat.behaviours.learners import td_critic_kernels as k

B, N = 400, 37


@pytest.fixture
def data():
    rng = np.random.default_rng(11)
    return {"trace": rng.normal(size=(B, N)), "phi": rng.normal(size=(B, N)), "v": rng.normal(size=B),
            "decay": rng.uniform(size=B), "gain": rng.uniform(size=B), "active": rng.uniform(size=B) < 0.8,
            "done": rng.uniform(size=B) < 0.2, "has": rng.uniform(size=B) < 0.9, "r": rng.normal(size=B),
            "prev": rng.normal(size=B), "lr": rng.uniform(size=B), "w": rng.normal(size=(B, N))}


@pytest.mark.parametrize("plain", [True, False])  # accumulating (ē += φ, a gain of 1) or exponential
def test_traces_and_outputs_are_numpys_to_the_bit(data, plain):
    d = data
    trace, prev, has, value = d["trace"].copy(), np.zeros(B), np.zeros(B, bool), np.full(B, 7.0)
    gain = np.ones(B) if plain else d["gain"]
    k.trace_and_outputs(d["v"].copy(), d["phi"], d["done"], d["active"], d["decay"], gain, trace, prev, has, value)
    grow, end = d["active"] & ~d["done"], d["active"] & d["done"]
    want = d["trace"].copy()
    fresh = d["phi"][grow] if plain else d["gain"][grow, None] * d["phi"][grow]
    want[grow] = want[grow] * d["decay"][grow, None] + fresh
    want[end] = 0.0
    v = np.where(d["done"], 0.0, d["v"])
    assert np.array_equal(trace, want)
    assert np.array_equal(value, np.where(d["active"], v, 7.0))
    assert np.array_equal(has, d["active"]) and np.array_equal(prev, np.where(d["active"], v, 0.0))


@pytest.mark.parametrize("mode", [k.LEARN_STEP, k.LEARN_DEFER, k.LEARN_NONE])
def test_td_error_and_update_are_numpys_to_the_bit(data, mode):
    d = data
    w, pending, td, size = d["w"].copy(), np.zeros((B, N)), np.full(B, 5.0), np.full(B, np.inf)
    k.td_error_and_update(d["v"].copy(), d["r"], d["done"], d["active"], d["has"], d["prev"], 0.9, d["lr"], mode,
                          d["trace"], w, pending, td, size)
    v = np.where(d["done"], 0.0, d["v"])
    live = d["active"] & d["has"]
    delta = v * 0.9
    delta += d["r"]
    delta -= d["prev"]
    delta *= live
    assert np.array_equal(td, np.where(d["active"], delta, 5.0))
    dw = d["trace"] * (d["lr"] * delta)[:, None]
    if mode == k.LEARN_STEP:
        assert np.array_equal(w, d["w"] + dw) and not pending.any()
        assert np.array_equal(size, np.where(live, np.abs(dw).max(axis=1), np.inf))
    elif mode == k.LEARN_DEFER:
        assert np.array_equal(pending, dw) and np.array_equal(w, d["w"]) and np.isinf(size).all()
    else:
        assert np.array_equal(w, d["w"]) and not pending.any()


def test_a_nan_step_wins_the_update_size_as_in_numpy(data):
    d = data
    trace = d["trace"].copy()
    trace[3, 5] = np.nan
    size = np.full(B, np.inf)
    k.td_error_and_update(d["v"].copy(), d["r"], np.zeros(B, bool), np.ones(B, bool), np.ones(B, bool), d["prev"],
                          1.0, d["lr"], k.LEARN_STEP, trace, d["w"].copy(), np.zeros((B, N)), np.zeros(B), size)
    assert np.isnan(size[3]) and np.isfinite(size[:3]).all()
