"""Metrics: per-trial records, per-run summaries, statistics over seeds, expect verdicts.

Every trial of every run gives one row: ``run, phase, trial, trial_steps,
trial_return, truncated``, one column per world event (its count in the trial)
and one per declared metric. A run's value of a metric is its ``summary`` over
that run's trials (default ``last`` for port and rms metrics, ``count`` for
``trials``, otherwise ``mean``); statistics over runs give the summary.json.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .dsl.columns import default_summary, metric_columns
from .dsl.schema import RULE, ExpectSpec

BASE_COLUMNS = ("run", "phase", "trial", "trial_steps", "trial_return", "truncated")
_INT_COLUMNS = ("run", "phase", "trial")  # the rest are float64


@dataclass(slots=True)  # not frozen: a frozen dataclass costs several times more to build, once per trial end
class TrialEnd:
    """The trials that ended at one tick, one entry per row: what the scheduler hands the recorder.

    ``rows`` are batch rows (ascending); every other array is over those rows. A trial ends when
    the world's ``done`` is set (then ``truncated`` is False), or at ``max_steps`` transitions or the
    world's own ``truncated`` (then True)."""

    rows: np.ndarray  # (k,) batch rows whose trial ended
    run: np.ndarray  # (k,) their global run indices
    phase: int  # index of the phase in the schedule
    trial: np.ndarray  # (k,) the trial's index within the phase, from 0
    steps: np.ndarray  # (k,) transitions in the trial
    ret: np.ndarray  # (k,) its return, the sum of the rewards of those transitions
    truncated: np.ndarray  # (k,) bool: cut short, not ended by done
    events: dict[str, np.ndarray]  # world event -> (k,) times it fired in the trial


class TrialColumns:
    """Per-trial rows in preallocated columns (int64 for ``run``, ``phase``, ``trial``, float64 for the
    rest): :meth:`reserve` claims the next rows, the caller writes them in place, column by column;
    capacity doubles when full."""

    def __init__(self, columns: list[str], capacity: int = 1024):
        self.names = list(columns)
        self.n = 0  # rows written
        self.last = slice(0, 0)  # the rows claimed by the last reserve
        self.cols = {c: np.zeros(capacity, np.int64 if c in _INT_COLUMNS else np.float64) for c in self.names}
        self._capacity = capacity

    def reserve(self, k: int) -> slice:
        """The next ``k`` rows (grown into when full), as a slice of every column."""
        n = self.n
        if n + k > self._capacity:
            self._capacity = max(2 * self._capacity, n + k)
            for c, col in self.cols.items():
                new = np.zeros(self._capacity, col.dtype)
                new[:n] = col[:n]
                self.cols[c] = new
        self.n = n + k
        self.last = slice(n, n + k)
        return self.last

    def table(self) -> dict[str, np.ndarray]:
        """Every row so far, in the order written (float64 zero-length columns when there is none)."""
        if not self.n:
            return {c: np.zeros(0) for c in self.names}
        return {c: col[:self.n] for c, col in self.cols.items()}

    def load(self, table: dict[str, np.ndarray]) -> None:
        """Replace the rows by ``table`` (a checkpoint's columns)."""
        self.n = 0
        rows = self.reserve(len(table[self.names[0]]))
        for c, col in self.cols.items():
            col[rows] = table[c]


class Recorder:
    """Collects per-trial rows (and probes) for one :class:`~animat.scheduler.Simulation`.

    It reads the trial-end records (:class:`TrialEnd`) the scheduler hands it, and the ports that
    metrics and records name through ``ports`` (``"module.port"`` -> the ``(B, ...)`` output array)."""

    def __init__(self, scenario, runs: np.ndarray, ports: Callable[[str], np.ndarray],
                 labels: np.ndarray | None = None):
        self.runs = runs
        self.labels = runs if labels is None else labels  # what the run column holds (a row's index, in a merged job)
        self._port = ports
        spec = scenario.spec
        self.events = list(scenario.world_cls.events)
        self.custom = [c for c in metric_columns(spec, scenario.graph.shapes, tuple(self.events))
                       if c.spec.port or c.spec.rms]
        self.columns = list(BASE_COLUMNS) + self.events + [c.name for c in self.custom]
        self.trials = TrialColumns(self.columns)
        self.trial_records = [r for r in spec.record if r.every == "trial"]
        self.tick_records = [r for r in spec.record if r.every != "trial"]
        self.probes: dict[str, dict[str, list]] = {
            r.port: {"run": [], "phase": [], "trial": [], "step": [], "value": []} for r in spec.record}
        phases = [p.name for p in spec.schedule.phases] or ["main"]
        self._keep = {r.port: self._filter(r, phases) for r in spec.record if r.runs or r.trials or r.phase}

    def _filter(self, r, phases: list[str]):
        """Which of some rows a filtered record keeps: its runs, trials of a phase, phase."""
        runs = np.isin(self.runs, r.runs) if r.runs is not None else None
        trials = np.asarray(r.trials) if r.trials is not None else None
        phase = phases.index(r.phase) if r.phase else None

        def keep(rows: np.ndarray, now: int, trial: np.ndarray) -> np.ndarray:
            if phase is not None and now != phase:
                return np.zeros(len(rows), bool)
            m = runs[rows] if runs is not None else np.ones(len(rows), bool)
            if trials is not None:
                m = m & np.isin(trial, trials)
            return m

        return keep

    def on_trial_end(self, end: TrialEnd) -> None:
        """Write the rows of ``end`` into the next rows of the columns (then read by :meth:`last`)."""
        rows, k, cols = end.rows, len(end.rows), self.trials.cols
        new = self.trials.reserve(k)
        cols["run"][new] = end.run
        cols["phase"][new] = end.phase
        cols["trial"][new] = end.trial
        cols["trial_steps"][new] = end.steps
        cols["trial_return"][new] = end.ret
        cols["truncated"][new] = end.truncated
        for e in self.events:
            cols[e][new] = end.events[e]
        for c in self.custom:
            m = c.spec
            if m.port:
                v = self._port(m.port)[rows]
                cols[c.name][new] = v if c.index is None else v[:, c.index]
            else:
                a, b = (self._port(p)[rows] for p in m.rms)
                diff = (a - b).reshape(k, -1)
                cols[c.name][new] = np.sqrt((diff * diff).sum(axis=1) / diff.shape[1])
        for r in self.trial_records:
            self._probe(r.port, rows, end.phase, end.trial, end.steps)

    def last(self, column: str) -> np.ndarray:
        """``column`` over the rows of the last :class:`TrialEnd` (what stop criteria judge)."""
        return self.trials.cols[column][self.trials.last]

    def on_tick(self, phase: int, active: np.ndarray, trial: np.ndarray, steps: np.ndarray) -> None:
        """Sample the active rows (``trial``, ``steps``: every row's trial in the phase and step in it) by
        each row's own step in its trial, so that batching cannot change what is kept."""
        for r in self.tick_records:
            mask = active if r.every == "tick" else active & (steps % r.every == 0)
            rows = mask.nonzero()[0]
            if len(rows):
                self._probe(r.port, rows, phase, trial[rows], steps[rows])

    def _probe(self, port: str, rows: np.ndarray, phase: int, trial: np.ndarray, steps: np.ndarray) -> None:
        """Keep ``port``'s values at ``rows`` (``trial``, ``steps``: over those rows)."""
        keep = self._keep.get(port)
        if keep is not None:
            ok = keep(rows, phase, trial)
            if not ok.any():
                return
            rows, trial, steps = rows[ok], trial[ok], steps[ok]
        p = self.probes[port]
        p["run"].append(self.labels[rows])
        p["phase"].append(np.full(len(rows), phase))
        p["trial"].append(np.array(trial, copy=True))
        p["step"].append(np.array(steps, copy=True))
        p["value"].append(np.array(self._port(port)[rows], copy=True))

    def table(self) -> dict[str, np.ndarray]:
        """All rows so far, sorted by (run, phase, trial) so batching cannot change the order."""
        cols = self.trials.table()
        order = np.lexsort((cols["trial"], cols["phase"], cols["run"]))
        return {c: v[order] for c, v in cols.items()}

    def probe_arrays(self) -> dict[str, np.ndarray]:
        out = {}
        for port, p in self.probes.items():
            if not p["run"]:
                continue
            cols = {k: np.concatenate(v) for k, v in p.items()}
            order = np.lexsort((cols["step"], cols["trial"], cols["phase"], cols["run"]))
            for k, v in cols.items():
                out[f"{port}/{k}"] = v[order]
        return out

    def state_dict(self) -> dict[str, np.ndarray]:
        out = {f"col/{k}": v for k, v in self.table().items()}
        out.update({f"probe/{k}": v for k, v in self.probe_arrays().items()})
        return out

    def load_state_dict(self, d: dict[str, np.ndarray]) -> None:
        self.trials.load({c: d[f"col/{c}"] for c in self.columns})
        for port, p in self.probes.items():
            for k in p:
                key = f"probe/{port}/{k}"
                p[k] = [d[key]] if key in d else []


# ----------------------------------------------------------------------------- summaries


def merge_tables(tables: list[dict[str, np.ndarray]]) -> dict[str, np.ndarray]:
    cols = {c: np.concatenate([t[c] for t in tables]) for c in tables[0]}
    order = np.lexsort((cols["trial"], cols["phase"], cols["run"]))
    return {c: v[order] for c, v in cols.items()}


def per_run(table: dict[str, np.ndarray], scenario, runs: int) -> dict[str, np.ndarray]:
    """Each metric's value per run (NaN for a run without trials)."""
    spec = scenario.spec
    phases = [p.name for p in spec.schedule.phases] or ["main"]
    reduce = {"mean": np.mean, "last": lambda a: a[-1], "first": lambda a: a[0], "sum": np.sum,
              "min": np.min, "max": np.max, "median": np.median, "nanmean": _nan(np.mean),
              "nanmedian": _nan(np.median), "nanmax": _nan(np.max)}
    out = {}
    for c in scenario.metric_columns():
        m, how = c.spec, default_summary(c.spec)
        col = table[c.source]
        keep = np.ones(len(col), bool) if m.phase is None else table["phase"] == phases.index(m.phase)
        if m.first is not None:
            keep &= table["trial"] < m.first
        vals = np.full(runs, np.nan)
        for r in range(runs):
            mine = keep & (table["run"] == r)
            if m.last is not None and mine.any():
                mine &= table["trial"] > table["trial"][mine].max() - m.last
            v = col[mine]
            if how == "count":
                vals[r] = len(v)
            elif how in ("trials_to", "steps_to"):
                vals[r] = _until(v, table["trial_steps"][mine], m.criterion, how)
            elif len(v):
                vals[r] = reduce[how](v)
        out[c.name] = vals
    return out


def _nan(reduce):
    """``reduce`` over the values that are not NaN (NaN when none is): e.g. an error defined only where a
    way-finder located its goal."""
    def over_finite(a: np.ndarray) -> float:
        ok = a[~np.isnan(a)]
        return float(reduce(ok)) if len(ok) else float("nan")
    return over_finite


def _until(values: np.ndarray, steps: np.ndarray, criterion: float, how: str) -> float:
    """trials_to: the 1-based trial that first reaches ``criterion`` (NaN if none); steps_to: the
    transitions of the trials before it plus ``criterion`` (the steps until it was reached)."""
    hit = np.flatnonzero(values >= criterion)
    if not len(hit):
        return float("nan")
    i = int(hit[0])
    return float(i + 1) if how == "trials_to" else float(steps[:i].sum() + criterion)


# two-sided 95% Student t quantiles for 1..30 degrees of freedom
_T95 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042]


def stats(values: np.ndarray) -> dict[str, Any]:
    """mean, sd (n−1), a t-based 95% interval of the mean, n and the values."""
    v = np.asarray(values, float)
    ok = v[~np.isnan(v)]
    n = len(ok)
    mean = float(ok.mean()) if n else float("nan")
    sd = float(ok.std(ddof=1)) if n > 1 else 0.0
    t = _T95[n - 2] if 2 <= n <= 31 else 1.96
    half = t * sd / math.sqrt(n) if n > 1 else 0.0
    return {"mean": mean, "sd": sd, "ci95": [mean - half, mean + half], "n": n,
            "values": [None if math.isnan(x) else float(x) for x in v]}


def paired(values: np.ndarray, baseline: np.ndarray) -> dict[str, Any]:
    """The paired difference ``values − baseline`` run by run (the same seeds on both sides), over the
    runs where both are defined: :func:`stats` of the differences (mean, sd, t-based 95% interval, n)."""
    a, b = np.asarray(values, float), np.asarray(baseline, float)
    if a.shape != b.shape:
        raise ValueError(f"paired values need the same runs on both sides ({len(a)} and {len(b)})")
    d = a - b
    return stats(d[~np.isnan(d)])


def stat(values: np.ndarray, name: str) -> float:
    v = np.asarray(values, float)
    v = v[~np.isnan(v)]
    if not len(v):
        return float("nan")
    return float({"mean": np.mean, "median": np.median, "sd": lambda a: np.std(a, ddof=1) if len(a) > 1 else 0.0,
                  "min": np.min, "max": np.max}[name](v))


# ----------------------------------------------------------------------------- expect


def short_names(keys: list[str]) -> dict[str, str]:
    """The shortest dotted suffix of each key that tells it from the others
    (``agent.modules.code.init.rules`` and ``agent.modules.out.init.rules``: ``code.init.rules``, …)."""
    out = {}
    for k in keys:
        parts = k.split(".")
        tail = k
        for n in range(1, len(parts) + 1):
            tail = ".".join(parts[-n:])
            if sum(o == tail or o.endswith("." + tail) for o in keys) == 1:
                break
        out[k] = tail
    return out


def where_text(where: dict, width: int = 40) -> str:
    """A sweep cell's parameters for a table or a legend: short keys, each value cut to ``width``
    characters (a swept mapping, e.g. a whole ``agent.modules``, would fill the line)."""
    names = short_names(list(where))
    out = []
    for k, v in where.items():
        text = str(v)
        out.append(f"{names[k]}={text if len(text) <= width else text[:width - 1] + '…'}")
    return ", ".join(out)


def _compare(m: re.Match, x: float) -> bool:
    if m["op"]:
        n = float(m["num"])
        return {"<=": x <= n, ">=": x >= n, "<": x < n, ">": x > n, "==": x == n}[m["op"]]
    a, b = float(m["a"]), float(m["b"])
    lo = x >= a if m["lo"] == "[" else x > a
    hi = x <= b if m["hi"] == "]" else x < b
    return bool(lo and hi)


def check(e: ExpectSpec, values: np.ndarray | None = None, cells: list | None = None,
          versus: np.ndarray | None = None) -> dict[str, Any]:
    """Judge one expectation on a run's per-run values, or on sweep cells
    (``cells``: list of (params, per-run values of e.metric)); ``versus``: the per-run values of
    ``e.versus_metric``."""
    m = RULE.match(e.rule)
    verdict: dict[str, Any] = {"metric": e.metric, "rule": e.rule}
    if e.thesis:
        verdict["thesis"] = e.thesis
    if e.versus_metric:
        num, den = stat(values, "mean"), stat(versus, "mean")
        x = num / den if den else float("nan")
        verdict.update(versus_metric=e.versus_metric, numerator=num, denominator=den, observed=x,
                       paired=_brief(paired(values, versus)), **{"pass": bool(not math.isnan(x) and _compare(m, x))})
        return verdict
    if cells is None:
        x = stat(values, m["stat"])
        verdict.update(observed=x, **{"pass": bool(not math.isnan(x) and _compare(m, x))})
        return verdict
    if m["stat"] == "ratio":
        return _ratio(e, m, cells, verdict)
    sel = [(p, v) for p, v in cells if all(_eq(p.get(k), w) for k, w in e.where.items())]
    if e.where:
        verdict["where"] = e.where
    stat_name = "mean" if m["stat"] in ("argmin", "argmax") else m["stat"]
    groups: dict[Any, list] = {}
    for p, v in sel:
        groups.setdefault(p[e.along] if e.along else None, []).append((p, v))
    curve = []
    for key, members in groups.items():
        scores = [stat(v, stat_name) for _, v in members]
        if not e.best_over and len(members) > 1:
            verdict.update(observed=None, error=f"{len(members)} cells match; fix the other axes with where:"
                           " or best_over:", **{"pass": False})
            return verdict
        pick = best_index(scores, e.best) if e.best_over else 0
        if pick is None:  # no cell of the group has a number (not run yet, or all NaN): a gap
            curve.append((key, float("nan"), members[0][0]))
        else:
            curve.append((key, scores[pick], members[pick][0]))
    if not curve:
        verdict.update(observed=None, error="no cell matches where:", **{"pass": False})
        return verdict
    if not e.along:
        x = curve[0][1]
        if e.best_over:
            verdict["best"] = {k: curve[0][2][k] for k in e.best_over}
        verdict.update(observed=x, **{"pass": bool(not math.isnan(x) and _compare(m, x))})
        return verdict
    xs = [c[0] for c in curve]
    ys = [c[1] for c in curve]
    verdict["along"] = e.along
    verdict["x"] = xs
    if e.best_over:
        verdict["best"] = [{k: c[2][k] for k in e.best_over} for c in curve]
    if m["trend"]:
        d = np.diff(ys)
        # monotone (ties allowed) and with an overall change: a flat curve neither rises nor falls
        if m["trend"] == "increasing":
            ok = bool(np.all(d >= 0) and ys[-1] > ys[0])
        else:
            ok = bool(np.all(d <= 0) and ys[-1] < ys[0])
        verdict.update(observed=ys, **{"pass": ok})
    elif m["stat"] in ("argmin", "argmax"):
        pick = best_index(ys, m["stat"][3:])
        if pick is None:
            verdict.update(observed=None, curve=ys, error="no cell along the axis has a number", **{"pass": False})
            return verdict
        at = xs[pick]
        verdict.update(observed=at, curve=ys, **{"pass": _compare(m, float(at))})
    else:
        verdict.update(observed=ys, **{"pass": all(_compare(m, y) for y in ys)})
    return verdict


def best_index(scores, best: str) -> int | None:
    """Index of the least (``best: min``) or greatest score, NaNs ignored; None when every score is
    NaN (cells not run yet after an interrupt, or a NaN sweep value)."""
    a = np.asarray(scores, float)
    if not len(a) or np.isnan(a).all():
        return None
    return int(np.nanargmin(a) if best == "min" else np.nanargmax(a))


def _ratio(e: ExpectSpec, m: re.Match, cells: list, verdict: dict) -> dict:
    """mean over the runs of the ``where`` cell divided by that of the ``versus`` cell."""
    def pick(sel: dict) -> np.ndarray | None:
        hits = [v for p, v in cells if all(_eq(p.get(k), w) for k, w in sel.items())]
        return hits[0] if len(hits) == 1 else None

    a, b = pick(e.where), pick(e.versus)
    num = None if a is None else stat(a, "mean")
    den = None if b is None else stat(b, "mean")
    verdict.update(where=e.where, versus=e.versus)
    if num is None or den is None or den == 0:
        verdict.update(observed=None, error="where: and versus: must each select one cell (and a non-zero mean)",
                       **{"pass": False})
        return verdict
    x = num / den
    # every cell runs the same seeds: run r of one cell pairs with run r of the other
    verdict.update(observed=x, numerator=num, denominator=den, paired=_brief(paired(a, b)),
                   **{"pass": _compare(m, x)})
    return verdict


def _brief(s: dict[str, Any]) -> dict[str, Any]:
    """A paired difference for summary.json: mean, sd, 95% interval and n (not every value)."""
    return {k: s[k] for k in ("mean", "sd", "ci95", "n")}


def _eq(a: Any, b: Any) -> bool:
    try:
        return float(a) == float(b)
    except (TypeError, ValueError):
        return a == b
