"""What ``animat run`` and ``animat sweep`` print when a run ends (or is interrupted).

- complete: the metrics (mean, sd, 95% interval; "n too small" below 3 runs), or for a sweep
  without ``expect:`` one row per cell and metric (mean ± the interval's half-width), then the
  ``expect`` verdicts; a ratio claim names what it is against and the paired difference per seed;
- interrupted: "interrupted" first, the metrics of the trials run so far marked partial, no claim
  judged, and the command that resumes the run;
- ``--quiet``: only the expect verdicts (a claim that fails must be seen) and the run directory.
"""

from __future__ import annotations

import math
from typing import Any

from animat.metrics import short_names, where_text
from animat.summary_text import interval_text, mean_pm, num, paired_text, rule_text, runs_text, sd_text


def partial_trials(s: dict) -> int:
    """Trials run so far (the ``trials`` metric counts them per run), over every cell."""
    blocks = [c.get("metrics", {}) for c in s.get("cells") or []] or [s.get("metrics", {})]
    total = 0
    for ms in blocks:
        vals = (ms.get("trials") or {}).get("values") or []
        total += int(sum(v for v in vals if v is not None and not math.isnan(v)))
    return total


def _plain(x: Any) -> Any:
    """``x`` with every NaN or infinity as None: strict JSON."""
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    return x


def machine_text(outcome, fmt: str) -> str:
    """``--format json``: {run_dir, status, exit_code, summary} (summary.json's content, NaN as null);
    ``--format csv``: one row per cell and metric — the cell's sweep params, metric, mean, sd, the 95 %
    interval, n (empty where undefined)."""
    import csv
    import io
    import json

    s = outcome.summary
    if fmt == "json":
        doc = {"run_dir": str(outcome.path), "status": outcome.status, "exit_code": outcome.exit_code,
               "summary": s}
        return json.dumps(_plain(doc), allow_nan=False, default=str) + "\n"
    cells = s.get("cells") or [{"params": {}, "metrics": s.get("metrics", {})}]
    axes = list(dict.fromkeys(a for c in cells for a in c.get("params", {})))
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["cell", *axes, "metric", "mean", "sd", "ci_low", "ci_high", "n"])

    def cell_text(v: Any) -> str:
        v = _plain(v)
        return "" if v is None else str(v)

    for i, c in enumerate(cells):
        for name, m in c.get("metrics", {}).items():
            lo, hi = (m.get("ci95") or [None, None])[:2]
            w.writerow([i, *(cell_text(c["params"].get(a)) for a in axes), name, cell_text(m.get("mean")),
                        cell_text(m.get("sd")), cell_text(lo), cell_text(hi), cell_text(m.get("n"))])
    return buf.getvalue()


def paired_machine_text(names: list[str], summaries: list[dict], figure, fmt: str) -> str:
    """``animat compare --format json|csv``: each metric of each later run against the first (its mean,
    the first's, and where the seeds pair, the mean difference per seed, its 95 % interval and n)."""
    import csv
    import io
    import json

    from animat.compare import paired_table

    rows, note = ([], None) if any(s.get("cells") for s in summaries) else paired_table(summaries)
    out = [{"metric": r["metric"], "run": names[r["versus"]], "first": names[0], "mean_first": r["mean_a"],
            "mean_run": r["mean_b"], "delta": (r["paired"] or {}).get("mean"),
            "ci_low": ((r["paired"] or {}).get("ci95") or [None, None])[0],
            "ci_high": ((r["paired"] or {}).get("ci95") or [None, None])[1], "n": (r["paired"] or {}).get("n")}
           for r in rows]
    if fmt == "json":
        return json.dumps(_plain({"figure": str(figure), "labels": names, "paired": out, "note": note}),
                          allow_nan=False, default=str) + "\n"
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    cols = ["metric", "run", "first", "mean_first", "mean_run", "delta", "ci_low", "ci_high", "n"]
    w.writerow(cols)
    for r in out:
        w.writerow(["" if _plain(r[c]) is None else r[c] for c in cols])
    return buf.getvalue()


def closing_text(outcome, quiet: bool) -> None:
    """Print the end of a run (see the module docstring)."""
    from rich.table import Table

    from animat.cli.common import table_console

    s = outcome.summary
    console = table_console()
    if outcome.status == "interrupted":
        console.print(f"interrupted after {outcome.elapsed:.1f} s: {partial_trials(s)} trials run; "
                      "the numbers below are partial and no claim is judged")
        if not quiet:
            _metrics(console, Table, s, partial=True)
        console.print(f"resume with  animat run --resume {outcome.path}")
        return
    if not quiet:
        _metrics(console, Table, s, partial=False)
    if s["expect"]:
        _verdicts(console, Table, s["expect"])
    if outcome.status not in ("complete", "interrupted"):
        for f in s.get("failures", []):
            if f.get("error", "").startswith("NonFiniteError: "):  # the NaN/inf guard: say where, no traceback
                import typer

                from animat.rundir import RunDir

                why = f["error"][len("NonFiniteError: "):]
                typer.echo(f"failed: {why}; the state at that tick is in {RunDir(outcome.path).checkpoint(f['job'])}",
                           err=True)
        console.print(f"status: {outcome.status} (see {outcome.path / 'summary.json'})")
    console.print(f"results: {outcome.path}" if not quiet else str(outcome.path))


def _metrics(console, Table, s: dict, partial: bool) -> None:
    tag = " — partial (interrupted)" if partial else ""
    elapsed = s.get("elapsed_s")
    took = f", {elapsed:.1f} s" if isinstance(elapsed, (int, float)) else ""
    title = f"{s['scenario']} — {runs_text(s['runs'])}{took}{tag}"
    if s["metrics"]:
        t = Table(title=title)
        for col in ("metric", "mean", "sd", "95% interval", "n"):
            t.add_column(col)
        for name, m in s["metrics"].items():
            t.add_row(name, num(m["mean"]), sd_text(m), interval_text(m), str(m.get("n", "")))
        console.print(t)
    elif s.get("cells") and (partial or not s["expect"]):
        _cells(console, Table, s, title)


def _cells(console, Table, s: dict, title: str) -> None:
    """One row per sweep cell and metric: the cell's params, then mean ± the 95% interval's half-width."""
    cells = s["cells"]
    axes = list(dict.fromkeys(a for c in cells for a in c.get("params", {})))
    short = short_names(axes)
    t = Table(title=f"{title}: {len(cells)} cells (mean ± 95% interval over runs)")
    t.add_column("cell", justify="right")
    for a in axes:
        t.add_column(short[a])
    t.add_column("metric")
    t.add_column("mean ± interval")
    t.add_column("n", justify="right")
    for i, c in enumerate(cells):
        ms = c.get("metrics") or {}
        params = [_short_value(c.get("params", {}).get(a)) for a in axes]
        if not ms:
            t.add_row(str(i), *params, "—", "not run", "0")
        for j, (name, m) in enumerate(ms.items()):
            first = j == 0
            t.add_row(str(i) if first else "", *(params if first else [""] * len(axes)), name, mean_pm(m),
                      str(m.get("n", "")), end_section=j == len(ms) - 1)
    console.print(t)


def _short_value(v: Any, width: int = 30) -> str:
    text = str(v)  # a swept value as written: 0.0 stays 0.0
    return text if len(text) <= width else text[:width - 1] + "…"


def _verdicts(console, Table, expect: list[dict]) -> None:
    t = Table(title="expect")
    show_paired = any(e.get("paired") for e in expect)
    for col in ("metric", "rule", "where", "observed", *(["paired Δ per seed (95%)"] if show_paired else []),
                "verdict"):
        t.add_column(col)
    for e in expect:
        row = [e["metric"], rule_text(e), where_text(e.get("where", {})), num(e.get("observed"))]
        if show_paired:
            row.append(paired_text(e))
        t.add_row(*row, "pass" if e["pass"] else "FAIL")
    console.print(t)
