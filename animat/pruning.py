"""Modules a sweep cell does not need: in a sweep that switches what drives the world (say
``agent.commands.drive: [learned.command, reflex.command]``), a cell's unused controller need not step.

A module is *read* in a scenario when its outputs reach, through other modules' inputs (same-tick or
``prev``), a world command (``agent.commands`` or a phase's own), a metric's port, a record or a stop
criterion. In a cell of a sweep, the modules that another cell reads and this one does not are
*pruned*: they do not step, end trials or reset in any phase, as if listed in every phase's ``skip:``.
Nothing they would compute reaches anything measured, and every module draws from its own random
stream, so no number changes (``tests/test_pruning.py`` compares pruned and unpruned runs bit for
bit). A module that no cell reads is kept: the scenario asked for it (its state may be what
another run ``load:``s).
"""

from __future__ import annotations

from .graph import parse_ref


def reads(scenario) -> set[str]:
    """The modules whose outputs something measured or commanded in ``scenario`` depends on."""
    spec, graph = scenario.spec, scenario.graph
    roots: set[str] = set()

    def add(text: str | None) -> None:
        ref = parse_ref(text) if text else None
        if ref is not None and ref.module != "world":
            roots.add(ref.module)

    for ref in graph.commands.values():
        add(str(ref))
    stops = list(spec.schedule.stop)
    for ph in spec.schedule.phases:
        for text in ph.commands.values():
            add(text)
        stops += list(ph.stop)
    for m in spec.metrics:
        add(m.port)
        for text in m.rms or ():
            add(text)
    for r in spec.record:
        add(r.port)
    for s in stops:
        add(s.port)
    seen: set[str] = set()
    todo = [m for m in roots if m in graph.sources]
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        todo += [r.module for r in graph.sources[name].values() if r.module != "world" and r.module not in seen]
    return seen


def _may_change_reads(axis: str) -> bool:
    """Whether a sweep axis can change what is read: a command, a module's inputs (or the module itself),
    a phase, a metric, a record or a stop criterion. A rate or a world param cannot."""
    parts = axis.split(".")
    if parts[0] in ("schedule", "metrics", "record"):
        return True
    if parts[:2] == ["agent", "commands"]:
        return True
    return parts[:2] == ["agent", "modules"] and (len(parts) <= 3 or parts[3] in ("inputs", "type"))


def pruned(scenario, cell) -> frozenset[str]:
    """The modules of sweep cell ``cell`` (a :meth:`Scenario.cell`) that another cell of ``scenario``
    reads and this one does not (none without a sweep, or when no axis can change what is read: then
    no cell is validated again)."""
    if not scenario.cells or not any(_may_change_reads(a) for a in scenario.spec.sweep):
        return frozenset()
    anywhere: set[str] = set()
    for params in scenario.cells:
        anywhere |= reads(scenario.cell(params))
    return frozenset(anywhere - reads(cell))
