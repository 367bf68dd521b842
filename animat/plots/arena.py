"""The arena: robot trajectories over the arena drawing, and a trial replayed as an animation
(thesis chapter 6; Prescott & Mayhew 1992). The learned steering over two range readings is a
``response_map`` figure (:mod:`animat.plots.response`).

Everything is drawn from recorded probes (``record: [{port: world.pose, every: tick, ...}]``) and
the scenario itself: the obstacles of a trial are rebuilt from the scenario, the run index and
the trial's layout index, exactly as the world drew them (:meth:`Arena.layout`).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, ClassVar, Literal

import numpy as np
from pydantic import Field

from ..figure import Figure, FigureContext
from .curves import _save


def _phase_index(scenario, phase: str | None) -> int:
    names = [p.name for p in scenario.spec.schedule.phases] or ["main"]
    return names.index(phase) if phase else 0


def arena_params(scenario, phase: int):
    """The world params of a phase (the phase's overrides applied)."""
    return scenario.phase_world_params[phase] if scenario.spec.schedule.phases else scenario.world_params


def trial_obstacles(scenario, run: int, phase: int, trial: int) -> tuple[object, list]:
    """(params, obstacles) of ``trial`` (0-based, within ``phase``) of run ``run``."""
    from ..module import BuildContext
    from ..seeds import RunStreams
    from ..worlds.arena import Arena

    params = arena_params(scenario, phase)
    w = Arena("world", params)
    runs = np.array([run])
    w.setup(BuildContext(1, scenario.spec.seed, runs, {}, w.dims({}), RunStreams(scenario.spec.seed, runs, "world")))
    return params, w.layout(0, trial)


def trial_landmarks(scenario, run: int, phase: int, trial: int) -> np.ndarray:
    """(N, 2) positions of every landmark (fixed, then random) of ``trial`` of run ``run``, as the world
    placed them (its phase's landmark_changes applied; a removed one is NaN)."""
    from ..module import BuildContext
    from ..seeds import RunStreams
    from ..worlds.arena import Arena

    params = arena_params(scenario, phase)
    w = Arena("world", params)
    runs = np.array([run])
    w.setup(BuildContext(1, scenario.spec.seed, runs, {}, w.dims({}), RunStreams(scenario.spec.seed, runs, "world")))
    return w.placed_landmarks(0, trial)


PALETTE = ("0.6", "tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:pink", "tab:olive")


def draw_coloured_path(ax, pose: np.ndarray, values: np.ndarray) -> list[int]:
    """The path ``pose`` (steps, 3) drawn in segments, each in the colour of its step's integer value
    (``PALETTE``; value 0 grey); returns the values that occur, for a legend."""
    from matplotlib.collections import LineCollection

    n = min(len(pose), len(values))
    if n < 2:
        return []
    v = np.asarray(values[:n]).ravel().astype(np.int64)
    seg = np.stack([pose[: n - 1, :2], pose[1:n, :2]], axis=1)
    colours = [PALETTE[int(k) % len(PALETTE)] for k in v[: n - 1]]
    ax.add_collection(LineCollection(seg, colors=colours, linewidths=1.6))
    return sorted({int(k) for k in v[: n - 1]})


def value_label(labels: list[str], k: int) -> str:
    return labels[k] if 0 <= k < len(labels) else str(k)


def draw_arena(ax, params, obstacles: list) -> None:
    """Walls, obstacles, goals and landmarks of an arena on ``ax`` (metres, equal aspect)."""
    import matplotlib.patches as mp

    from ..worlds.arena import obstacle_outline

    W, H = params.size
    if params.walls:
        ax.add_patch(mp.Rectangle((0, 0), W, H, fill=False, lw=2.0, ec="0.2"))
    for ob in obstacles:
        kind, pts = obstacle_outline(ob)
        if kind == "circle":
            ax.add_patch(mp.Circle(pts[0, :2], pts[0, 2], fc="0.55", ec="0.2"))
        elif kind == "segment":
            ax.plot(pts[:2, 0], pts[:2, 1], color="0.3", lw=max(1.0, 40 * pts[2, 0]))
        else:
            ax.add_patch(mp.Polygon(pts, closed=True, fc="0.55", ec="0.2"))
    for g in params.goals:
        ax.add_patch(mp.Circle(g.at, g.radius, fc=(0.3, 0.8, 0.3, 0.35), ec="g"))
    for m in params.landmarks:
        ax.plot(*m.at, marker="*", color="tab:orange", ms=10)
        ax.annotate(m.name or str(m.id), m.at, xytext=(3, 3), textcoords="offset points", fontsize=7)
    ax.set_xlim(-0.1, W + 0.1)
    ax.set_ylim(-0.1, H + 0.1)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])


def _pose_rows(probes: dict, key: str, run: int, phase: int) -> dict[str, np.ndarray] | None:
    if f"{key}/value" not in probes:
        return None
    keep = (probes[f"{key}/run"] == run) & (probes[f"{key}/phase"] == phase)
    return {k: probes[f"{key}/{k}"][keep] for k in ("trial", "step", "value")}


def trial_poses(probes: dict, key: str, run: int, phase: int, trial: int) -> np.ndarray:
    """The recorded (steps, 3) poses of one trial, in step order (empty when not recorded)."""
    rows = _pose_rows(probes, key, run, phase)
    if rows is None:
        return np.zeros((0, 3))
    sel = rows["trial"] == trial
    order = np.argsort(rows["step"][sel], kind="stable")
    return rows["value"][sel][order]


def _prefixes(scenario) -> list[tuple[str, dict]]:
    return [(f"cell{c}/", p) for c, p in enumerate(scenario.cells)] if scenario.cells else [("", {})]


def trajectories(scenario, probes: dict, f, path: Path) -> None:
    """Robot paths of chosen trials (``at``; default the first and last recorded) over the arena,
    one row per sweep cell; collisions marked where the recorded ``collision`` port is given."""
    import matplotlib.pyplot as plt

    phase = _phase_index(scenario, f.phase)
    prefixes = [(pre, cell) for pre, cell in _prefixes(scenario)
                if all(cell.get(k) == v for k, v in f.where.items())]
    key = f.points
    trials = list(f.at)
    if not trials:
        rows = _pose_rows(probes, prefixes[0][0] + key, f.run, phase)
        if rows is None or not len(rows["trial"]):
            raise ValueError(f"no recorded {key} for run {f.run} in phase {f.phase or 'the first'}")
        seen = np.unique(rows["trial"])
        trials = [int(seen[0]), int(seen[-1])]
    if not prefixes:
        raise ValueError(f"no sweep cell has {f.where}")
    fig, axes = plt.subplots(len(prefixes), len(trials), figsize=(3.6 * len(trials), 3.6 * len(prefixes)),
                             squeeze=False)
    used: dict[int, str] = {}
    for i, (prefix, cell) in enumerate(prefixes):
        for j, trial in enumerate(trials):
            ax = axes[i][j]
            params, obstacles = trial_obstacles(scenario.cell(cell), f.run, phase, trial)
            draw_arena(ax, params, obstacles)
            pose = trial_poses(probes, prefix + key, f.run, phase, trial)
            if f.landmarks:
                xy = trial_landmarks(scenario.cell(cell), f.run, phase, trial)
                if len(xy):
                    ax.plot(xy[:, 0], xy[:, 1], "*", color="tab:orange", ms=6, ls="none")
            if len(pose):
                if f.colour:
                    values = trial_poses(probes, prefix + f.colour, f.run, phase, trial).ravel().astype(np.int64)
                    if f.colour_when:
                        (port, want), = f.colour_when.items()
                        gate = trial_poses(probes, prefix + port, f.run, phase, trial).ravel()
                        n = min(len(values), len(gate))
                        values = np.where(gate[:n] == want, values[:n], 0)
                    for k in draw_coloured_path(ax, pose, values):
                        used.setdefault(k, value_label(f.labels, k))
                else:
                    ax.plot(pose[:, 0], pose[:, 1], color="tab:blue", lw=1.0)
                ax.plot(*pose[0, :2], "o", color="tab:green", ms=4)
                ax.plot(*pose[-1, :2], "s", color="tab:red", ms=4)
                if f.output:
                    hit = trial_poses(probes, prefix + f.output, f.run, phase, trial).ravel().astype(bool)
                    n = min(len(hit), len(pose))
                    ax.plot(pose[:n][hit[:n], 0], pose[:n][hit[:n], 1], "x", color="tab:red", ms=5)
            label = ", ".join(f"{a.split('.')[-1]}={v}" for a, v in cell.items())
            ax.set_title(f"trial {trial + 1}" + (f" — {label}" if label else ""), fontsize=8)
    if used:
        import matplotlib.lines as ml

        handles = [ml.Line2D([], [], color=PALETTE[k % len(PALETTE)], lw=2, label=name)
                   for k, name in sorted(used.items())]
        fig.legend(handles=handles, loc="lower center", ncol=min(len(handles), 5), fontsize=8, frameon=False)
    fig.suptitle(f.title or f"{scenario.name}: trajectories (run {f.run})")
    _save(fig, path)


def recorded_trials(probes: dict, key: str, run: int, phase: int) -> list[int]:
    """The trials (0-based) of ``run`` in ``phase`` with a recorded ``key``."""
    rows = _pose_rows(probes, key, run, phase)
    return [] if rows is None else [int(t) for t in np.unique(rows["trial"])]


def _listing(trials: list[int], most: int = 12) -> str:
    shown = [str(t + 1) for t in trials[:most]]
    return ", ".join(shown) + (f", … ({len(trials)} in all)" if len(trials) > most else "")


def replay(scenario, probes: dict, out: Path, trial: int, run: int = 0, phase: str | None = None,
           cell: int | None = None, pose: str = "world.pose", fps: int = 20, every: int = 1,
           progress=None, colour: str | None = None, labels: list[str] | None = None,
           estimate: str | None = None, colour_when: tuple[str, int] | None = None) -> int:
    """Render one recorded trial as an animation (GIF by Pillow, or MP4 by ffmpeg, from the suffix of
    ``out``), headless. Returns the number of frames. ``progress(frame, frames)`` is called as each
    frame is written. ``colour`` (a recorded integer port, e.g. an arbiter's ``winner``) colours the path
    by its value and names the value in the title (``labels``), where ``colour_when`` = (port, value)
    holds if given (grey elsewhere); ``estimate`` (a recorded (2,) point in the
    robot's frame, e.g. a way-finder's ``goal``) is drawn where it puts that point in the arena."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.animation as animation
    import matplotlib.patches as mp
    import matplotlib.pyplot as plt

    ph = _phase_index(scenario, phase)
    prefix = f"cell{cell}/" if scenario.cells else ""
    if scenario.cells and cell is None:
        prefix, cell = "cell0/", 0
    sc = scenario.cell(scenario.cells[cell]) if scenario.cells else scenario
    poses = trial_poses(probes, prefix + pose, run, ph, trial)
    if not len(poses):
        seen = recorded_trials(probes, prefix + pose, run, ph)
        where = f"run {run} (phase {phase or 'the first'})"
        if seen:
            hint = f"trials of {where} with a recorded {pose}: {_listing(seen)} (--trial is 1-based)"
        else:
            runs = sorted({int(r) for r in probes.get(f"{prefix}{pose}/run", [])})
            hint = (f"no trial of {where} has one" + (f"; runs recorded: {', '.join(map(str, runs))}" if runs else "")
                    + f"; record it with `record: [{{port: {pose}, every: tick}}]`")
        raise ValueError(f"trial {trial + 1} of run {run} (phase {phase or 'the first'}) has no recorded {pose}; "
                         + hint)
    extra = {}
    for what, port in (("colour", colour), ("estimate", estimate),
                       ("when", colour_when[0] if colour_when else None)):
        if port is None:
            continue
        values = trial_poses(probes, prefix + port, run, ph, trial)
        if len(values) < len(poses):
            raise ValueError(f"--{what}: {port} is not recorded for every step of trial {trial + 1} of run {run} "
                             f"({len(values)} of {len(poses)} steps); record it with `record: [{{port: {port}, "
                             "every: tick}]`")
        extra[what] = values[: len(poses)][::every]
    if "colour" in extra and "when" in extra:  # colour only the steps where the gate port has its value
        extra["colour"] = np.where(extra["when"].ravel() == colour_when[1], extra["colour"].ravel(), 0)
    params, obstacles = trial_obstacles(sc, run, ph, trial)
    poses = poses[::every]
    fig, ax = plt.subplots(figsize=(5, 5))
    draw_arena(ax, params, obstacles)
    marks = trial_landmarks(sc, run, ph, trial)
    if len(marks):
        ax.plot(marks[:, 0], marks[:, 1], "*", color="tab:orange", ms=6, ls="none")
    path_line, = ax.plot([], [], color="tab:blue", lw=1.0)
    from matplotlib.collections import LineCollection

    coloured = LineCollection([], linewidths=1.6)
    ax.add_collection(coloured)
    guess, = ax.plot([], [], "x", color="tab:red", ms=9, mew=2)
    r = params.robot.radius
    body = mp.Circle((poses[0, 0], poses[0, 1]), r, fc="tab:blue", ec="k", alpha=0.8)
    ax.add_patch(body)
    nose, = ax.plot([], [], color="k", lw=1.5)
    title = ax.set_title("")
    names = list(labels or [])

    def frame(k: int):
        x, y, a = poses[k]
        if "colour" in extra:
            v = extra["colour"].ravel().astype(np.int64)
            coloured.set_segments(np.stack([poses[:k, :2], poses[1:k + 1, :2]], axis=1))
            coloured.set_color([PALETTE[int(c) % len(PALETTE)] for c in v[:k]])
        else:
            path_line.set_data(poses[:k + 1, 0], poses[:k + 1, 1])
        body.center = (x, y)
        nose.set_data([x, x + 1.5 * r * math.cos(a)], [y, y + 1.5 * r * math.sin(a)])
        if "estimate" in extra:
            ahead, left = extra["estimate"][k]
            c, sn = math.cos(a), math.sin(a)
            guess.set_data([x + ahead * c - left * sn], [y + ahead * sn + left * c])
        text = f"{scenario.name} — run {run}, trial {trial + 1}, step {k * every}"
        if "colour" in extra:
            text += f"\n{colour}: {value_label(names, int(extra['colour'].ravel()[k]))}"
        title.set_text(text)
        return path_line, coloured, guess, body, nose, title

    anim = animation.FuncAnimation(fig, frame, frames=len(poses), blit=False)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    writer = animation.FFMpegWriter(fps=fps) if out.suffix.lower() == ".mp4" else animation.PillowWriter(fps=fps)
    anim.save(str(out), writer=writer, progress_callback=progress)
    plt.close(fig)
    return len(poses)


class Trajectories(Figure):
    """Recorded robot poses over the drawing of their trial's layout, collisions marked."""

    kind: Literal["trajectories"]
    source: ClassVar[str] = "probes"
    points: str = Field(description="the recorded pose")
    output: str | None = Field(None, description="a recorded collision flag, marked on the path")
    colour: str | None = Field(None, description="a recorded integer port (e.g. an arbiter's winner): the path "
                               "is coloured by its value, 0 grey")
    labels: list[str] = Field(default_factory=list, description="names of the colour port's values 0, 1, …, "
                              "for the legend")
    colour_when: dict[str, int] = Field(default_factory=dict, description="{recorded port: value}: colour only "
                                        "the steps where that port has that value (e.g. the priority arbiter's "
                                        "winner is the goal taxis); the others grey")
    where: dict[str, Any] = Field(default_factory=dict, description="sweep param -> value: draw only these "
                                  "cells (default: every cell, one row each)")
    landmarks: bool = Field(False, description="mark the trial's landmarks (fixed and random) with stars")
    at: list[int] = Field(default_factory=list, description="trials, 0-based (default: the first and last "
                          "recorded)")
    run: int = Field(0, ge=0, description="which run to draw")
    phase: str | None = Field(None, description="only probes of this phase")

    def check(self, ctx: FigureContext) -> None:
        ctx.needs("trajectories", self.kind)
        ctx.recorded_port(self.points, ("points",))
        ctx.recorded_port(self.output, ("output",))
        ctx.recorded_port(self.colour, ("colour",))
        for port in self.colour_when:
            ctx.recorded_port(port, ("colour_when",))
        if len(self.colour_when) > 1:
            ctx.problem(("colour_when",), "give one port")
        for k in self.where:
            ctx.axis(k)
        ctx.phase(self.phase)

    def draw(self, scenario, data, path: Path) -> None:
        trajectories(scenario, data, self, path)
