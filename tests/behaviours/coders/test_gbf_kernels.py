"""The GBF coder's compiled arithmetic against the numpy it replaced, to the bit.

The reference functions below are the coder's numpy code before its kernels (the numbers of every
GBF scenario were computed with it). The kernels take over only sums that numpy computes in the same
order on every CPU (gbf_kernels' docstring): a strided ``einsum`` axis term by term, a contiguous one
of at most two terms, ``sum`` along an axis in its pairwise order. Shapes cover both sides of each
rule (N = 1, 2, 3, 4; up to 20 units; a 200-term pairwise sum)."""

from __future__ import annotations

import numpy as np
import pytest

from animat.behaviours.coders import gbf_kernels as k
from animat.behaviours.coders.gbf import GBF, LOG2PI
from animat.module import BuildContext, StepContext
from animat.seeds import RunStreams


def numpy_forward(A, c, x, logp, alive):
    d = x[:, None, :] - c
    Ad = np.einsum("bmij,bmj->bmi", A, d)
    hd = np.einsum("bmki,bmk->bmi", A, Ad)
    _, logdet = np.linalg.slogdet(A)
    logg = logp + logdet - 0.5 * A.shape[-1] * LOG2PI - 0.5 * np.einsum("bmi,bmi->bm", Ad, Ad)
    logg = np.where(alive, logg, -np.inf)
    w = np.exp(logg - logg.max(axis=1, keepdims=True))
    return {"d": d, "Ad": Ad, "hd": hd, "logg": logg, "phi": w / w.sum(axis=1, keepdims=True), "g": np.exp(logg)}


def numpy_spring(c, scale, alive):
    diff = c[:, :, None, :] - c[:, None, :, :]
    near = np.exp(-np.einsum("bijn,bijn->bij", diff, diff) / scale[:, None, None])
    near = near * (alive[:, :, None] & alive[:, None, :])
    return np.einsum("bij,bijn->bin", near, diff)


def coder(B, M, N, seed):
    params = {"units": M, "learning": "reinforcement", "spring": 0.3, "spring_range": 0.4}
    mod = GBF("code", GBF.Params.model_validate(params))
    runs = np.arange(B)
    mod.setup(BuildContext(B, 0, runs, {"x": (N,)}, {"N": N, "units": M}, RunStreams(0, runs, "module:code")))
    rng = np.random.default_rng(seed)
    mod.c[:] = rng.uniform(size=mod.c.shape)
    mod.A[:] = rng.normal(size=mod.A.shape) * np.exp(rng.normal(size=mod.A.shape)) + 3 * np.eye(N)
    mod.alive_[:] = rng.uniform(size=(B, M)) < 0.9
    mod.alive_[:, 0] = True
    return mod, rng


SHAPES = [(1, 1, 1), (3, 3, 1), (1, 8, 2), (5, 8, 2), (4, 20, 2), (2, 6, 3), (3, 16, 4), (2, 3, 4)]


@pytest.mark.parametrize(("B", "M", "N"), SHAPES)
def test_forward_is_numpys_to_the_bit(B, M, N):
    mod, rng = coder(B, M, N, seed=B * 100 + M * 10 + N)
    x = rng.uniform(size=(B, N))
    got = mod.forward(x)
    want = numpy_forward(mod.A, mod.c, x, np.zeros((B, M)), mod.alive_)
    for key in want:
        assert np.array_equal(got[key], want[key]), key


@pytest.mark.parametrize(("B", "M", "N"), SHAPES)
def test_spring_is_numpys_to_the_bit(B, M, N):
    mod, _ = coder(B, M, N, seed=7 + M + N)
    assert np.array_equal(mod._spring(), numpy_spring(mod.c, mod._spring_scale, mod.alive_))


@pytest.mark.parametrize(("B", "M", "N"), SHAPES)
def test_published_outputs_are_numpys_to_the_bit(B, M, N):
    mod, rng = coder(B, M, N, seed=5 + B)
    x, active = rng.uniform(size=(B, N)), rng.uniform(size=B) < 0.7
    for port in ("phi", "g", "recon", "recon_error"):
        mod.out[port][:] = 9.0
    f = mod.forward(x)
    mod._publish(f, x, active)
    recon = np.einsum("bm,bmn->bn", f["phi"], mod.c)
    err = x - recon
    wants = {"phi": f["phi"], "g": f["g"], "recon": recon, "recon_error": np.einsum("bn,bn->b", err, err)}
    for port, want in wants.items():
        got = mod.out[port]
        assert np.array_equal(got[active], want[active]) and (got[~active] == 9.0).all(), port


@pytest.mark.parametrize(("B", "M", "N"), SHAPES)
def test_published_parameters_and_clamp_are_numpys_to_the_bit(B, M, N):
    mod, _ = coder(B, M, N, seed=3)
    mod._publish_params()
    assert np.array_equal(mod.out["info"], np.einsum("bmki,bmkj->bmij", mod.A, mod.A))
    assert np.array_equal(mod.out["centres"], mod.c) and np.array_equal(mod.out["alive"], mod.alive_)
    A0, cap = mod.A.copy(), 2.5
    k.clamp(mod.A, cap, False)
    norms = np.linalg.norm(A0, axis=3)
    assert np.array_equal(mod.A, A0 * np.minimum(1.0, cap / np.maximum(norms, 1e-300))[..., None])


@pytest.mark.parametrize("n", [1, 2, 7, 8, 9, 16, 127, 128, 129, 200, 1000, 5000])
def test_pairwise_sum_is_numpys(n):
    rng = np.random.default_rng(n)
    a = rng.normal(size=n) * np.exp(4 * rng.normal(size=n))
    assert 0.0 + k.pairwise(a, 0, n) == a.sum()


def test_a_learning_step_is_numpys_to_the_bit():
    """apply, clamp and the eligibility of one reinforcement tick, fused, against their numpy forms."""
    B, M, N = 6, 8, 2
    mod, rng = coder(B, M, N, seed=11)
    for name in ("elig_c", "elig_A", "stored_hd", "stored_dA"):
        setattr(mod, name, rng.normal(size=getattr(mod, name).shape))
    mod.stored_phi[:] = rng.dirichlet(np.ones(M), size=B)
    mod.elig_valid[:] = [True, True, False, True, True, False]
    mod.has_stored[:] = [True, False, True, True, True, True]
    active = np.array([True, True, True, False, True, True])
    error, credit = rng.normal(size=B), rng.normal(size=(B, M))
    c0, A0, ec0, eA0 = mod.c.copy(), mod.A.copy(), mod.elig_c.copy(), mod.elig_A.copy()
    ctx = StepContext(True, False, active, np.full(B, 100, np.int64), np.zeros(B, np.int64))
    mod._learn(error, active, ctx, credit, active & mod.has_stored)

    p = mod.params
    e = error * (active & np.array([True, True, False, True, True, False]))
    c = c0 + p.lr_centre.start * (e[:, None, None] * ec0)
    A = A0 + p.lr_shape.start * (e[:, None, None, None] * eA0)
    A *= np.minimum(1.0, (1.0 / p.min_width) / np.maximum(np.linalg.norm(A, axis=3), 1e-300))[..., None]
    rows = active & np.array([True, False, True, True, True, True])
    beta = mod.stored_phi * (credit - np.einsum("bm,bm->b", credit, mod.stored_phi)[:, None])
    elig_c = np.where(rows[:, None, None], ec0 * p.trace + beta[..., None] * mod.stored_hd, ec0)
    elig_A = np.where(rows[:, None, None, None], eA0 * p.trace + beta[..., None, None] * mod.stored_dA, eA0)
    assert np.array_equal(mod.c, c) and np.array_equal(mod.A, A)
    assert np.array_equal(mod.elig_c, elig_c) and np.array_equal(mod.elig_A, elig_A)
    assert mod.elig_valid.tolist() == [True, True, True, True, True, True]
