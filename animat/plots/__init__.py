"""Figures, one file per family; :func:`draw_figures` draws what a scenario asks for."""

from __future__ import annotations

import sys
from pathlib import Path


def draw_figures(scenario, merged: dict, summary: dict, figdir: Path, probes: dict | None = None) -> list[str]:
    """Draw the scenario's ``figures:`` (or a learning curve of trial_steps) into ``figdir``.

    A figure that cannot be drawn is reported on stderr and skipped: it never costs the results."""
    import matplotlib

    matplotlib.use("Agg")
    from ..dsl.schema import FigureSpec

    specs = list(scenario.spec.figures)
    if not specs and not scenario.cells:
        specs = [FigureSpec(kind="learning_curve", metric="trial_steps")]
    figdir.mkdir(parents=True, exist_ok=True)
    names = []
    for i, f in enumerate(specs):
        name = f.file or f"{i:02d}-{f.kind}-{f.metric or 'probes'}.png"
        try:
            _draw(scenario, merged, summary, probes or {}, f, figdir / name)
        except Exception as exc:
            print(f"animat: figure {name} was not drawn: {type(exc).__name__}: {exc}", file=sys.stderr)
            continue
        names.append(name)
    return names


def _draw(scenario, merged: dict, summary: dict, probes: dict, f, path: Path) -> None:
    from .arena import trajectories
    from .bars import bars
    from .curves import learning_curve, metric_series, probe_curve, sweep_curve
    from .fields import output_map, receptive_fields
    from .maze import maze_policy
    from .response import response_map
    from .wayfinding import error_by_chain

    # each kind draws from what it needs: the per-trial table, the summary, the probes, or the run dir
    data = {"learning_curve": (learning_curve, merged), "sweep": (sweep_curve, summary), "bars": (bars, summary),
            "metric_series": (metric_series, summary), "probe_curve": (probe_curve, probes),
            "maze_policy": (maze_policy, probes), "receptive_fields": (receptive_fields, probes),
            "output_map": (output_map, probes), "trajectories": (trajectories, probes),
            "response_map": (response_map, path.parent.parent), "error_by_chain": (error_by_chain, merged)}
    draw, source = data[f.kind]
    draw(scenario, source, f, path)
