"""``homing``: path integration back to, or on to, a remembered point (thesis ch. 1: the invertebrate
strategy — "homing or retracing familiar routes" by path integration and a compass sense).

It reads a dead-reckoned pose (``path_integrator.pose``, or ``odometry.pose``) and remembers one point
in that frame: the origin (``remember: -1``: the nest, where the integrator was reset), or the last
place it stood on with index ``remember`` (``place`` input). Its outputs are the vector to that point
in the robot's frame. Choices that are ours: the remembered point is overwritten at each visit; the
confidence is 1 / (1 + e) with e = ``error_per_m`` × metres integrated since the point was fixed (the
dead-reckoning error grows with the path, so far from the point the estimate is trusted less). For an
outward excursion and the way back (``scenarios/ch7_homing.yaml``): with ``after`` the vector is offered
(``located``) only once that many metres have been integrated since the point was fixed — the excursion
is over, homing starts — and ``arrived`` turns true, for the rest of the trial, once the vector offered is
shorter than ``arrive``: the robot believes it is there (an arbiter stops it).
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from pydantic import Field

from animat.module import In, Module, Out, Params, module


class HomingParams(Params):
    remember: int = Field(-1, ge=-1, description="−1: the integrator's origin; k ≥ 0: the last visit to place k")
    error_per_m: float = Field(0.05, ge=0.0, description="expected position error per metre integrated (m/m), "
                               "for the confidence")
    after: float = Field(0.0, ge=0.0, description="offer the vector (located) only after this many metres "
                         "integrated since the point was fixed: an outward excursion first (0: always)")
    arrive: float = Field(0.0, ge=0.0, description="arrived turns true (for the rest of the trial) once the vector "
                          "offered is at most this long (m; 0: never)")


@module("homing")
class Homing(Module):
    """The egocentric vector to a remembered point: R(−θ̂)(p − [x̂, ŷ]) from a dead-reckoned pose (thesis ch. 1)."""

    Params = HomingParams
    inputs: ClassVar = {
        "pose": In((3,), doc="dead-reckoned [x, y, heading] (path_integrator.pose)"),
        "travelled": In((), doc="metres integrated (path_integrator.travelled)"),
        "place": In((), np.int64, optional=True, doc="the place the robot stands on (world.place; −1 none)"),
    }
    outputs: ClassVar = {
        "goal": Out((2,), doc="the remembered point in the robot's frame [ahead, left] (m)"),
        "bearing": Out((), doc="its bearing (rad, anticlockwise from ahead)"),
        "distance": Out((), doc="its distance (m)"),
        "located": Out((), np.bool_, doc="a point is remembered"),
        "confidence": Out((), doc="1 / (1 + error_per_m × metres since the point was fixed); 0: none"),
        "arrived": Out((), np.bool_, doc="the vector offered has been shorter than arrive in this trial"),
    }
    state: ClassVar = ("point", "known", "since", "arrived")
    example: ClassVar = {"params": {"remember": 0, "after": 0.5, "arrive": 1.0},
                         "inputs": {"pose": (3,), "travelled": (), "place": ()}}

    def build(self, ctx) -> None:
        B = ctx.batch
        self.point = np.zeros((B, 2))
        self.known = np.zeros(B, bool)
        self.since = np.zeros(B)  # the integrator's travelled when the point was fixed
        self.arrived = np.zeros(B, bool)

    def reset(self, mask: np.ndarray) -> None:
        self.arrived[mask] = False
        if self.params.remember < 0:  # the origin: fixed at the start of every trial
            self.point[mask] = 0.0
            self.known[mask] = True
            self.since[mask] = 0.0

    def step(self, x, ctx):
        p, out, active = self.params, self.out, ctx.active
        pose, travelled = x["pose"], x["travelled"]
        if p.remember >= 0 and "place" in x:
            mark = active & (x["place"] == p.remember)
            self.point[mark] = pose[mark, :2]
            self.known |= mark
            np.copyto(self.since, travelled, where=mark)
        dx, dy = self.point[:, 0] - pose[:, 0], self.point[:, 1] - pose[:, 1]
        c, s = np.cos(pose[:, 2]), np.sin(pose[:, 2])
        ahead, left = c * dx + s * dy, -s * dx + c * dy
        err = p.error_per_m * np.abs(travelled - self.since)
        known = self.known & (travelled - self.since >= p.after) if p.after > 0.0 else self.known
        m = active
        if p.arrive > 0.0:
            self.arrived |= m & known & (np.hypot(ahead, left) <= p.arrive)
        np.copyto(out["arrived"], self.arrived, where=m)
        np.copyto(out["goal"], np.where(known[:, None], np.stack([ahead, left], axis=1), 0.0), where=m[:, None])
        np.copyto(out["bearing"], np.where(known, np.arctan2(left, ahead), 0.0), where=m)
        np.copyto(out["distance"], np.where(known, np.hypot(ahead, left), 0.0), where=m)
        np.copyto(out["located"], known, where=m)
        np.copyto(out["confidence"], np.where(known, 1.0 / (1.0 + err), 0.0), where=m)
        return out
