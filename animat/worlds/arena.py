"""A 2-D arena on pymunk 7: a mobile robot among obstacles (thesis chapter 6; Prescott & Mayhew 1992).

Description
    The world of thesis chapter 6 and of Prescott & Mayhew, "Obstacle avoidance
    through reinforcement learning", NIPS 4:523–530 (1992): a simulated vehicle
    drives about a walled arena among static obstacles; it is punished when it
    hits one. The geometry is ours (FACTS.md ch. 6 [ours]): the size, the
    obstacles, the robot's size and speed are parameters of the scenario.

    Each batch row has its own ``pymunk.Space`` (no gravity), rebuilt afresh at
    the start of every trial so that no contact cache outlives a trial: the same
    seed replays bit for bit, batched or one run at a time. The robot is a
    dynamic body (a circle or a convex polygon) whose velocity is set from the
    drive command at every substep; static shapes are the border walls and the
    obstacles. Collisions are reported by a pymunk collision handler
    (``space.on_collision(ROBOT, OBSTACLE, pre_solve=…)``, the pymunk-7 API), with
    the contact point.

    One tick is ``dt`` seconds, integrated in ``substeps`` equal pymunk steps.
    On a contact, ``on_collision: stop`` ends the motion of the tick: the robot is
    put back where it was at the start of the tick (keeping the heading it turned
    to, when that is free), moved ``backoff`` metres against its direction of
    travel (when that place is free) and stopped;
    ``on_collision: end`` ends the trial (``done``).

Commands
    =====  ==========  =========================================================
    drive  (2,) float  ``drive.kind: unicycle``: [forward speed v (m/s), turn rate
                       ω (rad/s, positive anticlockwise)], clipped to
                       [min_speed, max_speed] × [−max_turn, max_turn];
                       ``differential``: [left, right] wheel speeds (m/s), clipped
                       to ±max_wheel, v = (l + r)/2, ω = (r − l)/wheel_base
    =====  ==========  =========================================================

Outputs
    ================  ===========  ===================================================
    pose              (3,) float   [x (m), y (m), heading (rad, in (−π, π])]
    speed             float        forward speed this tick: displacement along the
                                   heading at the start of the tick / dt (m/s)
    turn              float        the turn rate commanded this tick (rad/s, after limits)
    distance          float        distance travelled this tick (m, |Δ position|)
    collision         bool         event: the robot touched an obstacle or wall this tick
    contact           (2,) float   the contact point of that collision, on the obstacle's
                                   surface (NaN without one)
    contact_bearing   float        bearing of the contact point to the heading, at the moment
                                   of contact (rad, anticlockwise; 0 without a collision)
    goal              bool         event: the robot's centre entered a goal region
    reward            float        the sum of the reward terms below (+ ``rewards.step``)
    reward_collision  float        ``rewards.collision`` × collision
    reward_speed      float        ``rewards.speed`` × speed
    reward_turn       float        ``rewards.turn`` × |turn|
    reward_goal       float        ``rewards.goal`` × goal
    done              bool         the trial ended (a collision with ``on_collision:
                                   end``, or a goal region with ``ends: true``)
    truncated         bool         ``limit`` transitions passed without ``done``
    trial_distance    float        metres travelled so far this trial
    trial_time        float        seconds so far this trial
    trial_collisions  float        collisions so far this trial
    collisions_per_m  float        trial_collisions / max(trial_distance, ``min_distance``)
    mean_speed        float        forward displacement this trial / trial_time (m/s)
    time_between      float        trial_time / max(trial_collisions, 1): the mean time
                                   between collisions (the trial's time when none)
    return_collision  float        the trial's sum of reward_collision (likewise the
    return_speed,     float        three terms after it): so a per-trial metric can
    return_turn,                   show what each term contributed
    return_goal
    ================  ===========  ===================================================

Layouts
    ``obstacles`` are fixed; ``layout.random`` adds ``count`` boxes and circles
    sampled, by rejection, so that they keep ``clearance`` from each other, from
    the walls and from the start region. The layout of a trial is drawn from its
    own stream, ``generator(seed, run, "arena-layout:<layout.seed>:<k>")``, with
    k = 0 for ``per: run`` (one layout per run) or the world's trial count for
    ``per: trial`` (a fresh layout each trial): a test phase that sets another
    ``layout.seed`` sees layouts no training trial saw.

Start state
    ``start.pose: [x, y, heading_deg]``, or a pose drawn per trial (the world's own
    stream) in ``start.region`` (default: the whole arena) with ``start.heading``
    (degrees; null: uniform), rejected until the robot is ``start.clearance`` from
    every shape.

Episode end
    ``done`` as above; ``truncated`` after ``limit`` transitions; or the
    schedule's ``max_steps``.

Sensors (agent modules in :mod:`animat.behaviours.sensors`) read the arena
through :meth:`Arena.view`, a read-only :class:`ArenaView` handed to them at build.

Checkpoints hold the pose, the counters and the running totals; a resumed run
rebuilds each space at the saved pose. The solver's contact cache is not saved,
and need not be: a tick never starts in contact (a collision puts the robot back
where it was free, or ends the trial), so a resume reaches the same numbers
(``tests/test_ch6.py``).
"""

from __future__ import annotations

import math
from typing import Annotated, ClassVar, Literal

import numpy as np
import pymunk
from pydantic import BaseModel, ConfigDict, Field, model_validator

from ..module import In, Out, Params, world
from ..seeds import generator
from .base import World

ROBOT, OBSTACLE = 1, 2  # collision types
ROBOT_GROUP = 1  # shapes of the robot share this group: queries with ROBOT_FILTER skip them
ROBOT_FILTER = pymunk.ShapeFilter(group=ROBOT_GROUP)

Vec2 = Annotated[list[float], Field(min_length=2, max_length=2)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class SegmentObstacle(_Strict):
    shape: Literal["segment"]
    a: Vec2 = Field(description="one end (m)")
    b: Vec2 = Field(description="the other end (m)")
    radius: float = Field(0.05, ge=0.0, description="half the thickness (m)")


class BoxObstacle(_Strict):
    shape: Literal["box"]
    at: Vec2 = Field(description="centre (m)")
    size: Vec2 = Field(description="[width, height] (m)")
    angle: float = Field(0.0, description="rotation (degrees, anticlockwise)")


class CircleObstacle(_Strict):
    shape: Literal["circle"]
    at: Vec2 = Field(description="centre (m)")
    radius: float = Field(gt=0.0, description="radius (m)")


class PolygonObstacle(_Strict):
    shape: Literal["polygon"]
    at: Vec2 = Field([0.0, 0.0], description="position of the polygon's origin (m)")
    points: list[Vec2] = Field(min_length=3, description="vertices about the origin (m); the convex hull is used")
    angle: float = Field(0.0, description="rotation about the origin (degrees, anticlockwise)")


Obstacle = Annotated[SegmentObstacle | BoxObstacle | CircleObstacle | PolygonObstacle,
                     Field(discriminator="shape")]


class Landmark(_Strict):
    id: int = Field(description="the identity a sensor reports")
    name: str = Field("", description="a label for figures")
    at: Vec2 = Field(description="position (m)")


class Goal(_Strict):
    at: Vec2 = Field(description="centre (m)")
    radius: float = Field(0.5, gt=0.0, description="radius of the region (m)")
    ends: bool = Field(True, description="reaching it ends the trial")


class Robot(_Strict):
    shape: Literal["circle", "polygon"] = Field("circle", description="body shape")
    radius: float = Field(0.2, gt=0.0, description="circle radius (m); for a polygon, its bounding radius is used "
                          "by the start and layout clearances")
    points: list[Vec2] | None = Field(None, description="polygon vertices in the body frame (x forward, m)")
    mass: float = Field(1.0, gt=0.0, description="mass (kg)")

    @model_validator(mode="after")
    def _poly(self) -> Robot:
        if self.shape == "polygon" and (not self.points or len(self.points) < 3):
            raise ValueError("a polygon robot needs at least 3 points")
        return self


class Start(_Strict):
    pose: list[float] | None = Field(None, min_length=3, max_length=3,
                                     description="[x, y, heading_deg]: the same pose every trial")
    region: list[Vec2] | None = Field(None, min_length=2, max_length=2,
                                      description="[[x0, y0], [x1, y1]]: draw the position uniformly in this "
                                      "rectangle (default: the whole arena)")
    heading: float | None = Field(None, description="heading for a drawn pose (degrees; null: uniform)")
    clearance: float = Field(0.1, ge=0.0, description="a drawn pose keeps this gap to every shape (m)")


class Drive(_Strict):
    kind: Literal["unicycle", "differential"] = Field("unicycle", description="what the drive command means")
    max_speed: float = Field(1.0, gt=0.0, description="unicycle: largest forward speed (m/s)")
    min_speed: float = Field(-0.5, le=0.0, description="unicycle: largest reverse speed, negative (m/s)")
    max_turn: float = Field(2.0, gt=0.0, description="unicycle: largest |turn rate| (rad/s)")
    max_wheel: float = Field(1.0, gt=0.0, description="differential: largest |wheel speed| (m/s)")
    wheel_base: float = Field(0.3, gt=0.0, description="differential: distance between the wheels (m)")


class RandomLayout(_Strict):
    count: int = Field(6, ge=0, description="obstacles to place")
    shapes: list[Literal["box", "circle"]] = Field(["box", "circle"], min_length=1,
                                                   description="kinds drawn uniformly")
    size: Vec2 = Field([0.3, 0.8], description="[low, high] of a circle's radius or half a box's side (m)")
    clearance: float = Field(0.6, ge=0.0, description="gap kept between obstacles, to walls and to the start "
                             "region (m)")
    tries: int = Field(200, ge=1, description="rejection tries per obstacle before it is left out")


class Layout(_Strict):
    random: RandomLayout = Field(default_factory=RandomLayout, description="obstacles sampled per layout")
    seed: int = Field(0, ge=0, description="layout stream: a phase that sets another seed sees unseen layouts")
    per: Literal["run", "trial"] = Field("run", description="one layout per run, or a fresh one every trial")


class ArenaRewards(_Strict):
    collision: float = Field(-1.0, description="× collision (a tick with a contact)")
    speed: float = Field(0.0, description="× forward speed (m/s)")
    turn: float = Field(0.0, description="× |turn rate| (rad/s): negative for a turning cost")
    goal: float = Field(1.0, description="× reaching a goal")
    step: float = Field(0.0, description="added every transition")


class ArenaParams(Params):
    size: Vec2 = Field([10.0, 10.0], description="[width, height] of the arena (m); the origin is a corner")
    walls: bool = Field(True, description="border walls around the arena")
    wall_radius: float = Field(0.05, ge=0.0, description="half the thickness of a border wall (m)")
    obstacles: list[Obstacle] = Field(default_factory=list, description="fixed static obstacles")
    layout: Layout | None = Field(None, description="random obstacles added to the fixed ones")
    landmarks: list[Landmark] = Field(default_factory=list, description="named points with an identity")
    goals: list[Goal] = Field(default_factory=list, description="goal regions")
    robot: Robot = Field(default_factory=Robot, description="the robot's body: circle or polygon, radius, mass")
    start: Start = Field(default_factory=Start, description="a fixed start pose, or a region to draw one in")
    drive: Drive = Field(default_factory=Drive, description="unicycle or differential, with its limits")
    dt: float = Field(0.1, gt=0.0, description="seconds per tick")
    substeps: int = Field(4, ge=1, description="pymunk steps per tick")
    on_collision: Literal["stop", "end"] = Field("stop", description="stop (and back off), or end the trial")
    backoff: float = Field(0.05, ge=0.0, description="on_collision stop: metres moved back")
    rewards: ArenaRewards = Field(default_factory=ArenaRewards, description="the reward terms' coefficients")
    min_distance: float = Field(0.5, gt=0.0, description="collisions_per_m divides by at least this (m)")
    limit: int | None = Field(None, ge=1, description="transitions per trial before truncation")


# ----------------------------------------------------------------------------- geometry helpers


def _rotate(points: list, angle: float) -> list[tuple[float, float]]:
    c, s = math.cos(angle), math.sin(angle)
    return [(c * x - s * y, s * x + c * y) for x, y in points]


def obstacle_shapes(ob, body: pymunk.Body) -> list[pymunk.Shape]:
    """The pymunk shapes of one obstacle spec, attached to ``body`` (the space's static body)."""
    if ob.shape == "segment":
        return [pymunk.Segment(body, tuple(ob.a), tuple(ob.b), ob.radius)]
    if ob.shape == "circle":
        return [pymunk.Circle(body, ob.radius, tuple(ob.at))]
    if ob.shape == "box":
        w, h = ob.size[0] / 2, ob.size[1] / 2
        corners = _rotate([(-w, -h), (w, -h), (w, h), (-w, h)], math.radians(ob.angle))
    else:
        corners = _rotate(ob.points, math.radians(ob.angle))
    x0, y0 = ob.at
    return [pymunk.Poly(body, [(x0 + x, y0 + y) for x, y in corners])]


def obstacle_outline(ob) -> tuple[str, np.ndarray]:
    """(kind, points) for drawing: 'circle' → [[x, y, r]], 'segment' → [a, b, [r, 0]], 'poly' → vertices."""
    if ob.shape == "circle":
        return "circle", np.array([[*ob.at, ob.radius]])
    if ob.shape == "segment":
        return "segment", np.array([ob.a, ob.b, [ob.radius, 0.0]])
    if ob.shape == "box":
        w, h = ob.size[0] / 2, ob.size[1] / 2
        pts = _rotate([(-w, -h), (w, -h), (w, h), (-w, h)], math.radians(ob.angle))
    else:
        pts = _rotate(ob.points, math.radians(ob.angle))
    return "poly", np.array([(ob.at[0] + x, ob.at[1] + y) for x, y in pts])


def _bounding(ob) -> tuple[float, float, float]:
    """(x, y, r): a circle holding the obstacle."""
    if ob.shape == "circle":
        return ob.at[0], ob.at[1], ob.radius
    if ob.shape == "segment":
        mx, my = (ob.a[0] + ob.b[0]) / 2, (ob.a[1] + ob.b[1]) / 2
        return mx, my, math.dist(ob.a, ob.b) / 2 + ob.radius
    if ob.shape == "box":
        return ob.at[0], ob.at[1], math.hypot(*ob.size) / 2
    return ob.at[0], ob.at[1], max(math.hypot(x, y) for x, y in ob.points)


def random_layout(p: ArenaParams, rng: np.random.Generator) -> list:
    """Sample ``p.layout.random.count`` obstacles by rejection (see the module docstring)."""
    lay = p.layout.random
    W, H = p.size
    placed = [_bounding(ob) for ob in p.obstacles]
    region = _start_region(p)
    out = []
    for _ in range(lay.count):
        for _ in range(lay.tries):
            kind = lay.shapes[int(rng.integers(len(lay.shapes)))]
            s = float(rng.uniform(lay.size[0], lay.size[1]))
            if kind == "circle":
                r = s
            else:
                aspect = float(rng.uniform(0.5, 1.0))
                angle = float(rng.uniform(0.0, 180.0))
                r = s * math.hypot(1.0, aspect)
            g = lay.clearance + r
            x = float(rng.uniform(g, W - g)) if W > 2 * g else W / 2
            y = float(rng.uniform(g, H - g)) if H > 2 * g else H / 2
            if any(math.hypot(x - a, y - b) < r + c + lay.clearance for a, b, c in placed):
                continue
            if region is not None:
                (x0, y0), (x1, y1) = region
                dx, dy = max(x0 - x, 0.0, x - x1), max(y0 - y, 0.0, y - y1)
                if math.hypot(dx, dy) < r + lay.clearance + p.robot.radius:
                    continue
            if kind == "circle":
                ob = CircleObstacle(shape="circle", at=[x, y], radius=s)
            else:
                ob = BoxObstacle(shape="box", at=[x, y], size=[2 * s, 2 * s * aspect], angle=angle)
            placed.append((x, y, r))
            out.append(ob)
            break
    return out


def _start_region(p: ArenaParams):
    if p.start.pose is not None:
        x, y = p.start.pose[0], p.start.pose[1]
        return (x, y), (x, y)
    if p.start.region is not None:
        (x0, y0), (x1, y1) = p.start.region
        return (min(x0, x1), min(y0, y1)), (max(x0, x1), max(y0, y1))
    return None


class _Row:
    """One batch row's pymunk space, robot and collision record."""

    __slots__ = ("space", "body", "shape", "hit", "contact", "bearing", "obstacles")

    def __init__(self):
        self.space: pymunk.Space | None = None
        self.hit = False
        self.contact = (math.nan, math.nan)
        self.bearing = 0.0
        self.obstacles: list = []


def _on_contact(arbiter: pymunk.Arbiter, space: pymunk.Space, row: _Row) -> None:
    """pre_solve handler (every substep in contact): note the collision and its point."""
    if not row.hit:
        pts = arbiter.contact_point_set.points
        if pts:
            q = pts[0].point_b  # on the obstacle's surface (shape b: the handler is ROBOT, OBSTACLE)
            row.contact = (q.x, q.y)
            p, a = row.body.position, row.body.angle
            row.bearing = (math.atan2(q.y - p.y, q.x - p.x) - a + math.pi) % (2 * math.pi) - math.pi
    row.hit = True


# ----------------------------------------------------------------------------- the view


class ArenaView:
    """What sensors may see of the arena: read-only arrays and queries, no way to change it.

    ``pose`` (B, 3), ``collision`` (B,), ``contact`` (B, 2), ``contact_bearing`` (B,) are read-only views of the
    world's outputs (current after every tick); ``goals`` (G, 2) and ``goal_radius`` (G,),
    ``landmarks`` (L, 2) with ``landmark_ids`` (L,); ``robot_radius``; ``size``; ``dt``.
    """

    def __init__(self, arena: Arena):
        self._arena = arena
        self.pose = _readonly(arena.out["pose"])
        self.collision = _readonly(arena.out["collision"])
        self.contact = _readonly(arena.out["contact"])
        self.contact_bearing = _readonly(arena.out["contact_bearing"])
        self.batch = arena.batch
        self._rays = None  # animat.worlds.rays.StaticRays, on the first raycast_rows

    @property
    def params(self) -> ArenaParams:
        return self._arena.params

    @property
    def robot_radius(self) -> float:
        return self._arena.params.robot.radius

    @property
    def size(self) -> tuple[float, float]:
        return tuple(self._arena.params.size)

    @property
    def dt(self) -> float:
        return self._arena.params.dt

    @property
    def goals(self) -> np.ndarray:
        return self._arena.goal_xy

    @property
    def goal_radius(self) -> np.ndarray:
        return self._arena.goal_r

    @property
    def landmarks(self) -> np.ndarray:
        return self._arena.landmark_xy

    @property
    def landmark_ids(self) -> np.ndarray:
        return self._arena.landmark_ids

    def raycast(self, row: int, x0: float, y0: float, x1: float, y1: float) -> float:
        """The fraction in [0, 1] of the segment (x0, y0)→(x1, y1) before the first shape that is
        not the robot (``segment_query_first`` with a filter that skips the robot); 1.0 on a miss."""
        hit = self._arena.rows[row].space.segment_query_first((x0, y0), (x1, y1), 0.0, ROBOT_FILTER)
        return 1.0 if hit is None else hit.alpha

    def raycast_rows(self, rows: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """:meth:`raycast` of many segments at once, from ``a[i]`` (n, 2) to each ``b[i, j]`` (n, N, 2) in
        row ``rows[i]``: (n, N). Vectorised against the static shapes (:mod:`animat.worlds.rays`, which
        gives pymunk's own answer); the robot is the only other shape and is skipped anyway."""
        if self._rays is None:
            from .rays import StaticRays  # numba's import (about 0.5 s) only where rays are cast

            self._rays = StaticRays(self.batch)
        for row in rows:
            self._rays.load(row, self._arena.rows[row].space)  # a new space (a reset) is read again
        return self._rays.cast(rows, a, b)

    def obstacles(self, row: int) -> list:
        """The obstacle specs (fixed and random) of ``row``'s current trial."""
        return list(self._arena.rows[row].obstacles)


def _readonly(a: np.ndarray) -> np.ndarray:
    v = a.view()
    v.flags.writeable = False
    return v


# ----------------------------------------------------------------------------- the world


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
        "contact": Out((2,), np.float64, "the contact point (NaN without a collision)"),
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
    }
    events: ClassVar = ("collision", "goal")
    state: ClassVar = ("s", "t", "trials", "progress")
    TERMS: ClassVar = ("collision", "speed", "turn", "goal")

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

    def derive(self) -> None:
        p = self.params
        self.goal_xy = np.array([g.at for g in p.goals], dtype=np.float64).reshape(-1, 2)
        self.goal_r = np.array([g.radius for g in p.goals], dtype=np.float64)
        self.goal_ends = np.array([g.ends for g in p.goals], dtype=bool)
        self.landmark_xy = np.array([m.at for m in p.landmarks], dtype=np.float64).reshape(-1, 2)
        self.landmark_ids = np.array([m.id for m in p.landmarks], dtype=np.int64)
        for a in (self.goal_xy, self.goal_r, self.landmark_xy, self.landmark_ids):
            a.flags.writeable = False
        G = len(self.goal_xy)  # goal buffers (the count may change with a phase's params)
        self._gdx, self._gdy = np.zeros((self.batch, G)), np.zeros((self.batch, G))
        self._inside = np.zeros((self.batch, G), bool)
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
        self._publish_pose(mask)

    def load_state_dict(self, d: dict[str, np.ndarray]) -> None:
        super().load_state_dict(d)
        for b in range(self.batch):  # rebuild every space at the saved pose (the trial's layout)
            self._space(b, self.layout(b, int(self.trials[b]) - 1), self.s[b])

    def _publish_pose(self, mask: np.ndarray) -> None:
        pose, h = self.out["pose"], self._heading
        np.copyto(pose, self.s, where=mask[:, None])
        np.add(self.s[:, 2], math.pi, out=h)  # the heading wrapped into [−π, π)
        np.mod(h, 2 * math.pi, out=h)
        h -= math.pi
        np.copyto(pose[:, 2], h, where=mask)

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
            inside &= self.goal_ends[None, :]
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
