"""The Bernoulli unit's tick around p = σ(w·φ), compiled (numba, cached on disk): see
:mod:`animat.behaviours.learners.bernoulli_actor`.

w·φ stays a numpy ``einsum`` and σ numpy's ``exp`` (a loop would sum in another order, and numpy's
``exp`` is not libm's on every CPU); the rest is elementwise, in numpy's order of operations, one
at a time (no fast-math), so the numbers are the same to the bit.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def act(e: np.ndarray, draw: np.ndarray, stochastic: bool, decay: float, phi: np.ndarray, w: np.ndarray,
        active: np.ndarray, trace: np.ndarray, has_prev: np.ndarray, action: np.ndarray, prob: np.ndarray,
        credit: np.ndarray) -> None:
    """In the active rows, with ``e`` = exp(−w·φ): p = 1 / (1 + e), y = [draw < p] (or [p ≥ ½]),
    ē ← λ ē + (y − p) φ, the outputs y, p and credit (y − p) w."""
    B, n = trace.shape
    for b in range(B):
        if not active[b]:
            continue
        p = 1.0 / (1.0 + e[b])
        up = draw[b] < p if stochastic else p >= 0.5
        y = 1.0 if up else 0.0
        score = y - p
        for i in range(n):
            trace[b, i] = trace[b, i] * decay + score * phi[b, i]
            credit[b, i] = score * w[b, i]
        action[b] = y
        prob[b] = p
        has_prev[b] = True
