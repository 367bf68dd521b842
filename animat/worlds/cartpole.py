"""The cart-pole (pole balancer) of Barto, Sutton & Anderson 1983 (thesis chapter 5).

Description
    A pole is hinged to a cart that moves along a track of limited length. The
    controller pushes the cart left or right and must keep the pole upright and
    the cart on the track: the delayed-reward control task of Barto, Sutton &
    Anderson, "Neuronlike adaptive elements that can solve difficult learning
    control problems", IEEE Trans. Systems, Man, and Cybernetics 13:834–846
    (1983), simulated as in Sutton & Anderson's ``pole.c``: Euler integration with
    time step τ = 0.02 s.

    Without friction (the default, as Gymnasium's ``CartPole-v1``) the
    accelerations are, with M = m_c + m_p and l the half-length of the pole::

        temp = (F + m_p l θ̇² sin θ) / M
        θ̈ = (g sin θ − cos θ · temp) / (l (4/3 − m_p cos²θ / M))
        ẍ = temp − m_p l θ̈ cos θ / M

    evaluated term for term as Gymnasium's ``cartpole.py`` does, so that a step
    here equals a step there (to rounding; the tests ask for 1e-12). With
    ``friction`` the corrected equations of R. V. Florian, "Correct equations for
    the dynamics of the cart-pole system" (Center for Cognitive and Neural
    Studies, Romania, 2005) are used instead of the 1983 paper's: the cart's
    friction is μ_c times the normal force N_c of the track (which the pole's
    motion changes and may reverse; 1983 takes μ_c sgn(ẋ)), and the hinge's is
    μ_p θ̇::

        s = sgn(N_c ẋ)
        θ̈ = (g sin θ + cos θ ((−F − m_p l θ̇² (sin θ + μ_c s cos θ)) / M + μ_c g s) − μ_p θ̇ / (m_p l))
             / (l (4/3 − m_p cos θ (cos θ − μ_c s sin θ) / M))
        N_c = M g − m_p l (θ̈ sin θ + θ̇² cos θ)
        ẍ = (F + m_p l (θ̇² sin θ − θ̈ cos θ) − μ_c N_c s) / M

    The denominator's ``μ_c s sin θ`` is what solving Florian's own force balance
    gives (N_c carries the term −m_p l θ̈ sin θ); the form usually quoted from his
    paper has ``cos θ − μ_c s`` there, which disagrees with a direct solve of the
    Newton–Euler equations (the tests solve them; the difference is up to 4e-5
    relative at the 1983 μ_c). θ̈ needs the sign of N_c, which needs θ̈: as
    Florian advises, θ̈ is computed with N_c > 0 and recomputed in the rows where
    N_c came out negative (N_c is then taken from the recomputed θ̈). Friction is
    kinetic only: at ẋ = 0 the cart feels none. The 1983 values are
    ``cart: 0.0005``, ``pole: 0.000002``.

    Euler kinematics (the order of ``pole.c`` and Gymnasium), from the state at t::

        x ← x + τ ẋ,   ẋ ← ẋ + τ ẍ,   θ ← θ + τ θ̇,   θ̇ ← θ̇ + τ θ̈

    Positive x and F point right; θ is 0 upright and positive when the pole leans
    right (clockwise), so a push to the right swings the pole back to the left.

Commands
    ======  =====  ===============================================================
    force   float  ``action: bang_bang``: +force_mag if force ≥ 0.5 else −force_mag
                   (Gymnasium's Discrete(2): 1 pushes right, 0 pushes left; a ±1
                   command works too); ``action: continuous``: clip(force, −1, 1) ·
                   force_mag newtons
    ======  =====  ===============================================================

Outputs
    =========  ==========  ============================================================
    state      (4,) float  [x (m), ẋ (m/s), θ (rad), θ̇ (rad/s)]; a running trial has
                           |x| ≤ ``limits.x`` (2.4 m) and |θ| ≤ ``limits.theta_deg``
                           (12° ≈ 0.2094 rad); velocities are unbounded
    reward     float       ``rewards.failure`` on the transition that fails, else
                           ``rewards.step``; 0 at the start of a trial
    done       bool        failure (terminated): |x| > 2.4 m or |θ| > 12°
    truncated  bool        ``limit`` transitions without a failure (Gymnasium's time
                           limit: 500 for CartPole-v1); never set without a limit
    failure    bool        event: this transition failed (counted per trial)
    =========  ==========  ============================================================

Reward
    By default −1 on failure and 0 otherwise (1983; Gymnasium's
    ``sutton_barto_reward=True``). Gymnasium's default, +1 for every step including
    the failing one, is ``rewards: {failure: 1.0, step: 1.0}``.

Start state
    ``start: {mode: rest}`` (the default, as 1983: every trial starts from the
    zero state) or ``start: {mode: uniform, scale: 0.05}``: each of the four
    variables uniform in (−scale, scale), drawn from the run's own stream, as
    Gymnasium's reset.

Episode end
    Termination: the cart leaves ±2.4 m or the pole leans past ±12°
    (``done``; strict inequalities, as Gymnasium). Truncation: ``limit``
    transitions (``truncated``), or the schedule's ``max_steps``.

Arguments
    ``gravity`` 9.8, ``masscart`` 1.0, ``masspole`` 0.1, ``length`` 0.5 (half the
    pole), ``force_mag`` 10.0, ``tau`` 0.02, ``friction: {cart, pole}``,
    ``limits: {x, theta_deg}``, ``rewards: {failure, step}``, ``start: {mode,
    scale}``, ``action``, ``limit``. Derived constants (M, m_p l, the angle limit in
    radians) are computed in one place, :meth:`CartPole.derive`, from these.
"""

from __future__ import annotations

import math
from typing import ClassVar, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ..module import In, Out, Params, world
from .base import World


class Friction(BaseModel):
    model_config = ConfigDict(extra="forbid")
    cart: float = Field(0.0, ge=0.0, description="μ_c, cart–track friction coefficient (1983: 0.0005)")
    pole: float = Field(0.0, ge=0.0, description="μ_p, pole–hinge friction coefficient (1983: 0.000002)")


class FailureLimits(BaseModel):
    model_config = ConfigDict(extra="forbid")
    x: float = Field(2.4, gt=0.0, description="the trial fails when |x| exceeds this (m)")
    theta_deg: float = Field(12.0, gt=0.0, le=180.0, description="the trial fails when |θ| exceeds this (degrees)")


class CartPoleRewards(BaseModel):
    model_config = ConfigDict(extra="forbid")
    failure: float = Field(-1.0, description="reward of the transition that fails")
    step: float = Field(0.0, description="reward of every other transition (Gymnasium: 1.0)")


class Start(BaseModel):
    model_config = ConfigDict(extra="forbid")
    mode: Literal["rest", "uniform"] = Field("rest", description="rest: the zero state; uniform: U(−scale, scale) "
                                             "for each variable, as Gymnasium")
    scale: float = Field(0.05, ge=0.0, description="half-width of the uniform start")


class CartPoleParams(Params):
    gravity: float = Field(9.8, description="g (m/s²)")
    masscart: float = Field(1.0, gt=0.0, description="m_c, mass of the cart (kg)")
    masspole: float = Field(0.1, gt=0.0, description="m_p, mass of the pole (kg)")
    length: float = Field(0.5, gt=0.0, description="l, half the length of the pole (m)")
    force_mag: float = Field(10.0, ge=0.0, description="magnitude of the force (N)")
    tau: float = Field(0.02, gt=0.0, description="Euler time step τ (s)")
    friction: Friction = Field(default_factory=Friction, description="friction coefficients (Florian 2005 form)")
    limits: FailureLimits = Field(default_factory=FailureLimits, description="failure limits")
    rewards: CartPoleRewards = Field(default_factory=CartPoleRewards)
    start: Start = Field(default_factory=Start, description="the state each trial starts from")
    action: Literal["bang_bang", "continuous"] = Field("bang_bang", description="bang_bang: ±force_mag by "
                                                       "force ≥ 0.5; continuous: clip(force, −1, 1)·force_mag")
    limit: int | None = Field(None, ge=1, description="transitions per trial before truncation (CartPole-v1: 500)")


@world("cartpole")
class CartPole(World):
    """The pole balancer of Barto, Sutton & Anderson 1983, Euler τ = 0.02 s, as Gymnasium's CartPole-v1."""

    Params = CartPoleParams
    inputs: ClassVar = {"force": In((), np.float64, doc="bang_bang: ≥ 0.5 pushes right; continuous: in [−1, 1]")}
    outputs: ClassVar = {
        "state": Out((4,), np.float64, "[x, ẋ, θ, θ̇] in m, m/s, rad, rad/s"),
        "reward": Out((), np.float64, "reward of the last transition"),
        "done": Out((), np.bool_, "the trial failed (terminated)"),
        "truncated": Out((), np.bool_, "the transition limit was reached"),
        "failure": Out((), np.bool_, "this transition failed"),
    }
    events: ClassVar = ("failure",)
    state: ClassVar = ("s", "t")

    def build(self, ctx) -> None:
        B = ctx.batch
        self.s = np.zeros((B, 4))
        self.t = np.zeros(B, np.int64)

    def derive(self) -> None:
        """Every derived constant, in one place: params store inputs only, since a derived constant
        stored beside them can disagree with them (Gymnasium's phys2d got polemass_length wrong)."""
        p = self.params
        self.total_mass = p.masspole + p.masscart
        self.polemass_length = p.masspole * p.length
        self.x_threshold = p.limits.x
        self.theta_threshold = p.limits.theta_deg * 2 * math.pi / 360  # as Gymnasium writes 12°
        self.frictionless = p.friction.cart == 0.0 and p.friction.pole == 0.0

    # ------------------------------------------------------------------ the dynamics

    def force(self, command: np.ndarray) -> np.ndarray:
        """The force (N) for a batch of commands."""
        p = self.params
        if p.action == "bang_bang":
            return np.where(command >= 0.5, p.force_mag, -p.force_mag)
        return np.clip(command, -1.0, 1.0) * p.force_mag

    def accelerations(self, s: np.ndarray, force: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(ẍ, θ̈) for states ``s`` (B, 4) under ``force`` (B,)."""
        p = self.params
        x_dot, theta, theta_dot = s[:, 1], s[:, 2], s[:, 3]
        costheta, sintheta = np.cos(theta), np.sin(theta)
        M, ml, l, g = self.total_mass, self.polemass_length, p.length, p.gravity
        if self.frictionless:  # Gymnasium's expressions, in its order of operations
            temp = (force + ml * np.square(theta_dot) * sintheta) / M
            thetaacc = (g * sintheta - costheta * temp) / (l * (4.0 / 3.0 - p.masspole * np.square(costheta) / M))
            xacc = temp - ml * thetaacc * costheta / M
            return xacc, thetaacc
        mu_c, mu_p = p.friction.cart, p.friction.pole
        sign_v = np.sign(x_dot)

        def theta_acc(s_: np.ndarray) -> np.ndarray:  # s_ = sgn(N_c ẋ)
            num = (g * sintheta
                   + costheta * ((-force - ml * np.square(theta_dot) * (sintheta + mu_c * s_ * costheta)) / M
                                 + mu_c * g * s_)
                   - mu_p * theta_dot / ml)
            return num / (l * (4.0 / 3.0 - p.masspole * costheta * (costheta - mu_c * s_ * sintheta) / M))

        def normal(thetaacc: np.ndarray) -> np.ndarray:
            return M * g - ml * (thetaacc * sintheta + np.square(theta_dot) * costheta)

        thetaacc = theta_acc(sign_v)  # first with N_c > 0
        n_c = normal(thetaacc)
        flipped = n_c < 0.0
        if np.count_nonzero(flipped):
            thetaacc = np.where(flipped, theta_acc(-sign_v), thetaacc)
            n_c = normal(thetaacc)
        sgn = np.sign(n_c * x_dot)
        xacc = (force + ml * (np.square(theta_dot) * sintheta - thetaacc * costheta) - mu_c * n_c * sgn) / M
        return xacc, thetaacc

    def advance(self, s: np.ndarray, force: np.ndarray) -> np.ndarray:
        """The next states after one Euler step of τ from ``s`` (B, 4); ``s`` is not changed."""
        xacc, thetaacc = self.accelerations(s, force)
        tau = self.params.tau
        new = np.empty_like(s)
        new[:, 0] = s[:, 0] + tau * s[:, 1]
        new[:, 1] = s[:, 1] + tau * xacc
        new[:, 2] = s[:, 2] + tau * s[:, 3]
        new[:, 3] = s[:, 3] + tau * thetaacc
        return new

    def failed(self, s: np.ndarray) -> np.ndarray:
        x, theta = s[:, 0], s[:, 2]
        xt, tt = self.x_threshold, self.theta_threshold
        return (x < -xt) | (x > xt) | (theta < -tt) | (theta > tt)

    # ------------------------------------------------------------------ the world interface

    def reset(self, mask: np.ndarray) -> None:
        st = self.params.start
        if st.mode == "uniform":
            u = self.rng.uniform(4, mask)
            np.copyto(self.s, -st.scale + 2.0 * st.scale * u, where=mask[:, None])
        else:
            self.s[mask] = 0.0
        self.t[mask] = 0
        out = self.out
        out["reward"][mask] = 0.0
        for k in ("done", "truncated", "failure"):
            out[k][mask] = False
        np.copyto(out["state"], self.s, where=mask[:, None])

    def step(self, mask: np.ndarray) -> None:
        new = self.advance(self.s, self.force(self.cmd["force"]))
        np.copyto(self.s, new, where=mask[:, None])
        self.t += mask
        fail = self.failed(new)
        r = self.params.rewards
        out = self.out
        np.copyto(out["reward"], np.where(fail, r.failure, r.step), where=mask)
        np.copyto(out["done"], fail, where=mask)
        np.copyto(out["failure"], fail, where=mask)
        limit = self.params.limit
        cut = (self.t >= limit) & ~fail if limit else np.zeros_like(mask)
        np.copyto(out["truncated"], cut, where=mask)
        np.copyto(out["state"], self.s, where=mask[:, None])
