"""Wiring: port references, same-tick order, one-tick delays and shape inference.

An input names its source as ``module.port``, ``world.output`` or
``prev(module.port)``. Same-tick edges must form a DAG; ``prev`` is a one-tick
delay (zeros at the start of a trial) and may close a loop. Shapes are inferred
from the world outward: a port's symbols (``"n"``) are bound by the shapes that
arrive at a module's inputs or by the module's ``dims()``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np

from .errors import Problem, suggest

REF = re.compile(r"^\s*(?:prev\(\s*(?P<pm>[A-Za-z_]\w*)\.(?P<pp>\w+)\s*\)|(?P<m>[A-Za-z_]\w*)\.(?P<p>\w+))\s*$")


@dataclass(frozen=True)
class Ref:
    """A source port; ``delayed`` for ``prev(...)``."""

    module: str  # "world" for the world
    port: str
    delayed: bool = False

    def __str__(self) -> str:
        s = f"{self.module}.{self.port}"
        return f"prev({s})" if self.delayed else s


def parse_ref(text: str) -> Ref | None:
    m = REF.match(text) if isinstance(text, str) else None
    if not m:
        return None
    if m["pm"]:
        return Ref(m["pm"], m["pp"], True)
    return Ref(m["m"], m["p"], False)


@dataclass
class Graph:
    """The static plan: module order, input sources, command sources and every port's shape."""

    order: list[str]
    sources: dict[str, dict[str, Ref]]  # module -> input port -> source
    commands: dict[str, Ref]
    shapes: dict[tuple[str, str], tuple]  # (component, port) -> shape without batch
    dtypes: dict[tuple[str, str], object]
    dims: dict[str, dict[str, int]] = field(default_factory=dict)
    in_shapes: dict[str, dict[str, tuple]] = field(default_factory=dict)


def _fmt(shape: tuple) -> str:
    return "(" + ", ".join(str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")"


MODULES_PATH = ("agent", "modules")


def build_graph(world, modules: dict, agent_spec, doc) -> tuple[Graph | None, list[Problem]]:
    """Check the wiring of ``modules`` (name -> component instance) against ``world``: the references,
    the same-tick order, the shapes, then the commands; each step only once the one before it held."""
    at = doc.problem
    shapes, dtypes = _world_ports(world)
    sources, commands, problems = _references(world, modules, agent_spec, at)
    if problems:  # shapes cannot be inferred through broken wiring
        return None, problems
    order, problems = _same_tick_order(modules, sources, at)
    if problems:
        return None, problems
    dims, in_shapes, problems = _infer_shapes(modules, order, sources, shapes, dtypes, at)
    problems += _module_checks(modules, order, sources, dims, at)
    problems += _command_shapes(world, commands, shapes, at)
    graph = Graph(order, sources, commands, shapes, dtypes, dims, in_shapes)
    return (None if problems else graph), problems


def _world_ports(world) -> tuple[dict, dict]:
    """The shapes and dtypes of the world's outputs, keyed ``("world", port)``."""
    wdims = world.dims({})
    shapes = {("world", p): tuple(wdims[s] if isinstance(s, str) else s for s in spec.shape)
              for p, spec in world.outputs.items()}
    dtypes = {("world", p): spec.dtype for p, spec in world.outputs.items()}
    return shapes, dtypes


def _references(world, modules: dict, agent_spec, at) -> tuple[dict, dict, list[Problem]]:
    """Every module input and world command resolved to its source port (or a problem)."""
    problems: list[Problem] = []
    mpath = MODULES_PATH

    def check_ref(text, path) -> Ref | None:
        ref = parse_ref(text)
        if ref is None:
            problems.append(at(path, f"expected module.port, world.output or prev(module.port), got {text!r}"))
            return None
        if ref.module == "world":
            if ref.port not in world.outputs:
                names = [f"world.{o}" for o in world.outputs]
                problems.append(at(path, f"unknown port 'world.{ref.port}'{suggest(str(ref), names)}"
                                   f" ({world.type_name} outputs: {', '.join(world.outputs)})"))
                return None
        elif ref.module not in modules:
            problems.append(at(path, f"unknown module '{ref.module}'{suggest(ref.module, list(modules) + ['world'])}"))
            return None
        elif ref.port not in modules[ref.module].outputs:
            outs = modules[ref.module].outputs
            names = [f"{ref.module}.{o}" for o in outs]
            problems.append(at(path, f"unknown port '{ref.module}.{ref.port}'{suggest(str(ref), names)}"
                               f" ({ref.module} outputs: {', '.join(outs)})"))
            return None
        return ref

    sources: dict[str, dict[str, Ref]] = {}
    for name, mod in modules.items():
        spec_inputs = agent_spec.modules[name].inputs
        sources[name] = {}
        for port, text in spec_inputs.items():
            path = mpath + (name, "inputs", port)
            if port not in mod.inputs:
                problems.append(at(path, f"{name} ({mod.type_name}) has no input '{port}'"
                                   f"{suggest(port, mod.inputs)} (inputs: {', '.join(mod.inputs) or 'none'})",
                                   key=True))
                continue
            ref = check_ref(text, path)
            if ref is not None:
                sources[name][port] = ref
        for port, spec in mod.inputs.items():
            if not spec.optional and port not in spec_inputs:
                problems.append(at(mpath + (name, "inputs"), f"{name} ({mod.type_name}) needs input '{port}'"
                                   " but it is not connected"))
    commands: dict[str, Ref] = {}
    for cmd, text in agent_spec.commands.items():
        path = ("agent", "commands", cmd)
        if cmd not in world.inputs:
            problems.append(at(path, f"{world.type_name} has no command '{cmd}'{suggest(cmd, world.inputs)}"
                               f" (commands: {', '.join(world.inputs) or 'none'})", key=True))
            continue
        ref = check_ref(text, path)
        if ref is not None:
            commands[cmd] = ref
    for cmd, spec in world.inputs.items():
        if not spec.optional and cmd not in agent_spec.commands:
            problems.append(at(("agent", "commands"),
                               f"{world.type_name} needs command '{cmd}' but it is not connected"))
    return sources, commands, problems


def _same_tick_order(modules: dict, sources: dict, at) -> tuple[list[str], list[Problem]]:
    """Kahn's algorithm over the same-tick edges, stable in declaration order; a cycle is a problem."""
    deps = {n: {r.module for r in sources[n].values() if not r.delayed and r.module != "world"} for n in modules}
    order: list[str] = []
    done: set[str] = set()
    while len(order) < len(modules):
        ready = [n for n in modules if n not in done and deps[n] <= done]
        if not ready:
            cycle = _find_cycle({n: deps[n] - done for n in modules if n not in done})
            return order, [at(MODULES_PATH + (cycle[0],), "same-tick cycle " + " -> ".join(cycle + [cycle[0]])
                              + "; break it with prev(...)")]
        order.extend(ready)
        done.update(ready)
    return order, []


def _infer_shapes(modules: dict, order: list[str], sources: dict, shapes: dict, dtypes: dict,
                  at) -> tuple[dict, dict, list[Problem]]:
    """Bind shape symbols from arriving inputs, iterating to a fixpoint so that prev() loops resolve;
    fills ``shapes`` and ``dtypes`` with every module output. Returns (dims, in_shapes, problems)."""
    problems: list[Problem] = []
    dims: dict[str, dict[str, int]] = {}
    in_shapes: dict[str, dict[str, tuple]] = {n: {} for n in modules}
    pending = list(order)
    failed: set[str] = set()  # modules whose inputs had a shape error, reported
    while pending:
        progressed = False
        for name in list(pending):
            mod = modules[name]
            known = {p: shapes[(r.module, r.port)] for p, r in sources[name].items() if (r.module, r.port) in shapes}
            binding, conflict = _bind(name, mod, known, sources[name], at, MODULES_PATH)
            problems.extend(conflict)
            if conflict:
                failed.add(name)
                pending.remove(name)
                progressed = True
                continue
            binding.update(mod.dims(known))
            outs = {}
            for port, spec in mod.outputs.items():
                if all(not isinstance(s, str) or s in binding for s in spec.shape):
                    outs[port] = tuple(binding[s] if isinstance(s, str) else s for s in spec.shape)
            if len(outs) == len(mod.outputs) and len(known) == len(sources[name]):
                for port, shp in outs.items():
                    shapes[(name, port)] = shp
                    dtypes[(name, port)] = mod.outputs[port].dtype
                dims[name], in_shapes[name] = binding, known
                pending.remove(name)
                progressed = True
            elif len(outs) == len(mod.outputs):
                for port, shp in outs.items():  # publish early so a prev() consumer can resolve
                    shapes[(name, port)] = shp
                    dtypes[(name, port)] = mod.outputs[port].dtype
        if not progressed:
            blocked = _downstream(failed, pending, sources)  # waiting on an error already reported: said once
            for name in pending:
                if name not in blocked:
                    problems.append(at(MODULES_PATH + (name,), f"cannot infer the shapes of {name}'s ports "
                                       "(its inputs depend on its own outputs)"))
            break
    return dims, in_shapes, problems


def _downstream(failed: set[str], pending: list[str], sources: dict) -> set[str]:
    """The modules of ``pending`` that read, directly or through others, a module in ``failed``."""
    blocked = set(failed)
    grew = True
    while grew:
        grew = False
        for name in pending:
            if name not in blocked and any(r.module in blocked for r in sources[name].values()):
                blocked.add(name)
                grew = True
    return blocked


def _module_checks(modules: dict, order: list[str], sources: dict, dims: dict, at) -> list[Problem]:
    """Each module's own checks of its params against the shapes it met and the inputs connected."""
    problems = []
    for name in order:
        if name in dims:
            for msg in modules[name].check(dims[name]) + modules[name].check_inputs(set(sources[name])):
                problems.append(at(MODULES_PATH + (name,), msg))
    return problems


def _command_shapes(world, commands: dict, shapes: dict, at) -> list[Problem]:
    """Each world command against the shape of the port that drives it."""
    wdims = world.dims({})
    problems = []
    for cmd, ref in commands.items():
        src = shapes.get((ref.module, ref.port))
        want = world.inputs[cmd].shape
        want = tuple(wdims.get(s, s) if isinstance(s, str) else s for s in want)
        if src is not None and src != want:
            problems.append(at(("agent", "commands", cmd), f"shape mismatch: world command '{cmd}' expects "
                               f"{_fmt(want)} but {ref} gives {_fmt(src)}"))
    return problems


def _bind(name, mod, known, sources, at, mpath):
    binding: dict[str, int] = {}
    origin: dict[str, str] = {}
    problems = []
    for port, shp in known.items():
        spec = mod.inputs[port]
        ref = sources[port]
        path = mpath + (name, "inputs", port)
        if len(spec.shape) != len(shp) or any(not isinstance(s, str) and s != d for s, d in zip(spec.shape, shp)):
            problems.append(at(path, f"shape mismatch: {name}.{port} expects {_fmt(spec.shape)} "
                               f"but {ref} gives {_fmt(shp)}"))
            continue
        if np.issubdtype(np.dtype(spec.dtype), np.integer):
            pass  # integer inputs accept any source; values are cast on use
        for s, d in zip(spec.shape, shp):
            if isinstance(s, str):
                if s in binding and binding[s] != d:
                    problems.append(at(path, f"shape mismatch: {name}.{port} has {s}={d} from {ref} but "
                                       f"{s}={binding[s]} from {origin[s]}"))
                binding.setdefault(s, d)
                origin.setdefault(s, str(ref))
    return binding, problems


def _find_cycle(deps: dict[str, set[str]]) -> list[str]:
    start = next(iter(deps))
    path, seen = [start], {start: 0}
    while True:
        nxt = sorted(deps[path[-1]], key=list(deps).index)[0]
        if nxt in seen:
            return path[seen[nxt]:]
        seen[nxt] = len(path)
        path.append(nxt)
