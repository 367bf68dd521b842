"""The Gaussian unit's tick around its sums, compiled (numba, cached on disk): see
:mod:`animat.behaviours.learners.gaussian_actor`.

μ = Wφ, Sφ and the credit Σ_a W[a, :] d_a stay numpy ``einsum`` calls (a loop would sum in another
order and move them in their last bit), and the normal draws stay the run's streams. The rest is
elementwise and done here in numpy's order of operations, one at a time (no fast-math), so the
numbers are the same to the bit; over a wide code (a 4,096-tile CMAC) it is also one pass over the
(A, n) arrays where numpy made three.
"""

from __future__ import annotations

import numba
import numpy as np

_JIT = {"cache": True, "nogil": True}


@numba.njit(**_JIT)
def _clip(v: float, lo: float, hi: float) -> float:
    """numpy's clip for lo ≤ hi: NaN stays NaN (the bounds are positive: no signed-zero ties)."""
    if v < lo:
        v = lo
    if v > hi:
        v = hi
    return v


@numba.njit(**_JIT)
def learn(w: np.ndarray, s: np.ndarray, trace_mu: np.ndarray, trace_sigma: np.ndarray, error: np.ndarray,
          bias: float, lr_mean: np.ndarray, lr_sigma: np.ndarray, learn_sigma: bool, lo: float, hi: float,
          active: np.ndarray, has_prev: np.ndarray) -> None:
    """W += α_μ (e − b)·live ē_μ and S += α_σ (e − b)·live ē_σ in every row, then S clipped to [lo, hi] in the
    live rows; nothing at all when no row is live (live: active and acted in this trial)."""
    B, A, n = w.shape
    anyone = False
    for b in range(B):
        if active[b] and has_prev[b]:
            anyone = True
    if not anyone:
        return
    for b in range(B):
        live = active[b] and has_prev[b]
        err = (error[b] - bias) * (1.0 if live else 0.0)
        mean_step = lr_mean[b] * err
        sigma_step = lr_sigma[b] * err
        for a in range(A):
            for i in range(n):
                w[b, a, i] = w[b, a, i] + trace_mu[b, a, i] * mean_step
            if learn_sigma:
                for i in range(n):
                    v = s[b, a, i] + trace_sigma[b, a, i] * sigma_step
                    s[b, a, i] = _clip(v, lo, hi) if live else v


@numba.njit(**_JIT)
def act(mu: np.ndarray, sig: np.ndarray, draw: np.ndarray, stochastic: bool, lo: float, hi: float,
        decay: float, phi: np.ndarray, active: np.ndarray, trace_mu: np.ndarray, trace_sigma: np.ndarray,
        d: np.ndarray, out_mu: np.ndarray, out_sigma: np.ndarray, out_action: np.ndarray) -> None:
    """σ ← clip(σ) (every row); in the active rows y = μ + σ·draw (or μ), the outputs, the traces
    ē ← λ ē + coef·φ with coef = y − μ and ((y − μ)² − σ²)/σ, and d ← (y − μ)/σ² for the credit."""
    B, A, n = trace_mu.shape
    for b in range(B):
        for a in range(A):
            sig[b, a] = _clip(sig[b, a], lo, hi)
        if not active[b]:
            continue
        for a in range(A):
            m, sd = mu[b, a], sig[b, a]
            y = draw[b, a] * sd + m if stochastic else m
            out_mu[b, a] = m
            out_sigma[b, a] = sd
            out_action[b, a] = y
            dev = y - m
            g = dev * dev
            g = g - sd * sd
            g = g / sd
            for i in range(n):
                trace_mu[b, a, i] = trace_mu[b, a, i] * decay + dev * phi[b, i]
                trace_sigma[b, a, i] = trace_sigma[b, a, i] * decay + g * phi[b, i]
            d[b, a] = dev / (sd * sd)
