"""``animat tune FILE``: search a scenario's (or several variants') params on Optuna with an equal
budget, confirm the best setting on fresh seeds and print the comparison (docs/tuning.md)."""

from __future__ import annotations

from pathlib import Path

import typer


def tune(
    files: list[Path] = typer.Argument(None, metavar="FILE [VARIANT...]",
                                       help="A scenario with tune:, or a file of tune: with variants:."),
    variants: bool = typer.Option(False, "--variants", help="Tune the scenario files given after FILE in its "
                                  "place, each with FILE's tune: (animat tune FILE --variants A.yaml B.yaml)."),
    set_: list[str] = typer.Option([], "--set", help="Override a value of FILE: path.to.key=value (repeatable)."),
    out: Path | None = typer.Option(None, "--out", help="Parent of the tuning run directory (default runs/)."),
    resume: Path | None = typer.Option(None, "--resume", help="Continue an interrupted tuning run directory "
                                       "(--set values add to the saved ones, e.g. --set tune.settings=20)."),
    join: Path | None = typer.Option(None, "--join", help="Evaluate settings of a running tuning run directory "
                                     "beside it (another process on the same study.db); no confirmation."),
    storage: str | None = typer.Option(None, "--storage", help="An Optuna storage URL to share (default: "
                                       "sqlite:///<run dir>/study.db)."),
    workers: int | None = typer.Option(None, "--workers", min=1, help="Settings evaluated at once (and variants "
                                       "confirmed at once); default 1 with --backend local, the Ray cluster's CPUs "
                                       "with --backend ray."),
    backend: str = typer.Option("local", "--backend", help="Where settings' jobs run: local (this process, or "
                                "--workers processes) or ray (docs/scaling.md)."),
    address: str | None = typer.Option(None, "--address", help="With --backend ray: the cluster to join "
                                       "(HOST:PORT from `ray start --head`); default: a local Ray."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No line per setting, no progress bars."),
) -> None:
    """Tune a scenario's params (or compare variants with equal budgets); confirm on fresh seeds."""
    from animat.backends import BackendError, make_backend
    from animat.cli.common import fail as _fail
    from animat.cli.common import stop
    from animat.dsl import ScenarioError
    from animat.rundir import RunDirError
    from animat.tune import TuneDirError, TuneMissing, load_plan, load_source, new_tune_dir, require_optuna
    from animat.tune import tune as run_tune
    from animat.tune.study import StudyError

    try:
        require_optuna()
    except TuneMissing as exc:
        typer.echo(str(exc), err=True)
        raise typer.Exit(2) from None
    files = list(files or [])
    if len(files) > 1 and not variants:
        typer.echo(f"one FILE expected, got {len(files)} (to compare variants: animat tune FILE --variants A B ...)",
                   err=True)
        raise typer.Exit(2)
    if variants and len(files) < 2:
        typer.echo("--variants: give the variant scenario files after FILE", err=True)
        raise typer.Exit(2)
    file, others = (files[0], files[1:]) if files else (None, [])
    if resume is not None and join is not None:
        typer.echo("give --resume DIR or --join DIR, not both", err=True)
        raise typer.Exit(2)
    resume = resume if resume is not None else join
    if resume is not None:
        try:
            source = load_source(resume)
        except TuneDirError as exc:
            stop(str(exc))
        source["sets"] = list(source["sets"]) + list(set_)
    elif file is None:
        typer.echo("give a tuning file (or --resume DIR)", err=True)
        raise typer.Exit(2)
    else:
        try:
            text = file.read_text(encoding="utf-8")
        except OSError as exc:
            typer.echo(f"{file}: cannot read ({exc.strerror})", err=True)
            raise typer.Exit(2) from None
        source = {"file": str(file), "text": text, "sets": set_, "variants": [str(v) for v in others]}
        if storage:
            source["storage"] = storage
    try:
        plan, subjects = load_plan(source["file"], source["text"], source["sets"], source["variants"])
    except ScenarioError as exc:
        _fail(exc)
    try:
        path = resume if resume is not None else new_tune_dir(plan, source["text"], out or Path("runs"))
    except OSError as exc:
        stop(f"{exc.filename or out}: cannot make the tuning run directory ({exc.strerror}); choose another --out")
    if not quiet:
        spec = plan.spec
        typer.echo(f"tuning {', '.join(s.name for s in subjects)}: {spec.settings} settings × {spec.runs} seeds "
                   f"(seed {plan.tune_seed}), confirmed on {plan.confirm_runs} runs of seed {plan.confirm_seed}")
        typer.echo(f"tuning run directory: {path}")
    try:
        engine = make_backend(backend, address, (workers or 1) if backend == "local" else workers)
    except BackendError as exc:
        stop(str(exc))
    try:
        slots = workers or (engine.cpus() if engine.name == "ray" else 1)
        if not quiet and slots > 1:
            typer.echo(f"{slots} settings at once on {engine.name}")
        outcome = run_tune(plan, subjects, source, path, storage=storage, progress=not quiet, echo=typer.echo,
                           join=join is not None, workers=slots, backend=engine,
                           resume=resume is not None and join is None)
    except (BackendError, RunDirError, StudyError) as exc:
        stop(str(exc))
    finally:
        engine.close()
    if outcome.status == "interrupted":
        typer.echo(f"interrupted: resume with  animat tune --resume {path}")
    elif outcome.status == "halted":
        typer.echo(f"tuning stopped: {outcome.why}\nthe settings it stopped were queued again and count toward no "
                   f"budget: make room (or fix the permissions) and continue with  animat tune --resume {path}",
                   err=True)
    elif outcome.status == "failed":
        typer.echo(outcome.why, err=True)
    elif join is not None:
        typer.echo(f"done: every study of {path} has its settings")
    else:
        _print_table(plan, outcome.rows)
        typer.echo(f"results: {path}")
    raise typer.Exit(outcome.exit_code)


def _print_table(plan, rows) -> None:
    from rich.table import Table

    from animat.cli.common import table_console
    from animat.tune.table import setting_text

    spec = plan.spec
    t = Table(title=f"{spec.settings} settings × {spec.runs} seeds each; confirmed on {plan.confirm_runs} fresh "
              f"seeds ({spec.objective.summary} {spec.objective.metric})")
    for col in ("variant", "best setting", "tuned", "confirmed [95% CI]", "paired diff to first [95% CI]"):
        t.add_column(col)
    for r in rows:
        c, d = r.confirmed, r.paired
        t.add_row(r.variant, setting_text(r.setting, r.edges), f"{r.tuned:.4g}",
                  f"{c['mean']:.4g} [{c['ci95'][0]:.4g}, {c['ci95'][1]:.4g}]",
                  "—" if d is None else f"{d['mean']:+.4g} [{d['ci95'][0]:+.4g}, {d['ci95'][1]:+.4g}]")
    table_console().print(t)
    if any(r.edges for r in rows):
        typer.echo("*: at the edge of its search range (within 5%): widen the range and tune again")
