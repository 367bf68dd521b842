"""Way-finding figures (thesis ch. 8): a goal-location error against the chain length that produced it."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import Field

from ..figure import Figure, FigureContext
from .curves import cell_label


def error_by_chain(scenario, merged: dict, f, path: Path) -> None:
    """The median (line) and the quartiles (band) of the per-trial metric ``f.metric`` (an error, NaN where
    nothing was located) at each value of the per-trial metric ``f.x`` (a chain length), one line per
    sweep cell, over every run's trials of the metric's phase."""
    import matplotlib.pyplot as plt

    columns = {c.name: c for c in scenario.metric_columns()}
    err_col, chain_col = columns[f.metric], columns[f.x]
    phases = [p.name for p in scenario.spec.schedule.phases] or ["main"]
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for c, t in sorted(merged.items()):
        keep = np.ones(len(t["run"]), bool)
        if err_col.spec.phase:
            keep &= t["phase"] == phases.index(err_col.spec.phase)
        err, chain = t[err_col.source][keep], t[chain_col.source][keep]
        ok = ~np.isnan(err) & (chain >= 0)
        lengths = np.unique(chain[ok]).astype(int)
        q = np.array([np.percentile(err[ok & (chain == n)], [25, 50, 75]) for n in lengths]).reshape(-1, 3)
        label = cell_label(scenario.cells[c], scenario.spec.sweep) if scenario.cells else None
        ax.plot(lengths, q[:, 1], marker="o", label=label)
        ax.fill_between(lengths, q[:, 0], q[:, 2], alpha=0.15)
    ax.set_xlabel(f"{f.x} (β-units in series)")
    ax.set_ylabel(f"{f.metric} (median, quartiles)")
    ax.set_title(f.title or f"{scenario.name}: {f.metric} against {f.x}")
    if f.log:
        ax.set_yscale("log")
    if scenario.cells and len(merged) <= 12:
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


class ErrorByChain(Figure):
    """A per-trial error metric's quartiles at each value of another per-trial metric (a chain length)."""

    kind: Literal["error_by_chain"]
    metric: str = Field(description="the per-trial error metric")
    x: str = Field(description="the per-trial metric that groups the error (a chain length)")
    log: bool = Field(False, description="a logarithmic y axis")

    def check(self, ctx: FigureContext) -> None:
        ctx.metric(self.metric, ("metric",))
        ctx.metric(self.x, ("x",))  # its x is a per-trial metric, not a sweep axis

    def draw(self, scenario, data, path: Path) -> None:
        error_by_chain(scenario, data, self, path)

