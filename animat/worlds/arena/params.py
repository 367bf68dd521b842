"""The arena's params: the YAML keys of ``world: {type: arena}`` (see :mod:`animat.worlds.arena`)."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from ...module import Params

Vec2 = Annotated[list[float], Field(min_length=2, max_length=2)]
Side = Annotated[float, Field(gt=0.0)]
Size2 = Annotated[list[Side], Field(min_length=2, max_length=2)]


class _Strict(BaseModel):
    # geometry must be finite: a NaN or an infinity would only fail inside pymunk, at run time
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


class SegmentObstacle(_Strict):
    shape: Literal["segment"]
    a: Vec2 = Field(description="one end (m)")
    b: Vec2 = Field(description="the other end (m)")
    radius: float = Field(0.05, ge=0.0, description="half the thickness (m)")


class BoxObstacle(_Strict):
    shape: Literal["box"]
    at: Vec2 = Field(description="centre (m)")
    size: Size2 = Field(description="[width, height] (m)")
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
    id: int = Field(ge=0, description="the identity a sensor reports")
    name: str = Field("", description="a label for figures")
    at: Vec2 = Field(description="position (m)")
    kind: int | None = Field(None, ge=0, description="what it looks like: landmarks of one kind look alike to a "
                             "landmark_sensor with report: kind (default: its id, so none look alike)")


def _ranges(ids: list[int]) -> str:
    """'0–15' or '0, 2, 5' (ids sorted)."""
    if ids and ids == list(range(ids[0], ids[-1] + 1)) and len(ids) > 2:
        return f"{ids[0]}–{ids[-1]}"
    return ", ".join(map(str, ids)) or "none"


class LandmarkChange(_Strict):
    """One change to the landmarks of every layout from the phase that sets it on (a condition of a test):
    the landmarks named by ``ids``, or ``random`` of them drawn from the change's own stream, are moved by
    ``move`` metres in a random direction, removed, or exchange places (``swap``: each stands where the
    next one stood, so a sensor sees their identities swapped). Applied in order, after the layout's
    landmarks are placed (``animat/worlds/arena/landmark_changes.py``)."""

    ids: list[int] | None = Field(None, min_length=1, description="the landmarks changed, by id")
    random: int | None = Field(None, ge=1, description="or this many landmarks, drawn at random per run and layout")
    near: Vec2 | None = Field(None, description="with random: the landmarks nearest this point (a cluster) "
                              "instead of drawn ones")
    move: float | None = Field(None, gt=0.0, description="move each this far (m) in a direction drawn uniformly "
                               "(redrawn while it would leave the arena)")
    remove: bool = Field(False, description="remove them (no sensor sees them)")
    swap: bool = Field(False, description="exchange their places: each stands where the next one stood")

    @model_validator(mode="after")
    def _one(self) -> LandmarkChange:
        if (self.ids is None) == (self.random is None):
            raise ValueError("give exactly one of ids (which landmarks) and random (how many, drawn)")
        if self.near is not None and self.random is None:
            raise ValueError("near: picks the random landmarks nearest a point: give random (how many) with it")
        what = [k for k, on in (("move", self.move is not None), ("remove", self.remove), ("swap", self.swap)) if on]
        if len(what) != 1:
            raise ValueError(f"give exactly one of move, remove and swap (got {what or 'none'})")
        return self


class Goal(_Strict):
    at: Vec2 = Field(description="centre (m)")
    radius: float = Field(0.5, gt=0.0, description="radius of the region (m)")
    ends: bool = Field(True, description="reaching it ends the trial (a trial that starts in it: once the robot "
                       "has left it and come back)")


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


class RandomLandmarks(_Strict):
    count: int = Field(10, ge=0, le=100_000, description="landmarks to place (besides the fixed ones)")
    clearance: float = Field(0.3, ge=0.0, description="gap kept to every obstacle and to the walls (m)")
    spacing: float = Field(0.0, ge=0.0, description="least distance between two landmarks (m)")
    kinds: int | None = Field(None, ge=1, description="draw each one's kind from this many, so that some look "
                              "alike; null: each is its own kind (its id)")
    moved: int = Field(0, ge=0, description="the first N random landmarks are drawn again, from another stream: "
                       "a phase that sets it sees those landmarks moved")
    tries: int = Field(1000, ge=1, description="rejection tries per landmark before it is an error")


class Layout(_Strict):
    random: RandomLayout = Field(default_factory=RandomLayout, description="obstacles sampled per layout")
    landmarks: RandomLandmarks | None = Field(None, description="point landmarks sampled per layout, after the "
                                              "obstacles and clear of them")
    seed: int = Field(0, ge=0, description="layout stream: a phase that sets another seed sees unseen layouts")
    per: Literal["run", "trial"] = Field("run", description="one layout per run, or a fresh one every trial")


class ArenaRewards(_Strict):
    collision: float = Field(-1.0, description="× collision (a tick with a contact)")
    speed: float = Field(0.0, description="× forward speed (m/s)")
    turn: float = Field(0.0, description="× |turn rate| (rad/s): negative for a turning cost")
    goal: float = Field(1.0, description="× reaching a goal")
    step: float = Field(0.0, description="added every transition")


class ArenaParams(Params):
    model_config = ConfigDict(extra="forbid", validate_default=True, allow_inf_nan=False)

    size: Size2 = Field([10.0, 10.0], description="[width, height] of the arena (m); the origin is a corner")
    walls: bool = Field(True, description="border walls around the arena")
    wall_radius: float = Field(0.05, ge=0.0, description="half the thickness of a border wall (m)")
    obstacles: list[Obstacle] = Field(default_factory=list, description="fixed static obstacles")
    layout: Layout | None = Field(None, description="random obstacles added to the fixed ones")
    landmarks: list[Landmark] = Field(default_factory=list, description="named points with an identity")
    goals: list[Goal] = Field(default_factory=list, description="goal regions")
    landmark_changes: list[LandmarkChange] = Field(default_factory=list, description="landmarks moved, removed or "
                                                   "swapped (set in a phase: the conditions of a test)")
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

    @model_validator(mode="after")
    def _fits(self) -> ArenaParams:
        """The robot must fit between the walls (a smaller arena only failed at run time, drawing a start)."""
        wall = self.wall_radius if self.walls else 0.0
        need = 2.0 * (self.robot.radius + wall)
        if min(self.size) <= need:
            raise ValueError(f"size {list(self.size)}: the arena is too small for the robot: each side must exceed "
                             f"2 × (robot.radius {self.robot.radius:g} + wall_radius {wall:g}) = {need:g} m")
        ids = [m.id for m in self.landmarks]
        if len(set(ids)) != len(ids):
            raise ValueError(f"landmarks: ids must be distinct (got {ids})")
        n_random = self.layout.landmarks.count if self.layout is not None and self.layout.landmarks is not None else 0
        first = max(ids) + 1 if ids else 0
        every = set(ids) | set(range(first, first + n_random))
        for k, change in enumerate(self.landmark_changes):
            unknown = sorted(set(change.ids or ()) - every)
            if unknown:
                raise ValueError(f"landmark_changes[{k}]: no landmark has id {unknown[0]} (the ids are "
                                 f"{_ranges(sorted(every))})")
            if change.random is not None and change.random > len(every):
                raise ValueError(f"landmark_changes[{k}]: random {change.random} is more than the {len(every)} "
                                 "landmarks")
            if change.swap and len(change.ids or range(change.random)) < 2:
                raise ValueError(f"landmark_changes[{k}]: swap needs at least two landmarks")
        return self

