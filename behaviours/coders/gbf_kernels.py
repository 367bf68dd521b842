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


@numba.njit(**_JIT)
def apply(e: np.ndarray, rate_c: np.ndarray, rate_A: np.ndarray, rate_s: np.ndarray, shape: bool, scales: bool,
          elig_c: np.ndarray, elig_A: np.ndarray, elig_s: np.ndarray, c: np.ndarray, A: np.ndarray,
          logit: np.ndarray) -> None:
    """θ ← θ + α (e ē) for the centres, the fields (with ``shape``) and the scale logits (with ``scales``)."""
    B, M, N = c.shape
    for b in range(B):
        for m in range(M):
            for i in range(N):
                c[b, m, i] = c[b, m, i] + rate_c[b] * (e[b] * elig_c[b, m, i])
                if shape:
                    for j in range(N):
                        A[b, m, i, j] = A[b, m, i, j] + rate_A[b] * (e[b] * elig_A[b, m, i, j])
            if scales:
                logit[b, m] = logit[b, m] + rate_s[b] * (e[b] * elig_s[b, m])


@numba.njit(**_JIT)
def clamp_rows(A: np.ndarray, norms: np.ndarray, cap: float) -> None:
    """A ← A · min(1, cap / max(|row|, 1e-300)), ``norms`` (B, M, N) the norms of A's rows."""
    B, M, N, _ = A.shape
    for b in range(B):
        for m in range(M):
            for i in range(N):
                f = cap / max(norms[b, m, i], 1e-300) if norms[b, m, i] == norms[b, m, i] else norms[b, m, i]
                f = min(1.0, f) if f == f else f
                for j in range(N):
                    A[b, m, i, j] = A[b, m, i, j] * f


@numba.njit(**_JIT)
def clamp_diagonal(A: np.ndarray, cap: float) -> None:
    """Each diagonal entry of A clipped to [−cap, cap] (NaN stays NaN)."""
    B, M, N, _ = A.shape
    for b in range(B):
        for m in range(M):
            for i in range(N):
                a = A[b, m, i, i]
                if a < -cap:
                    a = -cap
                if a > cap:
                    a = cap
                A[b, m, i, i] = a


@numba.njit(**_JIT)
def spring_exponent(sq: np.ndarray, scale: np.ndarray, out: np.ndarray) -> None:
    """out ← −|c_i − c_j|² / (2 r²), with ``sq`` the squared distances and ``scale`` = 2 r² per row."""
    B, M, _ = sq.shape
    for b in range(B):
        for i in range(M):
            for j in range(M):
                out[b, i, j] = -sq[b, i, j] / scale[b]


@numba.njit(**_JIT)
def spring_alive(near: np.ndarray, alive: np.ndarray) -> None:
    """Only units both alive push each other: near ← near · [alive_i and alive_j]."""
    B, M, _ = near.shape
    for b in range(B):
        for i in range(M):
            for j in range(M):
                near[b, i, j] = near[b, i, j] * (1.0 if alive[b, i] and alive[b, j] else 0.0)


@numba.njit(**_JIT)
def spring_step(pull: np.ndarray, spring: np.ndarray, rate: np.ndarray, active: np.ndarray, c: np.ndarray) -> None:
    """c ← c + α ((κ Σ_j near_ij (c_i − c_j)) · active), ``pull`` the sum, κ = ``spring`` per row."""
    B, M, N = c.shape
    for b in range(B):
        on = 1.0 if active[b] else 0.0
        for m in range(M):
            for i in range(N):
                c[b, m, i] = c[b, m, i] + rate[b] * ((spring[b] * pull[b, m, i]) * on)


@numba.njit(**_JIT)
def log_activations(logp: np.ndarray, logdet: np.ndarray, q: np.ndarray, const: float, alive: np.ndarray,
                    out: np.ndarray) -> None:
    """ln g = ln p̂ + ln|A| − (N/2) ln 2π − ½ |A d|² (``q`` = |A d|², ``const`` = (N/2) ln 2π), −∞ for a unit
    not alive."""
    B, M = out.shape
    for b in range(B):
        for m in range(M):
            if alive[b, m]:
                out[b, m] = ((logp[b, m] + logdet[b, m]) - const) - 0.5 * q[b, m]
            else:
                out[b, m] = -np.inf


@numba.njit(**_JIT)
def equal_scales(alive: np.ndarray, out: np.ndarray) -> None:
    """Without learned scales every living unit of a row weighs 1/(units alive), a dead one 0."""
    B, M = out.shape
    for b in range(B):
        k = 0
        for m in range(M):
            if alive[b, m]:
                k += 1
        share = 1.0 / max(k, 1)
        for m in range(M):
            out[b, m] = share if alive[b, m] else 0.0


@numba.njit(**_JIT)
def publish(active: np.ndarray, phi: np.ndarray, g: np.ndarray, recon: np.ndarray, recon_error: np.ndarray,
            out_phi: np.ndarray, out_g: np.ndarray, out_recon: np.ndarray, out_error: np.ndarray) -> None:
    """The active rows' φ, g, x̂ and |x − x̂|² into the output ports (the other rows keep theirs)."""
    B, M = phi.shape
    for b in range(B):
        if not active[b]:
            continue
        for m in range(M):
            out_phi[b, m] = phi[b, m]
            out_g[b, m] = g[b, m]
        for i in range(recon.shape[1]):
            out_recon[b, i] = recon[b, i]
        out_error[b] = recon_error[b]
