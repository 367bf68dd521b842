"""The CMAC's hashed tile index, compiled (numba, cached on disk): see :mod:`animat.behaviours.coders.cmac`.

For tiling t with tile coordinates c_0 … c_{N−1}, on unsigned 64-bit integers (mod 2^64)::

    h ← t;  for each d: h ← mix(h · K + c_d + 1);   index = h mod H
    mix(z) = splitmix64's finaliser: z ← (z ⊕ (z ≫ 30)) · M1;  z ← (z ⊕ (z ≫ 27)) · M2;  z ← z ⊕ (z ≫ 31)

with K = 0x9E3779B97F4A7C15, M1 = 0xBF58476D1CE4E5B9, M2 = 0x94D049BB133111EB. A loop per tile
(16 inputs, 8 tilings: 128 mixes) costs about as much as one numpy call; in numpy it was ~130 calls a tick.
"""

from __future__ import annotations

import numba
import numpy as np

_K = np.uint64(0x9E3779B97F4A7C15)
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_ONE, _S30, _S27, _S31 = np.uint64(1), np.uint64(30), np.uint64(27), np.uint64(31)


@numba.njit(cache=True, nogil=True)
def hash_tiles(tiling: np.ndarray, coords: np.ndarray, size: int, out: np.ndarray) -> None:
    """``out[m, t]`` = the table index of tile ``coords[m, t]`` (M, T, N) of tiling ``tiling[t]``."""
    H = np.uint64(size)
    for m in range(coords.shape[0]):
        for t in range(coords.shape[1]):
            h = np.uint64(tiling[t])
            for d in range(coords.shape[2]):
                h = h * _K + np.uint64(coords[m, t, d]) + _ONE
                h ^= h >> _S30
                h *= _M1
                h ^= h >> _S27
                h *= _M2
                h ^= h >> _S31
            out[m, t] = np.int64(h % H)
