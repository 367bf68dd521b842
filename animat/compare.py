"""Comparing finished run directories: labels that say what differs, and paired differences per seed.

Two runs of the same ``seed`` and ``runs`` run the same seeds: run r of one and run r of the
other share every random stream that both scenarios have (a world's, a module's of the same
name), so the difference of their values run by run removes the variation the seeds share
(common random numbers). :func:`paired_table` reports, for every metric both summaries have, each
side's mean and the mean of the per-seed differences with its 95% interval (Student t).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from .metrics import paired, short_names


def _flat(x: Any, prefix: str = "") -> dict[str, Any]:
    if isinstance(x, dict):
        out: dict[str, Any] = {}
        for k, v in x.items():
            out.update(_flat(v, f"{prefix}{k}."))
        return out
    return {prefix[:-1]: x}


def _resolved(d: Path) -> dict[str, Any]:
    try:
        data = yaml.safe_load((Path(d) / "scenario.yaml").read_text(encoding="utf-8"))
    except (OSError, ValueError, yaml.YAMLError):  # unreadable or not UTF-8: no label from it
        return {}
    return _flat(data) if isinstance(data, dict) else {}


def run_labels(dirs: list[Path], names: list[str]) -> list[str]:
    """A legend label per run directory: its scenario name, and where two share a name, what differs
    between their resolved scenarios (``name (lam=0.3)`` and ``name (lam=0.9)``)."""
    labels = list(names)
    for name in dict.fromkeys(names):
        same = [i for i, n in enumerate(names) if n == name]
        if len(same) < 2:
            continue
        flats = [_resolved(dirs[i]) for i in same]
        keys = sorted({k for f in flats for k in f if k != "about"})
        differ = [k for k in keys if len({json.dumps(f.get(k), sort_keys=True, default=str) for f in flats}) > 1]
        short = short_names(differ)
        for i, f in zip(same, flats):
            text = ", ".join(f"{short[k]}={_value(f.get(k))}" for k in differ[:3])
            text += ", …" if len(differ) > 3 else ""
            labels[i] = f"{name} ({text})" if differ else f"{name} ({Path(dirs[i]).name})"
    return labels


def _value(v: Any, width: int = 24) -> str:
    text = "—" if v is None else str(v)
    return text if len(text) <= width else text[:width - 1] + "…"


def check_summary(summary: Any) -> None:
    """Raise ValueError unless ``summary`` has the shape :func:`paired_table` reads (summary.json of a run:
    ``metrics`` a mapping of name -> {mean, values: [numbers or null]})."""
    if not isinstance(summary, dict) or not isinstance(summary.get("scenario"), str):
        raise ValueError("summary.json names no scenario")
    metrics = summary.get("metrics") or {}
    if not isinstance(metrics, dict):
        raise ValueError(f"summary.json: metrics is a {type(metrics).__name__}, not a mapping")
    for name, m in metrics.items():
        values = m.get("values") if isinstance(m, dict) else None
        if not isinstance(values, list) or not all(v is None or isinstance(v, (int, float)) for v in values) \
                or not (m.get("mean") is None or isinstance(m.get("mean"), (int, float))):
            raise ValueError(f"summary.json: metrics.{name} is not {{mean: number, values: [numbers]}}")


def paired_table(summaries: list[dict]) -> tuple[list[dict], str | None]:
    """Rows ``{metric, versus, mean_a, mean_b, paired}`` of every metric in all the summaries, each
    later run against the first; and a note when the runs cannot be paired (different seeds or run
    counts: then ``paired`` is None and only the means are given)."""
    base = summaries[0]
    note = None
    same_seeds = all(s.get("seed") == base.get("seed") and s.get("runs") == base.get("runs") for s in summaries)
    if not same_seeds:
        note = ("not paired: the runs do not share their seeds (seed and runs differ), so only each side's mean "
                "is shown")
    rows = []
    for j, s in enumerate(summaries[1:], start=1):
        for name, a in (base.get("metrics") or {}).items():
            b = (s.get("metrics") or {}).get(name)
            if b is None:
                continue
            va = np.array([np.nan if v is None else v for v in a["values"]], float)
            vb = np.array([np.nan if v is None else v for v in b["values"]], float)
            rows.append({"metric": name, "versus": j, "mean_a": a["mean"], "mean_b": b["mean"],
                         "paired": paired(vb, va) if same_seeds else None})
    return rows, note
