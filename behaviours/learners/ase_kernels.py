"""The ASE's tick around its sum s = w·x, compiled (numba, cached on disk): see
:mod:`animat.behaviours.learners.ase`.

s stays a numpy ``einsum`` (a loop would sum in another order and move s in its last bit), and
so does the logistic variant's probability (numpy's ``exp`` is not libm's on every CPU). What is
left is elementwise, done here in numpy's order of operations, one at a time (no fast-math), so
the numbers are the same to the bit.
"""

from __future__ import annotations

import numba
import numpy as np

_JIT = {"cache": True, "nogil": True}


@numba.njit(**_JIT)
def act(s: np.ndarray, prob: np.ndarray, draw: np.ndarray, rule: int, noise: float, keep: float, fresh: float,
        x: np.ndarray, w: np.ndarray, active: np.ndarray, trace: np.ndarray, has_prev: np.ndarray,
        action: np.ndarray, push: np.ndarray, activation: np.ndarray, credit: np.ndarray) -> None:
    """The action of the active rows, their trace e ← δ e + ((1 − δ) c) x (eq. 3) and outputs.

    ``rule`` 0: push = s ≥ 0; 1: push = s + σ·draw ≥ 0 (``draw``: standard normals); 2: push =
    draw < p (``draw``: uniforms; p = ``prob``, the logistic of s); 3: push = p ≥ ½. c = y = 2 push − 1
    for rules 0 and 1, push − ½ for 2 and 3. ``keep`` = δ, ``fresh`` = 1 − δ."""
    B, n = trace.shape
    for b in range(B):
        if not active[b]:
            continue
        if rule == 0:
            up = s[b] >= 0.0
        elif rule == 1:
            up = s[b] + noise * draw[b] >= 0.0
        elif rule == 2:
            up = draw[b] < prob[b]
        else:
            up = prob[b] >= 0.5
        p = 1.0 if up else 0.0
        y = 2.0 * p - 1.0
        c = y if rule <= 1 else p - 0.5
        coef = fresh * c
        for i in range(n):
            trace[b, i] = trace[b, i] * keep + coef * x[b, i]
            credit[b, i] = c * w[b, i]
        action[b] = y
        push[b] = p
        activation[b] = s[b]
        has_prev[b] = True
