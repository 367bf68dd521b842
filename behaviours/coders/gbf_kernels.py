"""The GBF coder's reinforcement bookkeeping, compiled (numba, cached on disk): see
:mod:`animat.behaviours.coders.gbf`.

The sums (``einsum``), ``inv``, ``slogdet`` and ``exp`` stay numpy calls (a loop would sum in another
order, LAPACK and numpy's ``exp`` round their own way); what is here is elementwise, in numpy's order
of operations, one at a time (no fast-math), so the numbers are the same to the bit.
"""

from __future__ import annotations

import numba
import numpy as np

_JIT = {"cache": True, "nogil": True}


@numba.njit(**_JIT)
def eligibility(phi: np.ndarray, credit: np.ndarray, mean: np.ndarray, rows: np.ndarray, decay: float,
                hd: np.ndarray, dA: np.ndarray, elig_c: np.ndarray, elig_A: np.ndarray, elig_s: np.ndarray) -> None:
    """β = φ (credit − credit·φ) (``mean`` = credit·φ per row), then in ``rows``: ē ← λ ē + β ∂ln g/∂θ
    for the centres (``hd`` = H d), the fields (``dA``) and the scale logits (∂ = 1)."""
    B, M, N = elig_c.shape
    for b in range(B):
        if not rows[b]:
            continue
        for m in range(M):
            beta = phi[b, m] * (credit[b, m] - mean[b])
            for i in range(N):
                elig_c[b, m, i] = elig_c[b, m, i] * decay + beta * hd[b, m, i]
                for j in range(N):
                    elig_A[b, m, i, j] = elig_A[b, m, i, j] * decay + beta * dA[b, m, i, j]
            elig_s[b, m] = elig_s[b, m] * decay + beta


@numba.njit(**_JIT)
def store(active: np.ndarray, phi: np.ndarray, hd: np.ndarray, A: np.ndarray, inv: np.ndarray, Ad: np.ndarray,
          d: np.ndarray, shape: int, stored_phi: np.ndarray, stored_hd: np.ndarray, stored_dA: np.ndarray,
          has_stored: np.ndarray) -> None:
    """Keep, for the active rows, φ, H d and ∂ln g/∂A: ``shape`` 1 (full) A⁻ᵀ − (A d) dᵀ with ``inv`` = A⁻¹,
    2 (diagonal) 1/a − a d² on the diagonal, 0 (fixed fields) nothing: the point the next tick's credit
    is judged at."""
    B, M, N = hd.shape
    for b in range(B):
        if not active[b]:
            continue
        for m in range(M):
            stored_phi[b, m] = phi[b, m]
            for i in range(N):
                stored_hd[b, m, i] = hd[b, m, i]
                for j in range(N):
                    if shape == 1:
                        grad = inv[b, m, j, i] - Ad[b, m, i] * d[b, m, j]
                    elif shape == 2 and i == j:
                        a = A[b, m, i, i]
                        grad = 1.0 / a - a * d[b, m, i] * d[b, m, i]
                    else:
                        grad = 0.0
                    stored_dA[b, m, i, j] = grad
        has_stored[b] = True
