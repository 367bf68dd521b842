"""What a scenario is, as a picture: its module graph, and what flowed through it at one tick.

:func:`graph_picture` lays the graph out in columns by same-tick depth (the world's outputs
on the left, the world's commands on the right), one box per module with its input ports
on the left edge and its output ports on the right, and draws every wire: same-tick edges
solid, ``prev(...)`` edges (a one-tick delay) dashed, commands bold. :func:`trace_tick`
re-runs one run of a run directory's job, deterministically (the same scenario, seed and
run index give bit-identical numbers, batched or not), up to one tick of one trial, and
captures what every module read and emitted at that tick; the picture then shows those
values beside the ports. Used by ``animat explain`` (cli/explain.py).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .graph import Ref


@dataclass
class Node:
    """A box of the picture: a module, the world's outputs, or the world's commands."""

    name: str
    title: str
    inputs: list[str]
    outputs: list[str]
    column: int
    row: float = 0.0


@dataclass
class Picture:
    """The laid-out graph: boxes and wires (source node, port, target node, port, kind)."""

    nodes: dict[str, Node]
    edges: list[tuple[str, str, str, str, str]]  # kind: "tick", "prev" or "command"
    columns: int = 0


@dataclass
class Trace:
    """What each module read (inputs) and emitted (outputs) at one tick of one run."""

    run: int
    phase: str
    trial: int  # 1-based, within the phase
    tick: int  # 0-based step within the trial
    world: dict[str, np.ndarray] = field(default_factory=dict)  # the world's outputs the modules saw
    inputs: dict[str, dict[str, np.ndarray]] = field(default_factory=dict)
    outputs: dict[str, dict[str, np.ndarray]] = field(default_factory=dict)
    commands: dict[str, np.ndarray] = field(default_factory=dict)


WORLD_OUT, WORLD_CMD = "world", "world commands"


def layout(scenario) -> Picture:
    """Columns by same-tick depth: a module sits one column right of its deepest same-tick source."""
    g = scenario.graph
    depth: dict[str, int] = {}
    for name in g.order:  # topological: every same-tick source is placed already
        srcs = [r.module for r in g.sources[name].values() if not r.delayed and r.module != "world"]
        depth[name] = 1 + max((depth[s] for s in srcs), default=0)
    last = max(depth.values(), default=0) + 1
    read = {r.port for refs in g.sources.values() for r in refs.values() if r.module == "world"}
    world_outs = [p for p in _world_ports(scenario) if p in read]
    nodes = {WORLD_OUT: Node(WORLD_OUT, f"world ({scenario.world_cls.type_name})", [], world_outs, 0)}
    for name in g.order:
        outs = [p for (m, p) in g.shapes if m == name]
        title = f"{name} ({scenario.module_classes[name].type_name})"
        nodes[name] = Node(name, title, list(g.sources[name]), outs, depth[name])
    nodes[WORLD_CMD] = Node(WORLD_CMD, "world commands", list(g.commands), [], last)
    edges = []
    for name in g.order:
        for port, ref in g.sources[name].items():
            edges.append((_node(ref), ref.port, name, port, "prev" if ref.delayed else "tick"))
    for cmd, ref in g.commands.items():
        edges.append((_node(ref), ref.port, WORLD_CMD, cmd, "command"))
    for col in range(last + 1):
        members = [n for n in nodes.values() if n.column == col]
        y = 0.0
        for n in members:
            n.row = y
            y += _height(n) + 0.8
    return Picture(nodes, edges, last + 1)


def _node(ref: Ref) -> str:
    return WORLD_OUT if ref.module == "world" else ref.module


def _world_ports(scenario) -> list[str]:
    return [p for (m, p) in scenario.graph.shapes if m == "world"]


def _height(n: Node) -> float:
    return 0.9 + 0.45 * max(len(n.inputs), len(n.outputs), 1)


# ----------------------------------------------------------------------------- tracing a tick


class NoSuchTick(ValueError):
    """The run never reached the asked-for tick (a shorter trial, or a trial it did not run)."""


def trace_tick(scenario, run: int, phase: str | None, trial: int, tick: int) -> Trace:
    """Re-run run ``run`` of ``scenario`` (one sweep cell already applied) to tick ``tick`` (0-based
    step) of trial ``trial`` (1-based) of ``phase`` (default the first) and capture that tick."""
    from .scheduler import Simulation

    names = [p.name for p in scenario.spec.schedule.phases] or ["main"]
    ph = names.index(phase) if phase else 0
    sim = Simulation(scenario, np.array([run]))
    trace = Trace(run, names[ph], trial, tick)
    order = list(scenario.graph.order)
    lasted: dict[int, int] = {}

    def here() -> bool:
        return bool(sim.phase == ph and sim.in_phase and sim.ctx.active[0]
                    and sim.trial_in_phase[0] == trial - 1 and sim.steps[0] == tick)

    def snap(d: dict) -> dict[str, np.ndarray]:
        return {k: np.array(v[0], copy=True) for k, v in d.items()}

    def wrap(i: int, step):
        name = order[i]

        def traced(x, ctx):
            if i == 0 and sim.phase == ph and sim.ctx.active[0]:
                lasted[int(sim.trial_in_phase[0])] = int(sim.steps[0])
            at = here()
            if at and i == 0:
                trace.world = snap(sim.world.out)
            if at:
                trace.inputs[name] = snap(x)
            out = step(x, ctx)
            if at:
                trace.outputs[name] = snap(out)
                if i == len(order) - 1:
                    trace.commands = snap(sim.world.cmd)
                    sim.interrupt = True  # stop at the end of this tick
            return out

        return traced

    sim.wrap_steps(lambda i, name, step: wrap(i, step))
    if not order:
        raise ValueError("the scenario has no modules to trace")
    sim.run()
    if not trace.outputs:
        if trial - 1 not in lasted:
            raise NoSuchTick(f"run {run} has no trial {trial} in phase {names[ph]}")
        raise NoSuchTick(f"trial {trial} of run {run} (phase {names[ph]}) has ticks 0..{lasted[trial - 1]}; "
                         f"there is no tick {tick}")
    return trace


def value_text(v: Any, width: int = 4) -> str:
    """A port's value, short: a number, a vector's first ``width`` entries, or a shape and mean."""
    a = np.asarray(v)
    if a.dtype == bool and a.ndim == 0:
        return str(bool(a)).lower()
    if a.ndim == 0:
        return f"{a.item():.4g}" if np.issubdtype(a.dtype, np.floating) else str(a.item())
    if a.ndim == 1:
        items = [value_text(x) for x in a[:width]]
        return "[" + ", ".join(items) + (f", … ({len(a)})" if len(a) > width else "") + "]"
    return f"{'×'.join(map(str, a.shape))} array, mean {float(np.mean(a)):.4g}"


def trace_lines(trace: Trace, scenario) -> list[str]:
    """The trace as text: each module's inputs (with their sources) and outputs, in tick order."""
    g = scenario.graph
    lines = [f"run {trace.run}, phase {trace.phase}, trial {trace.trial}, tick {trace.tick}"
             " (re-run from the scenario and seed)"]
    for name in g.order:
        lines.append(f"{name} ({scenario.module_classes[name].type_name})")
        for port, ref in g.sources[name].items():
            lines.append(f"  in  {port:<12} ← {str(ref):<24} {value_text(trace.inputs[name][port], 6)}")
        for port, v in trace.outputs[name].items():
            lines.append(f"  out {port:<12} {'':<26} {value_text(v, 6)}")
    lines.append("world commands")
    for cmd, ref in g.commands.items():
        lines.append(f"  {cmd:<16} ← {str(ref):<24} {value_text(trace.commands[cmd], 6)}")
    return lines


# ----------------------------------------------------------------------------- drawing


COLOURS = {"tick": "0.35", "prev": "tab:orange", "command": "tab:green"}


def draw(scenario, out: Path, trace: Trace | None = None) -> Path:
    """Draw the graph (with ``trace``'s values) to ``out`` (.svg or .png, by suffix)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

    plt.rcParams["svg.fonttype"] = "none"  # SVG text stays text (searchable, selectable)
    pic = layout(scenario)
    col_w, box_w = 6.0 if trace else 4.2, 2.6
    tall = max(n.row + _height(n) for n in pic.nodes.values())
    fig, ax = plt.subplots(figsize=(max(6.0, col_w * pic.columns * 0.75), max(3.0, tall * 0.55 + 1.2)))
    anchors: dict[tuple[str, str, str], tuple[float, float]] = {}
    for n in pic.nodes.values():
        x0, y0, h = n.column * col_w, -n.row, _height(n)
        face = "#eef3fb" if n.name not in (WORLD_OUT, WORLD_CMD) else "#e8f4e6"
        ax.add_patch(FancyBboxPatch((x0, y0 - h), box_w, h, boxstyle="round,pad=0.05", fc=face, ec="0.3"))
        ax.text(x0 + box_w / 2, y0 - 0.35, n.title, ha="center", va="center", fontsize=8, weight="bold")
        for i, p in enumerate(n.inputs):
            y = y0 - 0.9 - 0.45 * i
            anchors[(n.name, "in", p)] = (x0, y)
            ax.plot(x0, y, "o", color="0.3", ms=3)
            ax.text(x0 + 0.1, y, p, ha="left", va="center", fontsize=7)
        for i, p in enumerate(n.outputs):
            y = y0 - 0.9 - 0.45 * i
            anchors[(n.name, "out", p)] = (x0 + box_w, y)
            ax.plot(x0 + box_w, y, "o", color="0.3", ms=3)
            ax.text(x0 + box_w - 0.1, y, p, ha="right", va="center", fontsize=7)
            if trace is not None:
                v = trace.world.get(p) if n.name == WORLD_OUT else trace.outputs.get(n.name, {}).get(p)
                if v is not None:
                    ax.text(x0 + box_w + 0.12, y + 0.12, value_text(v), ha="left", va="bottom", fontsize=6,
                            color="tab:blue")
        if trace is not None and n.name == WORLD_CMD:
            for i, p in enumerate(n.inputs):
                if p in trace.commands:
                    ax.text(x0 + box_w + 0.12, y0 - 0.9 - 0.45 * i, value_text(trace.commands[p]), ha="left",
                            va="center", fontsize=6, color="tab:blue")
    top = 0.6
    for src, sport, dst, dport, kind in pic.edges:
        a, b = anchors[(src, "out", sport)], anchors[(dst, "in", dport)]
        backwards = b[0] <= a[0]
        if backwards:  # an arc above: its peak is half the control point's offset, 0.35·distance
            top = max(top, b[1] + 0.5 * 0.35 * float(np.hypot(b[0] - a[0], b[1] - a[1])) + 0.3)
        ax.add_patch(FancyArrowPatch(a, b, arrowstyle="-|>", mutation_scale=8, lw=1.6 if kind == "command" else 0.9,
                                     color=COLOURS[kind], linestyle="--" if kind == "prev" else "-",
                                     connectionstyle=f"arc3,rad={0.35 if backwards else 0.08}"))
    ax.plot([], [], color=COLOURS["tick"], label="same tick")
    ax.plot([], [], color=COLOURS["prev"], linestyle="--", label="prev(): one tick later")
    ax.plot([], [], color=COLOURS["command"], lw=1.6, label="command to the world")
    ax.legend(loc="lower right", fontsize=7, frameon=False)
    title = scenario.name
    if trace is not None:
        title += f" — run {trace.run}, {trace.phase} trial {trace.trial}, tick {trace.tick}"
    ax.set_title(title, fontsize=10)
    ax.set_xlim(-0.5, (pic.columns - 1) * col_w + box_w + (2.5 if trace else 0.5))
    ax.set_ylim(-tall - 0.8, top)
    ax.set_axis_off()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, bbox_inches="tight")
    plt.close(fig)
    return out
