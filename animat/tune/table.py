"""The comparison table: each variant's best setting, its confirmed score with a 95% interval, and the
paired difference to the first variant on the same confirmation seeds."""

from __future__ import annotations

import csv
import io
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from animat.metrics import stats
from animat.rundir import atomic_write

from .confirm import Confirmation
from .outputs import short
from .space import at_edge
from .study import counted
from .subject import Plan, Subject


@dataclass
class Row:
    variant: str
    settings: int
    pruned: int
    seconds: float  # every evaluation's wall time, an interrupted one's part included
    setting: dict[str, Any]
    edges: list[str]
    tuned: float
    confirmed: dict
    paired: dict | None  # stats of (this − first) run by run; None for the first variant


def setting_text(setting: dict[str, Any], edges: list[str]) -> str:
    parts = []
    for p, v in setting.items():
        text = f"{v:.3g}" if isinstance(v, float) else str(v)
        parts.append(f"{short(p)}={text}{'*' if p in edges else ''}")
    return " ".join(parts)


def make_rows(plan: Plan, subjects: list[Subject], studies: list, confirmations: list[Confirmation]) -> list[Row]:
    from optuna.trial import TrialState

    rows = []
    first = confirmations[0].values
    for s, study, c in zip(subjects, studies, confirmations):
        trials = counted(study, plan.spec.settings)
        edges = [p for p, v in c.setting.items() if at_edge(s.space[p], v)]
        paired = None if c is confirmations[0] else stats(np.asarray(c.values) - np.asarray(first))
        rows.append(Row(s.name, len(trials), sum(t.state == TrialState.PRUNED for t in trials),
                        sum(float(t.user_attrs.get("seconds", 0.0)) for t in study.get_trials(deepcopy=False)),
                        c.setting, edges, c.tuned, c.stats, paired))
    return rows


def _ci(m: dict) -> str:
    return f"{m['mean']:.4g} [{m['ci95'][0]:.4g}, {m['ci95'][1]:.4g}]"


def write_table(plan: Plan, rows: list[Row], out: Path) -> None:
    """variants.csv, variants.md and variants.json in the tuning run directory."""
    spec = plan.spec
    head = ["variant", "settings", "pruned", "study_s", "best setting", "tuned", "confirmed mean", "ci95 low",
            "ci95 high", "sd", "paired diff", "diff ci95 low", "diff ci95 high"]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(head)
    for r in rows:
        d = r.paired
        w.writerow([r.variant, r.settings, r.pruned, round(r.seconds, 1), setting_text(r.setting, r.edges),
                    r.tuned, r.confirmed["mean"], *r.confirmed["ci95"], r.confirmed["sd"],
                    *(["", "", ""] if d is None else [d["mean"], *d["ci95"]])])
    atomic_write(out / "variants.csv", buf.getvalue())
    md = [f"Budget: {spec.settings} settings × {spec.runs} tuning seeds (seed {plan.tune_seed}, runs 0–"
          f"{spec.runs - 1}) per variant, {spec.sampler} sampler, pruner {spec.pruner}; objective "
          f"{spec.objective.summary} {spec.objective.metric} ({spec.objective.direction}); confirmed on seed "
          f"{plan.confirm_seed}, runs 0–{plan.confirm_runs - 1}.", "",
          "| variant | settings (pruned) | study time | best setting | tuned | confirmed mean [95% CI] | sd | "
          "paired diff to first [95% CI] |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        diff = "—" if r.paired is None else _ci(r.paired)
        md.append(f"| {r.variant} | {r.settings} ({r.pruned}) | {r.seconds / 60:.1f} min | "
                  f"{setting_text(r.setting, r.edges)} | {r.tuned:.4g} | {_ci(r.confirmed)} | "
                  f"{r.confirmed['sd']:.3g} | {diff} |")
    if any(r.edges for r in rows):
        md += ["", "`*`: the chosen value lies at the edge of its search range (within 5%): widen the range."]
    atomic_write(out / "variants.md", "\n".join(md) + "\n")
    atomic_write(out / "variants.json", json.dumps([r.__dict__ for r in rows], indent=2, default=float))
