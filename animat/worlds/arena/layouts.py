"""Geometry of arena layouts: obstacle shapes and outlines, bounding circles, random layouts."""

from __future__ import annotations

import math

import numpy as np
import pymunk

from .params import ArenaParams, BoxObstacle, CircleObstacle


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
            # a goal place stays free for the robot to stand on (arenas without goals draw exactly as
            # before): at least as strict as the start rule below, so that a phase starting the robot on
            # a goal's centre draws the layout of a phase that does not
            if any(math.hypot(x - g.at[0], y - g.at[1]) < r + lay.clearance + max(g.radius, p.robot.radius)
                   for g in p.goals):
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



def random_landmarks(p: ArenaParams, obstacles: list, rng: np.random.Generator,
                     count: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(positions (N, 2), kinds (N,)) of ``p.layout.landmarks.count`` point landmarks, sampled uniformly by
    rejection ``clearance`` from every obstacle's bounding circle and from the walls, and ``spacing`` from
    each other (fixed landmarks included). Kinds are drawn from ``kinds`` values, or are the ids."""
    spec = p.layout.landmarks
    W, H = p.size
    c = spec.clearance
    if W <= 2 * c or H <= 2 * c:
        raise ValueError(f"layout.landmarks.clearance {c:g} leaves no room in an arena of {W:g} × {H:g} m")
    placed = [_bounding(ob) for ob in obstacles]
    points = [tuple(m.at) for m in p.landmarks]
    first = len(points)
    count = spec.count if count is None else count
    for k in range(count):
        for _ in range(spec.tries):
            x, y = float(rng.uniform(c, W - c)), float(rng.uniform(c, H - c))
            if any(math.hypot(x - a, y - b) < r + c for a, b, r in placed):
                continue
            if spec.spacing > 0.0 and any(math.hypot(x - a, y - b) < spec.spacing for a, b in points):
                continue
            points.append((x, y))
            break
        else:
            raise ValueError(f"layout.landmarks: no free place for landmark {k + 1} of {count} after "
                             f"{spec.tries} tries (too many obstacles, or clearance/spacing too large)")
    xy = np.array(points[first:], dtype=np.float64).reshape(-1, 2)
    if spec.kinds is None:
        kinds = np.full(len(xy), -1, np.int64)  # the arena fills in the ids
    else:
        kinds = rng.integers(spec.kinds, size=len(xy)).astype(np.int64)
    return xy, kinds
