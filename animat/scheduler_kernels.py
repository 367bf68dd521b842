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


@numba.njit(cache=True, nogil=True)
def ended_rows(ended: np.ndarray, done: np.ndarray, truncated: np.ndarray, rows: np.ndarray,
               rows_truncated: np.ndarray) -> int:
    """The rows of ``ended`` into ``rows`` (ascending); each one's trial ``truncated`` (cut short: not
    ``done``), into ``truncated`` and ``rows_truncated`` over those rows. Returns how many."""
    k = 0
    for b in range(ended.shape[0]):
        if ended[b]:
            cut = not done[b]
            truncated[b] = cut
            rows[k] = b
            rows_truncated[k] = cut
            k += 1
    return k


@numba.njit(cache=True, nogil=True)
def close_trials(rows: np.ndarray, trials: int, trial_in_phase: np.ndarray, trial: np.ndarray, labels: np.ndarray,
                 steps: np.ndarray, ret: np.ndarray, out_trial: np.ndarray, out_run: np.ndarray,
                 out_steps: np.ndarray, out_ret: np.ndarray, done_in_phase: np.ndarray,
                 finished: np.ndarray) -> None:
    """For the ended ``rows``: their trial in the phase, run label, steps and return (the record), then
    one more trial counted (in the phase and in all); ``finished`` once ``trials`` are done in the phase."""
    for i in range(rows.shape[0]):
        b = rows[i]
        out_trial[i] = trial_in_phase[b]
        out_run[i] = labels[b]
        out_steps[i] = steps[b]
        out_ret[i] = ret[b]
        n = trial_in_phase[b] + 1
        trial_in_phase[b] = n
        trial[b] += 1
        done_in_phase[i] = n
        finished[i] = n >= trials


@numba.njit(cache=True, nogil=True)
def stop_streak(values: np.ndarray, below: bool, threshold: float, for_trials: int, rows: np.ndarray,
                streak: np.ndarray, finished: np.ndarray) -> None:
    """A stop criterion over the ended ``rows`` (``values`` over them): a row's ``streak`` of successive
    trials with value < ``threshold`` (``below``) or > it grows by one, or restarts at 0; the row is
    ``finished`` once its streak reaches ``for_trials``."""
    for i in range(rows.shape[0]):
        b = rows[i]
        met = values[i] < threshold if below else values[i] > threshold
        run = streak[b] + 1 if met else 0
        streak[b] = run
        if run >= for_trials:
            finished[i] = True


@numba.njit(cache=True, nogil=True)
def clear_rows(rows: np.ndarray, steps: np.ndarray, ret: np.ndarray, truncated: np.ndarray) -> None:
    """A trial starts in ``rows``: no steps, no return, not truncated."""
    for i in range(rows.shape[0]):
        b = rows[i]
        steps[b] = 0
        ret[b] = 0.0
        truncated[b] = False
