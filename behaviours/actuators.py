"""Actuators: from a learner's action to a drive command, with saturation (thesis chapter 6).

A Gaussian action unit (Williams 1992; thesis 3.2) emits unbounded real
actions; the robot's motors have limits. An actuator maps actions to the
arena's ``drive`` command and saturates it, so that what the world executes
is what the actuator reports.

- ``unicycle``: u = [speed action, turn action] (or u = [turn action] at a fixed
  ``cruise`` speed) → [v, ω] = [clip(speed_offset + speed_scale·u₀, min_speed,
  max_speed), clip(turn_scale·u₁, −max_turn, max_turn)].
- ``differential``: u = [left, right] → wheel speeds clip(scale·u, ±max_wheel);
  or, with ``mode: unicycle``, u = [v, ω] → [v − ω·b/2, v + ω·b/2], then clipped.

``confidence`` (for a ``blend`` arbiter) is 1 − min(1, σ/sigma_ref) when the
actor's σ is connected (a unit still exploring widely is not sure of its
action), otherwise 1.
"""

from __future__ import annotations

from typing import ClassVar, Literal

import numpy as np
from pydantic import Field

from animat.module import In, Module, Out, Params, module


class UnicycleParams(Params):
    cruise: float = Field(0.5, description="forward speed when u has only a turn component (m/s)")
    speed_scale: float = Field(1.0, description="v = speed_offset + speed_scale · u₀ (m/s per unit)")
    speed_offset: float = Field(0.0, description="v at u₀ = 0 (m/s)")
    turn_scale: float = Field(1.0, description="ω = turn_scale · u_turn (rad/s per unit)")
    min_speed: float = Field(0.0, description="lowest forward speed (m/s; negative to allow reversing)")
    max_speed: float = Field(1.0, description="highest forward speed (m/s)")
    max_turn: float = Field(2.0, gt=0.0, description="largest |ω| (rad/s)")
    sigma_ref: float = Field(1.0, gt=0.0, description="σ of the turn action at which confidence reaches 0")


@module("unicycle")
class Unicycle(Module):
    """[speed, turn] actions → a saturated unicycle command [v (m/s), ω (rad/s)]."""

    Params = UnicycleParams
    inputs: ClassVar = {
        "u": In(("k",), doc="[speed, turn] actions (k = 2) or [turn] (k = 1, at the cruise speed)"),
        "sigma": In(("k",), optional=True, doc="the actor's σ per action: gives confidence"),
    }
    outputs: ClassVar = {
        "out": Out((2,), doc="[v, ω] after saturation"),
        "saturated": Out((), np.bool_, doc="a limit clipped the command"),
        "confidence": Out((), doc="1 − min(1, σ_turn / sigma_ref), or 1 without σ"),
    }
    example: ClassVar = {"params": {"max_turn": 1.0}, "inputs": {"u": (2,), "sigma": (2,)}}

    def check(self, dims):
        p = self.params
        problems = [] if dims["k"] in (1, 2) else [f"u: expected 1 or 2 actions, got {dims['k']}"]
        if p.min_speed > p.max_speed:
            problems.append(f"min_speed {p.min_speed} is above max_speed {p.max_speed}")
        return problems

    def build(self, ctx) -> None:
        B = ctx.batch
        self._k = ctx.dims["k"]
        p = self.params
        self._raw, self._cmd = np.zeros((B, 2)), np.zeros((B, 2))
        self._lo, self._hi = np.array([p.min_speed, -p.max_turn]), np.array([p.max_speed, p.max_turn])
        self._diff, self._sat, self._conf = np.zeros((B, 2), bool), np.zeros(B, bool), np.ones(B)

    def step(self, x, ctx):
        p, out, active = self.params, self.out, ctx.active
        u, raw, cmd = x["u"], self._raw, self._cmd
        if self._k == 2:
            np.multiply(u[:, 0], p.speed_scale, out=raw[:, 0])
            raw[:, 0] += p.speed_offset
        else:
            raw[:, 0] = p.cruise
        np.multiply(u[:, -1], p.turn_scale, out=raw[:, 1])
        np.clip(raw, self._lo, self._hi, out=cmd)
        m = active[:, None]
        np.copyto(out["out"], cmd, where=m)
        np.not_equal(cmd, raw, out=self._diff)
        np.any(self._diff, axis=1, out=self._sat)
        np.copyto(out["saturated"], self._sat, where=active)
        sig = x.get("sigma")
        if sig is not None:  # 1 − min(1, σ/σ_ref)
            conf = np.divide(sig[:, -1], p.sigma_ref, out=self._conf)
            np.minimum(conf, 1.0, out=conf)
            np.subtract(1.0, conf, out=conf)
            np.copyto(out["confidence"], conf, where=active)
        else:
            np.copyto(out["confidence"], 1.0, where=active)
        return out


class DifferentialParams(Params):
    mode: Literal["wheels", "unicycle"] = Field("wheels", description="u is [left, right] (wheels), or [v, ω] "
                                                "to convert (unicycle)")
    scale: float = Field(1.0, description="wheels: speed per unit of u (m/s)")
    wheel_base: float = Field(0.3, gt=0.0, description="distance between the wheels b (m)")
    max_wheel: float = Field(1.0, gt=0.0, description="largest |wheel speed| (m/s)")


@module("differential")
class Differential(Module):
    """Two wheel speeds [left, right] (m/s), saturated; from wheel actions or from [v, ω]."""

    Params = DifferentialParams
    inputs: ClassVar = {"u": In((2,), doc="[left, right] actions, or [v, ω] with mode: unicycle")}
    outputs: ClassVar = {
        "out": Out((2,), doc="[left, right] wheel speeds after saturation (m/s)"),
        "saturated": Out((), np.bool_, doc="a limit clipped the command"),
    }
    example: ClassVar = {"params": {"mode": "unicycle", "max_wheel": 0.5}, "inputs": {"u": (2,)}}

    def build(self, ctx) -> None:
        B = ctx.batch
        self._raw, self._cmd, self._half = np.zeros((B, 2)), np.zeros((B, 2)), np.zeros(B)
        self._diff, self._sat = np.zeros((B, 2), bool), np.zeros(B, bool)

    def step(self, x, ctx):
        p, out, active, raw, cmd = self.params, self.out, ctx.active, self._raw, self._cmd
        u = x["u"]
        if p.mode == "unicycle":
            half = np.multiply(u[:, 1], 0.5 * p.wheel_base, out=self._half)
            np.subtract(u[:, 0], half, out=raw[:, 0])
            np.add(u[:, 0], half, out=raw[:, 1])
        else:
            np.multiply(u, p.scale, out=raw)
        np.clip(raw, -p.max_wheel, p.max_wheel, out=cmd)
        m = active[:, None]
        np.copyto(out["out"], cmd, where=m)
        np.not_equal(cmd, raw, out=self._diff)
        np.any(self._diff, axis=1, out=self._sat)
        np.copyto(out["saturated"], self._sat, where=active)
        return out
