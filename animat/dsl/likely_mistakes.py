"""Warnings: what a scenario may legally say but probably did not mean.

Each is a located :class:`~animat.errors.Problem` that never stops a run; the commands print them
once, on stderr (``file:line:col: warning: path: message``), unless ``--quiet`` is given or the
scenario says ``warnings: ignore``. Found after validation succeeded:

* a module whose outputs nothing reads (no module's input, command, metric, record, stop or figure):
  it steps and learns for nothing;
* a stop criterion that needs more trials in a row than its phase has: it can never fire, so the
  phase can never end early;
* a figure that would be empty: it draws a run, a phase or trials that the ``record:`` of the port it
  draws leaves out;
* an index past a phase that an override shortened (:mod:`animat.dsl.indices`).
"""

from __future__ import annotations

from typing import Any

from .errors import Problem
from .indices import phase_trials
from .loader import Document


def likely_mistakes(spec: Any, graph: Any, figures: list, asked: dict[int, set[str]], reads: set[str],
                    doc: Document) -> list[Problem]:
    """The warnings of a validated scenario (see the module docstring)."""
    return (_unread_modules(spec, graph, reads, doc) + _stops_that_cannot_fire(spec, doc)
            + _empty_figures(spec, figures, asked, doc))


def _module_of(text: str) -> str | None:
    from ..graph import parse_ref

    ref = parse_ref(text)
    return ref.module if ref is not None else None


def _unread_modules(spec: Any, graph: Any, reads: set[str], doc: Document) -> list[Problem]:
    read = {r.module for name, srcs in graph.sources.items() for r in srcs.values() if r.module != name}
    read |= {r.module for r in graph.commands.values()}
    read |= {_module_of(t) for ph in spec.schedule.phases for t in ph.commands.values()}
    read |= {_module_of(t) for t in reads}
    read |= {_module_of(v) for values in spec.sweep.values() for v in values if isinstance(v, str)}
    out = []
    for name in graph.order:
        ports = [p for (m, p) in graph.shapes if m == name]
        if name in read or not ports:
            continue
        out.append(doc.problem(("agent", "modules", name), f"nothing reads the outputs of '{name}' (no module's "
                               "input, command, metric, record, stop or figure names them): it steps for "
                               f"nothing; read one of {', '.join(f'{name}.{p}' for p in ports)}, or remove it",
                               key=True))
    return out


def _stops_that_cannot_fire(spec: Any, doc: Document) -> list[Problem]:
    trials = phase_trials(spec)
    out = []
    stops = [(("schedule", "stop", i), s, list(trials)) for i, s in enumerate(spec.schedule.stop)]
    stops += [(("schedule", "phases", j, "stop", i), s, [ph.name]) for j, ph in enumerate(spec.schedule.phases)
              for i, s in enumerate(ph.stop)]
    for path, stop, names in stops:
        longest = max(trials[n][0] for n in names)
        if stop.for_trials > longest:
            where = f"phase '{names[0]}'" if len(names) == 1 else "the longest phase"
            out.append(doc.problem(path + ("for_trials",) if "for_trials" in _keys(doc, path) else path,
                                   f"this stop needs {stop.for_trials} trials in a row but {where} has {longest}: "
                                   "it can never fire, so the phase never ends early"))
    return out


def _keys(doc: Document, path: tuple) -> set:
    node: Any = doc.data
    for part in path:
        try:
            node = node[part]
        except (KeyError, IndexError, TypeError):
            return set()
    return set(node) if isinstance(node, dict) else set()


def _empty_figures(spec: Any, figures: list, asked: dict[int, set[str]], doc: Document) -> list[Problem]:
    records = {r.port: r for r in spec.record}
    out = []
    for i, fig in enumerate(figures):
        run, phase, at = getattr(fig, "run", None), getattr(fig, "phase", None), getattr(fig, "at", None)
        for port in sorted(p for p in asked.get(i, ()) if p in records):
            r = records[port]
            why = None
            if isinstance(run, int) and r.runs is not None and run not in r.runs:
                why = f"it draws run {run}, and the record of {port} keeps runs {r.runs} only"
            elif phase and r.phase and phase != r.phase:
                why = f"it draws phase '{phase}', and {port} is recorded in phase '{r.phase}' only"
            elif isinstance(at, list) and at and r.trials is not None and not set(at) & set(r.trials):
                why = f"it draws trials {at}, and the record of {port} keeps trials {r.trials} only"
            if why:
                out.append(doc.problem(("figures", i), f"this {fig.kind} figure would be empty: {why}"))
                break
    return out
