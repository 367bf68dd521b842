"""Figures, one file per family; :func:`draw_figures` draws what a scenario asks for.

Each figure kind is a pydantic model with its own ``check`` and ``draw`` (:mod:`animat.figure`),
defined beside the drawing code it calls and registered as an ``animat.figures`` entry point."""

from __future__ import annotations

import sys
from pathlib import Path


def draw_figures(scenario, merged: dict, summary: dict, figdir: Path, probes: dict | None = None) -> list[str]:
    """Draw the scenario's ``figures:`` (or a learning curve of trial_steps) into ``figdir``.

    A figure that cannot be drawn is reported on stderr and skipped: it never costs the results."""
    import matplotlib

    matplotlib.use("Agg")
    from ..registry import FIGURES
    from ..rundir import inside

    figures = list(scenario.figures)
    if not figures and not scenario.cells:
        figures = [FIGURES["learning_curve"](kind="learning_curve", metric="trial_steps")]
    figdir.mkdir(parents=True, exist_ok=True)
    # each kind draws from what it needs: the per-trial table, the summary, the probes, or the run dir
    sources = {"table": merged, "summary": summary, "probes": probes or {}, "run_dir": figdir.parent}
    names = []
    for i, f in enumerate(figures):
        name = f.file or f.default_file(i)
        try:
            f.draw(scenario, sources[f.source], inside(figdir, name))  # a plain name: nothing outside figures/
        except Exception as exc:
            print(f"animat: figure {name} was not drawn: {type(exc).__name__}: {exc}", file=sys.stderr)
            continue
        names.append(name)
    return names
