"""The metric columns a scenario declares: built-ins, world events, then its ``metrics:``.

Validation needs them (to check the names that stop criteria, expectations and figures use)
and so does the recorder (:mod:`animat.metrics`), so they live here, below both.
"""

from __future__ import annotations

from dataclasses import dataclass

from .schema import MetricSpec


def default_summary(m: MetricSpec) -> str:
    if m.summary:
        return m.summary
    if m.name == "trials":
        return "count"
    return "last" if (m.port or m.rms) else "mean"


@dataclass(frozen=True)
class Column:
    """A metric as the summary sees it: its name, the metrics.csv column it reads, how it reduces."""

    name: str
    source: str
    spec: MetricSpec
    index: int | None = None  # component of a vector port


def metric_columns(spec, shapes: dict, events: tuple) -> list[Column]:
    """Every metric of a scenario: built-ins, world events, then the declared ones
    (a vector port of shape (k,) gives k metrics ``name[0]`` … ``name[k-1]``)."""
    declared = {m.name: m for m in spec.metrics}
    cols = [Column(n, "trial_steps" if n == "trials" else n, declared.get(n) or MetricSpec(name=n))
            for n in ("trial_steps", "trial_return", "trials")]
    cols += [Column(e, e, declared.get(e) or MetricSpec(name=e, event=e)) for e in events]
    for m in spec.metrics:
        if m.event and m.name != m.event:
            cols.append(Column(m.name, m.event, m))
        elif m.column:
            cols.append(Column(m.name, m.column, m))
        elif m.port:
            shape = shapes.get(tuple(m.port.split(".", 1)), ())
            if len(shape) == 1:
                cols += [Column(f"{m.name}[{i}]", f"{m.name}[{i}]", m, i) for i in range(shape[0])]
            else:
                cols.append(Column(m.name, m.name, m))
        elif m.rms:
            cols.append(Column(m.name, m.name, m))
    return cols
