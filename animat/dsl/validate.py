"""From a marked YAML document to a validated :class:`Scenario`, reporting every problem.

Validation happens once, here: the schema, then each component's own ``Params``
(after its type is resolved), then the wiring (:func:`animat.graph.build_graph`),
then the references of metrics, records, stop criteria, expectations and sweeps.
Nothing downstream re-checks the YAML.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, get_args, get_origin

from pydantic import BaseModel, ValidationError

from ..registry import resolve
from .errors import Problem, ScenarioError, dotted, suggest
from .limits import cells_problem, nonfinite_params, nonfinite_values, size_problems
from .loader import Document, apply_overrides, load_file, load_text
from .phase_modules import phase_module_params
from .phase_modules import shape_problems as phase_shape_problems
from .schema import ScenarioSpec
from .templates import expand_uses

if TYPE_CHECKING:
    from ..graph import Graph


@dataclass
class Scenario:
    """A validated scenario: the spec, resolved components and the wiring plan."""

    doc: Document
    spec: ScenarioSpec
    world_cls: type
    world_params: BaseModel
    phase_world_params: list[BaseModel]
    module_classes: dict[str, type]
    module_params: dict[str, BaseModel]
    graph: Graph
    cells: list[dict[str, Any]] = field(default_factory=list)  # sweep grid: path -> value
    figures: list = field(default_factory=list)  # validated figures (animat.figure.Figure), one per entry
    preload: dict[str, dict] | None = None  # module -> loaded state, filled by animat/preload.py
    phase_module_params: list[dict[str, BaseModel]] = field(default_factory=list)  # per phase: its overrides
    warnings: list[Problem] = field(default_factory=list)  # legal but probably a mistake (likely_mistakes.py)

    @property
    def name(self) -> str:
        return self.spec.name

    def metric_columns(self) -> list:
        from .columns import metric_columns

        return metric_columns(self.spec, self.graph.shapes, tuple(self.world_cls.events))

    def metric_names(self) -> list[str]:
        return [c.name for c in self.metric_columns()]

    def cell(self, params: dict[str, Any]) -> Scenario:
        """The scenario with one sweep cell's values set (validated like ``--set``)."""
        if not params:
            return self
        doc = self.doc.copy()
        for path, value in params.items():
            _set(doc.data, path.split("."), value)
        axes = list(doc.data.pop("sweep", None) or {})
        return validate(doc, axes)

    def resolved(self) -> dict[str, Any]:
        """The scenario with every default filled in, as plain data (written to the run dir)."""
        data = self.spec.model_dump(mode="json", exclude_none=True)
        data["world"] = {"type": self.spec.world.type, **self.world_params.model_dump(mode="json")}
        for name, spec in self.spec.agent.modules.items():
            data["agent"]["modules"][name] = {"type": spec.type, "inputs": dict(spec.inputs),
                                              **self.module_params[name].model_dump(mode="json")}
            if spec.load is not None:
                data["agent"]["modules"][name]["load"] = spec.load.model_dump(mode="json", exclude_none=True)
            if spec.frozen:
                data["agent"]["modules"][name]["frozen"] = True
        return data


def _set(data: dict, parts: list[str], value: Any) -> None:
    """Set a dotted path (list items by index); ValueError when the path cannot exist."""
    for i, part in enumerate(parts):
        last = i == len(parts) - 1
        if isinstance(data, list):
            if not (str(part).isdigit() and int(part) < len(data)):
                raise ValueError(f"'{'.'.join(parts[:i + 1])}' is not an item of the list")
            part = int(part)
        elif not isinstance(data, dict):
            raise ValueError(f"'{'.'.join(parts[:i])}' is not a mapping")
        if last:
            data[part] = value
        else:
            data = data.setdefault(part, {}) if isinstance(data, dict) else data[part]


def load_scenario(path: str, sets: list[str] | None = None, quick: bool = False) -> Scenario:
    """Read, override and validate a scenario file. Raises :class:`ScenarioError`."""
    doc = load_file(path)
    return prepare(doc, sets, quick)


def load_scenario_text(text: str, file: str = "<string>", sets: list[str] | None = None,
                       quick: bool = False) -> Scenario:
    return prepare(load_text(text, file), sets, quick)


def prepare(doc: Document, sets: list[str] | None = None, quick: bool = False) -> Scenario:
    if quick and isinstance(doc.data, dict) and isinstance(doc.data.get("quick"), dict):
        doc = apply_overrides(doc, [f"{k}={_yaml(v)}" for k, v in doc.data["quick"].items()])
    if sets:
        doc = apply_overrides(doc, sets)
    return validate(doc)


def _yaml(v: Any) -> str:
    import json

    return json.dumps(v)


def validate(doc: Document, axes: list[str] | None = None) -> Scenario:
    """Validate a document; ``axes`` are the sweep axes when ``doc`` is one cell of a sweep."""
    try:
        return _validate(doc, axes)
    except ScenarioError as exc:
        if not doc.created:
            raise
        raise ScenarioError(_created_by_typo(exc.problems, doc)) from None


def _created_by_typo(problems: list[Problem], doc: Document) -> list[Problem]:
    """A ``--set`` whose path names a key that does not exist makes a new mapping there
    (``agent.modules.critc.lr=0.1`` makes a module ``critc``); where an existing key is a close
    match, the problems inside the new mapping become one that names the typo and the nearest name."""
    out = list(problems)
    for path, siblings in doc.created.items():
        prefix = dotted(path)
        inside = [p for p in out if p.path == prefix or p.path.startswith((prefix + ".", prefix + "["))]
        hint = suggest(str(path[-1]), siblings)
        if not inside or not hint or any(p.path == prefix and "did you mean" in p.message for p in inside):
            continue  # nothing wrong inside, nothing near, or the schema already named the typo
        first = inside[0]
        file, line, col = doc.where(path, key=True)
        out = [p for p in out if p not in inside]
        parent = dotted(path[:-1]) if len(path) > 1 else "the scenario"
        out.append(Problem(file, line, col, prefix, f"no key '{path[-1]}' in {parent}{hint} (as a new key: "
                           f"{first.path}: {first.message})"))
    return out


def _validate(doc: Document, axes: list[str] | None) -> Scenario:
    problems: list[Problem] = []
    if not isinstance(doc.data, dict):
        raise ScenarioError([doc.problem((), "expected a mapping of scenario keys (name, world, agent, ...)")])
    doc = expand_uses(doc)  # use: templates become ordinary modules first (animat/dsl/templates.py)
    problems += nonfinite_values(doc)
    try:
        spec = ScenarioSpec.model_validate(doc.data)
    except ValidationError as exc:
        problems += pydantic_problems(exc, doc, (), ScenarioSpec)
        raise ScenarioError(_said_once(problems + _component_problems(doc))) from None
    if (too_many := cells_problem(spec, doc)) is not None:
        problems.append(too_many)

    plugins = spec.plugins
    base = _scenario_folder(doc)
    problems += _plugin_problems(spec, doc, base)
    world_cls = world_params = None
    try:
        world_cls = resolve("world", spec.world.type, plugins, base)
    except KeyError as exc:
        problems.append(doc.problem(("world", "type"), exc.args[0]))
    if world_cls is not None:
        problems += [doc.problem(("world", "type"), f"world '{spec.world.type}' breaks the world contract: {msg}")
                     for msg in world_cls.contract_problems()]
        world_params = _params(world_cls, spec.world.params(), doc, ("world",), problems)
        if world_params is not None:
            problems += [doc.problem(("world", *at), msg) for at, msg in world_cls.params_problems(world_params)]
    phase_world_params = []
    for i, phase in enumerate(spec.schedule.phases):
        if world_cls is not None and world_params is not None:
            merged = {**spec.world.params(), **phase.world}
            ppath = ("schedule", "phases", i, "world")
            pp = _params(world_cls, merged, doc, ppath, problems, only=set(phase.world))
            phase_world_params.append(pp)
            if pp is not None and phase.world:  # what the phase's own keys break (the scenario's: said above)
                said = {msg for _, msg in world_cls.params_problems(world_params)}
                problems += [doc.problem(ppath + at, msg) for at, msg in world_cls.params_problems(pp)
                             if msg not in said]
            if pp is not None and world_cls("world", pp).dims({}) != world_cls("world", world_params).dims({}):
                problems.append(doc.problem(ppath, "a phase may not change the world's port shapes "
                                            f"({world_cls('world', world_params).dims({})} here)"))
    module_classes, module_params = {}, {}
    for name, mspec in spec.agent.modules.items():
        path = ("agent", "modules", name)
        if name == "world" or not name.isidentifier():
            problems.append(doc.problem(path, f"'{name}' cannot name a module (use an identifier other than 'world')",
                                        key=True))
            continue
        try:
            cls = resolve("module", mspec.type, plugins, base)
        except KeyError as exc:
            problems.append(doc.problem(path + ("type",), exc.args[0]))
            continue
        params = _params(cls, mspec.params(), doc, path, problems)
        if params is not None:
            module_classes[name], module_params[name] = cls, params
    phase_modules = phase_module_params(spec, module_classes, module_params, doc, _params, problems)
    if problems:
        raise ScenarioError(_said_once(problems))

    from ..graph import build_graph  # here, not at import: graph imports the dsl's errors

    world = world_cls("world", world_params)
    modules = {n: module_classes[n](n, module_params[n]) for n in module_classes}
    graph, gproblems = build_graph(world, modules, spec.agent, doc)
    problems += gproblems
    figures: list = []
    warned: list[Problem] = []
    top = axes is None  # not one cell of a sweep: warnings are said here, once
    if graph is not None:
        axes = list(spec.sweep) if axes is None else axes
        reads: set[str] = set()
        asked: dict[int, set[str]] = {}
        problems += _check_refs(spec, graph, world_cls, doc, axes, reads)
        figures, fproblems = _check_figures(spec, graph, world_cls, doc, axes, reads, asked)
        problems += fproblems
        from .indices import index_problems

        index_errors, index_warnings = index_problems(spec, figures, doc, top)
        problems += index_errors
        if top:
            from .likely_mistakes import likely_mistakes

            warned = index_warnings + likely_mistakes(spec, graph, figures, asked, reads, doc)
        problems += size_problems(spec, graph, doc)
        problems += _frozen_problems(spec, doc)
        problems += _phase_command_problems(spec, graph, world, doc)
        problems += _skip_problems(spec, graph, doc)
        problems += _world_fit_problems(modules, [world_params, *phase_world_params], doc)
        problems += phase_shape_problems(phase_modules, module_classes, module_params, graph.in_shapes, doc)
    if problems:
        raise ScenarioError(_said_once(problems))
    scenario = Scenario(doc, spec, world_cls, world_params, phase_world_params, module_classes,
                        module_params, graph, figures=figures, phase_module_params=phase_modules,
                        warnings=[] if spec.warnings == "ignore" else sorted(set(warned), key=_order))
    if spec.sweep:
        scenario.cells = _cells(scenario, doc)
    return scenario


def _order(p: Problem) -> tuple:
    return (p.file, p.line, p.col, p.message)


def _scenario_folder(doc: Document) -> Path | None:
    """The folder of the scenario file, where listed plug-ins not on the Python path are looked for."""
    path = Path(doc.file)
    return path.resolve().parent if path.is_file() else None


def _plugin_problems(spec: ScenarioSpec, doc: Document, base: Path | None) -> list[Problem]:
    """Each ``plugins:`` entry names a package found on the Python path or next to the scenario;
    one that is not is reported with the nearest package a type of the file names."""
    from ..registry import PLUGIN_TYPE, find_plugin

    types = [spec.world.type, *(m.type for m in spec.agent.modules.values())]
    named = sorted({m["module"].split(".")[0] for t in types if (m := PLUGIN_TYPE.match(t))})
    where = f" or in the scenario's folder ({base})" if base is not None else ""
    return [doc.problem(("plugins", i), f"no package '{p}' on the Python path{where}"
                        f"{suggest(p, [n for n in named if n not in spec.plugins])}")
            for i, p in enumerate(spec.plugins) if find_plugin(p, base) is None]


def _frozen_problems(spec: ScenarioSpec, doc: Document) -> list[Problem]:
    """A phase's ``frozen:`` must name modules of the agent."""
    names = list(spec.agent.modules)
    return [doc.problem(("schedule", "phases", i, "frozen", k), f"unknown module '{n}'{suggest(n, names)}")
            for i, ph in enumerate(spec.schedule.phases) for k, n in enumerate(ph.frozen) if n not in names]


def _phase_command_problems(spec: ScenarioSpec, graph: Graph, world, doc: Document) -> list[Problem]:
    """A phase's ``commands:`` name world commands and ports of the right shape, as agent.commands do."""
    from ..graph import parse_ref

    problems = []
    wdims = world.dims({})
    for i, ph in enumerate(spec.schedule.phases):
        for cmd, text in ph.commands.items():
            path = ("schedule", "phases", i, "commands", cmd)
            if cmd not in world.inputs:
                problems.append(doc.problem(path, f"{world.type_name} has no command '{cmd}'"
                                            f"{suggest(cmd, world.inputs)}", key=True))
                continue
            ref = parse_ref(text)
            if ref is None or (ref.module, ref.port) not in graph.shapes:
                names = [f"{m}.{p}" for m, p in graph.shapes]
                problems.append(doc.problem(path, f"unknown port {text!r}{suggest(str(text), names)}"))
                continue
            want = tuple(wdims.get(s, s) if isinstance(s, str) else s for s in world.inputs[cmd].shape)
            if graph.shapes[(ref.module, ref.port)] != want:
                problems.append(doc.problem(path, f"shape mismatch: world command '{cmd}' expects {want} but "
                                            f"{ref} gives {graph.shapes[(ref.module, ref.port)]}"))
    return problems


def _world_fit_problems(modules: dict, world_params: list, doc: Document) -> list[Problem]:
    """Each module's params against the world's, the scenario's and each phase's (``Module.check_against_world``)."""
    return [doc.problem(("agent", "modules", name, key), message)
            for name, mod in modules.items() for wp in world_params if wp is not None
            for key, message in mod.check_against_world(wp)]


def _skip_problems(spec: ScenarioSpec, graph: Graph, doc: Document) -> list[Problem]:
    """A phase's ``skip:`` names modules whose outputs nothing that steps in the phase reads: not another
    module, not the phase's commands, not a metric of the phase."""
    from ..graph import parse_ref

    problems: list[Problem] = []
    names = list(spec.agent.modules)
    for i, ph in enumerate(spec.schedule.phases):
        skipped = set(ph.skip)
        for k, n in enumerate(ph.skip):
            if n not in names:
                problems.append(doc.problem(("schedule", "phases", i, "skip", k), f"unknown module '{n}'"
                                            f"{suggest(n, names)}"))
                continue
            readers = sorted(m for m, srcs in graph.sources.items() if m not in skipped
                             and any(ref.module == n for ref in srcs.values()))
            if readers:
                problems.append(doc.problem(("schedule", "phases", i, "skip", k),
                                            f"'{n}' cannot be skipped in phase '{ph.name}': {', '.join(readers)} "
                                            "read its outputs and step (skip them too)"))
            commands = {**{c: str(r) for c, r in graph.commands.items()}, **ph.commands}
            for cmd, text in commands.items():
                ref = parse_ref(text)
                if ref is not None and ref.module == n:
                    problems.append(doc.problem(("schedule", "phases", i, "skip", k),
                                                f"'{n}' cannot be skipped in phase '{ph.name}': the world's "
                                                f"command '{cmd}' comes from {text}"))
            for j, m in enumerate(spec.metrics):
                ref = parse_ref(m.port) if m.port else None
                if ref is not None and ref.module == n and m.phase in (None, ph.name):
                    problems.append(doc.problem(("metrics", j, "port"), f"metric '{m.name}' reads {m.port}, but "
                                                f"'{n}' is skipped in phase '{ph.name}'"))
    return problems


def _said_once(problems: list[Problem]) -> list[Problem]:
    """A non-finite number another check also refused (``lam: .nan`` is above 1 too) is said once."""
    marks = {(p.file, p.line, p.col) for p in problems if not p.message.startswith("expected a finite number")}
    return [p for p in problems if not (p.message.startswith("expected a finite number")
                                        and (p.file, p.line, p.col) in marks)]


def _component_problems(doc: Document) -> list[Problem]:
    """Best effort when the schema failed: still check each component's params, so that
    every problem of a file is reported in one pass."""
    data, problems = doc.data, []
    plugins = data.get("plugins") if isinstance(data.get("plugins"), list) else []
    comps = []
    if isinstance(data.get("world"), dict):
        comps.append(("world", ("world",), data["world"]))
    agent = data.get("agent")
    if isinstance(agent, dict) and isinstance(agent.get("modules"), dict):
        comps += [("module", ("agent", "modules", n), m) for n, m in agent["modules"].items() if isinstance(m, dict)]
    for kind, path, raw in comps:
        if not isinstance(raw.get("type"), str):
            continue
        try:
            cls = resolve(kind, raw["type"], plugins, _scenario_folder(doc))
        except KeyError as exc:
            problems.append(doc.problem(path + ("type",), exc.args[0]))
            continue
        params = {k: v for k, v in raw.items() if k not in ("type", "inputs")}
        _params(cls, params, doc, path, problems)
    return problems


def _params(cls, raw: dict, doc: Document, path: tuple, problems: list, only: set | None = None):
    """Validate a component's params; a param that names a file reads it relative to the scenario's
    directory (the validation context ``{"base": dir}``), and problems inside such a file (a
    ScenarioError raised by its validator) are reported at that file's own lines."""
    try:
        params = cls.Params.model_validate(raw, context={"base": str(Path(doc.file).parent)})
    except ScenarioError as exc:
        problems.extend(exc.problems)
        return None
    except ValidationError as exc:
        found = pydantic_problems(exc, doc, path, cls.Params)
        if only is not None:  # a phase override: report only the keys it set
            prefix = dotted(path) + "."
            found = [p for p in found if p.path.startswith(prefix)
                     and p.path[len(prefix):].split(".")[0].split("[")[0] in only] or found
        problems.extend(found)
        return None
    bad = nonfinite_params(params, doc, path)
    if only is not None:
        prefix = dotted(path) + "."
        bad = [p for p in bad if p.path[len(prefix):].split(".")[0].split("[")[0] in only]
    seen = {(p.file, p.line, p.col) for p in problems}
    problems.extend(p for p in bad if (p.file, p.line, p.col) not in seen)  # .nan in the YAML: said once
    return None if bad else params


def _port_checker(graph: Graph, doc: Document, problems: list[Problem], reads: set[str] | None = None):
    """``port(text, path, scalar=False)``: the shape of the port ``text`` names, or None after
    reporting at ``path`` why it names none (or is not the scalar asked for); each port asked
    about is added to ``reads``."""
    from ..graph import parse_ref

    def port(text: str, path: tuple, scalar: bool = False):
        if reads is not None:
            reads.add(str(text))
        ref = parse_ref(text)
        if ref is None or ref.delayed:
            problems.append(doc.problem(path, f"expected module.port or world.output, got {text!r}"))
            return None
        key = (ref.module, ref.port)
        if key not in graph.shapes:
            names = [f"{m}.{p}" for m, p in graph.shapes]
            problems.append(doc.problem(path, f"unknown port '{text}'{suggest(text, names)}"))
            return None
        if scalar and graph.shapes[key] != ():
            problems.append(doc.problem(path, f"'{text}' has shape {graph.shapes[key]}; a scalar per run is needed"))
        return graph.shapes[key]

    return port


def _check_refs(spec: ScenarioSpec, graph: Graph, world_cls, doc: Document, axes: list[str],
                reads: set[str] | None = None) -> list[Problem]:
    """The references of metrics, records, stop criteria and expectations (figures: _check_figures)."""
    problems: list[Problem] = []
    port = _port_checker(graph, doc, problems, reads)
    seen: set = set()
    for i, m in enumerate(spec.metrics):
        path = ("metrics", i)
        builtin = m.name in ("trial_steps", "trial_return", "trials") and not (m.port or m.rms or m.event or m.column)
        if m.name in seen or (m.name in ("trial_steps", "trial_return", "trials", *world_cls.events) and not builtin
                              and not (m.event == m.name)):
            problems.append(doc.problem(path, f"metric name '{m.name}' is taken (built-in, event or listed twice)"))
        seen.add(m.name)
        if m.port:
            shape = port(m.port, path + ("port",))
            if shape is not None and len(shape) > 1:
                problems.append(doc.problem(path + ("port",), f"'{m.port}' has shape {shape}; a metric reads a "
                                            "scalar or a vector (one metric per component) per run"))
        if m.rms:
            a, b = (port(m.rms[j], path + ("rms", j)) for j in range(2))
            if a is not None and b is not None and a != b:
                problems.append(doc.problem(path + ("rms",), f"rms needs two ports of one shape, got {a} and {b}"))
        if m.event and m.event not in world_cls.events:
            problems.append(doc.problem(path + ("event",), f"unknown event '{m.event}'"
                                        f"{suggest(m.event, world_cls.events)} (events: "
                                        f"{', '.join(world_cls.events) or 'none'})"))
    phases = [p.name for p in spec.schedule.phases]
    for i, m in enumerate(spec.metrics):
        if m.phase and m.phase not in phases:
            hint = suggest(m.phase, phases)
            problems.append(doc.problem(("metrics", i, "phase"), f"unknown phase '{m.phase}'{hint}"))
    for i, r in enumerate(spec.record):
        port(r.port, ("record", i, "port"))
        if r.port in [q.port for q in spec.record[:i]]:
            problems.append(doc.problem(("record", i, "port"), f"'{r.port}' is recorded twice"))
        if r.phase and r.phase not in (phases or ["main"]):
            problems.append(doc.problem(("record", i, "phase"), f"unknown phase '{r.phase}'{suggest(r.phase, phases)}"))
    from .columns import metric_columns

    metric_names = [c.name for c in metric_columns(spec, graph.shapes, tuple(world_cls.events))]
    stops = [(("schedule", "stop", i), s) for i, s in enumerate(spec.schedule.stop)]
    stops += [(("schedule", "phases", j, "stop", i), s) for j, ph in enumerate(spec.schedule.phases)
              for i, s in enumerate(ph.stop)]
    for path, s in stops:
        if s.port:
            port(s.port, path + ("port",), scalar=True)
        elif s.metric not in metric_names:
            hint = suggest(s.metric, metric_names)
            problems.append(doc.problem(path + ("metric",), f"unknown metric '{s.metric}'{hint}"))
    for i, e in enumerate(spec.expect):
        path = ("expect", i)
        if e.versus_metric and (e.versus or e.along or e.best_over):
            problems.append(doc.problem(path, "versus_metric compares two metrics of the same runs: it takes no "
                                        "along:, best_over: or versus: (in a sweep it is judged per cell, in the "
                                        "cells where: selects)"))
        for name in (e.metric, e.versus_metric):
            if name and name not in metric_names:
                problems.append(doc.problem(path, f"unknown metric '{name}'{suggest(name, metric_names)}"
                                            f" (metrics: {', '.join(metric_names)})"))
        for key in [*e.where, *e.versus, *e.best_over, *([e.along] if e.along else [])]:
            if key not in axes:
                problems.append(doc.problem(path, f"'{key}' is not a sweep axis{suggest(key, axes)}"
                                            f" (sweep: {', '.join(axes) or 'none'})"))
    return problems


def _check_figures(spec: ScenarioSpec, graph: Graph, world_cls, doc: Document, axes: list[str],
                   reads: set[str] | None = None, asked: dict[int, set[str]] | None = None
                   ) -> tuple[list, list[Problem]]:
    """Each ``figures:`` entry validated by its kind's model, then checked by the kind itself
    (:class:`animat.figure.Figure`): the validated figures, and the problems."""
    from ..figure import FigureContext
    from ..registry import FIGURES, RegistryError
    from .columns import metric_columns

    problems: list[Problem] = []
    port = _port_checker(graph, doc, problems, reads)
    metric_names = [c.name for c in metric_columns(spec, graph.shapes, tuple(world_cls.events))]
    phases = [p.name for p in spec.schedule.phases]
    recorded = {r.port for r in spec.record}
    figures = []
    for i, entry in enumerate(spec.figures):
        path = ("figures", i)
        if entry.kind not in FIGURES:
            kinds = FIGURES.names()
            problems.append(doc.problem(path + ("kind",), f"unknown figure kind '{entry.kind}'"
                                        f"{suggest(entry.kind, kinds)} (kinds: {', '.join(kinds)})"))
            continue
        try:
            cls = FIGURES[entry.kind]
        except RegistryError as exc:
            problems.append(doc.problem(path + ("kind",), str(exc)))
            continue
        try:
            fig = cls.model_validate(entry.data())
        except ValidationError as exc:
            problems.extend(pydantic_problems(exc, doc, path, cls))
            continue
        seen = _Asked(recorded)  # the recorded ports the kind asks about: what it will draw from
        fig.check(FigureContext(doc, path, port, metric_names, seen, axes, phases, world_cls.type_name,
                                frozenset(world_cls.capabilities), problems))
        if asked is not None:
            asked[len(figures)] = seen.asked
        if reads is not None:
            reads.update(seen.asked)
        figures.append(fig)
    return figures, problems


class _Asked(set):
    """The recorded ports, remembering which a figure kind asked about (``port in recorded``)."""

    def __init__(self, items):
        super().__init__(items)
        self.asked: set[str] = set()

    def __contains__(self, port: object) -> bool:
        self.asked.add(str(port))
        return super().__contains__(port)


def _cells(scenario: Scenario, doc: Document) -> list[dict[str, Any]]:
    spec = scenario.spec
    problems = []
    for path, values in spec.sweep.items():
        if not values:
            problems.append(doc.problem(("sweep", path), "expected a non-empty list of values"))
    if problems:
        raise ScenarioError(problems)
    axes = list(spec.sweep)
    cells = [dict(zip(axes, combo, strict=True)) for combo in itertools.product(*spec.sweep.values())]
    # Validate each value once; the value's mark is its place in the sweep list.
    for path, values in spec.sweep.items():
        parts = tuple(int(p) if p.isdigit() else p for p in path.split("."))
        for j, value in enumerate(values):
            sub = doc.copy()
            try:
                _set(sub.data, path.split("."), value)
            except ValueError as exc:
                problems.append(doc.problem(("sweep", path), str(exc), key=True))
                break
            sub.data.pop("sweep", None)
            sub.values[parts] = doc.where(("sweep", path, j))
            try:
                validate(sub, list(spec.sweep))
            except ScenarioError as exc:
                problems.extend(exc.problems)
    if problems:
        raise ScenarioError(problems)
    return cells


# ----------------------------------------------------------------------------- pydantic -> located problems


def pydantic_problems(exc: ValidationError, doc: Document, prefix: tuple, model: type) -> list[Problem]:
    out = []
    for err in exc.errors(include_url=False):
        loc = _data_loc(err["loc"], _at(doc.data, prefix))
        path = prefix + loc
        kind = err["type"]
        if kind == "extra_forbidden" and loc:
            key = loc[-1]
            allowed = _fields_at(model, loc[:-1])
            hint = suggest(str(key), allowed) if allowed else ""
            listing = f" (expected one of: {', '.join(allowed)})" if allowed and not hint else ""
            out.append(doc.problem(path, f"unknown key '{key}'{hint}{listing}", key=True))
        elif kind == "missing":
            out.append(doc.problem(path[:-1], f"missing required key '{loc[-1]}'") if loc else
                       doc.problem(path, "missing value"))
            out[-1] = Problem(out[-1].file, out[-1].line, out[-1].col, dotted(path), "required key is missing")
        else:
            msg = err["msg"]
            if msg.startswith("Value error, "):
                msg = msg[len("Value error, "):]
            given = err.get("input")
            if kind not in ("model_type", "dict_type") and not isinstance(given, (dict, list)):
                msg += f" (got {given!r})"
            out.append(doc.problem(path, msg))
    return out


def _data_loc(loc: tuple, data: Any) -> tuple:
    """A pydantic error's location as a path into the data: its union and validator tags
    (``function-after[...]``) dropped, but a key of the data kept even when it looks like one."""
    out: list = []
    node = data
    for part in loc:
        if isinstance(node, dict) and part in node:
            node = node[part]
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            node = node[part]
        elif _is_tag(part):
            continue
        else:
            node = None
        out.append(part)
    return tuple(out)


def _at(data: Any, path: tuple) -> Any:
    for part in path:
        try:
            data = data[part]
        except (KeyError, IndexError, TypeError):
            return None
    return data


def _is_tag(part: Any) -> bool:
    return isinstance(part, str) and ("[" in part or part.startswith("function-"))


def _fields_at(model: Any, loc: tuple) -> list[str]:
    """The keys a model accepts at ``loc`` (walking nested models, dicts and lists)."""
    tp = model
    for part in loc:
        tp = _strip(tp)
        if isinstance(tp, type) and issubclass(tp, BaseModel):
            f = tp.model_fields.get(part) if isinstance(part, str) else None
            if f is None:
                return []
            tp = f.annotation
        elif get_origin(tp) in (dict, list):
            tp = get_args(tp)[-1]
        else:
            return []
    tp = _strip(tp)
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        return list(tp.model_fields)
    return []


def _strip(tp: Any) -> Any:
    import types
    import typing

    while True:
        origin = get_origin(tp)
        if origin is typing.Annotated:
            tp = get_args(tp)[0]
        elif origin in (typing.Union, types.UnionType):
            models = [a for a in get_args(tp) if isinstance(a, type) and issubclass(a, BaseModel)]
            others = [a for a in get_args(tp) if get_origin(a) in (dict, list)]
            tp = models[0] if models else (others[0] if others else tp)
            if not models and not others:
                return tp
        else:
            return tp


__all__ = ["Scenario", "load_scenario", "load_scenario_text", "validate", "ScenarioError"]
