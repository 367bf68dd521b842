"""A 2-D arena on pymunk 7: a mobile robot among obstacles (thesis chapter 6; Prescott & Mayhew 1992).

Description
    The world of thesis chapter 6 and of Prescott & Mayhew, "Obstacle avoidance
    through reinforcement learning", NIPS 4:523–530 (1992): a simulated vehicle
    drives about a walled arena among static obstacles; it is punished when it
    hits one. The geometry is ours (docs/literature.md ch. 6 [ours]): the size, the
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

from .layouts import _bounding, obstacle_outline, obstacle_shapes, random_layout
from .params import (
    ArenaParams,
    ArenaRewards,
    BoxObstacle,
    CircleObstacle,
    Drive,
    Goal,
    Landmark,
    Layout,
    Obstacle,
    PolygonObstacle,
    RandomLayout,
    Robot,
    SegmentObstacle,
    Start,
    Vec2,
)
from .physics import OBSTACLE, ROBOT, ROBOT_FILTER, ROBOT_GROUP
from .view import ArenaView
from .world import Arena

__all__ = [
    "Arena", "ArenaParams", "ArenaRewards", "ArenaView", "BoxObstacle", "CircleObstacle", "Drive", "Goal",
    "Landmark", "Layout", "OBSTACLE", "Obstacle", "PolygonObstacle", "ROBOT", "ROBOT_FILTER", "ROBOT_GROUP",
    "RandomLayout", "Robot", "SegmentObstacle", "Start", "Vec2", "_bounding", "obstacle_outline",
    "obstacle_shapes", "random_layout",
]
