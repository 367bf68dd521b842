"""A vector metric's components (e.g. choice frequencies) against predicted values."""

from __future__ import annotations

from pathlib import Path
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field

from ..figure import Figure, FigureContext
from .curves import _save, cell_label


def bars(scenario, summary: dict, f, path: Path) -> None:
    import matplotlib.pyplot as plt

    groups = [("", summary["metrics"])] if not scenario.cells else [
        (cell_label(c["params"], scenario.spec.sweep), c["metrics"]) for c in summary["cells"]]
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    width = 0.8 / (len(groups) + bool(f.reference))
    for g, (label, metrics) in enumerate(groups):
        names = sorted((k for k in metrics if k.startswith(f.metric + "[")), key=lambda k: int(k.split("[")[1][:-1]))
        x = np.arange(len(names))
        means = [metrics[k]["mean"] for k in names]
        errs = [(metrics[k]["ci95"][1] - metrics[k]["ci95"][0]) / 2 for k in names]
        ax.bar(x + g * width, means, width, yerr=errs, capsize=3, label=f"measured {label}".strip())
    if f.reference:
        ax.bar(np.arange(len(f.reference)) + len(groups) * width, f.reference, width, label="predicted",
               color="none", edgecolor="k", hatch="//")
    ax.set_xticks(np.arange(len(names)) + width * len(groups) / 2, [str(i) for i in range(len(names))])
    ax.set_xlabel(f"{f.metric} component")
    ax.set_ylabel(f.metric)
    ax.set_title(f.title or f"{scenario.name}: {f.metric}")
    ax.legend(fontsize=8)
    _save(fig, path)


class Bars(Figure):
    """A vector metric's components (one bar per component and sweep cell) against predicted values."""

    kind: Literal["bars"]
    source: ClassVar[str] = "summary"
    metric: str = Field(description="a vector metric (a port of shape (k,))")
    reference: list[float] = Field(default_factory=list, description="the predicted values")

    def check(self, ctx: FigureContext) -> None:
        if self.metric in ctx.metric_names:
            ctx.problem(("metric",), f"a bars figure draws a vector metric; '{self.metric}' is a scalar")
        elif not any(n.startswith(self.metric + "[") for n in ctx.metric_names):
            ctx.metric(self.metric, ("metric",))

    def draw(self, scenario, data, path: Path) -> None:
        bars(scenario, data, self, path)
