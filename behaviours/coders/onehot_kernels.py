"""The one-hot coder's tick, compiled (numba, cached on disk): see :mod:`animat.behaviours.coders.onehot`.
Exact (it writes zeros and ones); one call a tick where numpy made five."""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def onehot(index: np.ndarray, active: np.ndarray, out: np.ndarray) -> None:
    """Row b of ``out`` (B, n) becomes the code of ``index[b]`` (all zeros outside 0..n−1), in the active rows."""
    B, n = out.shape
    for b in range(B):
        if not active[b]:
            continue
        for i in range(n):
            out[b, i] = 0.0
        k = index[b]
        if 0 <= k < n:
            out[b, k] = 1.0
