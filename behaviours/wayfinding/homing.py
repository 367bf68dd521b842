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

**Systematic search** (``search`` > 0; Wehner & Srinivasan 1981, J. Comp. Physiol. 142:315–338: a desert
ant whose home vector has run out without finding the nest searches in loops of growing size centred on
where it expected the nest). Once the vector offered is shorter than ``spent`` the module searches for the
rest of the trial: its vector points to a waypoint on the Archimedean spiral r = ``search`` · φ / 2π about
the remembered point (``search`` is the gap between loops, m), and the waypoint moves on along the spiral,
by arcs of at most ``spent``, whenever the robot is within ``spent`` of it; past ``search_radius`` the spiral
starts again from the centre. The spiral is ours; the ants' loops are irregular and re-centred.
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
    search: float = Field(0.0, ge=0.0, description="the gap between the loops of the systematic search once the "
                          "vector is spent (m; 0: no search)")
    spent: float = Field(0.3, gt=0.0, description="the vector is spent (the search starts) when shorter than this "
                         "(m); also a search waypoint's reach and the longest arc between two")
    search_radius: float = Field(4.0, gt=0.0, description="the search spiral starts again from its centre past "
                                 "this radius (m)")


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
        "searching": Out((), np.bool_, doc="the systematic search is on (the vector was spent in this trial)"),
    }
    state: ClassVar = ("point", "known", "since", "arrived", "searching", "phi")
    example: ClassVar = {"params": {"remember": 0, "after": 0.5, "arrive": 1.0, "search": 0.4},
                         "inputs": {"pose": (3,), "travelled": (), "place": ()}}

    def build(self, ctx) -> None:
        B = ctx.batch
        self.point = np.zeros((B, 2))
        self.known = np.zeros(B, bool)
        self.since = np.zeros(B)  # the integrator's travelled when the point was fixed
        self.arrived = np.zeros(B, bool)
        self.searching = np.zeros(B, bool)
        self.phi = np.zeros(B)  # the search waypoint's angle along the spiral (rad)

    def reset(self, mask: np.ndarray) -> None:
        self.arrived[mask] = False
        self.searching[mask] = False
        self.phi[mask] = 0.0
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
        err = p.error_per_m * np.abs(travelled - self.since)
        known = self.known & (travelled - self.since >= p.after) if p.after > 0.0 else self.known
        m = active
        if p.search > 0.0:
            dx, dy = self._search(m & known, dx, dy)
        c, s = np.cos(pose[:, 2]), np.sin(pose[:, 2])
        ahead, left = c * dx + s * dy, -s * dx + c * dy
        if p.arrive > 0.0:
            self.arrived |= m & known & (np.hypot(ahead, left) <= p.arrive)
        np.copyto(out["arrived"], self.arrived, where=m)
        np.copyto(out["goal"], np.where(known[:, None], np.stack([ahead, left], axis=1), 0.0), where=m[:, None])
        np.copyto(out["bearing"], np.where(known, np.arctan2(left, ahead), 0.0), where=m)
        np.copyto(out["distance"], np.where(known, np.hypot(ahead, left), 0.0), where=m)
        np.copyto(out["located"], known, where=m)
        np.copyto(out["confidence"], np.where(known, 1.0 / (1.0 + err), 0.0), where=m)
        np.copyto(out["searching"], self.searching, where=m)
        return out

    def _search(self, rows: np.ndarray, dx: np.ndarray, dy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The offsets (world frame of the pose) to this tick's target: the point itself, or for a searching
        row the spiral waypoint, moved on (a few arcs at most per tick) while the robot is within reach."""
        p = self.params
        self.searching |= rows & (np.hypot(dx, dy) <= p.spent)
        look = rows & self.searching
        if not look.any():
            return dx, dy
        turn = p.search / (2.0 * np.pi)  # r = turn · φ
        phi = self.phi
        for _ in range(8):
            r = turn * phi
            wx, wy = dx + r * np.cos(phi), dy + r * np.sin(phi)  # waypoint − pose
            near = look & (np.hypot(wx, wy) <= p.spent)
            if not near.any():
                break
            nxt = phi + p.spent / np.maximum(r, p.spent)  # an arc of at most spent
            nxt = np.where(turn * nxt > p.search_radius, 0.0, nxt)
            np.copyto(phi, nxt, where=near)
        r = turn * phi
        return (np.where(look, dx + r * np.cos(phi), dx), np.where(look, dy + r * np.sin(phi), dy))
