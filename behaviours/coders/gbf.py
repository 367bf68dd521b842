"""Gaussian basis function (GBF) units: adaptive centres and receptive fields (thesis 4.2–4.3).

Each unit i has a centre c_i, an information matrix H_i = A_iᵀA_i (the inverse
covariance, kept positive definite by adapting its square root A_i, as the
thesis recommends) and, optionally, a scale p̂_i. Its activation (eqs. 4.2.8, 4.3.13)

    g_i(x) = p̂_i (2π)^(−N/2) |H_i|^(1/2) exp(−½ (x − c_i)ᵀ H_i (x − c_i))

is normalised over the units (eq. 4.1.6), φ_i = g_i / Σ_j g_j, computed from
log g so that φ stays normalised far from every unit. The reconstruction is
x̂ = Σ_i φ_i c_i (eq. 4.2.3), or, with ``reconstruction: principal_axis`` (ours),
Σ_i φ_i (c_i + u_i u_iᵀ (x − c_i)) with u_i the major axis of unit i's field.

Learning (``learning``), each an exact gradient step on the parameters stored:

``competitive``          Δc_i = α φ_i H_i (x − c_i), fixed radial fields (eq. 4.2.2; with
                         ``winner: true`` only the nearest unit moves, eq. 4.2.1).
``adaptive_variance``    axis-aligned fields, A_i = diag(a_i) = diag(1/w_i):
                         Δc_i = α φ_i H_i d_i, Δa_ij = α φ_i (1/a_ij − a_ij d_ij²) (eqs. 4.2.5–4.2.6).
``adaptive_covariance``  Δc_i = α φ_i H_i d_i, ΔA_i = α φ_i A_i (S_i − d_i d_iᵀ) (eq. 4.2.9, through
                         the square root: ∂/∂A of f(AᵀA) is 2A ∂f/∂H).
                         These three climb Q = Σ_i φ_i ln g_i(x) with the responsibilities φ held.
``reinforcement``        climb e · credit · φ(x), the consumer's error e times the linearised log
                         policy: with β_i = e φ_i (credit_i − credit·φ) (eq. 4.3.10 when credit = (y−p)w)
                         Δc_i = α β_i H_i d_i (4.3.11), ΔA_i = α β_i A_i (S_i − d_i d_iᵀ) (4.3.12),
                         and, with ``scales: true``, Δa_i = α β_i on the logits of p̂ = softmax(a)
                         (4.3.13–4.3.14; the softmax keeps p̂ positive and summing to one — ours,
                         the thesis's rule is in the missing appendix B). ``receptive_field:
                         diagonal`` restricts A to a diagonal (the "variance only" variant).

``init: {rules: FILE}`` starts the net from fuzzy if-then rules, one unit per rule
(thesis 4.3, "Relationship to fuzzy inference systems"): centres at the terms' means,
H_i = diag(1/width²), scale logits ln weight_i − ln|A_i|, so that φ is the rules'
normalised firing strength (see :mod:`animat.behaviours.fuzzy.seed`); a seeded net uses
its scales in the forward pass whether or not ``scales`` learns them.

d_i = x − c_i and S_i = H_i⁻¹. ``node_generation`` (eqs. 4.2.3–4.2.4) adds a unit at x,
up to ``units``, whenever |x − x̂| > threshold. ``spring`` (ours: appendix B is missing)
adds Δc_i = α κ Σ_j (c_i − c_j) exp(−|c_i − c_j|²/(2 r²)), pushing units apart.

Timing in reinforcement mode: the error and credit arrive one tick late through
``prev(...)`` (docs/architecture.md, the tick). At tick t the coder applies ``error`` (δ(t−1), judging the
action of t−2) to the eligibility it built from ``credit`` (of t−2) at tick t−1, then
builds the eligibility of the action of t−1 from the credit now arriving and what it
stored at t−1, with trace decay λ. The last error of a trial is applied in
``end_trial``, where the delayed buffers already hold it.

Ports
    in:  x (N,), credit (M,) [optional], error () [optional], done () [optional: the unsupervised
         rules skip a terminal observation, e.g. the second tick of an immediate trial]
    out: phi (M,), g (M,), recon (N,), recon_error () = |x − x̂|², centres (M, N),
         info (M, N, N) = H, scales (M,), alive (M,) (units in use)
"""

from __future__ import annotations

from types import SimpleNamespace
from typing import ClassVar, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from animat.behaviours.fuzzy.seed import RulesPath, gbf_parameters, gbf_problems, rule_base
from animat.behaviours.learner import Learner
from animat.dsl.schedules import Rate
from animat.module import In, Out, Params, module, per_row

LOG2PI = np.log(2 * np.pi)


class GBFInit(BaseModel):
    model_config = ConfigDict(extra="forbid")
    centre: list[float] | float = Field(0.5, description="where the units start (one value, or per dimension)")
    spread: float = Field(0.01, ge=0.0, description="units start uniformly within ±spread of the centre")
    width: float = Field(0.1, gt=0.0, description="initial receptive-field width (H = I / width²)")
    rules: RulesPath | None = Field(None, description="start from a fuzzy rule file instead, one unit per rule "
                                    "(docs/fuzzy-rules.md; centre, spread and width are then not used)")


class NodeGeneration(BaseModel):
    model_config = ConfigDict(extra="forbid")
    threshold: float = Field(gt=0.0, description="add a unit at x when |x − x̂| exceeds this")
    start: int = Field(1, ge=1, description="units alive at the start")


class GBFParams(Params):
    units: int = Field(ge=1, description="number of units M (the maximum, with node generation)")
    learning: Literal["none", "competitive", "adaptive_variance", "adaptive_covariance", "reinforcement"] = Field(
        "adaptive_covariance", description="which rule adapts the units")
    receptive_field: Literal["full", "diagonal"] = Field(
        "full", description="reinforcement mode: full covariance (GBF) or axis-aligned (variance only)")
    init: GBFInit = Field(default_factory=GBFInit)
    centres: list[list[float]] | None = Field(None, description="explicit initial centres (M lists of N)")
    widths: list[list[float]] | None = Field(None, description="explicit initial widths (M lists of N)")
    lr_centre: Rate = Field(0.05, description="learning rate of the centres (may be a schedule)")
    lr_shape: Rate = Field(0.05, description="learning rate of the receptive fields A (may be a schedule)")
    lr_scale: Rate = Field(0.05, description="learning rate of the scale logits, with scales: true "
                           "(may be a schedule)")
    scales: bool = Field(False, description="adaptive scale parameters p̂ (thesis 4.3.13–14)")
    winner: bool = Field(False, description="competitive: move only the nearest unit (eq. 4.2.1)")
    trace: float = Field(0.0, ge=0.0, le=1.0, description="eligibility trace decay λ (reinforcement, delayed tasks)")
    spring: float = Field(0.0, ge=0.0, description="strength κ of the repulsion between centres")
    spring_range: float = Field(0.1, gt=0.0, description="range r of the repulsion")
    node_generation: NodeGeneration | None = None
    min_width: float = Field(1e-3, gt=0.0, description="no field narrower than this along any axis")
    reconstruction: Literal["centres", "principal_axis"] = Field(
        "centres", description="x̂ = Σ φ_i c_i (eq. 4.2.3), or Σ φ_i (c_i + u_i u_iᵀ d_i) along each unit's "
        "major axis u_i (ours: the unit as a local 1-D coordinate system)")


@module("gbf")
class GBF(Learner):
    """Gaussian basis function units with adaptive centres and covariance (thesis eqs. 4.2.8–4.3.14)."""

    Params = GBFParams
    inputs: ClassVar = {
        "x": In(("N",), doc="the input point"),
        "credit": In(("units",), optional=True, doc="∂ln π/∂φ from the consumer (reinforcement)"),
        "error": In((), optional=True, doc="the consumer's error (reinforcement)"),
        "done": In((), np.bool_, optional=True, doc="a terminal observation: no new input to learn from"),
    }
    outputs: ClassVar = {
        "phi": Out(("units",), doc="normalised activations φ"),
        "g": Out(("units",), doc="activations g"),
        "recon": Out(("N",), doc="reconstruction x̂ = Σ φ_i c_i"),
        "recon_error": Out((), doc="|x − x̂|²"),
        "centres": Out(("units", "N"), doc="centres c_i"),
        "info": Out(("units", "N", "N"), doc="information matrices H_i"),
        "scales": Out(("units",), doc="scale parameters p̂_i"),
        "alive": Out(("units",), np.bool_, doc="units in use"),
    }
    state: ClassVar = ("c", "A", "logit", "alive_", "elig_c", "elig_A", "elig_s", "elig_valid",
                       "stored_phi", "stored_hd", "stored_dA", "has_stored")
    per_trial: ClassVar = ("elig_c", "elig_A", "elig_s", "elig_valid", "has_stored")
    row_params: ClassVar = ("lr_centre", "lr_shape", "lr_scale", "spring", "spring_range", "init.width")
    example: ClassVar = {"params": {"units": 3, "learning": "reinforcement", "scales": True, "trace": 0.5,
                                    "spring": 0.01, "init": {"spread": 0.3, "width": 0.5}},
                         "inputs": {"x": (2,), "credit": (3,), "error": ()}}

    def dims(self, in_shapes):
        return {"units": self.params.units}

    def check(self, dims):
        p, M, N = self.params, self.params.units, dims["N"]
        out = []
        if p.centres is not None and (len(p.centres) != M or any(len(c) != N for c in p.centres)):
            out.append(f"centres: {M} lists of {N} numbers expected")
        if p.widths is not None and (len(p.widths) != M or any(len(w) != N or min(w) <= 0 for w in p.widths)):
            out.append(f"widths: {M} lists of {N} positive numbers expected")
        if isinstance(p.init.centre, list) and len(p.init.centre) != N:
            out.append(f"init.centre: {N} numbers expected")
        if p.learning == "reinforcement" and p.node_generation is not None:
            out.append("node_generation works with the unsupervised rules only")
        if p.init.rules is not None:
            out += gbf_problems(p.init.rules, M, N)
            out += [f"{k}: not used with init.rules (the rules give every unit)" for k in
                    ("centres", "widths", "node_generation") if getattr(p, k) is not None]
        return out

    def check_inputs(self, connected: set[str]) -> list[str]:
        if self.params.learning == "reinforcement" and not {"credit", "error"} <= connected:
            return ["learning: reinforcement needs its inputs credit and error connected "
                    "(e.g. prev(actor.credit), prev(critic.td_error))"]
        return []

    # ------------------------------------------------------------------ build

    def build(self, ctx) -> None:
        p, B, M, N = self.params, ctx.batch, self.params.units, ctx.dims["N"]
        self.N = N
        self.diagonal = p.learning == "adaptive_variance" or (
            p.learning == "reinforcement" and p.receptive_field == "diagonal")
        self.fixed_shape = p.learning in ("none", "competitive")
        self.c = np.zeros((B, M, N))
        self.seeded = p.init.rules is not None  # seeded scales are used even when not learned
        if self.seeded:
            seed = gbf_parameters(rule_base(p.init.rules))
            self.c[:] = seed["centres"]
        elif p.centres is not None:
            self.c[:] = np.array(p.centres, float)
        else:
            centre = np.broadcast_to(np.asarray(p.init.centre, float), (N,))
            for b in range(B):  # per-run stream: a run starts the same batched or alone
                self.c[b] = centre + p.init.spread * (2 * self.rng.generator(b).random((M, N)) - 1)
        width = per_row(p.init.width, 3)  # one number, or one per row
        widths = np.array(p.widths, float) if p.widths is not None else np.broadcast_to(width, (B, M, N))
        self.A = np.zeros((B, M, N, N))
        self.A[:, :, np.arange(N), np.arange(N)] = 1.0 / widths
        self.logit = np.zeros((B, M))
        if self.seeded:
            self.A[:] = seed["A"]
            self.logit[:] = seed["logit"]
        self.alive_ = np.ones((B, M), bool)
        if p.node_generation is not None:
            self.alive_[:, p.node_generation.start:] = False
        self.elig_c, self.elig_A = np.zeros((B, M, N)), np.zeros((B, M, N, N))
        self.elig_s = np.zeros((B, M))
        self.elig_valid = np.zeros(B, bool)
        self.stored_phi, self.stored_hd = np.zeros((B, M)), np.zeros((B, M, N))
        self.stored_dA = np.zeros((B, M, N, N))
        self.has_stored = np.zeros(B, bool)
        self._eye = np.eye(N)
        self._diag = np.eye(N, dtype=bool)
        self._x = None
        from . import gbf_kernels  # numba's import only once a coder is built (not to validate)

        # the functions, not the module, so that a coder can still be deep-copied or pickled
        self._kernels = SimpleNamespace(**{name: getattr(gbf_kernels, name) for name in (
            "learn", "clamp", "activations", "normalise", "store", "publish", "publish_params",
            "spring_differences", "spring_exponent", "spring_near", "spring_pull", "spring_step")})
        self._no_scale = np.zeros((B, M))  # zeros: ln p̂ without scales, and the credit end_trial lacks
        self._rates = {name: np.zeros(B) for name in ("lr_centre", "lr_shape", "lr_scale")}
        # scratch, so that a tick allocates little: the forward pass, and what end_trial's update lacks
        self._d, self._Ad, self._hd = np.zeros((B, M, N)), np.zeros((B, M, N)), np.zeros((B, M, N))
        self._q, self._logg, self._phi = np.zeros((B, M)), np.zeros((B, M)), np.zeros((B, M))
        self._z = np.zeros((B, 2 * M))  # exp's input: ln g − max ln g, then ln g
        self._never, self._no_mean = np.zeros(B, bool), np.zeros(B)
        self._recon, self._err2 = np.zeros((B, N)), np.zeros(B)
        per_b = lambda v: np.ascontiguousarray(np.broadcast_to(v, (B, 1, 1))[:, 0, 0], dtype=float)  # noqa: E731
        self._spring_scale = per_b(2 * per_row(p.spring_range, 3) ** 2)  # 2 r², as the exponent divides by it
        self._spring_k = per_b(per_row(p.spring, 3))
        self._near, self._diff, self._pull = np.zeros((B, M, M)), np.zeros((B, M, M, N)), np.zeros((B, M, N))
        self._packed = np.zeros((B, M * (M + 1) // 2))  # the spring's symmetric exponents, i ≤ j
        self._publish_params()

    # ------------------------------------------------------------------ the units

    def forward(self, x: np.ndarray) -> dict[str, np.ndarray]:
        """Activations and the pieces of their gradients at ``x`` (B, N), for all units (scratch arrays,
        valid until the next call)."""
        d, Ad, z, M = self._d, self._Ad, self._z, self.params.units
        np.subtract(x[:, None, :], self.c, out=d)  # (B, M, N)
        own = self.N <= 2  # A d and |A d|²: numpy's order is the kernel's on every CPU only up to two terms
        if not own:
            np.einsum("bmij,bmj->bmi", self.A, d, out=Ad)
            np.einsum("bmi,bmi->bm", Ad, Ad, out=self._q)
        _, logdet_a = np.linalg.slogdet(self.A)
        # H d = Aᵀ(A d), without forming H; ln g; and exp's input (φ by log-sum-exp, and g)
        self._kernels.activations(self.A, d, own, Ad, self._q, self._log_scales(), logdet_a, 0.5 * self.N * LOG2PI,
                                  self.alive_, self._hd, self._logg, z)
        np.exp(z, out=z)
        self._kernels.normalise(z, self._phi)
        return {"d": d, "Ad": Ad, "hd": self._hd, "logg": self._logg, "phi": self._phi, "g": z[:, M:]}

    def _log_scales(self) -> np.ndarray:
        if not (self.params.scales or self.seeded):
            return self._no_scale  # ln p̂ = 0 (zeros, never written)
        a = np.where(self.alive_, self.logit, -np.inf)
        a = a - a.max(axis=1, keepdims=True)
        return a - np.log(np.exp(a).sum(axis=1, keepdims=True))

    def _shape_grad(self, f: dict) -> np.ndarray:
        """∂ ln g_i/∂A_i = A_i (S_i − d dᵀ) = A_i⁻ᵀ − (A_i d) dᵀ (diagonal: 1/a − a d²), (B, M, N, N)."""
        A, d = self.A, f["d"]
        if self.diagonal:
            a = A[:, :, self._diag]  # (B, M, N)
            out = np.zeros_like(A)
            out[:, :, self._diag] = 1.0 / a - a * d * d
            return out
        return np.linalg.inv(A).swapaxes(-1, -2) - f["Ad"][..., :, None] * d[..., None, :]

    def _spring(self) -> np.ndarray:
        """Σ_j near_ij (c_i − c_j), near_ij = exp(−|c_i − c_j|²/(2 r²)) between living units (κ applied later).

        The kernels sum what numpy sums alike on every CPU (module docstring of ``gbf_kernels``):
        |c_i − c_j|² over at most two axes, the pull over j (a strided axis) with two or more; numpy
        sums the others, from the differences (B, M, M, N)."""
        k, c, diff, near, packed, N = self._kernels, self.c, self._diff, self._near, self._packed, self.N
        if N != 2:
            k.spring_differences(c, diff)  # c_i − c_j
        sq = near if N <= 2 else np.einsum("bijn,bijn->bij", diff, diff)  # (near: a placeholder, not read)
        k.spring_exponent(c, sq, N <= 2, self._spring_scale, packed)  # the upper triangle
        np.exp(packed, out=packed)
        k.spring_near(packed, self.alive_, near)
        if N == 1:
            return np.einsum("bij,bijn->bin", near, diff)
        k.spring_pull(near, c, self._pull)
        return self._pull

    def _scaled(self, name: str, ctx, arr: np.ndarray) -> np.ndarray:
        """``arr`` (batch first) times the learning rate ``name``, a constant or one value per run."""
        return self._rate_rows(name, ctx).reshape((-1,) + (1,) * (arr.ndim - 1)) * arr

    # ------------------------------------------------------------------ learning

    def _rate_rows(self, name: str, ctx) -> np.ndarray:
        """The learning rate ``name`` now, one value per row (a constant, a row_params array or a schedule)."""
        return self.rate(name, ctx, self._rates[name])

    def _learn(self, error: np.ndarray, gate: np.ndarray, ctx, credit: np.ndarray | None = None,
               rows: np.ndarray | None = None) -> np.ndarray:
        """Reinforcement: θ += α e ē with e = error in the rows of ``gate`` whose eligibility is built
        (the fields clamped); then, given the ``credit`` that judges the stored point, ē = λ ē +
        ∂(credit·φ)/∂θ there for ``rows`` (β = φ (credit − credit·φ)). Returns the centres' rate."""
        p, rate = self.params, self._rate_rows
        rate_c = rate("lr_centre", ctx)
        rate_A = self._rates["lr_shape"] if self.fixed_shape else rate("lr_shape", ctx)
        rate_s = rate("lr_scale", ctx) if p.scales else self._rates["lr_scale"]
        if credit is None:
            credit, mean, rows = self._no_scale, self._no_mean, self._never
        else:
            mean = np.einsum("bm,bm->b", credit, self.stored_phi)
        self._kernels.learn(error, gate, self.elig_valid, rows, rate_c, rate_A, rate_s, not self.fixed_shape,
                            p.scales, self.diagonal, 1.0 / p.min_width, credit, mean, p.trace, self.stored_phi,
                            self.stored_hd, self.stored_dA, self.elig_c, self.elig_A, self.elig_s, self.c, self.A,
                            self.logit)
        return rate_c

    def _clamp(self) -> None:
        """Keep every axis of every field at least ``min_width`` wide (|A| rows bounded)."""
        self._kernels.clamp(self.A, 1.0 / self.params.min_width, self.diagonal)

    def step(self, x, ctx):
        p, active = self.params, ctx.active
        self._x = x
        point = x["x"]
        reinforce = p.learning == "reinforcement"
        rate_c = None
        if reinforce and ctx.learn and "error" in x and "credit" in x:
            rate_c = self._learn(x["error"], active, ctx, x["credit"], active & self.has_stored)
        if p.node_generation is not None and ctx.learn:
            self._generate(point, active if "done" not in x else active & ~x["done"])
        f = self.forward(point)
        self._publish(f, point, active)
        push = self._spring() if np.any(p.spring) and ctx.learn else None  # at the same centres as the rule
        if reinforce:  # the point the next tick's credit judges: φ, H d and ∂ln g/∂A = A⁻ᵀ − (A d) dᵀ
            shape = 0 if self.fixed_shape else (2 if self.diagonal else 1)
            inv = np.linalg.inv(self.A) if shape == 1 else self.A
            self._kernels.store(active, f["phi"], f["hd"], self.A, inv, f["Ad"], f["d"], shape, self.stored_phi,
                                self.stored_hd, self.stored_dA, self.has_stored)
        elif p.learning != "none" and ctx.learn:
            self._unsupervised(f, active if "done" not in x else active & ~x["done"], ctx)
        if push is not None:
            rate_c = self._rate_rows("lr_centre", ctx) if rate_c is None else rate_c
            self._kernels.spring_step(push, self._spring_k, rate_c, active, self.c)
        self._publish_params()
        return self.out

    def _unsupervised(self, f: dict, active: np.ndarray, ctx) -> None:
        p = self.params
        resp = f["phi"]
        if p.winner:
            resp = np.eye(p.units)[np.argmax(np.where(self.alive_, f["logg"], -np.inf), axis=1)]
        resp = resp * active[:, None]
        self.c += self._scaled("lr_centre", ctx, resp[..., None] * f["hd"])
        if not self.fixed_shape:
            self.A += self._scaled("lr_shape", ctx, resp[..., None, None] * self._shape_grad(f))
            self._clamp()

    def _generate(self, point: np.ndarray, active: np.ndarray) -> None:
        f = self.forward(point)
        recon = np.einsum("bm,bmn->bn", f["phi"], self.c)
        far = active & (np.linalg.norm(point - recon, axis=1) > self.params.node_generation.threshold)
        free = ~self.alive_
        rows = np.flatnonzero(far & free.any(axis=1))
        if len(rows):
            slot = free[rows].argmax(axis=1)
            self.c[rows, slot] = point[rows]
            width = self.params.init.width
            self.A[rows, slot] = self._eye / (width[rows, None, None] if isinstance(width, np.ndarray) else width)
            self.logit[rows, slot] = 0.0
            self.alive_[rows, slot] = True

    def end_trial(self, mask: np.ndarray, ctx) -> None:
        """Apply the trial's last error (already in the delayed buffer) to the last eligibility."""
        x = self._x
        if self.params.learning != "reinforcement" or not ctx.learn or x is None or "error" not in x:
            return
        self._learn(x["error"], mask, ctx)

    # ------------------------------------------------------------------ outputs

    def _publish(self, f: dict, point: np.ndarray, active: np.ndarray) -> None:
        out = self.out
        if self.params.reconstruction == "principal_axis":
            _, vecs = np.linalg.eigh(np.einsum("bmki,bmkj->bmij", self.A, self.A))  # smallest: the longest axis
            u = vecs[..., :, 0]
            local = self.c + u * np.einsum("bmn,bmn->bm", u, f["d"])[..., None]
            recon = np.einsum("bm,bmn->bn", f["phi"], local)
        elif self.N == 2:  # x̂ and |x − x̂|² in the kernel: numpy sums both alike on every CPU (gbf_kernels)
            self._kernels.publish(active, f["phi"], f["g"], self.c, point, True, self._recon, self._err2,
                                  out["phi"], out["g"], out["recon"], out["recon_error"])
            return
        else:
            recon = np.einsum("bm,bmn->bn", f["phi"], self.c)
        err = point - recon
        self._kernels.publish(active, f["phi"], f["g"], self.c, point, False, recon, np.einsum("bn,bn->b", err, err),
                              out["phi"], out["g"], out["recon"], out["recon_error"])

    def _publish_params(self) -> None:
        out, learned = self.out, self.params.scales or self.seeded
        self._kernels.publish_params(self.c, self.A, self.alive_, not learned, out["centres"], out["info"],
                                     out["scales"], out["alive"])
        if learned:
            out["scales"][:] = np.exp(self._log_scales())
