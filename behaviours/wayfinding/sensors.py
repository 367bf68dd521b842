"""Way-finding sensors in the arena: landmarks in view and dead reckoning (thesis chapters 1, 7, 8).

- ``landmark_sensor``: the landmarks the robot can see, each as an identity and a
  position in the robot's egocentric frame [ahead, left] (m). A landmark is seen
  when it is within ``range``, inside the field of view and not occluded: a ray
  from the robot's centre to it reaches it before any obstacle or wall (the rays
  of every landmark and row of a tick in one vectorised call,
  ``ArenaView.raycast_rows``, which gives pymunk's ``segment_query_first``). Noise (ours, docs/literature.md ch. 8
  leaves the noise model to us): distance d·(1 + σ_d·ε₁), bearing θ + σ_b·ε₂,
  ε ~ N(0, 1), and with probability ``misidentify`` the identity reported is
  another one, drawn uniformly from the rest. With ``report: kind`` it reports
  what a landmark looks like (its kind), so that look-alikes share an identity.
- ``path_integrator``: dead reckoning from the *commanded* motion (the drive
  command [v, ω] of the last tick; chapter 1: invertebrates home by path
  integration), with Gaussian noise per metre and per radian and a systematic
  turn drift; reset to the origin when the robot stands on a chosen place.

Every draw is a fixed number per active row per tick, so a run's readings do not
depend on what it is batched with.
"""

from __future__ import annotations

import math
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field

from animat.module import BuildContext, In, Module, Out, Params, StepContext, module

ARENA = {"type": "arena", "size": [6.0, 6.0],
         "obstacles": [{"shape": "circle", "at": [4.0, 3.0], "radius": 0.3}],
         "landmarks": [{"id": 0, "at": [1.0, 1.0]}, {"id": 1, "at": [5.0, 1.0]}, {"id": 2, "at": [5.0, 5.0]},
                       {"id": 3, "at": [1.0, 5.0]}],
         "goals": [{"at": [3.0, 3.0], "radius": 0.3, "ends": False}]}  # the world check_module builds


def arena_view(ctx: BuildContext, who: str):
    view = ctx.world
    if view is None or not hasattr(view, "raycast"):
        raise ValueError(f"{who} reads an arena: it needs world type 'arena' (this world gives it no view)")
    return view


class LandmarkSensorParams(Params):
    slots: int = Field(16, ge=1, le=4096, description="most landmarks reported in one tick (the nearest seen)")
    range: float = Field(10.0, gt=0.0, description="farthest landmark seen (m)")
    fov: float = Field(360.0, gt=0.0, le=360.0, description="field of view (degrees), centred ahead")
    occlusion: bool = Field(True, description="a landmark behind an obstacle or wall is not seen (a ray test)")
    noise_distance: float = Field(0.0, ge=0.0, description="sd of the distance error, a fraction of the distance")
    noise_bearing: float = Field(0.0, ge=0.0, description="sd of the bearing error (rad)")
    misidentify: float = Field(0.0, ge=0.0, le=1.0, description="probability that a seen landmark is reported "
                               "with another identity")
    report: Literal["id", "kind"] = Field("id", description="id: each landmark's own identity; kind: what it "
                                          "looks like (look-alikes share it)")
    order: Literal["measured", "truth"] = Field("measured", description="measured: the slots are sorted by the "
                                               "noisy distance the sensor reports; truth: by the true distance "
                                               "(an order that carries no noise)")


@module("landmark_sensor")
class LandmarkSensor(Module):
    """The landmarks in view: identity and egocentric position [d cos θ, d sin θ] with noise (module docstring).

    The ``slots`` nearest landmarks in view (by the true distance) are reported, sorted by the distance
    measured (``order: measured``; with ``order: truth`` by the true one, an order that carries no noise, so
    a model that reads it would learn which landmark is nearest exactly); an empty slot has id −1, seen
    false and position 0."""

    Params = LandmarkSensorParams
    outputs: ClassVar = {
        "ids": Out(("slots",), np.int64, "identity (or kind) of each landmark seen; −1: an empty slot"),
        "xy": Out(("slots", 2), doc="its position in the robot's frame [ahead, left] (m)"),
        "seen": Out(("slots",), np.bool_, "the slot holds a landmark"),
        "count": Out((), np.int64, "landmarks seen"),
    }
    example: ClassVar = {"params": {"slots": 4, "noise_distance": 0.05, "noise_bearing": 0.02,
                                    "misidentify": 0.1}, "inputs": {}, "world": ARENA}

    def dims(self, in_shapes):
        return {"slots": self.params.slots}

    def build(self, ctx) -> None:
        self.view = arena_view(ctx, "landmark_sensor")
        K = self.params.slots
        self._xy = np.zeros((ctx.batch, K, 2))
        self._ids = np.full((ctx.batch, K), -1, np.int64)

    def step(self, x, ctx: StepContext):
        p, view, out, active = self.params, self.view, self.out, ctx.active
        K = p.slots
        pose, where = view.pose, view.landmarks
        idents = view.landmark_ids[None, :] if p.report == "id" else view.landmark_kinds
        idents = np.broadcast_to(idents, where.shape[:2])
        dx = where[:, :, 0] - pose[:, 0:1]
        dy = where[:, :, 1] - pose[:, 1:2]
        dist = np.hypot(dx, dy)
        bearing = (np.arctan2(dy, dx) - pose[:, 2:3] + math.pi) % (2 * math.pi) - math.pi
        near = dist <= p.range
        if p.fov < 360.0:
            near &= np.abs(bearing) <= math.radians(p.fov) / 2
        noisy = p.noise_distance > 0.0 or p.noise_bearing > 0.0
        eps = self.rng.normal(2 * K, mask=active).reshape(-1, K, 2) if noisy else None
        wrong = self.rng.uniform(2 * K, mask=active).reshape(-1, K, 2) if p.misidentify > 0.0 else None
        choices = np.unique(idents) if p.misidentify > 0.0 else None
        xy, ids = self._xy, self._ids
        rows = np.flatnonzero(active)
        clear = None
        if p.occlusion and len(rows) and where.shape[1]:  # every landmark's ray at once (pymunk's own answer)
            clear = np.ones(near.shape, bool)
            clear[rows] = view.raycast_rows(rows, pose[rows, :2], where[rows]) >= 1.0
        for b in rows:
            xy[b] = 0.0
            ids[b] = -1
            cand = np.flatnonzero(near[b])
            cand = cand[np.argsort(dist[b, cand], kind="stable")]
            n = 0
            for j in cand:
                if n == K:
                    break
                if clear is not None and not clear[b, j]:
                    continue
                d, th = float(dist[b, j]), float(bearing[b, j])
                if eps is not None:
                    d *= 1.0 + p.noise_distance * float(eps[b, n, 0])
                    th += p.noise_bearing * float(eps[b, n, 1])
                xy[b, n] = d * math.cos(th), d * math.sin(th)
                ident = int(idents[b, j])
                if wrong is not None and wrong[b, n, 0] < p.misidentify and len(choices) > 1:
                    others = choices[choices != ident]
                    ident = int(others[min(int(wrong[b, n, 1] * len(others)), len(others) - 1)])
                ids[b, n] = ident
                n += 1
            if p.order == "measured" and eps is not None and n > 1:
                by = np.argsort(np.hypot(xy[b, :n, 0], xy[b, :n, 1]), kind="stable")
                xy[b, :n] = xy[b, by]
                ids[b, :n] = ids[b, by]
        np.copyto(out["xy"], xy, where=active[:, None, None])
        np.copyto(out["ids"], ids, where=active[:, None])
        np.copyto(out["seen"], ids >= 0, where=active[:, None])
        np.copyto(out["count"], (ids >= 0).sum(axis=1), where=active)
        return out


class PathIntegratorParams(Params):
    noise_distance: float = Field(0.0, ge=0.0, description="sd of the error per metre commanded (fraction)")
    noise_turn: float = Field(0.0, ge=0.0, description="sd of the heading error per radian commanded (fraction)")
    drift: float = Field(0.0, description="systematic heading drift per metre commanded (rad/m)")
    home: int = Field(0, ge=-1, description="the goal place (index in the world's goals) where the estimate is "
                      "reset to the origin when the place input is connected; −1: never")


@module("path_integrator")
class PathIntegrator(Module):
    """Dead reckoning from the commanded motion (thesis ch. 1: invertebrate path integration).

    Each tick the command [v, ω] (unicycle units: m/s, rad/s) over ``dt`` gives ds = v·dt and dθ = ω·dt,
    measured as ds·(1 + n_d·ε₁), dθ·(1 + n_t·ε₂) + drift·|ds|, and integrated (midpoint heading) into
    (x̂, ŷ, θ̂) in the frame the robot had at the last reset. ``home`` is the origin in the robot's frame
    [ahead, left], i.e. the vector back to where it was reset. The commanded motion is not the true one:
    a collision that stops the robot is an error the integrator cannot see."""

    Params = PathIntegratorParams
    inputs: ClassVar = {
        "command": In((2,), doc="the drive command of this tick: [v (m/s), ω (rad/s)]"),
        "place": In((), np.int64, optional=True, doc="the place the robot stands on (world.place; −1 none)"),
    }
    outputs: ClassVar = {
        "pose": Out((3,), doc="estimated [x, y, heading] since the last reset (m, m, rad)"),
        "home": Out((2,), doc="the reset point in the robot's frame [ahead, left] (m)"),
        "travelled": Out((), doc="metres commanded since the last reset"),
    }
    state: ClassVar = ("est", "travelled")
    example: ClassVar = {"params": {"noise_distance": 0.05, "noise_turn": 0.02, "drift": 0.01},
                         "inputs": {"command": (2,)}, "world": ARENA}

    def build(self, ctx) -> None:
        self.view = arena_view(ctx, "path_integrator")
        self.est = np.zeros((ctx.batch, 3))
        self.travelled = np.zeros(ctx.batch)

    def reset(self, mask: np.ndarray) -> None:
        self.est[mask] = 0.0
        self.travelled[mask] = 0.0

    def step(self, x, ctx):
        p, out, active, est = self.params, self.out, ctx.active, self.est
        if "place" in x and p.home >= 0:
            at_home = active & (x["place"] == p.home)
            est[at_home] = 0.0
            self.travelled[at_home] = 0.0
        dt = self.view.dt
        ds = x["command"][:, 0] * dt
        dth = x["command"][:, 1] * dt
        if p.noise_distance or p.noise_turn:
            e = self.rng.normal(2, mask=active)
            ds = ds * (1.0 + p.noise_distance * e[:, 0])
            dth = dth * (1.0 + p.noise_turn * e[:, 1])
        dth = dth + p.drift * np.abs(ds)
        mid = est[:, 2] + 0.5 * dth
        new = np.stack([est[:, 0] + ds * np.cos(mid), est[:, 1] + ds * np.sin(mid), est[:, 2] + dth], axis=1)
        np.copyto(est, new, where=active[:, None])
        np.add(self.travelled, np.abs(ds), out=self.travelled, where=active)
        c, s = np.cos(est[:, 2]), np.sin(est[:, 2])
        home = np.stack([-(c * est[:, 0] + s * est[:, 1]), s * est[:, 0] - c * est[:, 1]], axis=1)
        np.copyto(out["pose"], est, where=active[:, None])
        np.copyto(out["home"], home, where=active[:, None])
        np.copyto(out["travelled"], self.travelled, where=active)
        return out
