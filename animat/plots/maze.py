"""The policy arrows and value columns of a grid maze (thesis figs. 3.3 and 3.4)."""

from __future__ import annotations

from pathlib import Path
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field

from ..figure import Figure, FigureContext
from .curves import _save

ARROWS = ((0, 0.35), (0.35, 0), (0, -0.35), (-0.35, 0))  # N, E, S, W in plot (x, y)


def _last(probes: dict, key: str, run: int) -> np.ndarray | None:
    if f"{key}/value" not in probes:
        return None
    mine = probes[f"{key}/run"] == run
    return probes[f"{key}/value"][mine][-1] if mine.any() else None


def maze_policy(scenario, probes: dict, f, path: Path) -> None:
    """Preferred move per cell (arrows) and the cell evaluations (columns), for one run, at its
    last recorded trial; one row of panels per sweep cell."""
    import matplotlib.pyplot as plt

    grid = [r.split() for r in scenario.world_params.layout]
    rows, cols = len(grid), len(grid[0])
    prefixes = [(f"cell{c}/", scenario.cells[c]) for c in range(len(scenario.cells))] if scenario.cells else [("", {})]
    fig = plt.figure(figsize=(9.0, 4.2 * len(prefixes)))
    for k, (prefix, params) in enumerate(prefixes):
        pref, vals = _last(probes, prefix + f.policy, f.run), _last(probes, prefix + f.values, f.run)
        label = ", ".join(f"{a.split('.')[-1]}={v}" for a, v in params.items())
        ax = fig.add_subplot(len(prefixes), 2, 2 * k + 1)
        for r in range(rows):
            for c in range(cols):
                sym = grid[r][c]
                y = rows - 1 - r
                color = {"H": "#d62728", "G": "#2ca02c", "#": "#444444", "A": "#1f77b4"}.get(sym)
                if color:
                    ax.add_patch(plt.Rectangle((c - 0.5, y - 0.5), 1, 1, color=color, alpha=0.35))
                    ax.text(c - 0.42, y + 0.22, sym, fontsize=8)
                if pref is not None and sym not in "G#":
                    w = pref.reshape(rows * cols, 4)[r * cols + c].astype(float).copy()
                    for a, (dr, dc) in enumerate(((-1, 0), (0, 1), (1, 0), (0, -1))):  # only existing paths
                        rr, cc = r + dr, c + dc
                        if not (0 <= rr < rows and 0 <= cc < cols) or grid[rr][cc] == "#":
                            w[a] = -np.inf
                    dx, dy = ARROWS[int(np.argmax(w))]
                    ax.arrow(c - dx / 2, y - dy / 2, dx, dy, head_width=0.15, length_includes_head=True, color="k")
        ax.set_xlim(-0.5, cols - 0.5)
        ax.set_ylim(-0.5, rows - 0.5)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(f"preferred moves {label}".strip(), fontsize=9)
        ax3 = fig.add_subplot(len(prefixes), 2, 2 * k + 2, projection="3d")
        if vals is not None:
            v = np.asarray(vals).reshape(rows, cols)
            xs, ys = np.meshgrid(np.arange(cols), rows - 1 - np.arange(rows))
            colors = np.where(v.ravel() >= 0, "#eeeeee", "#222222")
            ax3.bar3d(xs.ravel() - 0.4, ys.ravel() - 0.4, np.minimum(v.ravel(), 0), 0.8, 0.8, np.abs(v.ravel()),
                      color=colors, shade=True, edgecolor="grey", linewidth=0.3)
        ax3.view_init(elev=40, azim=-70)  # the start corner at the back left, as in the left panel
        ax3.set_title(f"evaluations V(cell) {label}".strip(), fontsize=9)
        ax3.set_xticks([])
        ax3.set_yticks([])
    fig.suptitle(f.title or f"{scenario.name}: policy and evaluations (run {f.run}, last trial)")
    _save(fig, path)


class MazePolicy(Figure):
    """Preferred moves and values of a grid maze at the last recorded trial (thesis figs. 3.3, 3.4)."""

    kind: Literal["maze_policy"]
    source: ClassVar[str] = "probes"
    policy: str = Field(description="recorded (cells, 4) preferences port")
    values: str = Field(description="recorded (cells,) values port")
    run: int = Field(0, ge=0, description="which run to draw")

    def check(self, ctx: FigureContext) -> None:
        ctx.needs("maze_policy", self.kind)
        ctx.recorded_port(self.policy, ("policy",))
        ctx.recorded_port(self.values, ("values",))

    def draw(self, scenario, data, path: Path) -> None:
        maze_policy(scenario, data, self, path)
