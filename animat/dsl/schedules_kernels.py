"""A linear schedule evaluated per row, compiled (numba, cached on disk): see
:meth:`animat.dsl.schedules.Schedule.at`.

In numpy a linear rate was five calls on a (B,) array (about 8 µs at B = 1, five rates a tick in
the chapter 4 network); here it is one. The arithmetic is numpy's, in its order, one operation at a
time (no fast-math): t / over, min(·, 1), start + (end − start) · frac, so the values are the same
to the bit. The exponential form keeps numpy's ``power``, whose last bit depends on the CPU.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def linear(start: float, starts: np.ndarray, end: float, over: int, t: np.ndarray, out: np.ndarray) -> None:
    """out[b] = s_b + (end − s_b) · min(t_b / over, 1), with s_b = ``starts[b]`` (one start per row), or
    ``start`` for every row when ``starts`` is empty."""
    same = starts.shape[0] == 0
    for b in range(t.shape[0]):
        s = start if same else starts[b]
        frac = t[b] / over
        if frac > 1.0:
            frac = 1.0
        out[b] = s + (end - s) * frac
