"""Learning curves with seed bands, and metrics along a sweep axis."""

from __future__ import annotations

import io
from pathlib import Path
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field, model_validator

from ..figure import Figure, FigureContext
from ..metrics import best_index, short_names, stat


def cell_label(params: dict, sweep: dict) -> str:
    """A sweep cell's legend: ``axis=value`` per axis, each axis by the shortest part of its path
    that tells it from the others (``code.init.rules``, ``out.init.rules``); a mapping or list value
    (a whole module swept) is named by its place in the axis's list, ``modules[1]``, since printing
    it would fill the figure."""
    names = short_names(list(params))
    out = []
    for k, v in params.items():
        if isinstance(v, (dict, list)):
            values = sweep.get(k, [])
            out.append(f"{names[k]}[{values.index(v)}]" if v in values else names[k])
        else:
            out.append(f"{names[k]}={v}")
    return ", ".join(out)


def series_colours(n: int) -> list:
    """``n`` colours that stay distinct: matplotlib's ten qualitative ones up to 10 series, beyond that
    evenly spaced samples of viridis (ordered like the swept values, and never repeated)."""
    import matplotlib

    if n <= 10:
        return [matplotlib.colormaps["tab10"](i) for i in range(n)]
    return [matplotlib.colormaps["viridis"](x) for x in np.linspace(0.0, 0.95, n)]


def _save(fig, path: Path) -> None:
    from ..rundir import atomic_write

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    atomic_write(path, buf.getvalue())
    import matplotlib.pyplot as plt

    plt.close(fig)


def learning_curve(scenario, merged: dict, f, path: Path) -> None:
    """Mean over runs of a per-trial metric, with a band of ±1 sd, one line per sweep cell."""
    import matplotlib.pyplot as plt

    column = {c.name: c for c in scenario.metric_columns()}[f.metric]
    phases = [p.name for p in scenario.spec.schedule.phases] or ["main"]
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    colours = series_colours(len(merged))
    for k, (c, t) in enumerate(sorted(merged.items())):
        keep = np.ones(len(t["run"]), bool)
        if column.spec.phase:
            keep &= t["phase"] == phases.index(column.spec.phase)
        runs = np.unique(t["run"])
        n = int(max(np.sum(keep & (t["run"] == r)) for r in runs))
        grid = np.full((len(runs), max(n, 1)), np.nan)
        for i, r in enumerate(runs):
            v = t[column.source][keep & (t["run"] == r)]
            grid[i, : len(v)] = v
        with np.errstate(all="ignore"):
            mean, sd = np.nanmean(grid, axis=0), np.nanstd(grid, axis=0)
        x = np.arange(1, len(mean) + 1)
        label = cell_label(scenario.cells[c], scenario.spec.sweep) if scenario.cells else None
        ax.plot(x, mean, label=label, color=colours[k])
        ax.fill_between(x, mean - sd, mean + sd, alpha=0.2, color=colours[k])
    ax.set_xlabel(f.xlabel or "trial")
    ax.set_ylabel(f.ylabel or f.metric)
    ax.set_title(f.title or f"{scenario.name}: {f.metric} (mean ± sd over {scenario.spec.runs} runs)")
    if scenario.cells and len(merged) <= 12:
        ax.legend(fontsize=7)
    if f.log:
        ax.set_yscale("log")
    if f.ylim:
        ax.set_ylim(*f.ylim)
    _save(fig, path)


def sweep_curve(scenario, summary: dict, f, path: Path) -> None:
    """A metric against one sweep axis; one line per ``series`` value; ``best_over`` axes minimised."""
    import matplotlib.pyplot as plt

    cells = summary["cells"]
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    series_vals = sorted({c["params"][f.series] for c in cells}) if f.series else [None]
    colours = series_colours(len(series_vals))
    for k, s in enumerate(series_vals):
        xs, ys, es = [], [], []
        for x in sorted({c["params"][f.x] for c in cells}):
            group = [c for c in cells if c["params"][f.x] == x and (s is None or c["params"][f.series] == s)]
            group = [c for c in group if f.metric in c["metrics"]]
            if not group:
                continue
            scores = [stat(np.array(c["metrics"][f.metric]["values"], float), "mean") for c in group]
            pick = best_index(scores, f.best) if f.best_over else 0
            if pick is None:  # no number in any cell of the group yet
                continue
            m = group[pick]["metrics"][f.metric]
            xs.append(x)
            ys.append(m["mean"])
            es.append((m["ci95"][1] - m["ci95"][0]) / 2)
        label = f"{f.series_label or f.series.split('.')[-1]}={s}" if f.series else None
        ax.errorbar(xs, ys, yerr=es, marker="o", capsize=3, label=label, color=colours[k])
    ax.set_xlabel(f.xlabel or f.x.split(".")[-1])
    best = f" (best over {', '.join(a.split('.')[-1] for a in f.best_over)})" if f.best_over else ""
    ax.set_ylabel(f.ylabel or f.metric + best)
    ax.set_title(f.title or f"{scenario.name}: {f.metric} vs {f.x.split('.')[-1]}")
    if f.series:
        ax.legend(fontsize=7)
    if f.ylim:
        ax.set_ylim(*f.ylim)
    _save(fig, path)


def probe_curve(scenario, probes: dict, f, path: Path) -> None:
    """Recorded ports (each component) against the trial, mean ± sd over runs, one line per sweep cell."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(f.ports), figsize=(4.2 * len(f.ports), 3.8), squeeze=False)
    prefixes = [(f"cell{c}/", scenario.cells[c]) for c in range(len(scenario.cells))] if scenario.cells else [("", {})]
    for ax, port in zip(axes[0], f.ports):
        for prefix, params in prefixes:
            key = f"{prefix}{port}"
            if f"{key}/value" not in probes:
                continue
            run, phase, trial = (probes[f"{key}/{k}"] for k in ("run", "phase", "trial"))
            value = probes[f"{key}/value"].reshape(len(run), -1)
            # one x per recorded trial, counted across phases
            order = {}
            for r in np.unique(run):
                mine = run == r
                order[r] = np.arange(mine.sum())
            index = np.zeros(len(run), int)
            for r, idx in order.items():
                index[run == r] = idx
            n = index.max() + 1
            for comp in range(value.shape[1]):
                grid = np.full((len(order), n), np.nan)
                for i, r in enumerate(order):
                    grid[i, index[run == r]] = value[run == r, comp]
                with np.errstate(all="ignore"):
                    mean, sd = np.nanmean(grid, axis=0), np.nanstd(grid, axis=0)
                label = cell_label(params, scenario.spec.sweep)
                if value.shape[1] > 1:
                    label = f"{label} [{comp}]".strip()
                x = np.arange(1, n + 1)
                ax.plot(x, mean, label=label or None)
                ax.fill_between(x, mean - sd, mean + sd, alpha=0.2)
            del phase, trial
        ax.set_xlabel("trial")
        ax.set_ylabel(port)
        if scenario.cells or any(probes.get(f"{p}{port}/value", np.zeros((1, 1))).ndim > 2 for p, _ in prefixes):
            ax.legend(fontsize=7)
    fig.suptitle(f.title or f"{scenario.name}: {', '.join(f.ports)} (mean ± sd over runs)")
    _save(fig, path)


def read_metrics_csv(run_dir: Path) -> dict[str, np.ndarray]:
    """A run directory's metrics.csv as columns (numbers as float, ``phase`` and ``cell`` as text)."""
    import csv

    with open(Path(run_dir) / "metrics.csv", newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    if not rows:
        raise ValueError(f"{run_dir}/metrics.csv is empty")
    head, body = rows[0], rows[1:]
    for i, r in enumerate(body, start=2):
        if len(r) != len(head):
            raise ValueError(f"{run_dir}/metrics.csv: line {i} has {len(r)} fields, the header {len(head)}: "
                             "the file is damaged")
    out = {}
    for j, name in enumerate(head):
        col = [r[j] for r in body]
        try:
            out[name] = np.array([float(v) if v != "" else np.nan for v in col])
        except ValueError:
            out[name] = np.array(col)
    return out


def compare_curves(series: list[tuple[str, dict[str, np.ndarray]]], metric: str, path: Path, log: bool = False,
                   title: str = "", phase: str | None = None) -> None:
    """One learning curve per run directory on one plot: the median over runs of ``metric`` per trial,
    with a band between the runs' 25th and 75th percentiles (robust on a log axis, where ±sd is not).
    A run that stopped early (its stop criterion met) carries its last value forward, so that the
    mean is over every run at every trial."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.8, 4.2))
    for label, t in series:
        if metric not in t:
            raise KeyError(f"{label}: no column '{metric}' in metrics.csv (columns: {', '.join(t)})")
        keep = np.ones(len(t["run"]), bool) if phase is None else t["phase"] == phase
        runs = np.unique(t["run"][keep])
        n = int(max(np.sum(keep & (t["run"] == r)) for r in runs))
        grid = np.empty((len(runs), n))
        for i, r in enumerate(runs):
            v = t[metric][keep & (t["run"] == r)]
            grid[i, : len(v)] = v
            grid[i, len(v):] = v[-1]
        x = np.arange(1, n + 1)
        line, = ax.plot(x, np.median(grid, axis=0), label=f"{label} ({len(runs)} run{'' if len(runs) == 1 else 's'})")
        lo, hi = np.percentile(grid, [25, 75], axis=0)
        ax.fill_between(x, lo, hi, color=line.get_color(), alpha=0.2, lw=0)
    ax.set_xlabel("trial")
    ax.set_ylabel(metric)
    if log:
        ax.set_yscale("log")
    ax.legend(fontsize=8)
    ax.set_title(title or f"{metric} per trial (median; band: 25–75th percentile of runs)", fontsize=9)
    _save(fig, path)


def metric_series(scenario, summary: dict, f, path: Path) -> None:
    """Several scalar metrics read as one curve, metric i at x = ``xs[i]`` (e.g. test scores after
    1,000, 2,500, … training inputs): the mean over runs with its 95% interval, one line per
    sweep cell."""
    import matplotlib.pyplot as plt

    cells = summary.get("cells") or [{"params": {}, "metrics": summary["metrics"]}]
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for c in cells:
        pts = [(x, c["metrics"][m]) for x, m in zip(f.xs, f.metrics) if m in c["metrics"]]
        ys = [m["mean"] for _, m in pts]
        es = [(m["ci95"][1] - m["ci95"][0]) / 2 for _, m in pts]
        label = cell_label(c["params"], scenario.spec.sweep) or None
        ax.errorbar([x for x, _ in pts], ys, yerr=es, marker="o", capsize=3, label=label)
    ax.set_xlabel(f.xlabel or "x")
    ax.set_ylabel(f.ylabel or "metric")
    ax.set_title(f.title or f"{scenario.name}: {', '.join(f.metrics[:3])}{', …' if len(f.metrics) > 3 else ''}")
    if len(cells) > 1:
        ax.legend(fontsize=7)
    if f.ylim:
        ax.set_ylim(*f.ylim)
    if f.log:
        ax.set_yscale("log")
    _save(fig, path)



# ----------------------------------------------------------------------------- figure kinds

YLIM = Field(None, min_length=2, max_length=2, description="[low, high] of the y axis")


class LearningCurve(Figure):
    """A per-trial metric, mean over runs with a band of ±1 sd, one line per sweep cell."""

    kind: Literal["learning_curve"]
    metric: str = Field(description="a per-trial metric")
    ylim: list[float] | None = YLIM
    log: bool = Field(False, description="a logarithmic y axis")
    xlabel: str = Field("", description="the x axis label (default: trial)")
    ylabel: str = Field("", description="the y axis label (default: the metric)")

    def check(self, ctx: FigureContext) -> None:
        ctx.metric(self.metric, ("metric",))

    def draw(self, scenario, data, path: Path) -> None:
        learning_curve(scenario, data, self, path)


class Sweep(Figure):
    """A metric along a sweep axis (mean and sd over runs), one line per value of ``series``."""

    kind: Literal["sweep"]
    source: ClassVar[str] = "summary"
    metric: str
    x: str = Field(description="the sweep param on the x axis")
    series: str | None = Field(None, description="a sweep param drawn as one line per value")
    best_over: list[str] = Field(default_factory=list, description="sweep params minimised (best) away")
    best: Literal["min", "max"] = "min"
    ylim: list[float] | None = YLIM
    xlabel: str = Field("", description="the x axis label (default: the param's last name)")
    ylabel: str = Field("", description="the y axis label (default: the metric)")
    series_label: str = Field("", description="the legend's name of the series param (default its last name)")

    def check(self, ctx: FigureContext) -> None:
        ctx.metric(self.metric, ("metric",))
        for axis in (self.x, self.series, *self.best_over):
            ctx.axis(axis)

    def draw(self, scenario, data, path: Path) -> None:
        sweep_curve(scenario, data, self, path)


class ProbeCurve(Figure):
    """Recorded ports over trials."""

    kind: Literal["probe_curve"]
    source: ClassVar[str] = "probes"
    ports: list[str] = Field(min_length=1, description="recorded ports to draw")

    def check(self, ctx: FigureContext) -> None:
        for j, port in enumerate(self.ports):
            ctx.recorded_port(port, ("ports", j))

    def draw(self, scenario, data, path: Path) -> None:
        probe_curve(scenario, data, self, path)


class MetricSeries(Figure):
    """Scalar metrics read as one curve over given x positions (e.g. a score after N trials)."""

    kind: Literal["metric_series"]
    source: ClassVar[str] = "summary"
    metrics: list[str] = Field(min_length=1, description="scalar metrics read as one curve")
    xs: list[float] = Field(description="the x of each metric")
    xlabel: str = Field("", description="the x axis label")
    ylabel: str = Field("", description="the y axis label")
    log: bool = Field(False, description="a logarithmic y axis")
    ylim: list[float] | None = YLIM

    @model_validator(mode="after")
    def _one_x_each(self) -> MetricSeries:
        if len(self.metrics) != len(self.xs):
            raise ValueError(f"a metric_series figure needs one x per metric ({len(self.metrics)} metrics, "
                             f"{len(self.xs)} xs)")
        return self

    def check(self, ctx: FigureContext) -> None:
        for j, name in enumerate(self.metrics):
            ctx.metric(name, ("metrics", j))

    def draw(self, scenario, data, path: Path) -> None:
        metric_series(scenario, data, self, path)
