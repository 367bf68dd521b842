"""``animat``: run, validate and inspect scenarios.

Exit codes: 0 ok, 1 an ``expect`` failed, 2 invalid input, 130 interrupted.
Heavy imports (numpy, matplotlib) happen inside the commands so ``--help`` is fast.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import typer

from animat.cli import explain, fuzzy

app = typer.Typer(add_completion=False, no_args_is_help=True, rich_markup_mode=None,
                  help="Modular adaptive agents in YAML: run the experiments of Prescott (1993) and your own.")

app.add_typer(fuzzy.app, name="fuzzy")  # animat fuzzy check | plot | extract (cli/fuzzy.py)
app.command()(explain.explain)  # animat explain FILE [--run DIR --trial K --tick T] (cli/explain.py)

SET_HELP = "Override a value: path.to.key=value (repeatable)."


def _version(value: bool) -> None:
    if value:
        from importlib.metadata import version

        typer.echo(f"animat {version('animat')}")
        raise typer.Exit(0)


@app.callback()
def _root(version: bool = typer.Option(False, "--version", is_eager=True, callback=_version,
                                       help="Print the version and exit.")) -> None:
    """Modular adaptive agents in YAML: run the experiments of Prescott (1993) and your own."""


def _fail(exc) -> None:
    """Print located problems to stderr and exit 2 (no traceback)."""
    typer.echo(str(exc), err=True)
    n = len(getattr(exc, "problems", [])) or 1
    typer.echo(f"{n} problem{'s' if n != 1 else ''} found", err=True)
    raise typer.Exit(2)


def _load(file: Path, sets: list[str], quick: bool):
    from animat.dsl import ScenarioError, load_scenario

    try:
        return load_scenario(str(file), sets or [], quick=quick)
    except ScenarioError as exc:
        _fail(exc)


def _text(file: Path) -> str:
    from animat.dsl.loader import read_file

    return read_file(str(file))  # already read and validated by _load: it cannot fail here


def _open_run_dir(path: Path, what: str = "a run directory"):
    """(RunDir, source, scenario) of an existing run directory; every way it can be wrong is exit 2."""
    from animat.dsl import ScenarioError
    from animat.rundir import RunDir, RunDirError

    rd = RunDir(path)
    try:
        source = rd.source()
        return rd, source, rd.scenario(source)
    except OSError as exc:
        _stop(f"{path}: not {what} ({exc.strerror}: {exc.filename})")
    except RunDirError as exc:
        _stop(str(exc))
    except ScenarioError as exc:
        _fail(exc)


def _stop(message: str) -> None:
    """A problem with a file or directory that is not a scenario's: the message, exit 2."""
    typer.echo(message, err=True)
    raise typer.Exit(2)


def _grid_sets(grid: list[str]) -> list[str]:
    """``--grid path=v1,v2`` becomes ``--set sweep.path=[v1, v2]``."""
    out = []
    for g in grid:
        key, _, vals = g.partition("=")
        if not vals:
            from animat.dsl.errors import Problem, ScenarioError

            _fail(ScenarioError([Problem("--grid", 1, 1, g, "expected path=v1,v2,...")]))
        out.append(f"sweep.{key}=[{vals}]")
    return out


def _execute(scenario, source: dict, out_dir: Path | None, resume: Path | None, workers, batch,
             quiet: bool, figures: bool) -> None:
    from animat.rundir import RunDir, RunDirError
    from animat.runs import new_run_dir, run_scenario

    if resume is not None:
        try:  # a directory another process is running is refused before anything else is said of it
            RunDir(resume).lock().unlock()
        except RunDirError as exc:
            _stop(str(exc))
    if resume is not None and _finished(resume):
        typer.echo(f"{resume}: already complete; nothing to resume (results: {resume / 'summary.json'})")
        raise typer.Exit(0)
    try:
        out = resume if resume else new_run_dir(scenario, out_dir or Path("runs"))
        if not quiet:
            typer.echo(f"{scenario.name}: {scenario.spec.about}".rstrip(": "))
            typer.echo(f"run directory: {out}")
        outcome = run_scenario(scenario, source, out, workers=workers, batch=batch, progress=not quiet,
                               figures=figures)
    except RunDirError as exc:
        _stop(str(exc))
    from animat.cli.closing import closing_text

    closing_text(outcome, quiet)
    raise typer.Exit(outcome.exit_code)


def _finished(run_dir: Path) -> bool:
    """A run directory whose summary says it is complete (every job's part written)."""
    import json

    try:
        return json.loads((run_dir / "summary.json").read_text()).get("status") == "complete"
    except (OSError, ValueError, AttributeError):
        return False


def _resume_conflicts(file, sets, quick, out, batch, recorded_batch) -> list[str]:
    """What ``--resume`` cannot honour: it continues the checkpoints of the scenario as it was started."""
    why = []
    if file is not None:
        why.append(f"a scenario file ({file}): the run directory holds its own scenario")
    if sets:
        why.append(f"--set {' '.join(sets)}: the checkpoints hold the state of the scenario as it was run")
    if quick:
        why.append("--quick: whether the run is quick was fixed when it started")
    if out is not None:
        why.append("--out: the results go into the run directory being resumed")
    if batch is not None and batch != recorded_batch:
        why.append(f"--batch {batch}: the jobs were planned with --batch {recorded_batch or 'all runs'}")
    return why


@app.command()
def run(
    file: Path | None = typer.Argument(None, help="Scenario YAML file."),
    set_: list[str] = typer.Option([], "--set", help=SET_HELP),
    out: Path | None = typer.Option(None, "--out", help="Parent of the run directory (default runs/)."),
    resume: Path | None = typer.Option(None, "--resume", help="Continue an interrupted run directory (as it was "
                                       "started: no FILE, --set, --quick or --out)."),
    workers: int | None = typer.Option(None, "--workers", min=1, help="Worker processes for sweeps."),
    batch: int | None = typer.Option(None, "--batch", min=1, help="Runs per batch (default: all)."),
    quick: bool = typer.Option(False, "--quick", help="Apply the scenario's quick: overrides."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar or metrics table: print the run "
                               "directory (and the expect verdicts)."),
    no_figures: bool = typer.Option(False, "--no-figures", help="Skip drawing figures."),
    view: bool = typer.Option(False, "--view", help="Watch run 0 of an arena scenario live in a pygame window "
                              "(the 'view' extra); writes nothing."),
) -> None:
    """Run a scenario: metrics, figures, summary and expect verdicts into a run directory."""
    if view:
        _view(file, set_, quick)
    if resume is not None:
        _, source, scenario = _open_run_dir(resume)
        why = _resume_conflicts(file, set_, quick, out, batch, source.get("batch"))
        if why:
            for w in why:
                typer.echo(f"--resume cannot honour {w}", err=True)
            typer.echo("--resume continues a run as it was started (it honours --workers, --quiet and "
                       "--no-figures); to change the scenario, start a new run", err=True)
            raise typer.Exit(2)
        _execute(scenario, source, None, resume, workers, source.get("batch") or batch, quiet, not no_figures)
    if file is None:
        typer.echo("give a scenario file (or --resume DIR)", err=True)
        raise typer.Exit(2)
    scenario = _load(file, set_, quick)
    source = {"file": str(file), "text": _text(file), "sets": set_, "quick": quick}
    _execute(scenario, source, out, None, workers, batch, quiet, not no_figures)


def _view(file: Path | None, sets: list[str], quick: bool) -> None:
    from animat.plots.live import ViewerMissing, view_scenario

    if file is None:
        typer.echo("give a scenario file to view", err=True)
        raise typer.Exit(2)
    scenario = _load(file, sets, quick)
    try:
        view_scenario(scenario)
    except (ViewerMissing, ValueError) as exc:
        typer.echo(str(exc), err=True)
        raise typer.Exit(2) from None
    raise typer.Exit(0)


@app.command()
def replay(
    run_dir: Path = typer.Argument(..., metavar="RUN_DIR", help="A run directory with recorded world.pose."),
    trial: int = typer.Option(1, "--trial", min=1, help="Trial number within the phase (1-based)."),
    out: Path = typer.Option(..., "-o", "--out", help="Output file: .gif (Pillow) or .mp4 (ffmpeg)."),
    run: int = typer.Option(0, "--run", min=0, help="Which run."),
    phase: str | None = typer.Option(None, "--phase", help="Which phase (default: the first)."),
    cell: int | None = typer.Option(None, "--cell", min=0, help="Which sweep cell (default: the first)."),
    fps: int = typer.Option(20, "--fps", min=1, help="Frames per second."),
    every: int = typer.Option(1, "--every", min=1, help="Draw every N-th recorded step."),
) -> None:
    """Render a recorded arena trial as an animation, headless (matplotlib)."""
    from animat.plots.arena import replay as render
    from animat.rundir import RunDirError, load_npz

    rd, source, scenario = _open_run_dir(run_dir, "a run directory with probes.npz")
    try:
        probes = load_npz(rd.probes_npz)
    except OSError as exc:
        _stop(f"{run_dir}: not a run directory with probes.npz ({exc.strerror})")
    except RunDirError as exc:
        _stop(str(exc))
    if scenario.world_cls.type_name != "arena":
        typer.echo(f"{run_dir}: replay draws an arena world; this run's world is "
                   f"'{scenario.world_cls.type_name}'", err=True)
        raise typer.Exit(2)
    phases = [p.name for p in scenario.spec.schedule.phases] or ["main"]
    if phase is not None and phase not in phases:
        typer.echo(f"--phase: unknown phase '{phase}' (phases: {', '.join(phases)})", err=True)
        raise typer.Exit(2)
    if cell is not None and cell >= max(len(scenario.cells), 1):
        typer.echo(f"--cell: {cell} is not a cell (the run has {len(scenario.cells) or 'no'} sweep cells)", err=True)
        raise typer.Exit(2)
    try:
        frames = render(scenario, probes, out, trial - 1, run=run, phase=phase, cell=cell, fps=fps, every=every)
    except ValueError as exc:
        typer.echo(str(exc), err=True)
        raise typer.Exit(2) from None
    typer.echo(f"{out}: {frames} frames")


@app.command()
def sweep(
    file: Path = typer.Argument(..., help="Scenario YAML file."),
    grid: list[str] = typer.Option([], "--grid", help="path=v1,v2,... (repeatable; adds to sweep:)."),
    set_: list[str] = typer.Option([], "--set", help=SET_HELP),
    out: Path | None = typer.Option(None, "--out"),
    workers: int | None = typer.Option(None, "--workers", min=1, help="Worker processes (default: cores)."),
    batch: int | None = typer.Option(None, "--batch", min=1),
    quick: bool = typer.Option(False, "--quick"),
    quiet: bool = typer.Option(False, "--quiet", "-q"),
    no_figures: bool = typer.Option(False, "--no-figures"),
) -> None:
    """Run a grid of cells (the scenario's sweep: plus --grid), each with its seeds."""
    sets = list(set_) + _grid_sets(grid)
    scenario = _load(file, sets, quick)
    source = {"file": str(file), "text": _text(file), "sets": sets, "quick": quick}
    _execute(scenario, source, out, None, workers, batch, quiet, not no_figures)


@app.command()
def validate(
    file: Path = typer.Argument(..., help="Scenario YAML file."),
    set_: list[str] = typer.Option([], "--set", help=SET_HELP),
) -> None:
    """Check a scenario (schema, params, wiring, shapes) without running it."""
    s = _load(file, set_, False)
    cells = f", {len(s.cells)} sweep cells" if s.cells else ""
    runs = f"{s.spec.runs} run{'s' if s.spec.runs != 1 else ''}"
    mods = f"{len(s.graph.order)} module{'s' if len(s.graph.order) != 1 else ''}"
    typer.echo(f"{file}: ok — {mods} ({', '.join(s.graph.order)}), "
               f"world {s.spec.world.type}, {runs}{cells}")


@app.command()
def modules() -> None:
    """List the registered module and world types."""
    from animat.module import MODULES, WORLDS, load_builtins

    load_builtins()
    width = shutil.get_terminal_size((100, 24)).columns
    for title, table in (("worlds", WORLDS), ("modules", MODULES)):
        typer.echo(f"{title}:")
        for name, cls in sorted(table.items()):
            typer.echo(f"  {name:<18} {_summary_line(cls.__doc__, width - 21)}")


def _summary_line(doc: str | None, width: int) -> str:
    """A docstring's first paragraph on one line, shortened at a word (never mid-word) to ``width``."""
    import textwrap

    para = " ".join(" ".join((doc or "").strip().split("\n\n")[0].split()).split())
    return textwrap.shorten(para, width=max(width, 30), placeholder=" …")


@app.command()
def describe(type_name: str = typer.Argument(..., metavar="TYPE")) -> None:
    """Show a module's or world's params and ports."""
    from animat.dsl.errors import suggest
    from animat.module import MODULES, WORLDS, load_builtins

    load_builtins()
    cls = MODULES.get(type_name) or WORLDS.get(type_name)
    if cls is None:
        typer.echo(f"unknown type '{type_name}'{suggest(type_name, [*MODULES, *WORLDS])}", err=True)
        raise typer.Exit(2)
    typer.echo(f"{type_name} — {(cls.__doc__ or '').strip().splitlines()[0] if cls.__doc__ else ''}")
    typer.echo("params:")
    for name, f in cls.Params.model_fields.items():
        default = "required" if f.is_required() else f"default {f.get_default(call_default_factory=True)!r}"
        typer.echo(f"  {name:<16} {default:<22} {f.description or ''}")
    for title, ports in (("inputs" if type_name in MODULES else "commands", cls.inputs), ("outputs", cls.outputs)):
        typer.echo(f"{title}:")
        for name, p in ports.items():
            opt = " (optional)" if getattr(p, "optional", False) else ""
            typer.echo(f"  {name:<16} shape {tuple(p.shape)!s:<10} {p.doc}{opt}")


@app.command()
def schema(out: Path | None = typer.Option(None, "--out", help="Write to a file instead of stdout.")) -> None:
    """Export the scenario language (with every module's params) as JSON Schema."""
    import json

    from animat.schema_export import scenario_json_schema

    text = json.dumps(scenario_json_schema(), indent=2)
    if out:
        out.write_text(text)
    else:
        typer.echo(text)


@app.command()
def report(run_dir: Path = typer.Argument(..., metavar="DIR", help="A run directory.")) -> None:
    """Write DIR/report.html: scenario, metrics, verdicts and figures on one page."""
    from animat.report import write_report

    try:
        path = write_report(run_dir)
    except FileNotFoundError as exc:
        typer.echo(f"{run_dir}: not a run directory ({exc})", err=True)
        raise typer.Exit(2) from None
    typer.echo(str(path))


@app.command()
def reproduce(
    chapter: int | None = typer.Option(None, "--chapter", help="Only this chapter's scenarios."),
    quick: bool = typer.Option(False, "--quick", help="Short versions (the scenarios' quick: overrides)."),
    scenarios_dir: Path = typer.Option(Path("scenarios"), "--scenarios", help="Where the ch*_*.yaml files are."),
    out: Path = typer.Option(Path("runs"), "--out"),
    workers: int | None = typer.Option(None, "--workers", min=1),
) -> None:
    """Run the thesis scenarios and print the thesis's number, ours, and the verdict."""
    from animat.reproduce import reproduce_table

    code = reproduce_table(scenarios_dir, chapter, quick, out, workers)
    raise typer.Exit(code)


@app.command()
def compare(
    run_dirs: list[Path] = typer.Argument(..., metavar="DIR...", help="Run directories to draw on one plot."),
    metric: str = typer.Option("trial_steps", "--metric", help="A per-trial column of metrics.csv."),
    log: bool = typer.Option(False, "--log", help="A logarithmic y axis (balance times)."),
    out: Path = typer.Option(Path("compare.png"), "-o", "--out", help="The figure file (PNG)."),
    label: list[str] = typer.Option([], "--label", help="A legend label per DIR (default: the scenario name, and "
                                    "what differs where two share it)."),
    phase: str | None = typer.Option(None, "--phase", help="Only trials of this phase."),
) -> None:
    """Draw one learning curve per run directory on one plot, and print each metric's paired
    difference per seed (every later DIR against the first) with its 95% interval."""
    import json

    import matplotlib

    matplotlib.use("Agg")
    from animat.compare import run_labels
    from animat.plots.curves import compare_curves, read_metrics_csv

    if label and len(label) != len(run_dirs):
        typer.echo(f"--label: {len(run_dirs)} labels expected (one per DIR), got {len(label)}", err=True)
        raise typer.Exit(2)
    tables, summaries = [], []
    for d in run_dirs:
        try:
            summary = json.loads((d / "summary.json").read_text())
            if not isinstance(summary, dict) or "scenario" not in summary:
                raise ValueError("summary.json names no scenario")
            summaries.append(summary)
            tables.append(read_metrics_csv(d))
        except (OSError, ValueError, KeyError, TypeError) as exc:
            typer.echo(f"{d}: not a finished run directory ({exc})", err=True)
            raise typer.Exit(2) from None
    names = label or run_labels(run_dirs, [s["scenario"] for s in summaries])
    try:
        compare_curves(list(zip(names, tables)), metric, out, log=log, phase=phase)
    except KeyError as exc:
        typer.echo(str(exc.args[0]), err=True)
        raise typer.Exit(2) from None
    _paired_text(names, summaries)
    typer.echo(str(out))


def _paired_text(names: list[str], summaries: list[dict]) -> None:
    from rich.console import Console
    from rich.table import Table

    from animat.compare import paired_table
    from animat.summary_text import interval_text, num

    console = Console(soft_wrap=True)
    sweeps = [n for n, s in zip(names, summaries) if s.get("cells")]
    if sweeps:
        console.print(f"paired differences: {', '.join(sweeps)} {'is a sweep' if len(sweeps) == 1 else 'are sweeps'}"
                      " (compare them within the run: its expect ratio claims give paired differences)")
        return
    rows, note = paired_table(summaries)
    if not rows:
        return
    t = Table(title=f"paired by seed: each run against {names[0]}" if note is None else "means (not paired)")
    for col in ("metric", "run", names[0], "run's mean", *(["Δ per seed (run − first)", "95% interval", "n"]
                                                           if note is None else [])):
        t.add_column(col)
    for r in rows:
        cells = [r["metric"], names[r["versus"]], num(r["mean_a"]), num(r["mean_b"])]
        if r["paired"] is not None:
            p = r["paired"]
            cells += [num(p["mean"]), interval_text(p), str(p["n"])]
        t.add_row(*cells)
    console.print(t)
    if note:
        console.print(note)


def main() -> None:
    try:
        app()  # usage errors and exits are handled by typer; anything else is a bug
    except KeyboardInterrupt:  # outside a run (e.g. while loading)
        sys.exit(130)
    except Exception:
        import traceback

        traceback.print_exc()
        typer.echo("animat: internal error (a bug, not your scenario): exit 3", err=True)
        sys.exit(3)


if __name__ == "__main__":
    main()
