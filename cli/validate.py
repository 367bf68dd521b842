"""``animat validate FILE``: check any file the other commands take, without running it.

A scenario is validated as ``animat run`` would (and its ``tune:`` section as ``animat tune`` would);
a tuning file (``tune:`` without ``agent:``) as ``animat tune`` reads it, with each variant; a fuzzy
rule file (``rules:`` without ``agent:``) as ``animat fuzzy check`` reads it. The line printed says
which kind of file it was and which command takes it.
"""

from __future__ import annotations

from pathlib import Path

import typer

from animat.cli.common import fail, load, stop

SET_HELP = "Override a value: path.to.key=value (repeatable)."


def file_kind(data: object) -> str:
    """``scenario``, ``tuning`` or ``rules``: what a file's top-level keys say it is."""
    if isinstance(data, dict) and "agent" not in data and "world" not in data:
        if "rules" in data and "tune" not in data:
            return "rules"
        if "tune" in data:
            return "tuning"
    return "scenario"


def validate(
    file: Path = typer.Argument(..., help="A scenario, tuning or fuzzy rule file (YAML)."),
    set_: list[str] = typer.Option([], "--set", help=SET_HELP),
) -> None:
    """Check a scenario (schema, params, wiring, shapes), a tuning file or a rule file without running it."""
    from animat.dsl import ScenarioError
    from animat.dsl.loader import load_file, read_file

    if file.is_dir():
        stop(f"{file}: a directory; validate takes a scenario, a tuning file or a rule file (a run directory is "
             "read by animat report, replay or compare)")
    try:
        doc = load_file(str(file))
    except ScenarioError as exc:
        fail(exc)
    kind = file_kind(doc.data)
    if kind == "rules":
        _rules(file, set_)
        return
    if kind == "tuning":
        plan, subjects = _plan(file, read_file(str(file)), set_)
        names = ", ".join(s.name for s in subjects)
        spec = plan.spec
        typer.echo(f"{file}: ok — tuning file: {len(subjects)} variant{'s' if len(subjects) != 1 else ''} "
                   f"({names}), {spec.settings} settings × {spec.runs} seeds, confirmed on {plan.confirm_runs} runs "
                   f"(run it with animat tune {file})")
        return
    s = load(file, set_, False)
    if isinstance(doc.data, dict) and "tune" in doc.data:
        _plan(file, read_file(str(file)), set_)
    cells = f", {len(s.cells)} sweep cells" if s.cells else ""
    runs = f"{s.spec.runs} run{'s' if s.spec.runs != 1 else ''}"
    mods = f"{len(s.graph.order)} module{'s' if len(s.graph.order) != 1 else ''}"
    typer.echo(f"{file}: ok — {mods} ({', '.join(s.graph.order)}), world {s.spec.world.type}, {runs}{cells}")


def _plan(file: Path, text: str, sets: list[str]):
    from animat.dsl import ScenarioError
    from animat.tune import load_plan

    try:
        return load_plan(str(file), text, sets, [])
    except ScenarioError as exc:
        fail(exc)


def _rules(file: Path, sets: list[str]) -> None:
    from animat.behaviours.fuzzy import RuleError, load_rules

    if sets:
        stop("--set: a rule file takes no overrides (edit the file)")
    try:
        rb = load_rules(str(file))
    except RuleError as exc:
        fail(exc)
    ins, outs = rb.input_names, rb.output_names
    typer.echo(f"{file}: ok — rule file: {len(rb.rules)} rule{'s' if len(rb.rules) != 1 else ''}, inputs "
               f"{', '.join(ins)}, outputs {', '.join(outs)} (animat fuzzy check {file} prints its tables)")
