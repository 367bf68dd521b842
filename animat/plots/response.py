"""What a trained agent does over a grid of its inputs: the learned force of the pole balancer over
(θ, θ̇), the learned steering over two range readings — drawn from the final checkpoint.

The run's last state is loaded into a fresh :class:`~animat.scheduler.Simulation` of G = grid²
copies of one run, the world's flags (``done``, events) cleared and its reward 0. The chosen input
port (a world output or a module output) is overwritten with the grid points, every module
downstream of it steps once with learning off and no exploration noise (``deterministic``), and
the chosen output port is read. Nothing is written back to the run.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..rundir import CHECKPOINTS, Checkpoint, RunDir, plan_jobs
from .curves import _save


def evaluate_grid(scenario, run_dir: Path, f) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(xs, ys, values[ny, nx]) of ``f.output`` over ``f.ranges`` of ``f.input``'s ``f.dims``."""
    from ..graph import parse_ref
    from ..scheduler import Simulation

    if scenario.cells:  # a sweep: the first cell's agent
        scenario = scenario.cell(scenario.cells[0])
    state, job_runs = _checkpoint_of(scenario, RunDir(run_dir), f.run)
    n = f.grid
    xs = np.linspace(*f.ranges[0], n)
    ys = np.linspace(*f.ranges[1], n)
    sim = Simulation(scenario, np.full(n * n, f.run))
    B = n * n
    sim.load_components(state.rows(job_runs.index(f.run), B, len(job_runs)), partial=True)
    sim.ctx.learn, sim.ctx.deterministic = False, True
    sim.ctx.active[:] = True
    src, out = parse_ref(f.input), parse_ref(f.output)
    points = np.array(f.fixed or [0.0] * _port(sim, src).shape[1], dtype=float)
    grid = np.repeat(points[None, :], B, axis=0)
    gx, gy = np.meshgrid(xs, ys)
    grid[:, f.dims[0]], grid[:, f.dims[1]] = gx.ravel(), gy.ravel()
    downstream = _downstream(scenario.graph, src.module)
    for name, arr in sim.world.out.items():  # a live, non-terminal state: no failure, no reward
        if arr.dtype == np.bool_ or name == "reward":
            arr[...] = 0
    if src.module == "world":
        sim.world.out[src.port][...] = grid
    for name, (step, x, ctx) in zip(scenario.graph.order, sim.plan):
        if name == src.module:
            sim.modules[name].out[src.port][...] = grid
        elif name in downstream:
            step(x, ctx)
    value = np.asarray(_port(sim, out), dtype=float).reshape(B, -1)[:, f.component]
    return xs, ys, value.reshape(n, n)


def response_map(scenario, run_dir: Path, f, path: Path) -> None:
    """An image of the output over the two chosen input dimensions (others at ``fixed``)."""
    import matplotlib.pyplot as plt

    xs, ys, v = evaluate_grid(scenario, run_dir, f)
    fig, ax = plt.subplots(figsize=(5.2, 4.2))
    top = float(np.abs(v).max()) or 1.0
    signed = v.min() < 0 < v.max()  # a diverging map centred on 0, so that white is the boundary
    im = ax.pcolormesh(xs, ys, v, shading="auto", cmap="coolwarm",
                       vmin=-top if signed else None, vmax=top if signed else None)
    fig.colorbar(im, ax=ax, label=f.output + (f"[{f.component}]" if f.component else ""))
    labels = f.labels or [f"{f.input}[{d}]" for d in f.dims]
    ax.set_xlabel(labels[0])
    ax.set_ylabel(labels[1])
    ax.set_title(f.title or f"{scenario.name}: {f.output} after training (run {f.run})", fontsize=9)
    _save(fig, path)


def _port(sim, ref) -> np.ndarray:
    return sim.world.out[ref.port] if ref.module == "world" else sim.modules[ref.module].out[ref.port]


def _downstream(graph, start: str) -> set[str]:
    """Modules that read ``start`` (directly or through others) within the same tick."""
    reached, frontier = set(), {start}
    while frontier:
        nxt = set()
        for name in graph.order:
            if name in reached or name == start:
                continue
            if any(not ref.delayed and ref.module in frontier for ref in graph.sources[name].values()):
                nxt.add(name)
        reached |= nxt
        frontier = nxt
    return reached


def _checkpoint_of(scenario, rd: RunDir, run: int) -> tuple[Checkpoint, list[int]]:
    if run >= scenario.spec.runs:
        raise ValueError(f"run {run} does not exist (the scenario has {scenario.spec.runs} runs)")
    for path in rd.checkpoints():
        state = Checkpoint.load(path)
        if state.runs is not None and state.cell == 0 and run in state.runs:
            return state, state.runs
    for job in plan_jobs(scenario):  # run directories written before meta/runs was saved
        if job.cell == 0 and run in job.runs and rd.checkpoint(job).exists():
            return rd.read_checkpoint(job), list(job.runs)
    raise FileNotFoundError(f"no checkpoint in {rd.path / CHECKPOINTS} holds run {run}")
