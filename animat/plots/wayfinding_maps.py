"""Way-finding drawn over the arena (thesis ch. 8; Prescott & Mayhew 1993): the landmark network a
``landmark_frames`` module learned, with the chain of β-units one query used, and a way-finder's
estimated goal positions against the true ones.

- ``landmark_network`` (from the run directory): the final checkpoint's state of the module for one
  run is loaded into a rebuilt agent (as ``response_map`` does); every landmark unit is drawn at the
  position of the landmark it stands for (the one with that identity: its id, else the first of that
  kind), the goal-place unit at the place's centre, and every β-unit as three links, one from each
  landmark of its frame to its target. With the recorded view of one query (``ids``, ``xy``, ``pose``)
  the module searches again from that view and the β-units its estimate came through are drawn bold.
- ``goal_estimates`` (from the probes): for every recorded query of a run, the estimate and the truth,
  both recorded in the robot's frame, turned into arena coordinates by the recorded pose and joined by a
  line; one panel per sweep cell, over the run's layout.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field

from ..figure import Figure, FigureContext
from .arena import _phase_index, arena_params, draw_arena, trial_obstacles, trial_poses
from .curves import _save, cell_label


def to_arena(pose: np.ndarray, ego: np.ndarray) -> np.ndarray:
    """Points ``ego`` (n, 2) in the robot's frame [ahead, left] to arena coordinates, by poses (n, 3)."""
    c, s = np.cos(pose[:, 2]), np.sin(pose[:, 2])
    return np.stack([pose[:, 0] + c * ego[:, 0] - s * ego[:, 1], pose[:, 1] + s * ego[:, 0] + c * ego[:, 1]], axis=1)


def identified_landmarks(scenario, run: int, phase: int, trial: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(positions (L, 2), ids (L,), kinds (L,)) of every landmark of ``trial`` of run ``run`` (fixed ones first),
    as the world placed them."""
    from ..module import BuildContext
    from ..seeds import RunStreams
    from ..worlds.arena import Arena

    params = arena_params(scenario, phase)
    w = Arena("world", params)
    runs = np.array([run])
    w.setup(BuildContext(1, scenario.spec.seed, runs, {}, w.dims({}), RunStreams(scenario.spec.seed, runs, "world")))
    xy = [np.array([m.at for m in params.landmarks], float).reshape(-1, 2)]
    kinds = [np.array([m.id if m.kind is None else m.kind for m in params.landmarks], np.int64)]
    if params.layout is not None and params.layout.landmarks is not None:
        more, more_kinds = w.landmarks_of(0, trial)
        xy.append(np.asarray(more, float).reshape(-1, 2))
        kinds.append(np.asarray(more_kinds, np.int64))
    return np.concatenate(xy), np.asarray(w.landmark_ids, np.int64), np.concatenate(kinds)


@dataclass
class NetworkDrawing:
    """What a ``landmark_network`` figure draws, in arena coordinates (m)."""

    landmarks: np.ndarray  # (L, 2) every landmark of the layout
    units: np.ndarray  # (n, 2) the landmark units, at their landmarks
    unit_ids: np.ndarray  # (n,) the identity each stands for
    goal: np.ndarray  # (2,) the goal place's unit
    links: np.ndarray  # (3 × β-units, 2, 2): frame landmark → target, three per β-unit
    chain: np.ndarray  # (3 × units of the chain, 2, 2) the same for the β-units of the query's chain
    chain_units: list  # their indices in the module's memory
    viewpoint: np.ndarray | None  # (3,) the query's pose
    in_view: np.ndarray  # (k, 2) the landmarks the module knew from the query's view
    estimate: np.ndarray | None  # (2,) where the query placed the goal (None: not located)
    params: object  # the arena's params (for its outline)
    obstacles: list


def _checkpoint_rows(scenario, run_dir: Path, cell: int, run: int):
    from ..rundir import Checkpoint, RunDir

    if run >= scenario.spec.runs:
        raise ValueError(f"run {run} does not exist (the scenario has {scenario.spec.runs} runs)")
    for path in RunDir(run_dir).checkpoints():
        state = Checkpoint.load(path)
        if state.runs is not None and state.cell == cell and run in state.runs:
            return state.rows(list(state.runs).index(run), 1, len(state.runs))
    raise FileNotFoundError(f"no checkpoint of cell {cell} in {run_dir} holds run {run}")


def network_drawing(scenario, run_dir: Path, f) -> NetworkDrawing:
    """The landmark network of ``f.module`` after run ``f.run`` of cell ``f.cell``, and the chain of the recorded
    query ``f.trial`` of ``f.phase`` (see the module docstring)."""
    from ..rundir import load_npz
    from ..scheduler import Simulation

    cells = scenario.cells or [{}]
    if f.cell >= len(cells):
        raise ValueError(f"cell {f.cell} does not exist (the scenario has {len(cells)} cells)")
    sc = scenario.cell(cells[f.cell])
    sim = Simulation(sc, np.array([f.run]))
    sim.load_components(_checkpoint_rows(scenario, run_dir, f.cell, f.run), partial=True)
    mod = sim.modules[f.module]
    if not hasattr(mod, "chain_units"):
        raise ValueError(f"'{f.module}' is a {type(mod).type_name} module, not landmark_frames")
    phase = _phase_index(sc, f.phase)
    params, obstacles = trial_obstacles(sc, f.run, phase, f.trial)
    where, ids, kinds = identified_landmarks(sc, f.run, phase, f.trial)

    def position(ident: int) -> np.ndarray:
        hit = np.flatnonzero(ids == ident)
        if not len(hit):
            hit = np.flatnonzero(kinds == ident)
        return where[hit[0]] if len(hit) else np.full(2, np.nan)

    alive_lm = np.flatnonzero(mod.lm_id[0] >= 0)
    nodes = np.full((mod.L + mod.G, 2), np.nan)
    for n in alive_lm:
        nodes[n] = position(int(mod.lm_id[0, n]))
    goal = np.asarray(params.goals[mod.params.goal].at, float) if mod.G else np.full(2, np.nan)
    if mod.G:
        nodes[mod.L + mod.params.goal] = goal

    def links(units) -> np.ndarray:
        units = np.asarray(units, np.int64)
        frames = nodes[mod.unit_frame[0, units]]  # (u, 3, 2)
        target = np.repeat(nodes[mod.unit_target[0, units]][:, None, :], 3, axis=1)
        return np.stack([frames, target], axis=2).reshape(-1, 2, 2)

    chain, viewpoint, in_view, estimate = [], None, np.zeros((0, 2)), None
    if f.ids:
        probes = load_npz(Path(run_dir) / "probes.npz")
        prefix = f"cell{f.cell}/" if scenario.cells else ""
        rows = [trial_poses(probes, prefix + port, f.run, phase, f.trial) for port in (f.ids, f.xy, f.pose)]
        if any(not len(r) for r in rows):
            raise ValueError(f"trial {f.trial} of run {f.run} has no recorded {f.ids}, {f.xy} and {f.pose}")
        view_ids, view_xy, viewpoint = (r[-1] for r in rows)
        view_ids = view_ids.astype(np.int64)
        chain = mod.chain_units(0, view_ids, view_xy, mod.L + mod.params.goal)
        in_view = nodes[mod.known_in_view(0, view_ids, view_xy)]
        g, _, n = mod.locate(0, view_ids, view_xy, mod.L + mod.params.goal)
        estimate = to_arena(viewpoint[None, :], g[None, :])[0] if n >= 0 else None
    alive = np.flatnonzero(mod.unit_alive[0])
    return NetworkDrawing(where, nodes[alive_lm], mod.lm_id[0, alive_lm].copy(), goal, links(alive), links(chain),
                          list(chain), viewpoint, in_view, estimate, params, obstacles)


def plot_network(ax, d: NetworkDrawing) -> dict:
    """Draw ``d`` on ``ax``; returns the artists by name (``links``, ``chain``, ``units``, ``goal``, ...)."""
    from matplotlib.collections import LineCollection

    draw_arena(ax, d.params, d.obstacles)
    art = {"links": LineCollection(d.links, colors=[(0.4, 0.4, 0.4, 0.18)], linewidths=0.5, zorder=2)}
    ax.add_collection(art["links"])
    art["landmarks"] = ax.scatter(*d.landmarks.T, s=10, c="0.7", marker="o", zorder=3)
    art["units"] = ax.scatter(*d.units.T, s=22, c="tab:orange", edgecolors="k", linewidths=0.4, zorder=4,
                              label="landmark units")
    art["goal"] = ax.scatter(*d.goal, s=120, c="tab:green", marker="*", edgecolors="k", zorder=6,
                             label="goal place")
    art["chain"] = LineCollection(d.chain, colors="tab:red", linewidths=1.6, zorder=5,
                                  label=f"chain of the query ({len(d.chain_units)} β-units)")
    ax.add_collection(art["chain"])
    if d.viewpoint is not None:
        art["in_view"] = ax.scatter(*d.in_view.reshape(-1, 2).T, s=60, facecolors="none", edgecolors="tab:blue",
                                    linewidths=1.0, zorder=5, label="in view")
        art["viewpoint"] = ax.scatter(*d.viewpoint[:2], s=50, c="tab:blue", marker="^", zorder=6, label="viewpoint")
        if d.estimate is not None:
            art["estimate"] = ax.scatter(*d.estimate, s=50, c="tab:red", marker="x", zorder=7, label="estimate")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return art


def landmark_network(scenario, run_dir: Path, f, path: Path) -> None:
    import matplotlib.pyplot as plt

    d = network_drawing(scenario, run_dir, f)
    fig, ax = plt.subplots(figsize=(7.0, 7.0))
    plot_network(ax, d)
    label = cell_label(scenario.cells[f.cell], scenario.spec.sweep) if scenario.cells else ""
    ax.set_title(f.title or f"{scenario.name}: {len(d.units)} landmark units, {len(d.links) // 3} β-units "
                 f"(run {f.run}{', ' + label if label else ''})", fontsize=9)
    _save(fig, path)


class LandmarkNetwork(Figure):
    """A landmark_frames module's landmark units and β-links over the arena, and one query's chain."""

    kind: Literal["landmark_network"]
    source: ClassVar[str] = "run_dir"  # the module's memory from the final checkpoint
    module: str = Field(description="the landmark_frames module")
    ids: str | None = Field(None, description="the recorded identities in view of the query (e.g. eyes.ids)")
    xy: str | None = Field(None, description="the recorded egocentric positions in view (e.g. eyes.xy)")
    pose: str | None = Field(None, description="the recorded pose of the query (world.pose)")
    phase: str | None = Field(None, description="the query's phase (default the first)")
    trial: int = Field(0, ge=0, description="the query: a trial of that phase, 0-based")
    run: int = Field(0, ge=0, description="which run to draw")
    cell: int = Field(0, ge=0, description="which sweep cell to draw")

    def check(self, ctx: FigureContext) -> None:
        ctx.needs("trajectories", self.kind)
        ctx.port(f"{self.module}.units", ctx.path + ("module",), True)
        given = [k for k in ("ids", "xy", "pose") if getattr(self, k)]
        if given and len(given) < 3:
            missing = [k for k in ("ids", "xy", "pose") if k not in given]
            ctx.problem((given[0],), f"a query needs ids, xy and pose together ({', '.join(missing)} missing)")
        for k in given:
            ctx.recorded_port(getattr(self, k), (k,))
        ctx.phase(self.phase)

    def draw(self, scenario, data, path: Path) -> None:
        landmark_network(scenario, data, self, path)

    def default_file(self, index: int) -> str:
        return f"{index:02d}-{self.kind}-{self.module}.png"


# ----------------------------------------------------------------------------- estimates against the truth


def estimate_segments(scenario, probes: dict, f, cell: int) -> tuple[np.ndarray, np.ndarray]:
    """(segments (n, 2, 2) estimate → truth in arena coordinates, located (n,)) of every recorded query of run
    ``f.run`` in ``f.phase``, for sweep cell ``cell``; unlocated queries have a NaN estimate."""
    phase = _phase_index(scenario, f.phase)
    prefix = f"cell{cell}/" if scenario.cells else ""

    def rows(port: str) -> tuple[np.ndarray, np.ndarray]:
        key = prefix + port
        if f"{key}/value" not in probes:
            raise ValueError(f"no recorded {port}")
        keep = (probes[f"{key}/run"] == f.run) & (probes[f"{key}/phase"] == phase)
        trial, step = probes[f"{key}/trial"][keep], probes[f"{key}/step"][keep]
        order = np.lexsort((step, trial))
        last = np.append(trial[order][1:] != trial[order][:-1], True)  # each trial's last record
        return trial[order][last], probes[f"{key}/value"][keep][order][last]

    trials, est = rows(f.estimate)
    for port in (f.located, f.truth, f.pose):
        t, _ = rows(port)
        if not np.array_equal(t, trials):
            raise ValueError(f"{port} and {f.estimate} are not recorded at the same trials")
    located = rows(f.located)[1].astype(bool).reshape(-1)
    truth = rows(f.truth)[1]
    truth = truth[:, f.goal] if truth.ndim == 3 else truth
    pose = rows(f.pose)[1]
    est_xy = np.where(located[:, None], to_arena(pose, est.reshape(-1, 2)), np.nan)
    return np.stack([est_xy, to_arena(pose, truth.reshape(-1, 2))], axis=1), located


def plot_estimates(ax, segments: np.ndarray, located: np.ndarray) -> dict:
    """Estimate → truth lines and estimate dots of the located queries on ``ax``; the artists by name."""
    from matplotlib.collections import LineCollection

    seg = segments[located]
    art = {"lines": LineCollection(seg, colors=[(0.8, 0.1, 0.1, 0.35)], linewidths=0.7, zorder=4)}
    ax.add_collection(art["lines"])
    art["estimates"] = ax.scatter(*seg[:, 0].reshape(-1, 2).T, s=6, c="tab:red", zorder=5, label="estimate")
    truth = np.unique(np.round(segments[:, 1], 9), axis=0)
    art["truth"] = ax.scatter(*truth.T, s=90, c="tab:green", marker="*", edgecolors="k", zorder=6, label="truth")
    return art


def goal_estimates(scenario, probes: dict, f, path: Path) -> None:
    import matplotlib.pyplot as plt

    prefixes = list(enumerate(scenario.cells)) if scenario.cells else [(0, {})]
    cols = min(len(prefixes), 4)
    rows = -(-len(prefixes) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.8 * cols, 3.8 * rows), squeeze=False)
    phase = _phase_index(scenario, f.phase)
    for ax in axes.ravel()[len(prefixes):]:
        ax.set_axis_off()
    for ax, (c, cell) in zip(axes.ravel(), prefixes):
        sc = scenario.cell(cell)
        params, obstacles = trial_obstacles(sc, f.run, phase, 0)
        draw_arena(ax, params, obstacles)
        seg, located = estimate_segments(scenario, probes, f, c)
        art = plot_estimates(ax, seg, located)
        if f.around is not None:  # a window around the truth, the arena's outline cut
            cx, cy = art["truth"].get_offsets()[0]
            ax.set_xlim(cx - f.around, cx + f.around)
            ax.set_ylim(cy - f.around, cy + f.around)
        err = np.hypot(*(seg[located, 0] - seg[located, 1]).T)
        label = cell_label(cell, scenario.spec.sweep) if cell else ""
        med = f"median {np.median(err):.2f} m" if len(err) else "none located"
        ax.set_title(f"{label}{': ' if label else ''}{located.sum()}/{len(located)} located, {med}", fontsize=8)
    fig.suptitle(f.title or f"{scenario.name}: estimated (red) and true (green) goal positions, run {f.run}",
                 fontsize=10)
    _save(fig, path)


class GoalEstimates(Figure):
    """Per query, a way-finder's estimated goal position joined to the true one, over the arena."""

    kind: Literal["goal_estimates"]
    source: ClassVar[str] = "probes"
    estimate: str = Field(description="the recorded estimate in the robot's frame (e.g. frames.goal)")
    located: str = Field(description="the recorded flag: an estimate exists (e.g. frames.located)")
    truth: str = Field(description="the recorded true position in the robot's frame (e.g. world.goal_ego)")
    pose: str = Field(description="the recorded pose of each query (world.pose)")
    goal: int = Field(0, ge=0, description="which goal of truth, when it holds several (world.goal_ego)")
    phase: str | None = Field(None, description="the queries' phase (default the first)")
    run: int = Field(0, ge=0, description="which run to draw")
    around: float | None = Field(None, gt=0.0, description="draw only this many metres around the (first) truth "
                                 "(default: the whole arena)")

    def check(self, ctx: FigureContext) -> None:
        ctx.needs("trajectories", self.kind)
        for k in ("estimate", "located", "truth", "pose"):
            ctx.recorded_port(getattr(self, k), (k,))
        ctx.phase(self.phase)

    def draw(self, scenario, data, path: Path) -> None:
        goal_estimates(scenario, data, self, path)

    def default_file(self, index: int) -> str:
        return f"{index:02d}-{self.kind}-{self.estimate.replace('.', '-')}.png"
