"""The BOXES coder's tick, compiled (numba, cached on disk): see :mod:`animat.behaviours.coders.boxes`.

Integer work only (counting cut points, one-hot writes), so it is exact. In numpy it was three calls
per input dimension plus eight for the one-hot write; here it is one.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def box_codes(xs: np.ndarray, cuts: np.ndarray, starts: np.ndarray, strides: np.ndarray, bounds: np.ndarray,
              check_bounds: bool, active: np.ndarray, code: np.ndarray, index: np.ndarray) -> None:
    """For each active row: the cell of ``xs[b]`` (dimension d's cut points are ``cuts[starts[d]:starts[d+1]]``;
    a value on a cut is in the cell above it, as ``searchsorted(side="right")``, and NaN above every cut),
    −1 when a value lies outside ``bounds`` (with ``check_bounds``); its one-hot ``code`` and ``index``."""
    B, D = xs.shape
    for b in range(B):
        if not active[b]:
            continue
        cell = 0
        for d in range(D):
            x = xs[b, d]
            above = 0
            for j in range(starts[d], starts[d + 1]):
                if not x < cuts[j]:  # x ≥ cut, or NaN
                    above += 1
            cell += above * strides[d]
        if check_bounds:
            for d in range(D):
                if xs[b, d] < bounds[d, 0] or xs[b, d] > bounds[d, 1]:
                    cell = -1
        old = index[b]
        if old >= 0:
            code[b, old] = 0.0
        if cell >= 0:
            code[b, cell] = 1.0
        index[b] = cell
