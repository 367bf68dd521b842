"""The trial-end bookkeeping compiled in animat/scheduler_kernels.py against the numpy it replaced."""

from __future__ import annotations

import numpy as np
import pytest

from animat import scheduler_kernels as k

B = 50


@pytest.fixture
def rng():
    return np.random.default_rng(4)


def test_ended_rows_and_closed_trials(rng):
    ended, done = rng.uniform(size=B) < 0.3, rng.uniform(size=B) < 0.5
    truncated = np.zeros(B, bool)
    rows, cut = np.full(B, -1), np.zeros(B, bool)
    n = k.ended_rows(ended, done, truncated, rows, cut)
    idx = ended.nonzero()[0]
    assert n == len(idx) and rows[:n].tolist() == idx.tolist()
    assert np.array_equal(cut[:n], ~done[idx]) and np.array_equal(truncated, ended & ~done)

    tip, trial = rng.integers(0, 9, B), rng.integers(0, 99, B)
    labels, steps, ret = rng.integers(0, 1000, B), rng.integers(1, 50, B), rng.normal(size=B)
    tip0, trial0 = tip.copy(), trial.copy()
    outs = [np.zeros(n, np.int64), np.zeros(n, np.int64), np.zeros(n, np.int64), np.zeros(n), np.zeros(n, np.int64),
            np.zeros(n, bool)]
    k.close_trials(idx, 8, tip, trial, labels, steps, ret, *outs)
    got_trial, got_run, got_steps, got_ret, done_in_phase, finished = outs
    assert got_trial.tolist() == tip0[idx].tolist() and got_run.tolist() == labels[idx].tolist()
    assert got_steps.tolist() == steps[idx].tolist() and np.array_equal(got_ret, ret[idx])
    assert done_in_phase.tolist() == (tip0[idx] + 1).tolist() and np.array_equal(finished, tip0[idx] + 1 >= 8)
    want_tip, want_trial = tip0.copy(), trial0.copy()
    want_tip[idx] += 1
    want_trial[idx] += 1
    assert np.array_equal(tip, want_tip) and np.array_equal(trial, want_trial)


@pytest.mark.parametrize(("below", "for_trials"), [(True, 1), (True, 3), (False, 2)])
def test_stop_streaks_count_successive_trials(rng, below, for_trials):
    streak, idx = rng.integers(0, 4, B), np.sort(rng.choice(B, 20, replace=False))
    values = rng.normal(size=20)
    values[3] = np.nan  # meets neither criterion
    finished = rng.uniform(size=20) < 0.2
    streak0, finished0 = streak.copy(), finished.copy()
    k.stop_streak(values, below, 0.1, for_trials, idx, streak, finished)
    cond = values < 0.1 if below else values > 0.1
    run_of = np.where(cond, streak0[idx] + 1, 0)
    want = streak0.copy()
    want[idx] = run_of
    assert np.array_equal(streak, want) and np.array_equal(finished, finished0 | (run_of >= for_trials))


def test_clear_rows(rng):
    steps, ret, truncated = rng.integers(1, 9, B), rng.normal(size=B), np.ones(B, bool)
    idx = np.array([0, 7, 49])
    k.clear_rows(idx, steps, ret, truncated)
    assert (steps[idx] == 0).all() and (ret[idx] == 0).all() and not truncated[idx].any()
    assert (np.delete(steps, idx) > 0).all() and np.delete(truncated, idx).all()
