"""The GBF coder's arithmetic outside numpy's sums, compiled (numba, cached on disk): see
:mod:`animat.behaviours.coders.gbf`.

Numpy keeps what it computes differently from one CPU to another or from one shape to another:
``einsum`` over a contiguous axis (its SIMD lanes, with fused multiply-adds where the CPU has
them), ``inv`` and ``slogdet`` (LAPACK) and ``exp``. What is here is numpy's arithmetic in numpy's
order, one operation at a time (no fast-math), so the numbers are the same to the bit: elementwise
steps; the sums numpy does in a plain loop (an ``einsum`` over a strided axis: term by term, from
zero), and ``sum`` along an axis, whose pairwise order :func:`pairwise` follows.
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
    """θ ← θ + α (e ē) for the centres, the fields (with ``shape``) and the scale logits (with ``scales``)
    (each row's parameters as one flat run, which the compiler may do several at a time: each element
    still gets the same two products and one sum)."""
    B, M, N = c.shape
    cf, ecf = c.reshape(B, M * N), elig_c.reshape(B, M * N)
    Af, eAf = A.reshape(B, M * N * N), elig_A.reshape(B, M * N * N)
    for b in range(B):
        eb = e[b]
        r = rate_c[b]
        for k in range(M * N):
            cf[b, k] = cf[b, k] + r * (eb * ecf[b, k])
        if shape:
            r = rate_A[b]
            for k in range(M * N * N):
                Af[b, k] = Af[b, k] + r * (eb * eAf[b, k])
        if scales:
            r = rate_s[b]
            for m in range(M):
                logit[b, m] = logit[b, m] + r * (eb * elig_s[b, m])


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
def spring_differences(c: np.ndarray, diff: np.ndarray) -> None:
    """diff[b, i, j] ← c_i − c_j."""
    B, M, N = c.shape
    for b in range(B):
        for i in range(M):
            for j in range(M):
                for n in range(N):
                    diff[b, i, j, n] = c[b, i, n] - c[b, j, n]


@numba.njit(**_JIT)
def spring_exponent(c: np.ndarray, sq: np.ndarray, own: bool, scale: np.ndarray, packed: np.ndarray) -> None:
    """−|c_i − c_j|² / (2 r²) for i ≤ j, row by row of the upper triangle, into ``packed`` (B, M(M+1)/2):
    the matrix is symmetric to the bit (c_j − c_i is exactly −(c_i − c_j)), so ``exp`` need see only
    half of it. ``scale`` = 2 r² per row; the squared distances are summed here with ``own`` (at most
    two axes: numpy's order on every CPU), else read from ``sq``."""
    B, M, N = c.shape
    for b in range(B):
        k = 0
        for i in range(M):
            for j in range(i, M):
                if own:
                    d2 = 0.0
                    for n in range(N):
                        dn = c[b, i, n] - c[b, j, n]
                        d2 += dn * dn
                else:
                    d2 = sq[b, i, j]
                packed[b, k] = -d2 / scale[b]
                k += 1


@numba.njit(**_JIT)
def spring_near(packed: np.ndarray, alive: np.ndarray, near: np.ndarray) -> None:
    """near_ij = near_ji ← exp(−|c_i − c_j|²/(2 r²)) from the upper triangle ``packed`` (after ``exp``),
    times [alive_i and alive_j]: only units both alive push each other."""
    B, M, _ = near.shape
    for b in range(B):
        k = 0
        for i in range(M):
            for j in range(i, M):
                v = packed[b, k] * (1.0 if alive[b, i] and alive[b, j] else 0.0)
                near[b, i, j] = v
                near[b, j, i] = v
                k += 1


@numba.njit(**_JIT)
def spring_pull(near: np.ndarray, c: np.ndarray, out: np.ndarray) -> None:
    """out[b, i] ← Σ_j near_ij (c_i − c_j), term by term from zero (as ``einsum`` sums a strided axis)."""
    B, M, N = c.shape
    for b in range(B):
        for i in range(M):
            for n in range(N):
                acc = 0.0
                for j in range(M):
                    acc += near[b, i, j] * (c[b, i, n] - c[b, j, n])
                out[b, i, n] = acc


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
def publish(active: np.ndarray, phi: np.ndarray, g: np.ndarray, c: np.ndarray, x: np.ndarray, own: bool,
            recon: np.ndarray, recon_error: np.ndarray, out_phi: np.ndarray, out_g: np.ndarray,
            out_recon: np.ndarray, out_error: np.ndarray) -> None:
    """The active rows' φ, g, x̂ and |x − x̂|² into the output ports (the other rows keep theirs). With
    ``own`` (two axes) x̂ = Σ_m φ_m c_m (a strided sum, term by term) and |x − x̂|² (two terms) are
    computed here into ``recon`` and ``recon_error``, else they are given there."""
    B, M = phi.shape
    N = recon.shape[1]
    for b in range(B):
        if not active[b]:
            continue
        if own:
            e2 = 0.0
            for i in range(N):
                acc = 0.0
                for m in range(M):
                    acc += phi[b, m] * c[b, m, i]
                recon[b, i] = acc
                err = x[b, i] - acc
                e2 += err * err
            recon_error[b] = e2
        for m in range(M):
            out_phi[b, m] = phi[b, m]
            out_g[b, m] = g[b, m]
        for i in range(recon.shape[1]):
            out_recon[b, i] = recon[b, i]
        out_error[b] = recon_error[b]


@numba.njit(**_JIT)
def _block(a: np.ndarray, start: int, n: int) -> float:
    """numpy's pairwise sum of at most 128 terms: term by term below 8, else 8 running sums."""
    if n < 8:
        res = 0.0
        for i in range(n):
            res += a[start + i]
        return res
    r0, r1, r2, r3 = a[start], a[start + 1], a[start + 2], a[start + 3]
    r4, r5, r6, r7 = a[start + 4], a[start + 5], a[start + 6], a[start + 7]
    i = 8
    while i < n - n % 8:
        j = start + i
        r0 += a[j]
        r1 += a[j + 1]
        r2 += a[j + 2]
        r3 += a[j + 3]
        r4 += a[j + 4]
        r5 += a[j + 5]
        r6 += a[j + 6]
        r7 += a[j + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[start + i]
        i += 1
    return res


@numba.njit(**_JIT)
def pairwise(a: np.ndarray, start: int, n: int) -> float:
    """Σ a[start:start + n] in numpy's pairwise order (its ``add.reduce`` along an axis): blocks of at
    most 128 terms (:func:`_block`), a longer run split in two halves (the first a multiple of 8)
    whose sums are added. The halving runs on an explicit stack: numba cannot cache a recursive
    function that another one calls."""
    if n <= 128:
        return _block(a, start, n)
    starts, sizes = np.empty(64, np.int64), np.empty(64, np.int64)
    left, waiting = np.empty(64), np.zeros(64, np.bool_)  # a frame's left half's sum, once known
    starts[0], sizes[0] = start, n
    top = 0
    while True:
        if sizes[top] > 128:  # split: the left half first
            half = sizes[top] // 2
            half -= half % 8
            starts[top + 1], sizes[top + 1], waiting[top + 1] = starts[top], half, False
            top += 1
            continue
        value = _block(a, starts[top], sizes[top])  # a leaf: its sum goes to the frames below
        top -= 1
        while top >= 0 and waiting[top]:
            value = left[top] + value  # both halves done
            top -= 1
        if top < 0:
            return value
        left[top], waiting[top] = value, True  # the left half is done: now the right half
        half = sizes[top] // 2
        half -= half % 8
        starts[top + 1], sizes[top + 1], waiting[top + 1] = starts[top] + half, sizes[top] - half, False
        top += 1


@numba.njit(**_JIT)
def clamp(A: np.ndarray, cap: float, diagonal: bool) -> None:
    """Keep every axis of every field at least 1/cap wide: full fields scale each row of A by
    min(1, cap / max(|row|, 1e-300)) (|row| as ``np.linalg.norm(A, axis=3)``: the squares summed in
    ``sum``'s order), diagonal ones clip the diagonal to [−cap, cap]. A row no longer than ``cap``
    is left as it is: its factor is exactly 1 (a quotient of at least 1 rounds to at least 1)."""
    if diagonal:
        clamp_diagonal(A, cap)
        return
    B, M, N, _ = A.shape
    sq = np.empty(N)
    for b in range(B):
        for m in range(M):
            for i in range(N):
                if N < 8:  # pairwise's order below 8 terms: one by one
                    total = 0.0
                    for j in range(N):
                        total += A[b, m, i, j] * A[b, m, i, j]
                else:
                    for j in range(N):
                        sq[j] = A[b, m, i, j] * A[b, m, i, j]
                    total = 0.0 + pairwise(sq, 0, N)
                norm = np.sqrt(total)
                if norm <= cap:
                    continue
                f = cap / max(norm, 1e-300) if norm == norm else norm
                f = min(1.0, f) if f == f else f
                for j in range(N):
                    A[b, m, i, j] = A[b, m, i, j] * f


@numba.njit(**_JIT)
def learn(error: np.ndarray, gate: np.ndarray, elig_valid: np.ndarray, rows: np.ndarray, rate_c: np.ndarray,
          rate_A: np.ndarray, rate_s: np.ndarray, shape: bool, scales: bool, diagonal: bool, cap: float,
          credit: np.ndarray, mean: np.ndarray, decay: float, stored_phi: np.ndarray, stored_hd: np.ndarray,
          stored_dA: np.ndarray, elig_c: np.ndarray, elig_A: np.ndarray, elig_s: np.ndarray, c: np.ndarray,
          A: np.ndarray, logit: np.ndarray) -> None:
    """One reinforcement update: e = error · [gate ∧ elig_valid]; θ += α e ē (:func:`apply`), the
    fields clamped (with ``shape``); then, in ``rows``, the eligibility of the stored point
    (:func:`eligibility`, ``mean`` = credit·φ) and ``elig_valid`` set."""
    B = error.shape[0]
    e = np.empty(B)
    for b in range(B):
        e[b] = error[b] * (1.0 if gate[b] and elig_valid[b] else 0.0)
    apply(e, rate_c, rate_A, rate_s, shape, scales, elig_c, elig_A, elig_s, c, A, logit)
    if shape:
        clamp(A, cap, diagonal)
    eligibility(stored_phi, credit, mean, rows, decay, stored_hd, stored_dA, elig_c, elig_A, elig_s)
    for b in range(B):
        elig_valid[b] = elig_valid[b] or rows[b]


@numba.njit(**_JIT)
def activations(A: np.ndarray, d: np.ndarray, own: bool, Ad: np.ndarray, q: np.ndarray, logp: np.ndarray,
                logdet: np.ndarray, const: float, alive: np.ndarray, hd: np.ndarray, logg: np.ndarray,
                z: np.ndarray) -> None:
    """With ``own`` (at most two axes: numpy's order on every CPU), A d into ``Ad`` and |A d|² into ``q``
    (else both are given); H d = Aᵀ (A d) into ``hd``; ln g into ``logg`` (:func:`log_activations`);
    and the exponents of φ's numerators, ln g − max ln g, into ``z[:, :M]`` and ln g into ``z[:, M:]``,
    for one ``exp``."""
    B, M, N = hd.shape
    for b in range(B):
        for m in range(M):
            if own:
                q2 = 0.0
                for i in range(N):
                    acc = 0.0
                    for j in range(N):
                        acc += A[b, m, i, j] * d[b, m, j]
                    Ad[b, m, i] = acc
                    q2 += acc * acc
                q[b, m] = q2
            for i in range(N):
                acc = 0.0
                for k in range(N):
                    acc += A[b, m, k, i] * Ad[b, m, k]
                hd[b, m, i] = acc
    log_activations(logp, logdet, q, const, alive, logg)
    for b in range(B):
        top = logg[b, 0]
        for m in range(1, M):
            v = logg[b, m]
            if v > top or v != v:  # numpy's max: a NaN wins
                top = v
        for m in range(M):
            z[b, m] = logg[b, m] - top
            z[b, M + m] = logg[b, m]


@numba.njit(**_JIT)
def normalise(w: np.ndarray, phi: np.ndarray) -> None:
    """φ = w / Σ w per row (the sum in numpy's pairwise order), ``w`` = exp(ln g − max ln g)."""
    B, M = phi.shape
    for b in range(B):
        total = 0.0 + pairwise(w[b], 0, M)
        for m in range(M):
            phi[b, m] = w[b, m] / total


@numba.njit(**_JIT)
def publish_params(c: np.ndarray, A: np.ndarray, alive: np.ndarray, equal: bool, out_centres: np.ndarray,
                   out_info: np.ndarray, out_scales: np.ndarray, out_alive: np.ndarray) -> None:
    """The parameters into the output ports: centres, H = AᵀA (term by term over the rows of A, as
    ``einsum`` sums a strided axis), the units alive and, with ``equal``, the equal scales."""
    B, M, N = c.shape
    for b in range(B):
        for m in range(M):
            out_alive[b, m] = alive[b, m]
            for i in range(N):
                out_centres[b, m, i] = c[b, m, i]
                for j in range(N):
                    acc = 0.0
                    for k in range(N):
                        acc += A[b, m, k, i] * A[b, m, k, j]
                    out_info[b, m, i, j] = acc
    if equal:
        equal_scales(alive, out_scales)
