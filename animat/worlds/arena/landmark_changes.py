"""Landmarks moved, removed or swapped: the ``landmark_changes`` of an arena (conditions of a test).

Each change picks its landmarks (by id, the ``random`` nearest a point, or ``random`` drawn) and moves,
removes or swaps them. A change's draws come from its own stream,
``generator(seed, run, "arena-landmark-changes:<layout.seed>:<layout>:<change index>")``, so a change
alters what it says and nothing else: the layout, the other landmarks and every other stream are as
they were without it. A removed landmark's position is NaN: no sensor sees it (nothing is nearer than
NaN), and figures skip it.
"""

from __future__ import annotations

import math

import numpy as np

from ...seeds import generator
from .params import ArenaParams

TRIES = 100  # directions drawn for a move before it is an error


def apply_changes(p: ArenaParams, xy: np.ndarray, ids: np.ndarray, seed: int, run: int, layout: int) -> None:
    """Apply ``p.landmark_changes`` in order to one layout's landmark positions ``xy`` (L, 2), in place
    (``ids`` (L,): the arena's identities)."""
    W, H = p.size
    clear = p.layout.landmarks.clearance if p.layout is not None and p.layout.landmarks is not None else 0.0
    layout_seed = p.layout.seed if p.layout is not None else 0
    for j, change in enumerate(p.landmark_changes):
        rng = generator(seed, run, f"arena-landmark-changes:{layout_seed}:{layout}:{j}")
        present = np.flatnonzero(~np.isnan(xy[:, 0]))
        if change.ids is not None:
            pick = np.array([int(np.flatnonzero(ids == i)[0]) for i in change.ids], np.int64)
        elif change.near is not None:
            d = np.hypot(xy[present, 0] - change.near[0], xy[present, 1] - change.near[1])
            pick = present[np.argsort(d, kind="stable")[: change.random]]
        else:
            pick = np.sort(rng.choice(present, size=min(change.random, len(present)), replace=False))
        if change.remove:
            xy[pick] = np.nan
        elif change.swap:
            xy[pick] = xy[np.roll(pick, -1)].copy()  # each stands where the next one stood
        else:
            for k in pick:
                if np.isnan(xy[k, 0]):
                    continue
                for _ in range(TRIES):
                    a = float(rng.uniform(-math.pi, math.pi))
                    x, y = xy[k, 0] + change.move * math.cos(a), xy[k, 1] + change.move * math.sin(a)
                    if clear <= x <= W - clear and clear <= y <= H - clear:
                        xy[k] = x, y
                        break
                else:
                    raise ValueError(f"landmark_changes[{j}]: no direction moves landmark {int(ids[k])} by "
                                     f"{change.move:g} m and keeps it in the arena ({TRIES} tries)")
