"""A rule base drawn: membership functions per input, and the output surface.

The top row has one panel per input with its terms (``any`` dotted); below, one
panel per output: the Sugeno output (:func:`~animat.behaviours.fuzzy.evaluate`) as a
curve over a single input, a coloured map over two, and for three or more a map
over the first two with the others at the middle of their ranges (named in the
panel's title). Headless (matplotlib's Agg backend).
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np

from .evaluator import evaluate, membership
from .rules import RuleBase


def plot_rules(rules: RuleBase, path: str | Path, outputs: list[str] | None = None, points: int = 121) -> Path:
    """Draw ``rules`` into the PNG file ``path``; returns the path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    outputs = outputs or rules.output_names
    N = len(rules.inputs)
    cols = max(N, len(outputs))
    fig, axes = plt.subplots(2, cols, figsize=(3.6 * cols, 6.4), squeeze=False)
    for j, var in enumerate(rules.inputs):
        ax = axes[0][j]
        xs = np.linspace(var.low, var.high, points)
        for t in var.terms.values():
            ax.plot(xs, membership(xs, t.mean, t.width), label=t.name)
        used_any = any(var.name not in r.conditions or r.conditions[var.name] == "any" for r in rules.rules)
        if used_any:
            a = var.any_term
            ax.plot(xs, membership(xs, a.mean, a.width), ":", color="grey", label="any")
        ax.set_xlabel(var.name)
        ax.set_ylim(0, 1.05)
        ax.set_title(f"{var.name}: membership")
        ax.legend(fontsize=7)
    for j in range(N, cols):
        axes[0][j].axis("off")
    mids = np.array([0.5 * (v.low + v.high) for v in rules.inputs])
    for k, out in enumerate(outputs):
        ax = axes[1][k]
        if N == 1:
            xs = np.linspace(rules.inputs[0].low, rules.inputs[0].high, points)
            ax.plot(xs, evaluate(rules, xs[:, None], out))
            ax.set_xlabel(rules.inputs[0].name)
            ax.set_ylabel(out)
            ax.set_title(f"{out} (Sugeno output)")
        else:
            a, b = rules.inputs[0], rules.inputs[1]
            xa, xb = np.linspace(a.low, a.high, points), np.linspace(b.low, b.high, points)
            ga, gb = np.meshgrid(xa, xb)
            x = np.tile(mids, (ga.size, 1))
            x[:, 0], x[:, 1] = ga.ravel(), gb.ravel()
            y = evaluate(rules, x, out).reshape(ga.shape)
            im = ax.pcolormesh(ga, gb, y, shading="auto", cmap="viridis")
            fig.colorbar(im, ax=ax, label=out)
            ax.set_xlabel(a.name)
            ax.set_ylabel(b.name)
            rest = ", ".join(f"{v.name}={m:g}" for v, m in zip(rules.inputs[2:], mids[2:]))
            ax.set_title(f"{out} (Sugeno output)" + (f"\nat {rest}" if rest else ""), fontsize=9)
            for r in rules.rules:
                ca, cb = rules.term_of(r, 0).mean, rules.term_of(r, 1).mean
                ax.plot(ca, cb, "w+", markersize=8)
    for k in range(len(outputs), cols):
        axes[1][k].axis("off")
    fig.suptitle(textwrap.fill(rules.about or Path(rules.file).name, 50 * cols), fontsize=9)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
