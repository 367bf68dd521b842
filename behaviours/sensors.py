"""Sensors of a robot in the pymunk arena (thesis chapter 6; Prescott & Mayhew 1992).

A sensor is an agent module that is handed, at build time, a read-only view
of its body and of the space (docs/architecture.md, worlds: :class:`animat.worlds.arena.ArenaView`,
``ctx.world``). At each tick it reads the world as the world left it after the
last transition, adds its own noise (its own random stream) and publishes a
reading. Prescott & Mayhew's vehicle had "a primitive range sensor": depth
readings along a few directions ahead of it (the geometry here is ours,
docs/literature.md ch. 6 [ours]).

- ``range_finder``: N rays cast from the robot's centre at fixed angles to its
  heading, all rows' rays in one call (the view's ``raycast_rows``: pymunk's
  ``segment_query_first`` answer, skipping the robot, see animat/worlds/rays.py);
  reads the distance to the first shape, capped at ``range``; Gaussian noise;
  a ray may drop out (read ``range``, as a missed echo).
- ``bumper``: the collision of the last transition, where on the body it was.
- ``compass``: the heading, with noise.
- ``odometry``: a pose estimate integrated from the robot's own motion, with
  noise per metre and per radian and a systematic turn drift; with a
  ``heading`` input (a ``compass``) the estimate's heading is the compass's.
- ``goal_sensor``: bearing and distance of a goal region's centre.

Rows outside ``ctx.active`` keep their readings; noise is drawn only for
active rows, so a run's readings do not depend on what it is batched with.
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
from pydantic import Field, model_validator

from animat.module import BuildContext, In, Module, Out, Params, StepContext, module

ARENA = {"type": "arena", "size": [4.0, 3.0],
         "obstacles": [{"shape": "circle", "at": [3.0, 1.5], "radius": 0.3}],
         "goals": [{"at": [3.5, 2.5], "radius": 0.3}]}  # the world check_module builds for these modules


def _view(ctx: BuildContext, who: str):
    view = ctx.world
    if view is None or not hasattr(view, "raycast"):
        raise ValueError(f"{who} reads an arena: it needs world type 'arena' (this world gives it no view)")
    return view


def _wrap(a: np.ndarray) -> np.ndarray:
    """Angles into [−π, π)."""
    return (a + math.pi) % (2 * math.pi) - math.pi


class RangeFinderParams(Params):
    rays: int = Field(5, ge=1, description="number of rays N (spread evenly over fov when angles is not given)")
    fov: float = Field(120.0, gt=0.0, le=360.0, description="field of view (degrees) the rays span, centred ahead")
    angles: list[float] | None = Field(None, description="explicit ray angles to the heading (degrees, "
                                       "anticlockwise); overrides rays and fov")
    range: float = Field(2.0, gt=0.0, description="longest reading (m): a ray that hits nothing reads this")
    noise: float = Field(0.0, ge=0.0, description="sd of Gaussian noise added to each reading (m)")
    dropout: float = Field(0.0, ge=0.0, le=1.0, description="probability that a ray misses (reads range)")

    def ray_angles(self) -> list[float]:
        """The ray angles in radians."""
        if self.angles is not None:
            return [math.radians(a) for a in self.angles]
        if self.rays == 1:
            return [0.0]
        half = self.fov / 2 if self.fov < 360.0 else 180.0 * (1 - 2 / self.rays)  # 360°: no doubled ray
        return [math.radians(-half + i * 2 * half / (self.rays - 1)) for i in range(self.rays)]

    @model_validator(mode="after")
    def _angles(self) -> RangeFinderParams:
        if self.angles is not None and not self.angles:
            raise ValueError("angles: give at least one angle (or leave it out)")
        return self


@module("range_finder")
class RangeFinder(Module):
    """Depth readings along N rays from the robot's centre (as ``segment_query_first``, skipping the robot).

    reading_j = min(range, distance to the first shape along heading + angle_j) + noise, clipped to
    [0, range]; with probability ``dropout`` a ray reads ``range``. ``depth`` is reading / range.
    """

    Params = RangeFinderParams
    outputs: ClassVar = {
        "ranges": Out(("rays",), doc="distance to the first shape along each ray (m), capped at range"),
        "depth": Out(("rays",), doc="ranges / range, in [0, 1]"),
    }
    example: ClassVar = {"params": {"rays": 3, "noise": 0.01, "dropout": 0.1}, "inputs": {}, "world": ARENA}

    def dims(self, in_shapes):
        return {"rays": len(self.params.ray_angles())}

    def build(self, ctx) -> None:
        self.view = _view(ctx, "range_finder")
        self._angles = np.array(self.params.ray_angles())
        B, N = ctx.batch, len(self._angles)
        self._ends = np.zeros((B, N, 2))
        self._read = np.zeros((B, N))
        self._a, self._trig, self._depth = np.zeros((B, N)), np.zeros((B, N)), np.zeros((B, N))

    def step(self, x, ctx: StepContext):
        p, out, active, view = self.params, self.out, ctx.active, self.view
        pose = view.pose
        R = p.range
        a, trig = self._a, self._trig
        np.add(pose[:, 2:3], self._angles[None, :], out=a)  # world angle of each ray
        np.cos(a, out=trig)
        np.multiply(trig, R, out=self._ends[:, :, 0])
        np.sin(a, out=trig)
        np.multiply(trig, R, out=self._ends[:, :, 1])
        self._ends += pose[:, None, :2]
        read, ends = self._read, self._ends
        rows = active.nonzero()[0]
        cast_rows = getattr(view, "raycast_rows", None)  # every ray of every row at once, where the view can
        if cast_rows is not None:
            read[rows] = R * cast_rows(rows, pose[rows, :2], ends[rows])
        else:
            for b in rows:
                x0, y0 = float(pose[b, 0]), float(pose[b, 1])
                for j in range(len(self._angles)):
                    read[b, j] = R * view.raycast(b, x0, y0, float(ends[b, j, 0]), float(ends[b, j, 1]))
        if p.noise > 0.0:
            read += p.noise * self.rng.normal(read.shape[1], mask=active)
            np.clip(read, 0.0, R, out=read)
        if p.dropout > 0.0:
            miss = self.rng.uniform(read.shape[1], mask=active) < p.dropout
            np.copyto(read, R, where=miss)
        m = active[:, None]
        np.copyto(out["ranges"], read, where=m)
        np.divide(read, R, out=self._depth)
        np.copyto(out["depth"], self._depth, where=m)
        return out


class BumperParams(Params):
    pass


@module("bumper")
class Bumper(Module):
    """The collision of the last transition: whether, and where on the body (bearing of the contact point
    to the heading, rad; ``side`` +1 left, −1 right, 0 dead ahead or none)."""

    Params = BumperParams
    outputs: ClassVar = {
        "bump": Out((), np.bool_, "the robot touched a shape in the last transition"),
        "angle": Out((), doc="bearing of the contact point to the heading (rad, anticlockwise); 0 without a bump"),
        "side": Out((), doc="+1 contact on the left, −1 on the right, 0 without one"),
    }
    example: ClassVar = {"params": {}, "inputs": {}, "world": ARENA}

    def build(self, ctx) -> None:
        self.view = _view(ctx, "bumper")
        self._ang, self._side = np.zeros(ctx.batch), np.zeros(ctx.batch)

    def step(self, x, ctx):
        view, out, active = self.view, self.out, ctx.active
        bump, ang = view.collision, self._ang
        ang[:] = 0.0
        np.copyto(ang, view.contact_bearing, where=bump)
        np.sign(ang, out=self._side)
        np.copyto(out["bump"], bump, where=active)
        np.copyto(out["angle"], ang, where=active)
        np.copyto(out["side"], self._side, where=active)
        return out


class CompassParams(Params):
    noise: float = Field(0.0, ge=0.0, description="sd of Gaussian noise on the heading (rad)")


@module("compass")
class Compass(Module):
    """The heading θ (rad, in [−π, π)) with Gaussian noise, and [cos θ, sin θ]."""

    Params = CompassParams
    outputs: ClassVar = {
        "heading": Out((), doc="heading (rad, anticlockwise from +x)"),
        "sincos": Out((2,), doc="[cos θ, sin θ] of the noisy heading"),
    }
    example: ClassVar = {"params": {"noise": 0.05}, "inputs": {}, "world": ARENA}

    def build(self, ctx) -> None:
        self.view = _view(ctx, "compass")
        self._h, self._sc = np.zeros(ctx.batch), np.zeros((ctx.batch, 2))

    def step(self, x, ctx):
        p, out, active = self.params, self.out, ctx.active
        h = self._h
        np.copyto(h, self.view.pose[:, 2])
        if p.noise > 0.0:
            h += p.noise * self.rng.normal(1, mask=active)[:, 0]
            np.copyto(h, _wrap(h))
        np.cos(h, out=self._sc[:, 0])
        np.sin(h, out=self._sc[:, 1])
        np.copyto(out["heading"], h, where=active)
        np.copyto(out["sincos"], self._sc, where=active[:, None])
        return out


class OdometryParams(Params):
    noise_distance: float = Field(0.0, ge=0.0, description="sd of the error per metre travelled (fraction)")
    noise_turn: float = Field(0.0, ge=0.0, description="sd of the heading error per radian turned (fraction)")
    drift: float = Field(0.0, description="systematic heading drift per metre travelled (rad/m)")
    origin: str = Field("start", pattern="^(start|zero)$",
                        description="start: the estimate starts at the true start pose; zero: at (0, 0, 0)")
    carried: bool = Field(False, description="passive transport: at a trial's start the estimate is kept as the "
                          "last trial left it (the robot was carried to its new start and felt nothing)")


@module("odometry")
class Odometry(Module):
    """Dead reckoning with drift: each tick the robot's true motion (forward distance ds along its old
    heading, turn dθ) is measured as ds·(1 + n_d·ε₁) and dθ·(1 + n_t·ε₂) + drift·|ds|, ε ~ N(0, 1),
    and integrated into the estimate (x̂, ŷ, θ̂). ``error`` is the distance from the true position.

    Path integration with a compass sense (thesis ch. 1; the desert ant's celestial compass, Wehner &
    Srinivasan 1981): with the ``heading`` input connected (``compass.heading``) the estimate's heading is
    the compass reading, not the integrated turns, so the turn noise and the drift no longer accumulate:
    the position integrates the tick's motion along the compass heading read at its start,
    x̂ += ds·cos θ_c − side·sin θ_c, ŷ += ds·sin θ_c + side·cos θ_c. The frame is then world-aligned
    (``origin: zero`` starts it at (0, 0), ``start`` at the true start).

    ``carried: true`` models passive transport (a displacement test): a trial's start does not reset the
    estimate, and the motion from where the last trial ended to the new start is not measured."""

    Params = OdometryParams
    inputs: ClassVar = {
        "heading": In((), optional=True, doc="a compass heading (rad; compass.heading): the estimate's heading"),
    }
    outputs: ClassVar = {
        "pose": Out((3,), doc="estimated [x, y, heading] (m, m, rad)"),
        "error": Out((), doc="distance between the estimated and the true position (m)"),
        "travelled": Out((), doc="metres measured since the estimate was last set (a trial's start unless "
                         "carried)"),
    }
    state: ClassVar = ("est", "last", "odo", "compass", "started")
    example: ClassVar = {"params": {"noise_distance": 0.05, "noise_turn": 0.02, "drift": 0.01},
                         "inputs": {}, "world": ARENA}

    def build(self, ctx) -> None:
        self.view = _view(ctx, "odometry")
        B = ctx.batch
        self.est = np.zeros((B, 3))
        self.last = np.zeros((B, 3))
        self.odo = np.zeros(B)
        self.compass = np.full(B, np.nan)  # the last compass reading (NaN: none since the estimate was set)
        self.started = np.zeros(B, bool)

    def reset(self, mask: np.ndarray) -> None:
        true = self.view.pose
        self.last[mask] = true[mask]
        keep = mask & self.started if self.params.carried else np.zeros_like(mask)
        fresh = mask & ~keep
        self.est[fresh] = true[fresh] if self.params.origin == "start" else 0.0
        self.odo[fresh] = 0.0
        self.compass[fresh] = np.nan
        self.started |= mask

    def step(self, x, ctx):
        p, out, active = self.params, self.out, ctx.active
        true, last, est = self.view.pose, self.last, self.est
        dx, dy = true[:, 0] - last[:, 0], true[:, 1] - last[:, 1]
        ds = dx * np.cos(last[:, 2]) + dy * np.sin(last[:, 2])
        side = -dx * np.sin(last[:, 2]) + dy * np.cos(last[:, 2])
        dth = _wrap(true[:, 2] - last[:, 2])
        e = self.rng.normal(2, mask=active) if (p.noise_distance or p.noise_turn) else np.zeros((len(ds), 2))
        ds_m = ds * (1.0 + p.noise_distance * e[:, 0])
        side_m = side * (1.0 + p.noise_distance * e[:, 0])
        if "heading" in x:
            now = x["heading"]
            before = np.where(np.isnan(self.compass), now, self.compass)  # the first reading: no turn yet
            c, s = np.cos(before), np.sin(before)  # ds and side are along the heading the tick started with
            new = np.stack([est[:, 0] + c * ds_m - s * side_m, est[:, 1] + s * ds_m + c * side_m,
                            _wrap(now)], axis=1)
            np.copyto(self.compass, now, where=active)
        else:
            dth_m = dth * (1.0 + p.noise_turn * e[:, 1]) + p.drift * np.abs(ds)
            c, s = np.cos(est[:, 2]), np.sin(est[:, 2])
            new = np.stack([est[:, 0] + c * ds_m - s * side_m, est[:, 1] + s * ds_m + c * side_m,
                            _wrap(est[:, 2] + dth_m)], axis=1)
        m = active[:, None]
        np.copyto(est, new, where=m)
        np.copyto(last, true, where=m)
        np.add(self.odo, np.abs(ds_m), out=self.odo, where=active)
        np.copyto(out["pose"], est, where=m)
        np.copyto(out["travelled"], self.odo, where=active)
        if p.origin == "start":
            err = np.hypot(est[:, 0] - true[:, 0], est[:, 1] - true[:, 1])
            np.copyto(out["error"], err, where=active)
        return out


class GoalSensorParams(Params):
    goal: int = Field(0, ge=0, description="which of the world's goals (index in world.goals)")
    noise_bearing: float = Field(0.0, ge=0.0, description="sd of Gaussian noise on the bearing (rad)")
    noise_distance: float = Field(0.0, ge=0.0, description="sd of Gaussian noise on the distance (fraction)")


@module("goal_sensor")
class GoalSensor(Module):
    """Bearing (rad, to the heading, anticlockwise, in [−π, π)) and distance (m) of a goal's centre."""

    Params = GoalSensorParams
    outputs: ClassVar = {
        "bearing": Out((), doc="bearing of the goal to the heading (rad)"),
        "distance": Out((), doc="distance to the goal's centre (m)"),
        "vector": Out((2,), doc="[cos, sin] of the bearing"),
    }
    example: ClassVar = {"params": {"noise_bearing": 0.05, "noise_distance": 0.02}, "inputs": {}, "world": ARENA}

    def build(self, ctx) -> None:
        self.view = _view(ctx, "goal_sensor")
        if self.params.goal >= len(self.view.goals):
            raise ValueError(f"goal_sensor: goal {self.params.goal} does not exist "
                             f"(the arena has {len(self.view.goals)} goals)")

    def step(self, x, ctx):
        p, out, active = self.params, self.out, ctx.active
        pose, (gx, gy) = self.view.pose, self.view.goals[p.goal]
        dx, dy = gx - pose[:, 0], gy - pose[:, 1]
        bearing = np.arctan2(dy, dx) - pose[:, 2]
        dist = np.hypot(dx, dy)
        if p.noise_bearing or p.noise_distance:
            e = self.rng.normal(2, mask=active)
            bearing = bearing + p.noise_bearing * e[:, 0]
            dist = dist * (1.0 + p.noise_distance * e[:, 1])
        bearing = _wrap(bearing)
        np.copyto(out["bearing"], bearing, where=active)
        np.copyto(out["distance"], dist, where=active)
        np.copyto(out["vector"], np.stack([np.cos(bearing), np.sin(bearing)], axis=1), where=active[:, None])
        return out
