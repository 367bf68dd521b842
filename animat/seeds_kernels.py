"""Serving buffered random numbers to a batch, compiled (numba, cached on disk): see
:class:`animat.seeds.RunStreams`. It copies numbers the Generators drew (exact); in numpy a draw
was about eight calls, here it is two.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def needs_refill(pos: np.ndarray, k: int, chunk: int, mask: np.ndarray) -> bool:
    """Whether a drawing row (one of ``mask``) has fewer than ``k`` numbers left."""
    for b in range(pos.shape[0]):
        if pos[b] + k > chunk and mask[b]:
            return True
    return False


@numba.njit(cache=True, nogil=True)
def serve(buf: np.ndarray, pos: np.ndarray, k: int, chunk: int, mask: np.ndarray, out: np.ndarray) -> None:
    """``out[b]`` = the next ``k`` numbers of row b's buffer (the last one repeated past its end, for a
    row that does not draw); the drawing rows move on by ``k``."""
    for b in range(pos.shape[0]):
        for j in range(k):
            out[b, j] = buf[b, min(pos[b] + j, chunk - 1)]
        if mask[b]:
            pos[b] += k
