"""The arena's geometry checked before a run: what the params, each valid on its own, get wrong together.

Goals, the start pose or region, fixed obstacles and landmarks must lie inside the arena; no fixed
obstacle may cover a goal (no point of the goal region the robot's centre can reach) or the start
(a fixed pose overlapping it, or a region where no pose keeps ``start.clearance``). A problem is a
pair of a path under ``world`` and a message naming the overlap; validation locates it in the file
(:meth:`animat.worlds.base.World.params_problems`). Reachability is judged on a grid of points over
the region (41 × 41), against the walls and the fixed obstacles only: random layouts are drawn per
run and their own rejection sampling keeps the start clear.
"""

from __future__ import annotations

import math

import numpy as np

from .params import ArenaParams

GRID = 41  # points per side of the grid a region is judged on


def geometry_problems(p: ArenaParams) -> list[tuple[tuple, str]]:
    """Every geometry problem of ``p`` as (path under ``world``, message)."""
    out: list[tuple[tuple, str]] = []
    w, h = p.size
    arena = f"the {w:g} × {h:g} m arena (x in [0, {w:g}], y in [0, {h:g}])"
    for k, ob in enumerate(p.obstacles):
        ref = [ob.a, ob.b] if ob.shape == "segment" else [ob.at]
        bad = [pt for pt in ref if not _inside(pt, p)]
        if bad:
            out.append((("obstacles", k), f"{_describe(ob)} is outside {arena}"))
    for k, lm in enumerate(p.landmarks):
        if not _inside(lm.at, p):
            out.append((("landmarks", k, "at"), f"landmark {lm.id} at {_pt(lm.at)} is outside {arena}"))
    reach = p.robot.radius
    for j, goal in enumerate(p.goals):
        if not _inside(goal.at, p):
            out.append((("goals", j, "at"), f"goal at {_pt(goal.at)} is outside {arena}"))
            continue
        pts = _disc(goal.at, goal.radius)
        free, blockers = _free(pts, p, reach)
        if not free.any():
            out.append((("goals", j), f"no point of the goal at {_pt(goal.at)} (radius {goal.radius:g} m) can be "
                        f"reached: {_blamed(blockers, p)}the robot's centre keeps {reach:g} m from every shape"))
    st = p.start
    if st.pose is not None:
        at = st.pose[:2]
        if not _inside(at, p):
            out.append((("start", "pose"), f"the start pose at {_pt(at)} is outside {arena}"))
        else:
            free, blockers = _free(np.array([at], float), p, reach)
            if not free.any():
                out.append((("start", "pose"), f"the robot (radius {reach:g} m) does not fit at the start pose "
                            f"{_pt(at)}: {_blamed(blockers, p)}move the pose or the obstacle"))
    elif st.region is not None:
        (x0, y0), (x1, y1) = st.region
        far = [f"x = {x:g}" for x in (x0, x1) if not 0.0 <= x <= w] + [f"y = {y:g}" for y in (y0, y1)
                                                                         if not 0.0 <= y <= h]
        if far:
            out.append((("start", "region"), f"the start region reaches {' and '.join(far)}, outside {arena}"))
        else:
            xs, ys = np.linspace(min(x0, x1), max(x0, x1), GRID), np.linspace(min(y0, y1), max(y0, y1), GRID)
            pts = np.stack(np.meshgrid(xs, ys), -1).reshape(-1, 2)
            free, blockers = _free(pts, p, reach + st.clearance)
            if not free.any():
                out.append((("start", "region"), f"no start pose in the region {_pt([x0, y0])}–{_pt([x1, y1])} "
                            f"is free: {_blamed(blockers, p)}a drawn pose keeps robot.radius + start.clearance = "
                            f"{reach + st.clearance:g} m from every shape"))
    return out


def _inside(pt, p: ArenaParams) -> bool:
    return 0.0 <= pt[0] <= p.size[0] and 0.0 <= pt[1] <= p.size[1]


def _pt(pt) -> str:
    return "[" + ", ".join(f"{float(v):g}" for v in pt) + "]"


def _describe(ob) -> str:
    if ob.shape == "segment":
        return f"the segment from {_pt(ob.a)} to {_pt(ob.b)}"
    if ob.shape == "box":
        return f"the {ob.size[0]:g} × {ob.size[1]:g} m box at {_pt(ob.at)}"
    if ob.shape == "circle":
        return f"the circle of radius {ob.radius:g} m at {_pt(ob.at)}"
    return f"the polygon at {_pt(ob.at)}"


def _blamed(blockers: list[int], p: ArenaParams) -> str:
    if not blockers:
        return "the walls are too close; "
    names = [f"obstacles[{k}] ({_describe(p.obstacles[k])})" for k in blockers]
    return f"{' and '.join(names)} cover{'s' if len(names) == 1 else ''} it; "


def _disc(centre, radius: float) -> np.ndarray:
    """Grid points of the disc (its centre first)."""
    xs = np.linspace(-radius, radius, GRID)
    grid = np.stack(np.meshgrid(xs, xs), -1).reshape(-1, 2)
    grid = grid[np.hypot(grid[:, 0], grid[:, 1]) <= radius]
    return np.vstack([[0.0, 0.0], grid]) + np.asarray(centre, float)


def _free(pts: np.ndarray, p: ArenaParams, gap: float) -> tuple[np.ndarray, list[int]]:
    """Which points keep ``gap`` from the walls and every fixed obstacle, and the obstacles that some
    point was too close to (the ones to blame when none is free)."""
    wall = (p.wall_radius + gap) if p.walls else 0.0
    ok = (pts[:, 0] >= wall) & (pts[:, 0] <= p.size[0] - wall) & (pts[:, 1] >= wall) & (pts[:, 1] <= p.size[1] - wall)
    blockers = []
    for k, ob in enumerate(p.obstacles):
        near = _distance(pts, ob) < gap
        if (near & ok).any() or near.all():
            blockers.append(k)
        ok &= ~near
    return ok, blockers


def _distance(pts: np.ndarray, ob) -> np.ndarray:
    """Signed distance from each point to the obstacle's surface (negative inside)."""
    if ob.shape == "circle":
        return np.hypot(*(pts - np.asarray(ob.at)).T) - ob.radius
    if ob.shape == "segment":
        return _to_segments(pts, np.array([ob.a]), np.array([ob.b])) - ob.radius
    if ob.shape == "box":
        w, h = ob.size[0] / 2, ob.size[1] / 2
        corners = [(-w, -h), (w, -h), (w, h), (-w, h)]
    else:
        corners = _hull([tuple(v) for v in ob.points])
    a = math.radians(ob.angle)
    c, s = math.cos(a), math.sin(a)
    poly = np.array([(ob.at[0] + c * x - s * y, ob.at[1] + s * x + c * y) for x, y in corners])
    d = _to_segments(pts, poly, np.roll(poly, -1, axis=0))
    return np.where(_in_convex(pts, poly), -d, d)


def _to_segments(pts: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance from each point to the nearest of the segments a[i]–b[i]."""
    ab = b - a
    length2 = np.maximum((ab ** 2).sum(1), 1e-300)
    t = np.clip(((pts[:, None, :] - a[None]) * ab[None]).sum(-1) / length2[None], 0.0, 1.0)
    near = a[None] + t[..., None] * ab[None]
    return np.hypot(*(pts[:, None, :] - near).transpose(2, 0, 1)).min(1)


def _in_convex(pts: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Points inside the convex polygon (vertices in either winding)."""
    edge = np.roll(poly, -1, axis=0) - poly
    rel = pts[:, None, :] - poly[None]
    cross = edge[None, :, 0] * rel[..., 1] - edge[None, :, 1] * rel[..., 0]
    return (cross >= 0).all(1) | (cross <= 0).all(1)


def _hull(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """The convex hull (Andrew's monotone chain), as the arena builds a polygon obstacle."""
    pts = sorted(set(points))
    if len(pts) < 3:
        return pts

    def turn(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list = []
    upper: list = []
    for q in pts:
        while len(lower) >= 2 and turn(lower[-2], lower[-1], q) <= 0:
            lower.pop()
        lower.append(q)
    for q in reversed(pts):
        while len(upper) >= 2 and turn(upper[-2], upper[-1], q) <= 0:
            upper.pop()
        upper.append(q)
    return lower[:-1] + upper[:-1]
