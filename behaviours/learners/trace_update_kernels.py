"""The update w ← w + (α e · live) ē shared by ``ase`` (eq. 2 of Barto, Sutton & Anderson 1983) and
``bernoulli_actor`` (REINFORCE along its trace), compiled (numba, cached on disk).

Elementwise, in numpy's order of operations ((α e) · live first, then times ē, then added), one at a
time (no fast-math), so the numbers are those the numpy update gave, to the bit.
"""

from __future__ import annotations

import numba
import numpy as np

_JIT = {"cache": True, "nogil": True}


@numba.njit(**_JIT)
def learn(w: np.ndarray, trace: np.ndarray, lr: np.ndarray, error: np.ndarray, active: np.ndarray,
          has_prev: np.ndarray) -> None:
    """w ← w + (α r̂ · live) e for every row (eq. 2), live = active and acted in this trial."""
    B, n = w.shape
    for b in range(B):
        step = lr[b] * error[b]
        step = step * (1.0 if active[b] and has_prev[b] else 0.0)
        for i in range(n):
            w[b, i] = w[b, i] + step * trace[b, i]
