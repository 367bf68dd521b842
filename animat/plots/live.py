"""A live pygame window onto an arena run (``animat run … --view``; the ``view`` extra).

One run of the scenario (run 0 of the first sweep cell unless told otherwise) is simulated in
this process exactly as ``animat run`` would simulate it, and the arena is drawn after every
world transition: walls, obstacles, goals, landmarks, the robot with its heading, its recent
path and a mark where it collided. Closing the window stops the run at the end of the tick.
Nothing is written: it is for watching, not measuring.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

MISSING = "animat run --view needs pygame (the 'view' extra): pip install 'animat[view]'"


class ViewerMissing(RuntimeError):
    """pygame is not installed."""


def view_scenario(scenario, run: int = 0, cell: int = 0, fps: int = 30, pixels: int = 640,
                  max_frames: int | None = None) -> int:
    """Simulate one run with a live window; returns the number of frames drawn."""
    try:
        import pygame
    except ImportError:
        raise ViewerMissing(MISSING) from None
    from ..scheduler import Simulation
    from ..worlds.arena import obstacle_outline

    sc = scenario.cell(scenario.cells[cell]) if scenario.cells else scenario
    if "trajectories" not in sc.world_cls.capabilities:
        raise ValueError(f"--view draws a world with the capability 'trajectories' (the arena); this scenario's "
                         f"world is '{sc.world_cls.type_name}'")
    sim = Simulation(sc, np.array([run]))
    world = sim.world
    W, H = world.params.size
    scale = pixels / max(W, H)
    pygame.init()
    screen = pygame.display.set_mode((int(W * scale), int(H * scale)))
    pygame.display.set_caption(f"animat — {sc.name}, run {run}")
    clock = pygame.time.Clock()
    trail: deque = deque(maxlen=600)
    hits: deque = deque(maxlen=50)
    frames = [0]

    def px(x: float, y: float) -> tuple[int, int]:
        return int(x * scale), int((H - y) * scale)

    def draw() -> None:
        for event in pygame.event.get():
            if event.type == pygame.QUIT:
                sim.interrupt = True
        screen.fill((250, 250, 250))
        pygame.draw.rect(screen, (40, 40, 40), pygame.Rect(0, 0, int(W * scale), int(H * scale)), 3)
        for ob in world.rows[0].obstacles:
            kind, pts = obstacle_outline(ob)
            if kind == "circle":
                pygame.draw.circle(screen, (140, 140, 140), px(pts[0, 0], pts[0, 1]), int(pts[0, 2] * scale))
            elif kind == "segment":
                pygame.draw.line(screen, (80, 80, 80), px(*pts[0]), px(*pts[1]), max(1, int(2 * pts[2, 0] * scale)))
            else:
                pygame.draw.polygon(screen, (140, 140, 140), [px(x, y) for x, y in pts])
        for g in world.params.goals:
            pygame.draw.circle(screen, (120, 200, 120), px(*g.at), int(g.radius * scale), 2)
        for m in world.params.landmarks:
            pygame.draw.circle(screen, (230, 140, 20), px(*m.at), 5)
        x, y, a = world.out["pose"][0]
        trail.append(px(x, y))
        if world.out["collision"][0]:
            hits.append(px(*world.out["contact"][0]))
        if len(trail) > 1:
            pygame.draw.lines(screen, (60, 110, 200), False, list(trail), 1)
        for h in hits:
            pygame.draw.circle(screen, (210, 40, 40), h, 3)
        r = world.params.robot.radius
        pygame.draw.circle(screen, (60, 110, 200), px(x, y), max(2, int(r * scale)))
        pygame.draw.line(screen, (0, 0, 0), px(x, y), px(x + 1.5 * r * math.cos(a), y + 1.5 * r * math.sin(a)), 2)
        pygame.display.flip()
        clock.tick(fps)
        frames[0] += 1
        if max_frames is not None and frames[0] >= max_frames:
            sim.interrupt = True

    step = world.step

    def step_and_draw(mask: np.ndarray) -> None:
        step(mask)
        draw()

    world.step = step_and_draw
    try:
        sim.run()
    finally:
        pygame.quit()
    return frames[0]
