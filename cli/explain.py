"""``animat explain FILE [--run DIR --trial K --tick T]``: the module graph as a picture.

Without ``--run``: the modules, their ports, the same-tick and ``prev()`` wires and the
world's commands, drawn to ``-o`` (SVG or PNG). With ``--run DIR``: the scenario of that
run directory (FILE is then optional) is re-run — run ``--run-index`` of sweep cell
``--cell`` — up to tick T of trial K, and what each module read and emitted at that tick
is printed and written beside the ports. The re-run is exact: a scenario and its seed give
bit-identical numbers, one run at a time or batched (animat/explain.py).
"""

from __future__ import annotations

from pathlib import Path

import typer


def explain(
    file: Path | None = typer.Argument(None, help="Scenario YAML file (optional with --run)."),
    run_dir: Path | None = typer.Option(None, "--run", help="A run directory: show one tick of its run."),
    trial: int = typer.Option(1, "--trial", min=1, help="With --run: the trial (1-based, within the phase)."),
    tick: int = typer.Option(0, "--tick", min=0, help="With --run: the step within the trial (0: its first state)."),
    phase: str | None = typer.Option(None, "--phase", help="With --run: the phase (default: the first)."),
    run_index: int = typer.Option(0, "--run-index", min=0, help="With --run: which run (seed index)."),
    cell: int | None = typer.Option(None, "--cell", min=0, help="With --run: which sweep cell (default: the first)."),
    set_: list[str] = typer.Option([], "--set", help="Override a value: path.to.key=value (repeatable)."),
    out: Path | None = typer.Option(None, "-o", "--out", help="The picture: .svg or .png (default NAME.svg)."),
) -> None:
    """Draw a scenario's module graph (SVG/PNG); with --run, what each module read and emitted at one tick."""
    from animat.cli.common import load, open_run_dir

    if out is not None and out.suffix.lower() not in (".svg", ".png"):
        typer.echo(f"--out: {out} must end in .svg or .png", err=True)
        raise typer.Exit(2)
    if run_dir is not None:
        if set_:
            typer.echo("--set: a run directory's scenario is what was run; --set cannot change it", err=True)
            raise typer.Exit(2)
        _, _, scenario = open_run_dir(run_dir)
    elif file is None:
        typer.echo("give a scenario file (or --run DIR)", err=True)
        raise typer.Exit(2)
    else:
        scenario = load(file, set_, False)
    from animat.explain import NoSuchTick, draw, trace_lines, trace_tick

    trace = None
    if run_dir is not None:
        phases = [p.name for p in scenario.spec.schedule.phases] or ["main"]
        if phase is not None and phase not in phases:
            typer.echo(f"--phase: unknown phase '{phase}' (phases: {', '.join(phases)})", err=True)
            raise typer.Exit(2)
        if run_index >= scenario.spec.runs:
            typer.echo(f"--run-index: {run_index} is not a run (the run has runs 0..{scenario.spec.runs - 1})",
                       err=True)
            raise typer.Exit(2)
        if cell is not None and cell >= max(len(scenario.cells), 1):
            typer.echo(f"--cell: {cell} is not a cell (the run has {len(scenario.cells) or 'no'} sweep cells)",
                       err=True)
            raise typer.Exit(2)
        sc = scenario.cell(scenario.cells[cell or 0]) if scenario.cells else scenario
        try:
            trace = trace_tick(sc, run_index, phase, trial, tick)
        except (NoSuchTick, ValueError) as exc:
            typer.echo(str(exc), err=True)
            raise typer.Exit(2) from None
        if scenario.cells:
            from animat.metrics import where_text

            typer.echo(f"cell {cell or 0}: {where_text(scenario.cells[cell or 0])}")
        for line in trace_lines(trace, sc):
            typer.echo(line)
        scenario = sc
    path = draw(scenario, out or Path(f"{scenario.name}.svg"), trace)
    typer.echo(str(path))
