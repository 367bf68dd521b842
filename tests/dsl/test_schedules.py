"""Schedules evaluated per row: the compiled linear form is numpy's arithmetic to the bit, and the
values are the thesis-style annealing a scenario writes (``{linear: [start, end], over: N}``)."""

from __future__ import annotations

import numpy as np
import pytest

from animat.dsl.schedules import Schedule


def numpy_linear(s: Schedule, t) -> np.ndarray:
    """The linear schedule as it was written in numpy before it was compiled."""
    frac = np.minimum(np.asarray(t, dtype=float) / s.over, 1.0)
    return s.start + (s.end - s.start) * frac


@pytest.mark.parametrize("per_row", [False, True])
def test_linear_is_numpys_arithmetic_to_the_bit(per_row):
    rng = np.random.default_rng(3)
    for _ in range(300):
        over = int(rng.integers(1, 10**6))
        start, end = (float(rng.normal() * 10.0 ** rng.integers(-6, 3)) for _ in range(2))
        t = rng.integers(0, 2 * over, size=int(rng.integers(1, 64)))
        s = Schedule(kind="linear", start=start, end=end, over=over)
        if per_row:  # a row_params batch: one start per row (animat/row_params.py)
            s = s.model_copy(update={"start": rng.normal(size=t.shape[0])})
        got = s.at(t)
        assert got.shape == t.shape and np.array_equal(got, numpy_linear(s, t))


def test_linear_values_and_shapes():
    s = Schedule(kind="linear", start=0.5, end=0.0, over=40000)
    assert s.at(0) == 0.5 and s.at(20000) == 0.25 and s.at(40000) == 0.0 and s.at(10**6) == 0.0
    assert isinstance(s.at(7), float)
    assert s.at(np.array([[0, 40000]])).tolist() == [[0.5, 0.0]]


def test_exponential_and_constant():
    s = Schedule(kind="exponential", start=0.5, end=0.005, over=1000)
    assert s.at(np.array([0, 1000, 5000])) == pytest.approx([0.5, 0.005, 0.005], rel=1e-12)
    assert s.at(500) == pytest.approx(0.05, rel=1e-12)
    assert Schedule(start=0.3).at(np.arange(4)) == 0.3


@pytest.mark.parametrize("spec", [{"kind": "constant", "start": 0.3},
                                  {"kind": "linear", "start": 0.5, "end": 0.1, "over": 100},
                                  {"kind": "exponential", "start": 0.5, "end": 0.1, "over": 100}])
def test_out_receives_the_values_a_plain_call_returns(spec):
    s, t = Schedule(**spec), np.array([0, 30, 100, 250])
    out = np.full(4, np.nan)
    assert s.at(t, out) is out and np.array_equal(out, np.broadcast_to(s.at(t), (4,)))
