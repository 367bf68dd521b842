"""The TD(λ) critic's tick after its predictions, compiled (numba, cached on disk): see
:mod:`animat.behaviours.learners.td_critic`.

The critic's predictions V = v·φ stay numpy ``einsum`` calls: a loop sums in another order
than einsum's vectorised one, and would move V in its last bit. Everything else the critic
does in a tick is elementwise, and done here in the order numpy did it, one operation at a
time (no fast-math: no reassociation, no fused multiply-add), so the numbers are the same to
the bit. In numpy it was about 20 calls a tick; here it is two.
"""

from __future__ import annotations

import numba
import numpy as np

_JIT = {"cache": True, "nogil": True}

LEARN_NONE, LEARN_STEP, LEARN_DEFER = 0, 1, 2  # no learning, Δv applied now, Δv summed into pending


@numba.njit(**_JIT)
def td_error_and_update(v: np.ndarray, r: np.ndarray, done: np.ndarray, active: np.ndarray,
                        has_prev: np.ndarray, prev_value: np.ndarray, gamma: float, lr: np.ndarray,
                        mode: int, trace: np.ndarray, w: np.ndarray, pending: np.ndarray,
                        td_error: np.ndarray, update_size: np.ndarray) -> None:
    """V ← 0 at terminal rows; e_TD = (r + γV − V_prev)·live (eq. 2.3.8), written to the active rows of
    ``td_error``; then Δv = α e_TD ē (eq. 2.3.11) for every row (0 where not live), added to ``w``
    (with max|Δv| to ``update_size`` of the live rows) or to ``pending``, as ``mode`` says."""
    B, n = trace.shape
    for b in range(B):
        if done[b]:
            v[b] = 0.0
        live = 1.0 if active[b] and has_prev[b] else 0.0
        delta = v[b] * gamma
        delta = delta + r[b]
        delta = delta - prev_value[b]
        delta = delta * live
        if active[b]:
            td_error[b] = delta
        if mode == LEARN_NONE:
            continue
        step = lr[b] * delta
        if mode == LEARN_STEP:
            big = 0.0
            for i in range(n):
                dw = trace[b, i] * step
                w[b, i] = w[b, i] + dw
                a = abs(dw)
                if big == big and (a > big or a != a):  # the max, NaN winning, as numpy's max
                    big = a
            if live != 0.0:
                update_size[b] = big
        else:
            for i in range(n):
                pending[b, i] = pending[b, i] + trace[b, i] * step


@numba.njit(**_JIT)
def trace_and_outputs(v: np.ndarray, phi: np.ndarray, done: np.ndarray, active: np.ndarray,
                      decay: np.ndarray, gain: np.ndarray, trace: np.ndarray,
                      prev_value: np.ndarray, has_prev: np.ndarray, value: np.ndarray) -> None:
    """ē ← γλ ē + φ (accumulating: ``gain`` 1, and 1 · φ is φ to the bit) or λ ē + (1 − λ) φ (eq. 2.3.10)
    in the active rows, 0 at a terminal one; V (0 at terminal rows) becomes the active rows' ``value``
    and next tick's V_prev."""
    B, n = trace.shape
    for b in range(B):
        if not active[b]:
            continue
        if done[b]:
            v[b] = 0.0
            for i in range(n):
                trace[b, i] = 0.0
        else:
            for i in range(n):
                trace[b, i] = trace[b, i] * decay[b] + gain[b] * phi[b, i]
        prev_value[b] = v[b]
        has_prev[b] = True
        value[b] = v[b]


@numba.njit(**_JIT)
def apply_pending(mask: np.ndarray, per_set: int, trials_in_set: np.ndarray, pending: np.ndarray, w: np.ndarray,
                  update_size: np.ndarray) -> None:
    """A trial ended in the rows of ``mask``: with ``per_set`` > 0 count it into the row's set, and where a set
    (or, with ``per_set`` 0, the trial) is complete, apply the summed Δv: max|Δv| to ``update_size``,
    w ← w + Δv, pending ← 0."""
    B, n = w.shape
    for b in range(B):
        if not mask[b]:
            continue
        if per_set > 0:
            count = trials_in_set[b] + 1
            if count < per_set:
                trials_in_set[b] = count
                continue
            trials_in_set[b] = 0
        big = 0.0
        for i in range(n):
            a = abs(pending[b, i])
            if big == big and (a > big or a != a):  # the max, NaN winning, as numpy's max
                big = a
            w[b, i] = w[b, i] + pending[b, i]
            pending[b, i] = 0.0
        update_size[b] = big
