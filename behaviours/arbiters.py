"""Arbiters and reflex behaviours: how several behaviours share one body (thesis chapters 6 and 8).

The thesis builds an animat from task-oriented behaviours, each a complete
sensorimotor loop, combined at run time by an arbiter rather than merged into
one controller (thesis ch. 1 and 8, "heterarchy"; docs/literature.md ch. 6 and 8): local
navigation sits under way-finding, and a learner sits on a reflex.

- ``priority``: subsumption (Brooks 1986). Behaviour 1 is the highest; the first
  active behaviour's command wins. A behaviour without an ``active_i`` input is
  always active (a default at the bottom).
- ``blend``: the commands weighted by each behaviour's confidence c_i ≥ 0,
  Σ c_i cmd_i / Σ c_i (zeros when every confidence is 0).

Both take any number of behaviours: ``cmd_1``, ``cmd_2``, … with their ``active_i`` or
``confidence_i`` (:class:`~animat.behaviours.wiring.NumberedPorts`; ``animat describe`` lists the
first four). The slots connected are taken in the order of their numbers; gaps are allowed.
- ``escape``: the built-in reflex: on a bump, back off at ``reverse`` speed while
  turning away from the side of the contact for ``duration`` ticks; otherwise
  inactive, commanding straight ahead at ``cruise`` speed.
- ``wander``: a random-steering controller (the baseline of chapter 6): forward
  at ``cruise`` speed, turn rate drawn uniformly in ±``max_turn`` and held for
  ``hold`` ticks; with ``ctx.deterministic`` its most likely command, straight ahead.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from pydantic import Field

from animat.behaviours.wiring import NumberedPorts, slots
from animat.module import In, Module, Out, Params, module

LISTED = 4  # behaviour slots that `animat describe` and the editor schema list; any number may be connected


def _command(k: int) -> In:
    return In(("d",), optional=k > 1, doc=f"command of behaviour {k}")


class NoArbiterParams(Params):
    pass


@module("priority")
class Priority(Module):
    """Subsumption: the command of the highest-priority active behaviour (1 is highest)."""

    Params = NoArbiterParams
    inputs: ClassVar = NumberedPorts(
        LISTED, cmd=_command,
        active=lambda k: In((), np.bool_, optional=True, doc=f"behaviour {k} wants control (default: always)"))
    outputs: ClassVar = {
        "command": Out(("d",), doc="the winning command (zeros when none is active)"),
        "winner": Out((), np.int64, doc="the behaviour in control (1-based; 0 for none)"),
        "active": Out((), np.bool_, doc="some behaviour is active"),
    }
    example: ClassVar = {"params": {}, "inputs": {"cmd_1": (2,), "active_1": (), "cmd_2": (2,)}}

    def check_inputs(self, connected):
        return [f"active_{i}: connected without cmd_{i}" for i in slots("active", connected)
                if f"cmd_{i}" not in connected]

    def build(self, ctx) -> None:
        B = ctx.batch
        self._slots = slots("cmd", ctx.in_shapes)
        self._win = np.zeros(B, np.int64)
        self._taken = np.zeros(B, bool)
        self._cmd = np.zeros((B, ctx.dims["d"]))

    def step(self, x, ctx):
        out, active = self.out, ctx.active
        win, taken, cmd = self._win, self._taken, self._cmd
        win[:] = 0
        taken[:] = False
        cmd[:] = 0.0
        for i in self._slots:
            a = x.get(f"active_{i}")
            take = ~taken if a is None else a & ~taken
            np.copyto(cmd, x[f"cmd_{i}"], where=take[:, None])
            win[take] = i
            taken |= take
        np.copyto(out["command"], cmd, where=active[:, None])
        np.copyto(out["winner"], win, where=active)
        np.copyto(out["active"], taken, where=active)
        return out


@module("blend")
class Blend(Module):
    """Confidence-weighted mean of the commands: Σ c_i cmd_i / Σ c_i."""

    Params = NoArbiterParams
    inputs: ClassVar = NumberedPorts(
        LISTED, cmd=_command,
        confidence=lambda k: In((), optional=True, doc=f"confidence of behaviour {k} (≥ 0; default 1)"))
    outputs: ClassVar = {
        "command": Out(("d",), doc="the blended command"),
        "confidence": Out((), doc="the largest confidence"),
    }
    example: ClassVar = {"params": {}, "inputs": {"cmd_1": (2,), "confidence_1": (), "cmd_2": (2,)}}

    def check_inputs(self, connected):
        return [f"confidence_{i}: connected without cmd_{i}" for i in slots("confidence", connected)
                if f"cmd_{i}" not in connected]

    def build(self, ctx) -> None:
        B = ctx.batch
        self._slots = slots("cmd", ctx.in_shapes)
        self._num, self._term = np.zeros((B, ctx.dims["d"])), np.zeros((B, ctx.dims["d"]))
        self._den, self._best, self._c = np.zeros(B), np.zeros(B), np.zeros(B)

    def step(self, x, ctx):
        out, active = self.out, ctx.active
        num, den, best = self._num, self._den, self._best
        num[:] = 0.0
        den[:] = 0.0
        best[:] = 0.0
        c = self._c
        for i in self._slots:
            conf = x.get(f"confidence_{i}")
            if conf is None:
                c[:] = 1.0
            else:
                np.maximum(conf, 0.0, out=c)
            np.multiply(x[f"cmd_{i}"], c[:, None], out=self._term)
            num += self._term
            den += c
            np.maximum(best, c, out=best)
        cmd = self._term
        cmd[:] = 0.0
        np.divide(num, den[:, None], out=cmd, where=den[:, None] > 0)
        np.copyto(out["command"], cmd, where=active[:, None])
        np.copyto(out["confidence"], best, where=active)
        return out


class EscapeParams(Params):
    duration: int = Field(3, ge=1, description="ticks the reflex keeps control after a bump")
    reverse: float = Field(-0.2, description="forward speed while escaping (m/s; negative backs off)")
    turn: float = Field(1.5, ge=0.0, description="|turn rate| while escaping, away from the contact (rad/s)")
    cruise: float = Field(0.5, description="forward speed commanded when inactive (m/s)")


@module("escape")
class Escape(Module):
    """Back off and turn away on a bump (the reflex a learner sits on); else straight on at ``cruise``.

    A bump on the left (``side`` > 0) turns right, on the right turns left; dead ahead (or without
    ``side``) it turns left. A bump while escaping starts the count again."""

    Params = EscapeParams
    inputs: ClassVar = {
        "bump": In((), np.bool_, doc="a collision in the last transition"),
        "side": In((), optional=True, doc="+1 contact on the left, −1 right (bumper.side)"),
    }
    outputs: ClassVar = {
        "command": Out((2,), doc="[v, ω]: escaping, or straight ahead at cruise"),
        "active": Out((), np.bool_, doc="the reflex is escaping"),
        "confidence": Out((), doc="1 while escaping, else 0"),
    }
    state: ClassVar = ("left", "direction")
    example: ClassVar = {"params": {"duration": 2}, "inputs": {"bump": (), "side": ()}}

    def build(self, ctx) -> None:
        B = ctx.batch
        self.left = np.zeros(B, np.int64)  # ticks of escape left
        self.direction = np.ones(B)  # +1 turn left, −1 turn right
        self._bump, self._on, self._away = np.zeros(B, bool), np.zeros(B, bool), np.zeros(B, bool)
        self._cmd = np.zeros((B, 2))

    def reset(self, mask: np.ndarray) -> None:
        self.left[mask] = 0
        self.direction[mask] = 1.0

    def step(self, x, ctx):
        p, out, active = self.params, self.out, ctx.active
        bump = np.logical_and(x["bump"], active, out=self._bump)
        side = x.get("side")
        np.copyto(self.direction, 1.0, where=bump)
        if side is not None:  # a contact on the left turns right
            np.greater(side, 0.0, out=self._away)
            self._away &= bump
            np.copyto(self.direction, -1.0, where=self._away)
        np.copyto(self.left, p.duration, where=bump)
        on = np.greater(self.left, 0, out=self._on)
        on &= active
        cmd = self._cmd
        cmd[:, 0] = p.cruise
        cmd[:, 1] = 0.0
        np.copyto(cmd[:, 0], p.reverse, where=on)
        np.multiply(self.direction, p.turn, out=cmd[:, 1], where=on)
        m = active[:, None]
        np.copyto(out["command"], cmd, where=m)
        np.copyto(out["active"], on, where=active)
        np.copyto(out["confidence"], on, where=active)
        self.left -= on
        return out


class WanderParams(Params):
    cruise: float = Field(0.5, description="forward speed (m/s)")
    max_turn: float = Field(1.0, ge=0.0, description="turn rates are drawn uniformly in ±max_turn (rad/s)")
    hold: int = Field(5, ge=1, description="ticks each drawn turn rate is held")


@module("wander")
class Wander(Module):
    """Random steering: [cruise, ω] with ω ~ U(−max_turn, max_turn) redrawn every ``hold`` ticks."""

    Params = WanderParams
    outputs: ClassVar = {"command": Out((2,), doc="[v, ω]")}
    state: ClassVar = ("omega", "age")
    example: ClassVar = {"params": {"hold": 2}, "inputs": {}}

    def build(self, ctx) -> None:
        B = ctx.batch
        self.omega = np.zeros(B)
        self.age = np.zeros(B, np.int64)
        self._fresh, self._rem = np.zeros(B, bool), np.zeros(B, np.int64)
        self._cmd = np.zeros((B, 2))

    def reset(self, mask: np.ndarray) -> None:
        self.age[mask] = 0

    def step(self, x, ctx):
        p, out, active = self.params, self.out, ctx.active
        if ctx.deterministic:
            np.copyto(self.omega, 0.0, where=active)
        else:
            np.remainder(self.age, p.hold, out=self._rem)  # a fresh turn every hold ticks
            np.equal(self._rem, 0, out=self._fresh)
            self._fresh &= active
            u = self.rng.uniform(1, mask=self._fresh)[:, 0]
            u *= 2.0
            u -= 1.0
            u *= p.max_turn
            np.copyto(self.omega, u, where=self._fresh)
            self.age += active
        cmd = self._cmd
        cmd[:, 0] = p.cruise
        cmd[:, 1] = self.omega
        np.copyto(out["command"], cmd, where=active[:, None])
        return out
