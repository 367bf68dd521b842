"""The random walk's transitions and resets, compiled (numba, cached on disk): see
:mod:`animat.worlds.random_walk`. Integer work and table look-ups only, so exact; in numpy a
tick was eight calls and a reset seven, here each is one.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def publish(pos: np.ndarray, state_of: np.ndarray, done_of: np.ndarray, reward_of: np.ndarray, state: np.ndarray,
            position: np.ndarray, done: np.ndarray, reward: np.ndarray) -> None:
    """Every row's outputs, functions of its position alone."""
    for b in range(pos.shape[0]):
        p = pos[b]
        state[b] = state_of[p]
        position[b] = p
        done[b] = done_of[p]
        reward[b] = reward_of[p]


@numba.njit(cache=True, nogil=True)
def step(moves: np.ndarray, drawn: np.ndarray, use_moves: bool, walk: np.ndarray, t: np.ndarray, pos: np.ndarray,
         mask: np.ndarray) -> None:
    """Move the rows of ``mask`` one step: the next move of their walk in ``moves`` (B, K, L), or ``drawn``."""
    for b in range(pos.shape[0]):
        if mask[b]:
            pos[b] += moves[b, walk[b], t[b]] if use_moves else drawn[b]
            t[b] += 1


@numba.njit(cache=True, nogil=True)
def reset(mask: np.ndarray, mid: int, walks: int, pos: np.ndarray, t: np.ndarray, walk: np.ndarray) -> None:
    """Start a trial in the rows of ``mask``: the middle state, and (``walks`` > 0) the set's next walk."""
    for b in range(pos.shape[0]):
        if mask[b]:
            pos[b] = mid
            t[b] = 0
            if walks > 0:
                walk[b] = (walk[b] + 1) % walks
