"""The arena world: one pymunk space per batch row, stepped from the drive command
(the full description is the package docstring, :mod:`animat.worlds.arena`)."""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
import pymunk

from ...module import In, Out, world
from ...seeds import generator
from ..base import World
from .landmark_changes import apply_changes
from .layouts import _start_region, obstacle_shapes, random_landmarks, random_layout
from .params import ArenaParams
from .physics import OBSTACLE, ROBOT, ROBOT_FILTER, _on_contact, _Row
from .view import ArenaView


@world("arena")
class Arena(World):
    """A pymunk arena with one robot per run: walls, obstacles, landmarks, goals (thesis ch. 6)."""

    Params = ArenaParams
    inputs: ClassVar = {"drive": In((2,), doc="unicycle: [v, ω]; differential: [left, right] wheel speeds")}
    outputs: ClassVar = {
        "pose": Out((3,), np.float64, "[x, y, heading] in m, m, rad"),
        "speed": Out((), np.float64, "forward speed this tick (m/s)"),
        "turn": Out((), np.float64, "turn rate this tick (rad/s)"),
        "distance": Out((), np.float64, "distance travelled this tick (m)"),
        "collision": Out((), np.bool_, "the robot touched a shape this tick"),
        "contact": Out((2,), np.float64, "the contact point (NaN without a collision)", finite=False),
        "contact_bearing": Out((), np.float64, "bearing of the contact to the heading when it happened (rad)"),
        "goal": Out((), np.bool_, "the robot reached a goal region"),
        "reward": Out((), np.float64, "sum of the reward terms"),
        "reward_collision": Out((), np.float64, "collision term"),
        "reward_speed": Out((), np.float64, "forward-speed term"),
        "reward_turn": Out((), np.float64, "turning term"),
        "reward_goal": Out((), np.float64, "goal term"),
        "done": Out((), np.bool_, "the trial ended"),
        "truncated": Out((), np.bool_, "the transition limit was reached"),
        "trial_distance": Out((), np.float64, "metres travelled this trial"),
        "trial_time": Out((), np.float64, "seconds this trial"),
        "trial_collisions": Out((), np.float64, "collisions this trial"),
        "collisions_per_m": Out((), np.float64, "collisions per metre this trial"),
        "mean_speed": Out((), np.float64, "mean forward speed this trial (m/s)"),
        "time_between": Out((), np.float64, "mean time between collisions this trial (s)"),
        "return_collision": Out((), np.float64, "the trial's sum of reward_collision"),
        "return_speed": Out((), np.float64, "the trial's sum of reward_speed"),
        "return_turn": Out((), np.float64, "the trial's sum of reward_turn"),
        "return_goal": Out((), np.float64, "the trial's sum of reward_goal"),
        "place": Out((), np.int64, "index of the goal place the robot's centre is in (−1: none)"),
        "goal_ego": Out(("goals", 2), np.float64, "each goal place's centre in the robot's frame "
                        "[ahead, left] (m): the truth a way-finder's estimate is scored against"),
    }
    events: ClassVar = ("collision", "goal")
    capabilities: ClassVar = frozenset({"view", "trajectories"})
    state: ClassVar = ("s", "t", "trials", "progress", "away")
    TERMS: ClassVar = ("collision", "speed", "turn", "goal")

    @classmethod
    def params_problems(cls, params) -> list[tuple[tuple, str]]:
        from .geometry import geometry_problems  # goals, start and obstacles inside the arena and clear

        return geometry_problems(params)

    def build(self, ctx) -> None:
        B = ctx.batch
        self.seed = ctx.seed
        self.runs = np.asarray(ctx.runs, dtype=np.int64)
        self.s = np.zeros((B, 3))  # x, y, heading (unwrapped)
        self.t = np.zeros(B, np.int64)
        self.trials = np.zeros(B, np.int64)  # trials started since the last configure (layout index, per: trial)
        self.progress = np.zeros(B)  # forward displacement this trial (m)
        self.rows = [_Row() for _ in range(B)]
        self._prev = np.zeros((B, 3))
        self._v, self._w, self._left, self._right = (np.zeros(B) for _ in range(4))
        self._dx, self._dy, self._d, self._fwd, self._speed = (np.zeros(B) for _ in range(5))
        self._tmp, self._total, self._heading = np.zeros(B), np.zeros(B), np.zeros(B)
        self._terms = np.zeros((len(self.TERMS), B))
        self._reached, self._ends, self._done, self._cut = (np.zeros(B, bool) for _ in range(4))
        self._layouts: dict[tuple[int, int], list] = {}
        self._view: ArenaView | None = None

    def dims(self, in_shapes) -> dict[str, int]:
        return {"goals": len(self.params.goals)}

    def derive(self) -> None:
        p = self.params
        self.goal_xy = np.array([g.at for g in p.goals], dtype=np.float64).reshape(-1, 2)
        self.goal_r = np.array([g.radius for g in p.goals], dtype=np.float64)
        self.goal_ends = np.array([g.ends for g in p.goals], dtype=bool)
        fixed_ids = [m.id for m in p.landmarks]
        n_random = p.layout.landmarks.count if p.layout is not None and p.layout.landmarks is not None else 0
        first = max(fixed_ids) + 1 if fixed_ids else 0  # random landmarks are numbered after the fixed ones
        self.landmark_ids = np.array(fixed_ids + list(range(first, first + n_random)), dtype=np.int64)
        self._fixed_xy = np.array([m.at for m in p.landmarks], dtype=np.float64).reshape(-1, 2)
        self._fixed_kind = np.array([m.id if m.kind is None else m.kind for m in p.landmarks], dtype=np.int64)
        L = len(self.landmark_ids)
        self.landmark_xy = np.zeros((self.batch, L, 2))  # per row: random landmarks differ by run
        self.landmark_kind = np.zeros((self.batch, L), np.int64)
        self.landmark_xy[:, : len(self._fixed_xy)] = self._fixed_xy
        self.landmark_kind[:, : len(self._fixed_xy)] = self._fixed_kind
        self._landmarks: dict[tuple[int, int], tuple[np.ndarray, np.ndarray]] = {}
        self._changed = np.zeros(self.batch, bool)  # the row's landmarks were changed (fixed ones to restore)
        for a in (self.goal_xy, self.goal_r, self.landmark_ids):
            a.flags.writeable = False
        G = len(self.goal_xy)  # goal buffers (the count may change with a phase's params)
        self._gdx, self._gdy = np.zeros((self.batch, G)), np.zeros((self.batch, G))
        self._inside = np.zeros((self.batch, G), bool)
        self.away = np.ones((self.batch, G), bool)  # the robot has been outside goal g this trial
        self._sub_dt = p.dt / p.substeps
        self._layouts = {}

    def configure(self, params) -> None:
        super().configure(params)
        self.trials[:] = 0

    def view(self) -> ArenaView:
        """The read-only view handed to sensors (one per world)."""
        if self._view is None:
            self._view = ArenaView(self)
        return self._view

    # ------------------------------------------------------------------ building a space

    def layout(self, row: int, k: int) -> list:
        """The obstacles (fixed, then random) of layout ``k`` of ``row``."""
        p = self.params
        if p.layout is None:
            return list(p.obstacles)
        key = (row, 0 if p.layout.per == "run" else k)
        if key not in self._layouts:
            rng = generator(self.seed, int(self.runs[row]), f"arena-layout:{p.layout.seed}:{key[1]}")
            self._layouts[key] = list(p.obstacles) + random_layout(p, rng)
            if p.layout.per == "trial":  # keep only the current trial's layout
                for old in [q for q in self._layouts if q[0] == row and q != key]:
                    del self._layouts[old]
        return self._layouts[key]

    def landmarks_of(self, row: int, k: int) -> tuple[np.ndarray, np.ndarray]:
        """(positions (N, 2), kinds (N,)) of the random landmarks of layout ``k`` of ``row``: drawn from
        ``generator(seed, run, "arena-landmarks:<layout.seed>:<k>")`` clear of that layout's obstacles, the
        first ``moved`` of them drawn again from ``"arena-landmarks-moved:<layout.seed>:<k>"``."""
        p = self.params
        spec = p.layout.landmarks
        key = (row, 0 if p.layout.per == "run" else k)
        if key not in self._landmarks:
            obstacles = self.layout(row, k)
            run = int(self.runs[row])
            xy, kinds = random_landmarks(p, obstacles, generator(self.seed, run,
                                                                 f"arena-landmarks:{p.layout.seed}:{key[1]}"))
            if spec.moved:
                n = min(spec.moved, len(xy))
                alt, _ = random_landmarks(p, obstacles, generator(self.seed, run,
                                                                  f"arena-landmarks-moved:{p.layout.seed}:{key[1]}"),
                                          count=n)
                xy[:n] = alt
            first = len(self._fixed_xy)
            kinds = np.where(kinds < 0, self.landmark_ids[first:], kinds)
            if p.layout.per == "trial":
                for old in [q for q in self._landmarks if q[0] == row and q != key]:
                    del self._landmarks[old]
            self._landmarks[key] = (xy, kinds)
        return self._landmarks[key]

    def placed_landmarks(self, row: int, k: int) -> np.ndarray:
        """(L, 2): every landmark (fixed, then random) of layout ``k`` of ``row`` as the world places it, its
        ``landmark_changes`` applied (a removed one is NaN)."""
        self._place_landmarks(row, k)
        return self.landmark_xy[row].copy()

    def _place_landmarks(self, row: int, k: int) -> None:
        p = self.params
        first = len(self._fixed_xy)
        if p.layout is not None and p.layout.landmarks is not None:
            xy, kinds = self.landmarks_of(row, k)
            self.landmark_xy[row, first:] = xy
            self.landmark_kind[row, first:] = kinds
        if p.landmark_changes or self._changed[row]:
            self.landmark_xy[row, :first] = self._fixed_xy
            self._changed[row] = bool(p.landmark_changes)
            if p.landmark_changes:
                layout = 0 if p.layout is None or p.layout.per == "run" else k
                apply_changes(p, self.landmark_xy[row], self.landmark_ids, self.seed, int(self.runs[row]), layout)

    def _space(self, row: int, obstacles: list, pose: np.ndarray) -> None:
        p = self.params
        r = self.rows[row]
        space = pymunk.Space()
        space.gravity = (0.0, 0.0)
        static = space.static_body
        shapes: list[pymunk.Shape] = []
        if p.walls:
            W, H, wr = p.size[0], p.size[1], p.wall_radius
            for a, b in (((0, 0), (W, 0)), ((W, 0), (W, H)), ((W, H), (0, H)), ((0, H), (0, 0))):
                shapes.append(pymunk.Segment(static, a, b, wr))
        for ob in obstacles:
            shapes.extend(obstacle_shapes(ob, static))
        for sh in shapes:
            sh.collision_type = OBSTACLE
            sh.friction = 0.0
        rb = p.robot
        if rb.shape == "circle":
            moment = pymunk.moment_for_circle(rb.mass, 0.0, rb.radius)
            body = pymunk.Body(rb.mass, moment)
            shape = pymunk.Circle(body, rb.radius)
        else:
            pts = [tuple(q) for q in rb.points]
            body = pymunk.Body(rb.mass, pymunk.moment_for_poly(rb.mass, pts))
            shape = pymunk.Poly(body, pts)
        shape.collision_type = ROBOT
        shape.filter = ROBOT_FILTER
        shape.friction = 0.0
        body.position = (float(pose[0]), float(pose[1]))
        body.angle = float(pose[2])
        space.add(*shapes, body, shape)
        space.on_collision(ROBOT, OBSTACLE, pre_solve=_on_contact, data=r)
        r.space, r.body, r.shape, r.obstacles = space, body, shape, obstacles
        r.hit, r.contact = False, (math.nan, math.nan)

    def _free(self, row: int, clearance: float) -> bool:
        """Is the robot of ``row``, where it stands, at least ``clearance`` from every shape?"""
        r = self.rows[row]
        r.space.reindex_shapes_for_body(r.body)
        if r.space.shape_query(r.shape):
            return False
        if clearance > 0.0:
            x, y = r.body.position
            reach = self.params.robot.radius + clearance
            if r.space.point_query_nearest((x, y), reach, ROBOT_FILTER) is not None:
                return False
        return True

    def _draw_start(self, row: int) -> None:
        p = self.params
        st = p.start
        r = self.rows[row]
        if st.pose is not None:
            return
        g = self.rng.generator(row)
        (x0, y0), (x1, y1) = _start_region(p) or ((0.0, 0.0), tuple(p.size))
        for _ in range(1000):
            x, y = float(g.uniform(x0, x1)), float(g.uniform(y0, y1))
            a = math.radians(st.heading) if st.heading is not None else float(g.uniform(-math.pi, math.pi))
            r.body.position, r.body.angle = (x, y), a
            if self._free(row, st.clearance):
                return
        raise RuntimeError(f"arena: no free start pose in {(x0, y0)}–{(x1, y1)} after 1000 tries "
                           "(too many obstacles, or start.clearance too large)")

    # ------------------------------------------------------------------ the world interface

    def reset(self, mask: np.ndarray) -> None:
        p = self.params
        for b in np.flatnonzero(mask):
            pose = np.zeros(3)
            if p.start.pose is not None:
                pose[:] = p.start.pose[0], p.start.pose[1], math.radians(p.start.pose[2])
            self._space(b, self.layout(b, int(self.trials[b])), pose)
            self._place_landmarks(b, int(self.trials[b]))
            self._draw_start(b)
            body = self.rows[b].body
            self.s[b] = body.position.x, body.position.y, body.angle
            self.trials[b] += 1
        self.t[mask] = 0
        self.progress[mask] = 0.0
        out = self.out
        for k, v in out.items():
            if k != "pose":
                v[mask] = False if v.dtype == np.bool_ else 0.0
        out["contact"][mask] = np.nan
        out["time_between"][mask] = 0.0
        out["place"][mask] = -1
        self._publish_pose(mask)
        if len(self.goal_xy):  # a trial that starts in a goal ends there only once it has left and come back
            inside = np.hypot(self.goal_xy[None, :, 0] - self.s[:, 0:1],
                              self.goal_xy[None, :, 1] - self.s[:, 1:2]) <= self.goal_r[None, :]
            np.copyto(self.away, ~inside, where=mask[:, None])

    def load_state_dict(self, d: dict[str, np.ndarray]) -> None:
        super().load_state_dict(d)
        for b in range(self.batch):  # rebuild every space at the saved pose (the trial's layout)
            self._space(b, self.layout(b, int(self.trials[b]) - 1), self.s[b])
            self._place_landmarks(b, int(self.trials[b]) - 1)
        self._publish_pose(np.ones(self.batch, bool))

    def _publish_pose(self, mask: np.ndarray) -> None:
        pose, h = self.out["pose"], self._heading
        np.copyto(pose, self.s, where=mask[:, None])
        np.add(self.s[:, 2], math.pi, out=h)  # the heading wrapped into [−π, π)
        np.mod(h, 2 * math.pi, out=h)
        h -= math.pi
        np.copyto(pose[:, 2], h, where=mask)
        if len(self.goal_xy):
            self._publish_places(mask)

    def _publish_places(self, mask: np.ndarray) -> None:
        """``place`` and ``goal_ego`` of the rows of ``mask`` from their pose (only arenas with goals)."""
        s, out = self.s, self.out
        dx = self.goal_xy[None, :, 0] - s[:, 0:1]
        dy = self.goal_xy[None, :, 1] - s[:, 1:2]
        c, sn = np.cos(s[:, 2:3]), np.sin(s[:, 2:3])
        ego = np.stack([c * dx + sn * dy, -sn * dx + c * dy], axis=2)
        np.copyto(out["goal_ego"], ego, where=mask[:, None, None])
        inside = np.hypot(dx, dy) <= self.goal_r[None, :]
        place = np.where(inside.any(axis=1), np.argmax(inside, axis=1), -1)
        np.copyto(out["place"], place, where=mask)

    def _command(self) -> None:
        """v, ω of every row from the drive command, after the limits."""
        d, cmd = self.params.drive, self.cmd["drive"]
        if d.kind == "unicycle":
            np.clip(cmd[:, 0], d.min_speed, d.max_speed, out=self._v)
            np.clip(cmd[:, 1], -d.max_turn, d.max_turn, out=self._w)
        else:
            left = np.clip(cmd[:, 0], -d.max_wheel, d.max_wheel, out=self._left)
            right = np.clip(cmd[:, 1], -d.max_wheel, d.max_wheel, out=self._right)
            np.add(left, right, out=self._v)
            self._v *= 0.5
            np.subtract(right, left, out=self._w)
            self._w /= d.wheel_base

    def step(self, mask: np.ndarray) -> None:
        p = self.params
        self._command()
        np.copyto(self._prev, self.s)
        out = self.out
        hit, contact, bearing = out["collision"], out["contact"], out["contact_bearing"]
        sub, n_sub, stop = self._sub_dt, p.substeps, p.on_collision == "stop"
        for b in np.flatnonzero(mask):
            r = self.rows[b]
            body, space = r.body, r.space
            v, w = float(self._v[b]), float(self._w[b])
            r.hit = False
            for _ in range(n_sub):
                a = body.angle
                body.velocity = (v * math.cos(a), v * math.sin(a))
                body.angular_velocity = w
                space.step(sub)
                if r.hit:
                    break
            if r.hit:
                hit[b] = True
                contact[b] = r.contact
                bearing[b] = r.bearing
                if stop:
                    self._back_off(b, v)
            else:
                hit[b] = False
                contact[b] = math.nan, math.nan
                bearing[b] = 0.0
            body.velocity, body.angular_velocity = (0.0, 0.0), 0.0
            self.s[b] = body.position.x, body.position.y, body.angle
        self.t += mask
        self._account(mask)

    def _back_off(self, b: int, v: float) -> None:
        """Put row ``b``'s robot back where it was at the start of the tick, keeping the heading it
        had turned to when that is free (a turn on the spot is never undone: undoing it would trap
        a robot whose every move from a corner collides), then ``backoff`` metres against its
        direction of travel when that place is free."""
        r, x, y, a0 = self.rows[b], *self._prev[b]
        body = r.body
        a = body.angle
        body.position = (x, y)
        if a != a0 and not self._free(b, 0.0):
            body.angle = a = a0
        back = self.params.backoff
        if back > 0.0 and v != 0.0:
            sgn = 1.0 if v > 0.0 else -1.0
            body.position = (x - sgn * back * math.cos(a), y - sgn * back * math.sin(a))
            if not self._free(b, 0.0):
                body.position = (x, y)
        self.rows[b].space.reindex_shapes_for_body(body)

    def _account(self, mask: np.ndarray) -> None:
        """Everything derived from the poses before and after the tick, vectorised over rows, into
        buffers preallocated at build (nothing is allocated per tick)."""
        p, out, s, prev, rows = self.params, self.out, self.s, self._prev, mask
        dx, dy, d, fwd, speed, tmp, total = self._dx, self._dy, self._d, self._fwd, self._speed, self._tmp, self._total
        np.subtract(s[:, 0], prev[:, 0], out=dx)
        np.subtract(s[:, 1], prev[:, 1], out=dy)
        np.hypot(dx, dy, out=d)
        np.cos(prev[:, 2], out=tmp)
        np.multiply(dx, tmp, out=fwd)
        np.sin(prev[:, 2], out=tmp)
        tmp *= dy
        fwd += tmp  # displacement along the heading at the start of the tick
        np.divide(fwd, p.dt, out=speed)
        np.copyto(out["distance"], d, where=rows)
        np.copyto(out["speed"], speed, where=rows)
        np.copyto(out["turn"], self._w, where=rows)
        reached, ends = self._reached, self._ends
        if len(self.goal_xy):
            gx, gy, inside = self._gdx, self._gdy, self._inside
            np.subtract(s[:, 0:1], self.goal_xy[None, :, 0], out=gx)
            np.subtract(s[:, 1:2], self.goal_xy[None, :, 1], out=gy)
            np.hypot(gx, gy, out=gx)
            np.less_equal(gx, self.goal_r[None, :], out=inside)
            np.any(inside, axis=1, out=reached)
            away = self.away
            np.logical_or(away, ~inside, out=away, where=rows[:, None])
            inside &= self.goal_ends[None, :]
            inside &= away
            np.any(inside, axis=1, out=ends)
        else:
            reached[:] = False
            ends[:] = False
        hit = out["collision"]
        rw, terms = p.rewards, self._terms
        np.multiply(hit, rw.collision, out=terms[0])
        np.multiply(speed, rw.speed, out=terms[1])
        np.abs(self._w, out=tmp)
        np.multiply(tmp, rw.turn, out=terms[2])
        np.multiply(reached, rw.goal, out=terms[3])
        np.add(terms[0], rw.step, out=total)
        for k in range(1, 4):
            total += terms[k]
        for k, term in zip(self.TERMS, terms):
            np.copyto(out[f"reward_{k}"], term, where=rows)
            np.add(out[f"return_{k}"], term, out=out[f"return_{k}"], where=rows)
        np.copyto(out["reward"], total, where=rows)
        np.copyto(out["goal"], reached, where=rows)
        done = self._done
        if p.on_collision == "end":
            np.logical_or(ends, hit, out=done)
        else:
            np.copyto(done, ends)
        np.copyto(out["done"], done, where=rows)
        if p.limit:
            np.greater_equal(self.t, p.limit, out=self._cut)
            self._cut &= ~done
            np.copyto(out["truncated"], self._cut, where=rows)
        else:
            np.copyto(out["truncated"], False, where=rows)
        np.add(out["trial_distance"], d, out=out["trial_distance"], where=rows)
        np.add(out["trial_time"], p.dt, out=out["trial_time"], where=rows)
        np.add(out["trial_collisions"], hit, out=out["trial_collisions"], where=rows)
        np.add(self.progress, fwd, out=self.progress, where=rows)
        tc, td, tt = out["trial_collisions"], out["trial_distance"], out["trial_time"]
        np.maximum(td, p.min_distance, out=tmp)
        np.divide(tc, tmp, out=tmp)
        np.copyto(out["collisions_per_m"], tmp, where=rows)
        np.maximum(tt, 1e-12, out=tmp)
        np.divide(self.progress, tmp, out=tmp)
        np.copyto(out["mean_speed"], tmp, where=rows)
        np.maximum(tc, 1.0, out=tmp)
        np.divide(tt, tmp, out=tmp)
        np.copyto(out["time_between"], tmp, where=rows)
        self._publish_pose(mask)
