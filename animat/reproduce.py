"""``animat reproduce``: run the thesis scenarios and print the thesis's number, ours, the verdict."""

from __future__ import annotations

import re
from pathlib import Path

from .dsl import ScenarioError, load_scenario
from .metrics import where_text
from .runs import new_run_dir, run_scenario
from .summary_text import paired_text, rule_text

CHAPTER = re.compile(r"^ch(\d+)_")
# learners of one task drawn on one plot after a chapter is reproduced: (figure, metric, log, files)
COMPARE = {5: ("ch5-learners.png", "trial_steps", True, ("ch5_pole_boxes.yaml", "ch5_pole_gbf.yaml",
                                                        "ch5_pole_mlp.yaml"))}


def thesis_files(folder: Path, chapter: int | None = None) -> list[Path]:
    files = []
    for path in sorted(Path(folder).glob("ch*_*.yaml")):
        m = CHAPTER.match(path.name)
        if m and (chapter is None or int(m.group(1)) == chapter):
            files.append(path)
    return files


def _observed(e: dict) -> str:
    x = e.get("observed")
    if isinstance(x, list):
        xs = e.get("x")
        if xs:
            return ", ".join(f"{a:g}: {b:.3f}" for a, b in zip(xs, x))
        return ", ".join(f"{v:.3g}" for v in x)
    if isinstance(x, float):
        return f"{x:.4g}"
    return "—" if x is None else str(x)


def reproduce_table(folder: Path, chapter: int | None, quick: bool, out: Path, workers: int | None,
                    backend=None) -> int:
    """Run each ``ch*_*.yaml`` (on ``backend``, default the local pool) and print one table; 0 when
    every verdict passes."""
    from rich.console import Console
    from rich.table import Table

    console = Console() if Console().is_terminal else Console(width=160)  # piped: do not wrap to 80
    files = thesis_files(folder, chapter)
    if not files:
        console.print(f"no thesis scenarios (ch*_*.yaml) in {folder}" + (f" for chapter {chapter}" if chapter else ""))
        return 2
    table = Table(title="animat reproduce" + (" --quick" if quick else ""), show_lines=True,
                  caption=("--quick: the short runs of each scenario's quick: block (smoke runs for the tests), "
                           "judged by the weaker claims those blocks state — the full runs are the reproduction")
                  if quick else None)
    for col in ("ch", "scenario", "claim (thesis / paper)", "rule", "ours", "paired Δ per seed (95%)", "verdict"):
        table.add_column(col, overflow="fold")
    failed = 0
    done: dict[str, Path] = {}
    for path in files:
        try:
            scenario = load_scenario(str(path), quick=quick)
        except ScenarioError as exc:
            console.print(str(exc))
            return 2
        console.print(f"[bold]{path.name}[/bold]: {scenario.spec.about}")
        run_dir = new_run_dir(scenario, out)
        source = {"file": str(path), "text": path.read_text(), "sets": [], "quick": quick}
        outcome = run_scenario(scenario, source, run_dir, workers=workers, progress=True, backend=backend)
        if outcome.status == "interrupted":
            console.print(f"interrupted: resume with  animat run --resume {run_dir}")
            return 130
        for f in outcome.summary.get("failures", []):
            console.print(f"  job {f['job']} failed: {f['error']} (traceback in {run_dir / 'summary.json'})")
        for e in outcome.summary["expect"]:
            ok = e["pass"]
            failed += not ok
            rule = rule_text(e)
            if e.get("where"):
                rule += " where " + where_text(e["where"])
            table.add_row(CHAPTER.match(path.name).group(1), scenario.name, e.get("thesis", ""), rule,
                          _observed(e), paired_text(e), "[green]pass[/green]" if ok else "[red]FAIL[/red]")
        console.print(f"  {outcome.path}  ({outcome.elapsed:.1f} s)")
        done[path.name] = outcome.path
    console.print(table)
    for figure in _comparisons(done, Path(out)):
        console.print(f"learners side by side: {figure}")
    return 1 if failed else 0


def _comparisons(done: dict[str, Path], out: Path) -> list[Path]:
    """Draw each chapter's COMPARE figure whose scenarios all ran now."""
    import matplotlib

    matplotlib.use("Agg")
    from .plots.curves import compare_curves, read_metrics_csv

    drawn = []
    for _chapter, (name, metric, log, names) in sorted(COMPARE.items()):
        if all(n in done for n in names):
            series = [(n.removesuffix(".yaml"), read_metrics_csv(done[n])) for n in names]
            compare_curves(series, metric, out / name, log=log)
            drawn.append(out / name)
    return drawn
