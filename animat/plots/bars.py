"""A vector metric's components (e.g. choice frequencies) against predicted values."""

from __future__ import annotations

from pathlib import Path

import numpy as np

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
