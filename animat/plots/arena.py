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

import numpy as np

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
    prefixes = _prefixes(scenario)
    key = f.points
    trials = list(f.at)
    if not trials:
        rows = _pose_rows(probes, prefixes[0][0] + key, f.run, phase)
        if rows is None or not len(rows["trial"]):
            raise ValueError(f"no recorded {key} for run {f.run} in phase {f.phase or 'the first'}")
        seen = np.unique(rows["trial"])
        trials = [int(seen[0]), int(seen[-1])]
    fig, axes = plt.subplots(len(prefixes), len(trials), figsize=(3.6 * len(trials), 3.6 * len(prefixes)),
                             squeeze=False)
    for i, (prefix, cell) in enumerate(prefixes):
        for j, trial in enumerate(trials):
            ax = axes[i][j]
            params, obstacles = trial_obstacles(scenario.cell(cell), f.run, phase, trial)
            draw_arena(ax, params, obstacles)
            pose = trial_poses(probes, prefix + key, f.run, phase, trial)
            if len(pose):
                ax.plot(pose[:, 0], pose[:, 1], color="tab:blue", lw=1.0)
                ax.plot(*pose[0, :2], "o", color="tab:green", ms=4)
                ax.plot(*pose[-1, :2], "s", color="tab:red", ms=4)
                if f.output:
                    hit = trial_poses(probes, prefix + f.output, f.run, phase, trial).ravel().astype(bool)
                    n = min(len(hit), len(pose))
                    ax.plot(pose[:n][hit[:n], 0], pose[:n][hit[:n], 1], "x", color="tab:red", ms=5)
            label = ", ".join(f"{a.split('.')[-1]}={v}" for a, v in cell.items())
            ax.set_title(f"trial {trial + 1}" + (f" — {label}" if label else ""), fontsize=8)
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
           progress=None) -> int:
    """Render one recorded trial as an animation (GIF by Pillow, or MP4 by ffmpeg, from the suffix of
    ``out``), headless. Returns the number of frames. ``progress(frame, frames)`` is called as each
    frame is written."""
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
    params, obstacles = trial_obstacles(sc, run, ph, trial)
    poses = poses[::every]
    fig, ax = plt.subplots(figsize=(5, 5))
    draw_arena(ax, params, obstacles)
    path_line, = ax.plot([], [], color="tab:blue", lw=1.0)
    r = params.robot.radius
    body = mp.Circle((poses[0, 0], poses[0, 1]), r, fc="tab:blue", ec="k", alpha=0.8)
    ax.add_patch(body)
    nose, = ax.plot([], [], color="k", lw=1.5)
    title = ax.set_title("")

    def frame(k: int):
        x, y, a = poses[k]
        path_line.set_data(poses[:k + 1, 0], poses[:k + 1, 1])
        body.center = (x, y)
        nose.set_data([x, x + 1.5 * r * math.cos(a)], [y, y + 1.5 * r * math.sin(a)])
        title.set_text(f"{scenario.name} — run {run}, trial {trial + 1}, step {k * every}")
        return path_line, body, nose, title

    anim = animation.FuncAnimation(fig, frame, frames=len(poses), blit=False)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    writer = animation.FFMpegWriter(fps=fps) if out.suffix.lower() == ".mp4" else animation.PillowWriter(fps=fps)
    anim.save(str(out), writer=writer, progress_callback=progress)
    plt.close(fig)
    return len(poses)
