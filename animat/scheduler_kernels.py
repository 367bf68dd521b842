"""The tick loop's per-row bookkeeping, compiled (numba, cached on disk): see :mod:`animat.scheduler`.

Which rows' trials end, which rows advance, and the counters of the rows that did: integer and
boolean work and one masked sum (a trial's return), so exact. In numpy it was nine calls a tick.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def trial_ends(steps: np.ndarray, max_steps: int, done: np.ndarray, cut: np.ndarray, active: np.ndarray,
               ended: np.ndarray) -> int:
    """``ended`` ← active and (at ``max_steps``, ``done`` or the world's ``cut``); returns how many."""
    count = 0
    for b in range(steps.shape[0]):
        end = active[b] and (steps[b] >= max_steps or done[b] or cut[b])
        ended[b] = end
        if end:
            count += 1
    return count


@numba.njit(cache=True, nogil=True)
def advancing(active: np.ndarray, ended: np.ndarray, advance: np.ndarray) -> None:
    """``advance`` ← active and not ended: the rows the world moves this tick."""
    for b in range(active.shape[0]):
        advance[b] = active[b] and not ended[b]


@numba.njit(cache=True, nogil=True)
def count_transition(advance: np.ndarray, learn: bool, steps: np.ndarray, t: np.ndarray, ret: np.ndarray,
                     reward: np.ndarray) -> None:
    """The rows that advanced: one more step in the trial (and learning step), the reward into the return."""
    for b in range(advance.shape[0]):
        if advance[b]:
            steps[b] += 1
            if learn:
                t[b] += 1
            ret[b] = ret[b] + reward[b]
