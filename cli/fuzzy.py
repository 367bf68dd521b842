"""``animat fuzzy``: check, draw and extract fuzzy rule bases (docs/fuzzy-rules.md).

Exit codes as for the other commands: 0 ok, 2 invalid input (a located problem
per line on stderr, then "N problems found").
"""

from __future__ import annotations

from pathlib import Path

import typer

app = typer.Typer(add_completion=False, no_args_is_help=True, rich_markup_mode=None,
                  help="Fuzzy if-then rules and GBF networks: check a rule file, draw it, read rules from a run.")


def _load(path: Path):
    from animat.behaviours.fuzzy import RuleError, load_rules
    from animat.cli.common import fail

    try:
        return load_rules(str(path))
    except RuleError as exc:
        fail(exc)


def _g(x: float) -> str:
    return f"{x:.4g}"


def _rule_table(rules, title: str, shapes=None):
    from rich.table import Table

    t = Table(title=title)
    t.add_column("#", justify="right")
    for v in rules.inputs:
        t.add_column(v.name)
    for o in rules.output_names:
        t.add_column(f"→ {o}", justify="right")
    t.add_column("weight", justify="right")
    if shapes is not None:
        t.add_column("tilt°", justify="right")
        t.add_column("coupling", justify="right")
    for i, r in enumerate(rules.rules):
        cells = []
        for j, v in enumerate(rules.inputs):
            term = rules.term_of(r, j)
            name = r.conditions.get(v.name, "any")
            cells.append(name if shapes is None and name == "any" else f"{name} ({_g(term.mean)} ± {_g(term.width)})")
        row = [str(i), *cells, *(_g(r.consequents[o]) for o in rules.output_names), _g(r.weight)]
        if shapes is not None:
            row += [f"{shapes[i].tilt_deg:.1f}", f"{shapes[i].coupling:.3f}"]
        t.add_row(*row)
    return t


@app.command()
def check(rules: Path = typer.Argument(..., metavar="RULES", help="A rule file (YAML).")) -> None:
    """Validate a rule file and print its variables and rule table."""
    from rich.table import Table

    from animat.cli.common import table_console

    rb = _load(rules)
    console = table_console()
    t = Table(title="inputs (in the order of the coder's x)")
    for col in ("input", "range", "terms (mean ± width)", "any"):
        t.add_column(col)
    for v in rb.inputs:
        terms = ", ".join(f"{n} {_g(x.mean)} ± {_g(x.width)}" for n, x in v.terms.items())
        t.add_row(v.name, f"[{_g(v.low)}, {_g(v.high)}]", terms, f"{_g(v.any_term.mean)} ± {_g(v.any_width)}")
    console.print(t)
    console.print(_rule_table(rb, "rules (zero-order Sugeno, product t-norm)"))
    ins, outs = rb.input_names, rb.output_names
    typer.echo(f"{rules}: ok — {len(rb.rules)} rule{'s' if len(rb.rules) != 1 else ''}, "
               f"{len(ins)} input{'s' if len(ins) != 1 else ''} ({', '.join(ins)}), "
               f"{len(outs)} output{'s' if len(outs) != 1 else ''} ({', '.join(outs)})")


@app.command()
def plot(
    rules: Path = typer.Argument(..., metavar="RULES", help="A rule file (YAML)."),
    out: Path | None = typer.Option(None, "--out", "-o", help="PNG file to write (default: RULES with .png)."),
    output: list[str] = typer.Option([], "--output", help="Only this output's surface (repeatable)."),
) -> None:
    """Draw the membership functions and the output surface of a rule file."""
    from animat.behaviours.fuzzy.plot import plot_rules
    from animat.dsl.errors import suggest

    rb = _load(rules)
    for name in output:
        if name not in rb.output_names:
            typer.echo(f"--output: unknown output '{name}'{suggest(name, rb.output_names)} "
                       f"(outputs: {', '.join(rb.output_names)})", err=True)
            raise typer.Exit(2)
    path = plot_rules(rb, out or rules.with_suffix(".png"), list(output) or None)
    typer.echo(str(path))


@app.command()
def extract(
    run_dir: Path = typer.Argument(..., metavar="RUN_DIR", help="A run directory."),
    module: str = typer.Option(..., "--module", help="The gbf coder whose units become rules."),
    run: int = typer.Option(0, "--run", min=0, help="Which run (seed) of the batch."),
    cell: int = typer.Option(0, "--cell", min=0, help="Which sweep cell (0 without a sweep)."),
    out: Path | None = typer.Option(None, "--out", "-o",
                                    help="YAML file to write (default: RUN_DIR/fuzzy-MODULE-runR.yaml)."),
) -> None:
    """Print and write the rule base of a trained GBF network, and how far each unit has rotated."""
    import yaml

    from animat.behaviours.fuzzy.extract import ExtractError, extracted_data, from_run
    from animat.cli.common import table_console
    from animat.rundir import atomic_write

    try:
        rb, shapes, meta = from_run(str(run_dir), module, run, cell)
    except ExtractError as exc:
        typer.echo(str(exc), err=True)
        raise typer.Exit(2) from None
    name = f"fuzzy-{module}-run{run}" + (f"-cell{cell}" if "cell_params" in meta else "") + ".yaml"
    path = out or Path(run_dir) / name
    text = yaml.safe_dump(extracted_data(rb, shapes, meta), sort_keys=False, allow_unicode=True,
                          default_flow_style=None, width=120)
    atomic_write(path, text)  # before printing: a closed pipe (| head) must not cost the file
    console = table_console()
    where = f", cell {cell}" if "cell_params" in meta else ""
    console.print(_rule_table(rb, f"{module}: one rule per unit (run {run}{where}, {meta['status']})", shapes))
    typer.echo("tilt°: angle of a field's major axis from the nearest axis; coupling: 1 − |H|/Π H_jj "
               "(0 = axis-aligned: the rule says all of it)")
    typer.echo(f"written: {path}")
