"""What validation refuses before anything is built: numbers that are not finite, and sizes beyond
stated bounds (each message gives the size and the limit).

The bounds are generous for experiments (the thesis's largest needs a few MB and 25 cells) and
stop a typo (``runs: 1000000000``, a sweep of a thousand values on each of two axes) before it
costs minutes or all the memory. The YAML-level bounds (nesting, alias expansion, list length)
are in :mod:`animat.dsl.loader`.
"""

from __future__ import annotations

import math
from typing import Any

from pydantic import BaseModel

from .errors import Problem
from .loader import Document

MAX_RUNS = 1_000_000  # runs of one scenario
MAX_CELLS = 10_000  # sweep cells
MAX_SWEEP_VALUES = 1_000  # values over all sweep axes (each is validated as its own scenario)
MAX_JOBS = 100_000  # cells × batches
MAX_BATCH_BYTES = 4 * 2**30  # port values held by one batch of runs (float64), 4 GiB


def nonfinite_values(doc: Document, data: Any = None, path: tuple = ()) -> list[Problem]:
    """Every NaN or ±inf number written in the document (``.nan``, ``.inf``, ``1e999``)."""
    data = doc.data if data is None and not path else data
    out: list[Problem] = []
    stack = [(path, data)]
    while stack:
        p, v = stack.pop()
        if isinstance(v, float) and not math.isfinite(v):
            out.append(doc.problem(p, f"expected a finite number (got {v})"))
        elif isinstance(v, dict):
            stack.extend((p + (k,), x) for k, x in v.items())
        elif isinstance(v, list):
            stack.extend((p + (i,), x) for i, x in enumerate(v))
    return out


def nonfinite_params(params: BaseModel, doc: Document, path: tuple) -> list[Problem]:
    """NaN or ±inf in a component's validated params (a string ``nan`` becomes a float there)."""
    data = params.model_dump(by_alias=True)
    return nonfinite_values(doc, data, path) if data else []


def size_problems(spec, graph, doc: Document) -> list[Problem]:
    """Runs, jobs and the memory of one batch's ports, against MAX_RUNS, MAX_JOBS, MAX_BATCH_BYTES."""
    problems = []
    runs = spec.runs
    if runs > MAX_RUNS:
        problems.append(doc.problem(("runs",), f"{runs:,} runs; the limit is {MAX_RUNS:,}"))
        return problems
    batch = min(spec.schedule.batch or runs, runs)
    cells = math.prod(len(v) for v in spec.sweep.values()) if spec.sweep else 1
    jobs = cells * math.ceil(runs / batch)
    if jobs > MAX_JOBS:
        problems.append(doc.problem(("runs",), f"{jobs:,} jobs ({cells:,} cells × {math.ceil(runs / batch):,} "
                                    f"batches of {batch:,} runs); the limit is {MAX_JOBS:,}: use a larger "
                                    "schedule.batch"))
    values = sum(math.prod(shape) for shape in graph.shapes.values())
    need = batch * values * 8
    if need > MAX_BATCH_BYTES:
        where = ("schedule", "batch") if spec.schedule.batch else ("runs",)
        problems.append(doc.problem(where, f"a batch of {batch:,} runs holds {batch:,} × {values:,} port values "
                                    f"= {_bytes(need)}; the limit is {_bytes(MAX_BATCH_BYTES)}: set "
                                    "schedule.batch to run them in smaller batches"))
    return problems


def cells_problem(spec, doc: Document) -> Problem | None:
    """A sweep of more than MAX_CELLS cells or MAX_SWEEP_VALUES values (refused before any is validated)."""
    sizes = [len(v) for v in spec.sweep.values()]
    cells = math.prod(sizes) if sizes else 1
    if cells <= MAX_CELLS and sum(sizes) > MAX_SWEEP_VALUES:
        return doc.problem(("sweep",), f"{sum(sizes):,} sweep values; the limit is {MAX_SWEEP_VALUES:,} (each is "
                           "validated as its own scenario)", key=True)
    if cells <= MAX_CELLS:
        return None
    return doc.problem(("sweep",), f"{' × '.join(f'{n:,}' for n in sizes)} = {cells:,} sweep cells; the limit is "
                       f"{MAX_CELLS:,}", key=True)


def _bytes(n: float) -> str:
    for unit in ("B", "kB", "MB", "GB", "TB", "PB"):
        if n < 1000 or unit == "PB":
            return f"{n:.3g} {unit}"
        n /= 1000
    return f"{n:.3g} PB"  # pragma: no cover
