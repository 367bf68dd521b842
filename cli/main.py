"""``animat``: run, validate and inspect scenarios.

Exit codes: 0 ok, 1 an ``expect`` failed or the run failed (a job raised, or a port became NaN/inf),
2 invalid input, 130 interrupted.
Heavy imports (numpy, matplotlib) happen inside the commands so ``--help`` is fast.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import typer

from animat.cli import explain, fuzzy, tune, validate
from animat.cli.common import fail, load, open_run_dir, stop

app = typer.Typer(add_completion=False, no_args_is_help=True, rich_markup_mode=None,
                  help="Modular adaptive agents in YAML: run the experiments of Prescott (1993) and your own.")

app.add_typer(fuzzy.app, name="fuzzy")  # animat fuzzy check | plot | extract (cli/fuzzy.py)
app.command()(explain.explain)  # animat explain FILE [--run DIR --trial K --tick T] (cli/explain.py)
app.command(name="tune")(tune.tune)  # animat tune FILE [--variants A B ...] (cli/tune.py)
app.command(name="validate")(validate.validate)  # animat validate FILE: a scenario, tuning or rule file

SET_HELP = "Override a value: path.to.key=value (repeatable)."
BACKEND_HELP = "Where jobs run: local (processes on this machine) or ray (docs/scaling.md)."
FORMAT_HELP = ("table (for people), json (the run directory, status and summary.json) or csv (one row per cell "
               "and metric): for scripts; json and csv print nothing else on stdout.")
ADDRESS_HELP = "With --backend ray: the cluster to join (HOST:PORT from `ray start --head`); default: a local Ray."


def _version(value: bool) -> None:
    if value:
        from importlib.metadata import version

        typer.echo(f"animat {version('animat')}")
        raise typer.Exit(0)


@app.callback()
def _root(version: bool = typer.Option(False, "--version", is_eager=True, callback=_version,
                                       help="Print the version and exit.")) -> None:
    """Modular adaptive agents in YAML: run the experiments of Prescott (1993) and your own."""


# the helpers every command shares live in cli/common.py (a command module imports them from there)
_fail, _load, _open_run_dir, _stop = fail, load, open_run_dir, stop


def _text(file: Path) -> str:
    from animat.dsl.loader import read_file

    return read_file(str(file))  # already read and validated by _load: it cannot fail here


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


def _backend(name: str, address: str | None, workers: int | None):
    """The backend of ``--backend``/``--address``/``--workers``; exit 2 when it cannot start."""
    from animat.backends import BackendError, make_backend

    try:
        return make_backend(name, address, workers)
    except BackendError as exc:
        _stop(str(exc))


def _execute(scenario, source: dict, out_dir: Path | None, resume: Path | None, workers, batch,
             quiet: bool, figures: bool, backend: str = "local", address: str | None = None,
             fmt: str = "table") -> None:
    from animat.backends import BackendError
    from animat.rundir import RunDir, RunDirError
    from animat.runs import new_run_dir, run_scenario

    if resume is not None:
        try:  # a directory another process is running is refused before anything else is said of it
            RunDir(resume).lock().unlock()
        except RunDirError as exc:
            _stop(str(exc))
    if resume is not None and _finished(resume):
        typer.echo(f"{resume}: already complete; nothing to resume (results: {resume / 'summary.json'})",
                   err=fmt != "table")
        raise typer.Exit(0)
    quiet = quiet or fmt != "table"
    engine = _backend(backend, address, workers)
    try:
        out = resume if resume else new_run_dir(scenario, out_dir or Path("runs"))
        if not quiet:
            typer.echo(f"{scenario.name}: {scenario.spec.about}".rstrip(": "))
            typer.echo(f"run directory: {out}")
        outcome = run_scenario(scenario, source, out, workers=workers, batch=batch, progress=not quiet,
                               figures=figures, backend=engine)
    except (RunDirError, BackendError) as exc:
        _stop(str(exc))
    finally:
        engine.close()
    from animat.cli.closing import closing_text, machine_text

    if fmt == "table":
        closing_text(outcome, quiet)
    else:
        typer.echo(machine_text(outcome, fmt), nl=False)
    _failures(outcome)
    raise typer.Exit(outcome.exit_code)


def _check_format(fmt: str) -> None:
    if fmt not in ("table", "json", "csv"):
        typer.echo(f"--format: expected table, json or csv, got {fmt!r}", err=True)
        raise typer.Exit(2)


def _failures(outcome) -> None:
    """Each job that raised, on stderr: its cell, the module it came from, the error."""
    s = outcome.summary
    for f in s.get("failures", []):
        where = f" in module '{f['module']}' ({f['type']})" if f.get("module") else ""
        cell = f" (cell {f['cell']})" if s["cells"] else ""
        if f.get("error", "").startswith("CapacityError: "):  # a capacity param too small: the message says enough
            typer.echo(f"job {f['job']}{cell} failed: {f['error'][len('CapacityError: '):]}", err=True)
            continue
        typer.echo(f"job {f['job']}{cell} failed{where}: {f['error']} — traceback in {outcome.path}/summary.json",
                   err=True)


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
    backend: str = typer.Option("local", "--backend", help=BACKEND_HELP),
    address: str | None = typer.Option(None, "--address", help=ADDRESS_HELP),
    quick: bool = typer.Option(False, "--quick", help="Apply the scenario's quick: overrides."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar or metrics table: print the run "
                               "directory (and the expect verdicts)."),
    no_figures: bool = typer.Option(False, "--no-figures", help="Skip drawing figures."),
    fmt: str = typer.Option("table", "--format", help=FORMAT_HELP),
    view: bool = typer.Option(False, "--view", help="Watch run 0 of an arena scenario live in a pygame window "
                              "(the 'view' extra); writes nothing."),
) -> None:
    """Run a scenario: metrics, figures, summary and expect verdicts into a run directory."""
    _check_format(fmt)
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
        _execute(scenario, source, None, resume, workers, source.get("batch") or batch, quiet, not no_figures,
                 backend, address, fmt)
    if file is None:
        typer.echo("give a scenario file (or --resume DIR)", err=True)
        raise typer.Exit(2)
    scenario = _load(file, set_, quick, quiet)
    source = {"file": str(file), "text": _text(file), "sets": set_, "quick": quick}
    _execute(scenario, source, out, None, workers, batch, quiet, not no_figures, backend, address, fmt)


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
    colour: str | None = typer.Option(None, "--colour", help="A recorded integer port (e.g. choose.winner): "
                                      "colour the path by its value."),
    labels: str | None = typer.Option(None, "--labels", help="Comma-separated names of the --colour values "
                                      "0, 1, … (e.g. none,frames,routes,homing)."),
    estimate: str | None = typer.Option(None, "--estimate", help="A recorded (2,) point in the robot's frame "
                                        "(e.g. choose.goal): drawn as a red × where it puts the goal."),
    when: str | None = typer.Option(None, "--when", help="PORT=VALUE: colour only the steps where the recorded "
                                    "PORT has VALUE (e.g. by_arbiter.winner=3: the goal taxis drives)."),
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
    if "trajectories" not in scenario.world_cls.capabilities:
        typer.echo(f"{run_dir}: replay draws a world with the capability 'trajectories' (the arena); this run's "
                   f"world is '{scenario.world_cls.type_name}'", err=True)
        raise typer.Exit(2)
    phases = [p.name for p in scenario.spec.schedule.phases] or ["main"]
    if phase is not None and phase not in phases:
        typer.echo(f"--phase: unknown phase '{phase}' (phases: {', '.join(phases)})", err=True)
        raise typer.Exit(2)
    if cell is not None and cell >= max(len(scenario.cells), 1):
        typer.echo(f"--cell: {cell} is not a cell (the run has {len(scenario.cells) or 'no'} sweep cells)", err=True)
        raise typer.Exit(2)
    gate = None
    if when is not None:
        port, sep, value = when.partition("=")
        try:
            gate = (port, int(value))
        except ValueError:
            gate = None
        if not sep or gate is None:
            typer.echo(f"--when: expected PORT=INTEGER (e.g. by_arbiter.winner=3), got {when!r}", err=True)
            raise typer.Exit(2)
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    bar = Progress(TextColumn(f"{out.name}"), BarColumn(), MofNCompleteColumn(), TextColumn("frames  ETA"),
                   TimeRemainingColumn(), console=Console(stderr=True), transient=True)
    task = None

    def advance(frame: int, frames: int) -> None:
        nonlocal task
        if task is None:
            task = bar.add_task("replay", total=frames)
        bar.update(task, completed=frame + 1)

    try:
        with bar:
            frames = render(scenario, probes, out, trial - 1, run=run, phase=phase, cell=cell, fps=fps, every=every,
                            progress=advance, colour=colour, estimate=estimate,
                            labels=labels.split(",") if labels else None, colour_when=gate)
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
    backend: str = typer.Option("local", "--backend", help=BACKEND_HELP),
    address: str | None = typer.Option(None, "--address", help=ADDRESS_HELP),
    quick: bool = typer.Option(False, "--quick"),
    quiet: bool = typer.Option(False, "--quiet", "-q"),
    no_figures: bool = typer.Option(False, "--no-figures"),
    fmt: str = typer.Option("table", "--format", help=FORMAT_HELP),
) -> None:
    """Run a grid of cells (the scenario's sweep: plus --grid), each with its seeds."""
    _check_format(fmt)
    sets = list(set_) + _grid_sets(grid)
    scenario = _load(file, sets, quick, quiet)
    source = {"file": str(file), "text": _text(file), "sets": sets, "quick": quick}
    _execute(scenario, source, out, None, workers, batch, quiet, not no_figures, backend, address, fmt)


@app.command()
def modules() -> None:
    """List the registered module and world types."""
    from animat.registry import MODULES, WORLDS

    width = shutil.get_terminal_size((100, 24)).columns
    for title, table in (("worlds", WORLDS.available()), ("modules", MODULES.available())):
        typer.echo(f"{title}:")
        for name, cls in sorted(table.items()):
            typer.echo(f"  {name:<18} {_summary_line(cls.__doc__, width - 21)}")


def _summary_line(doc: str | None, width: int) -> str:
    """A docstring's first paragraph on one line, shortened at a space (never inside a word, nor after
    the hyphen of a compound) to ``width``."""
    para = " ".join((doc or "").strip().split("\n\n")[0].split())
    width = max(width, 30)
    if len(para) <= width:
        return para
    out = ""
    for word in para.split(" "):
        if len(out) + len(word) + 1 + 2 > width:
            break
        out = f"{out} {word}" if out else word
    return out + " …"


@app.command()
def describe(type_name: str = typer.Argument(..., metavar="TYPE")) -> None:
    """Show a module's or world's params and ports."""
    from animat.dsl.errors import suggest
    from animat.registry import MODULES, WORLDS, RegistryError

    table = MODULES if type_name in MODULES else WORLDS
    if type_name not in table:
        typer.echo(f"unknown type '{type_name}'{suggest(type_name, [*MODULES, *WORLDS])}", err=True)
        raise typer.Exit(2)
    try:
        cls = table[type_name]
    except RegistryError as exc:
        typer.echo(str(exc), err=True)
        raise typer.Exit(2) from None
    typer.echo(f"{type_name} — {(cls.__doc__ or '').strip().splitlines()[0] if cls.__doc__ else ''}")
    typer.echo("params:")
    for name, f in cls.Params.model_fields.items():
        default = "required" if f.is_required() else f"default {yaml_value(f.get_default(call_default_factory=True))}"
        typer.echo(f"  {name:<16} {default:<22} {f.description or ''}")
    for title, ports in (("inputs" if type_name in MODULES else "commands", cls.inputs), ("outputs", cls.outputs)):
        typer.echo(f"{title}:")
        for name, p in ports.items():
            opt = " (optional)" if getattr(p, "optional", False) else ""
            typer.echo(f"  {name:<16} shape {tuple(p.shape)!s:<10} {p.doc}{opt}")


def yaml_value(v) -> str:
    """A param's default as it would be written in a scenario file (YAML flow: ``{cart: 0.0, pole: 0.0}``,
    ``true``, ``null``, ``sigmoid``), not as a Python repr."""
    import yaml
    from pydantic import BaseModel

    if isinstance(v, BaseModel):
        v = v.model_dump(mode="json", exclude_none=True)
    text = yaml.safe_dump(v, default_flow_style=True, allow_unicode=True, width=10_000, sort_keys=False).strip()
    return text.removesuffix("\n...").removesuffix("...").strip()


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
    except ValueError as exc:  # a damaged summary.json (not JSON, not UTF-8, or values of the wrong type)
        typer.echo(str(exc) if str(exc).startswith(str(run_dir)) else f"{run_dir}/summary.json: {exc}", err=True)
        raise typer.Exit(2) from None
    typer.echo(str(path))


@app.command()
def reproduce(
    chapter: int | None = typer.Option(None, "--chapter", help="Only this chapter's scenarios."),
    quick: bool = typer.Option(False, "--quick", help="Short versions (the scenarios' quick: overrides)."),
    scenarios_dir: Path = typer.Option(Path("scenarios"), "--scenarios", help="Where the ch*_*.yaml files are."),
    out: Path = typer.Option(Path("runs"), "--out"),
    workers: int | None = typer.Option(None, "--workers", min=1),
    backend: str = typer.Option("local", "--backend", help=BACKEND_HELP),
    address: str | None = typer.Option(None, "--address", help=ADDRESS_HELP),
) -> None:
    """Run the thesis scenarios and print the thesis's number, ours, and the verdict."""
    from animat.backends import BackendError
    from animat.reproduce import reproduce_table

    engine = _backend(backend, address, workers)
    try:
        code = reproduce_table(scenarios_dir, chapter, quick, out, workers, backend=engine)
    except BackendError as exc:
        _stop(str(exc))
    finally:
        engine.close()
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
    fmt: str = typer.Option("table", "--format", help="table, or for scripts json ({figure, labels, paired, "
                            "note}) or csv (one row per metric and run): nothing else on stdout."),
) -> None:
    """Draw one learning curve per run directory on one plot, and print each metric's paired
    difference per seed (every later DIR against the first) with its 95% interval."""
    import json

    _check_format(fmt)

    import matplotlib

    matplotlib.use("Agg")
    from animat.compare import check_summary, run_labels
    from animat.plots.curves import compare_curves, read_metrics_csv

    if label and len(label) != len(run_dirs):
        typer.echo(f"--label: {len(run_dirs)} labels expected (one per DIR), got {len(label)}", err=True)
        raise typer.Exit(2)
    tables, summaries = [], []
    for d in run_dirs:
        try:
            summary = json.loads((d / "summary.json").read_text())
            check_summary(summary)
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
    if fmt == "table":
        _paired_text(names, summaries)
        typer.echo(str(out))
    else:
        from animat.cli.closing import paired_machine_text

        typer.echo(paired_machine_text(names, summaries, out, fmt), nl=False)


def _paired_text(names: list[str], summaries: list[dict]) -> None:
    from rich.table import Table

    from animat.cli.common import table_console
    from animat.compare import paired_table
    from animat.summary_text import interval_text, num

    console = table_console()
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
