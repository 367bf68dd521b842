"""What a study leaves in its directory: trials.csv, best.yaml and the figures (matplotlib)."""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path
from typing import Any

import yaml

from animat.rundir import atomic_write

from .subject import Plan, Subject


def short(path: str) -> str:
    """A param path without the ``agent.modules.`` in front: ``critic.lr``, ``code.init.width``."""
    return path.removeprefix("agent.modules.")


def write_trials(study, subject: Subject, path: Path) -> None:
    """Every setting: its number, state, objective (a pruned one's last intermediate value), the
    tuning packs it ran, its wall time, the error of a failed job of it, and its params."""
    params = list(subject.space)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["number", "state", "value", "packs", "seconds", "error", *params])
    for t in study.get_trials(deepcopy=False):
        if t.user_attrs.get("host") is None and t.state.name == "WAITING":
            continue
        value = t.value if t.value is not None else t.user_attrs.get("partial")
        w.writerow([t.number, t.state.name.lower(), "" if value is None else repr(float(value)),
                    t.user_attrs.get("packs", ""), t.user_attrs.get("seconds", ""), t.user_attrs.get("error", ""),
                    *[t.params.get(p, "") for p in params]])
    atomic_write(path, buf.getvalue())


def write_best(plan: Plan, subject: Subject, setting: dict[str, Any], path: Path) -> str:
    """best.yaml: the scenario with the best setting written in, seeded as the confirmation is."""
    data = subject.best_data(setting, plan.confirm_seed, plan.confirm_runs)
    head = (f"# {subject.name} with the best of {plan.spec.settings} settings tuned by animat tune on seed "
            f"{plan.tune_seed} (runs 0-{plan.spec.runs - 1});\n# confirmed on seed {plan.confirm_seed} "
            f"(runs 0-{plan.confirm_runs - 1}): animat run this file to run the confirmation again.\n")
    text = head + yaml.safe_dump(data, sort_keys=False, allow_unicode=True)
    atomic_write(path, text)
    return text


def draw_figures(study, subject: Subject, directions: str, out: Path) -> list[str]:
    """objective.png (each setting's objective in order, best so far), slices.png (the objective
    against each param), importances.png (Optuna's fANOVA importances); returns the files drawn."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from optuna.trial import TrialState

    out.mkdir(parents=True, exist_ok=True)
    trials = study.get_trials(deepcopy=False, states=(TrialState.COMPLETE, TrialState.PRUNED))
    complete = [t for t in trials if t.state == TrialState.COMPLETE]
    if not complete:
        return []
    files = []
    better = max if directions == "maximize" else min
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot([t.number for t in complete], [t.value for t in complete], "o", ms=4, label="setting")
    pruned = [t for t in trials if t.state == TrialState.PRUNED and t.user_attrs.get("partial") is not None]
    if pruned:
        ax.plot([t.number for t in pruned], [t.user_attrs["partial"] for t in pruned], "x", ms=4, color="grey",
                label="pruned (partial)")
    best, run = [], None
    for t in complete:
        run = t.value if run is None else better(run, t.value)
        best.append(run)
    ax.step([t.number for t in complete], best, where="post", color="C3", label="best so far")
    ax.set_xlabel("setting (trial number)")
    ax.set_ylabel(subject_objective_label(study))
    ax.set_title(f"{subject.name}: objective over settings")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "objective.png", dpi=110)
    plt.close(fig)
    files.append("objective.png")

    params = list(subject.space)
    cols = min(3, len(params))
    rows = math.ceil(len(params) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.6 * rows), squeeze=False)
    for ax, p in zip(axes.flat, params):
        r = subject.space[p]
        xs = [t.params[p] for t in complete]
        if r.kind == "choice":
            labels = [str(c) for c in r.choice]
            xs = [labels.index(str(x)) for x in xs]
            ax.set_xticks(range(len(labels)), labels)
        ax.scatter(xs, [t.value for t in complete], c=[t.number for t in complete], cmap="viridis", s=12)
        if r.kind == "log":
            from matplotlib.ticker import NullFormatter

            ax.set_xscale("log")
            ax.xaxis.set_minor_formatter(NullFormatter())  # short log ranges would label every minor tick
        if r.kind != "choice":
            ax.set_xlim(*r.bounds)
        ax.set_title(short(p), fontsize=9)
    for ax in list(axes.flat)[len(params):]:
        ax.axis("off")
    fig.suptitle(f"{subject.name}: objective against each param (colour: trial number)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out / "slices.png", dpi=110)
    plt.close(fig)
    files.append("slices.png")

    if len(complete) >= 2 and len(params) >= 1:
        import optuna

        try:
            imp = optuna.importance.get_param_importances(study)
        except (RuntimeError, ValueError):  # e.g. every setting scored the same
            imp = {}
        if imp:
            fig, ax = plt.subplots(figsize=(6, 0.4 * len(imp) + 1.2))
            names = list(imp)[::-1]
            ax.barh(names, [imp[n] for n in names])
            ax.set_xlabel("importance (fANOVA, share of the objective's variance)")
            ax.set_title(f"{subject.name}: param importances")
            fig.tight_layout()
            fig.savefig(out / "importances.png", dpi=110)
            plt.close(fig)
            files.append("importances.png")
    return files


def subject_objective_label(study) -> str:
    return str(study.user_attrs.get("objective", "objective"))
