"""animat worlds as Gymnasium environments (needs the extra ``animat[gym]``).

Importing this module registers them with Gymnasium::

    import gymnasium
    import animat.envs  # registers the ids below

    env = gymnasium.make("animat/GridMaze-v0", render_mode="rgb_array")

(``gymnasium.make("animat.envs:animat/GridMaze-v0")`` imports it for you.)

=========================  ================  ==================  ==============================================
id                         observation       action              the world (docs/gymnasium.md)
=========================  ================  ==================  ==============================================
``animat/CartPole-v0``     Box(4) float32    Discrete(2)         ``cartpole`` as Gymnasium's CartPole-v1
``animat/GridMaze-v0``     Discrete(cells)   Discrete(4) NESW    ``grid_maze``, the hazard maze of thesis 3.1
``animat/XTask-v0``        Box(2) float32    Discrete(2)         ``sampler``: the X task of thesis 4.3
``animat/FourArms-v0``     Discrete(1)       Discrete(4)         ``arms``: the four-arm maze of thesis 3.1
``animat/ArenaGoal-v0``    Box(rays + 2)     Box(2) in [−1, 1]   ``arena``: local navigation to a goal (ch. 6)
=========================  ================  ==================  ==============================================

Every environment takes ``render_mode="rgb_array"`` (``render()`` returns an
(H, W, 3) uint8 frame) and, where pygame is installed (the extra ``view``),
``"human"`` (a window, redrawn at every step). Keyword arguments of
``gymnasium.make`` are params of the world (e.g. ``layout=[...]`` for the maze),
merged over the defaults shown by each class.

``animat/CartPole-v0`` is the ``cartpole`` world (Barto, Sutton & Anderson 1983)
with one run, set up as Gymnasium's ``CartPole-v1``: Discrete(2) actions (0
pushes left, 1 right), the observation [x, ẋ, θ, θ̇] as float32 in the Box
(±4.8, ±inf, ±24°, ±inf), +1 reward for every step including the failing one
(``sutton_barto_reward=True``: 0, and −1 on failure), a uniform start in
(−0.05, 0.05) and termination at |x| > 2.4 or |θ| > 12°. Its dynamics agree
with CartPole-v1 step for step (tests/worlds/test_cartpole.py).

Seeding (every environment): ``reset(seed=s)`` rebuilds the world's random
stream from a seed drawn with ``self.np_random`` (itself seeded by ``s``, as
Gymnasium's ``Env.reset``), so a seeded reset is reproducible and an unseeded
one continues the stream. ``options`` of ``reset`` are accepted and ignored.
"""

from __future__ import annotations

import copy
import importlib.util
import math
from abc import ABC, abstractmethod
from typing import Any, ClassVar

import numpy as np

try:
    import gymnasium
    from gymnasium import spaces
except ImportError as exc:
    raise ImportError("animat.envs needs the extra: pip install 'animat[gym]'") from exc

from .module import BuildContext, StepContext
from .seeds import RunStreams

HUMAN = importlib.util.find_spec("pygame") is not None  # "human" rendering needs pygame (the extra view)
RENDER_MODES = ["rgb_array", "human"] if HUMAN else ["rgb_array"]


def _merge(base: dict, over: dict) -> dict:
    """``over`` merged into a copy of ``base``, mapping by mapping."""
    out = copy.deepcopy(base)
    for k, v in over.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


class WorldEnv(gymnasium.Env, ABC):
    """One run (batch row) of an animat world, with optional sensor modules, as a Gymnasium env.

    A subclass names the world (``world_type``: a class), its default params (``defaults``), the
    sensors whose outputs make the observation (``sensors``: name → (class, params)), and maps
    observations, actions and frames (``_obs``, ``_command``, ``_draw``). The world is built, reset
    and stepped exactly as the scheduler does it, so a transition is the world's own.
    """

    world_type: ClassVar[type]
    defaults: ClassVar[dict] = {}
    metadata: ClassVar[dict] = {"render_modes": RENDER_MODES, "render_fps": 10}
    id: ClassVar[str] = ""

    def __init__(self, render_mode: str | None = None, **params: Any):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            extra = " ('human' needs pygame: pip install 'animat[view]')" if render_mode == "human" else ""
            raise ValueError(f"{self.id}: render_mode {render_mode!r} is not one of "
                             f"{self.metadata['render_modes']}{extra}")
        self.render_mode = render_mode
        raw = _merge(self.defaults, params)
        self.world = self.world_type("world", self.world_type.Params.model_validate(raw))
        self.sensors: dict = {}
        self._mask = np.ones(1, bool)
        self._ctx = StepContext(True, False, np.ones(1, bool), np.zeros(1, np.int64), np.zeros(1, np.int64))
        self._world_seed: int | None = None
        self._terminated = False
        self._window = None
        self._build(0)  # replaced at the first reset; built now for the spaces

    def sensor_specs(self) -> dict:
        """name → (module class, params dict) of the sensors this env reads."""
        return {}

    def _build(self, seed: int) -> None:
        runs = np.arange(1)
        w = self.world
        w.setup(BuildContext(1, seed, runs, {}, w.dims({}), RunStreams(seed, runs, "world")))
        view = w.view() if hasattr(w, "view") else None
        self.sensors = {}
        for name, (cls, raw) in self.sensor_specs().items():
            mod = cls(name, cls.Params.model_validate(raw))
            mod.setup(BuildContext(1, seed, runs, {}, mod.dims({}), RunStreams(seed, runs, f"module:{name}"), view))
            self.sensors[name] = mod
        for port, spec in w.inputs.items():
            if not spec.optional or self._uses(port):
                shape = tuple(w.dims({}).get(s, s) if isinstance(s, str) else s for s in spec.shape)
                w.cmd[port] = np.zeros((1, *shape), dtype=spec.dtype)

    def _uses(self, port: str) -> bool:
        return True

    def _sense(self) -> None:
        for mod in self.sensors.values():
            mod.step({}, self._ctx)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None or self._world_seed is None:
            self._world_seed = int(self.np_random.integers(2**63))
            self._build(self._world_seed)
        self.world.reset(self._mask)
        for mod in self.sensors.values():
            mod.reset(self._mask)
        self._sense()
        self._terminated = False
        if self.render_mode == "human":
            self._show()
        return self._obs(), {}

    def step(self, action):
        if self._world_seed is None:
            raise gymnasium.error.ResetNeeded("call reset before step")
        if not self.action_space.contains(action):
            raise ValueError(f"{action!r} ({type(action)}) is not an action of {self.action_space}")
        if self._terminated:
            gymnasium.logger.warn("step() called after the episode terminated; call reset() first")
        self._command(action)
        self.world.step(self._mask)
        self._sense()
        out = self.world.out
        self._terminated = bool(out["done"][0])
        truncated = bool(out["truncated"][0]) if "truncated" in out else False
        if self.render_mode == "human":
            self._show()
        return self._obs(), float(out["reward"][0]), self._terminated, truncated, {}

    @abstractmethod
    def _obs(self):
        """The observation of row 0 in this environment's observation space."""

    def _command(self, action) -> None:
        self.world.cmd["action"][0] = int(action)

    # ------------------------------------------------------------------ rendering

    def render(self):
        if self.render_mode == "rgb_array":
            return self.frame()
        if self.render_mode == "human":
            self._show()
        return None

    def frame(self) -> np.ndarray:
        """The current state as an (H, W, 3) uint8 picture (matplotlib, headless)."""
        import matplotlib

        matplotlib.use("Agg", force=False)
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        fig = Figure(figsize=(4, 4), dpi=80)
        FigureCanvasAgg(fig)
        ax = fig.add_axes((0.02, 0.02, 0.96, 0.9))
        self._draw(ax)
        fig.canvas.draw()
        return np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()

    @abstractmethod
    def _draw(self, ax) -> None:
        """Draw the current state on the matplotlib axes ``ax``."""

    def _show(self) -> None:
        import pygame

        rgb = self.frame()
        if self._window is None:
            pygame.init()
            self._window = pygame.display.set_mode((rgb.shape[1], rgb.shape[0]))
            pygame.display.set_caption(self.id)
            self._clock = pygame.time.Clock()
        pygame.event.pump()
        self._window.blit(pygame.surfarray.make_surface(rgb.swapaxes(0, 1)), (0, 0))
        pygame.display.flip()
        self._clock.tick(self.metadata["render_fps"])

    def close(self) -> None:
        if self._window is not None:
            import pygame

            pygame.display.quit()
            self._window = None
        close = getattr(self.world, "close", None)
        if close is not None:
            close()


# ----------------------------------------------------------------------------- cart-pole


class CartPoleEnv(WorldEnv):
    """The ``cartpole`` world as Gymnasium's CartPole-v1 (Barto, Sutton & Anderson 1983; one run)."""

    id = "animat/CartPole-v0"
    metadata: ClassVar[dict] = {"render_modes": RENDER_MODES, "render_fps": 50}

    def __init__(self, render_mode: str | None = None, sutton_barto_reward: bool = False, **params: Any):
        from .worlds.cartpole import CartPole

        self.world_type = CartPole
        rewards = {"failure": -1.0, "step": 0.0} if sutton_barto_reward else {"failure": 1.0, "step": 1.0}
        self.defaults = {"rewards": rewards, "start": {"mode": "uniform", "scale": 0.05}}
        super().__init__(render_mode, **params, action="bang_bang")
        w = self.world  # observation bounds as Gymnasium's: twice the failure limits
        high = np.array([w.x_threshold * 2, np.inf, w.theta_threshold * 2, np.inf], dtype=np.float32)
        self.action_space = spaces.Discrete(2)
        self.observation_space = spaces.Box(-high, high, dtype=np.float32)

    def _build(self, seed: int) -> None:
        super()._build(seed)
        self.world.cmd["force"] = np.zeros(1)

    def _obs(self) -> np.ndarray:
        return self.world.out["state"][0].astype(np.float32)

    @property
    def state(self) -> np.ndarray:
        """The world's state [x, ẋ, θ, θ̇] (float64), as Gymnasium's ``CartPoleEnv.state``."""
        return self.world.s[0]

    def _command(self, action) -> None:
        self.world.cmd["force"][0] = float(action)

    def _draw(self, ax) -> None:
        import matplotlib.patches as mp

        x, _, theta, _ = self.state
        lim = self.world.x_threshold
        ax.axhline(0.0, color="0.3", lw=1)
        ax.add_patch(mp.Rectangle((x - 0.25, -0.075), 0.5, 0.15, fc="0.2"))
        length = 2 * self.world.params.length
        ax.plot([x, x + length * math.sin(theta)], [0.0, length * math.cos(theta)], color="tab:orange", lw=5,
                solid_capstyle="round")
        ax.plot([-lim, -lim], [-0.2, 0.2], color="tab:red", lw=1)
        ax.plot([lim, lim], [-0.2, 0.2], color="tab:red", lw=1)
        ax.set_xlim(-lim - 0.3, lim + 0.3)
        ax.set_ylim(-0.5, 1.5)
        ax.set_aspect("equal")
        ax.set_axis_off()
        ax.set_title(f"x = {x:+.2f} m, θ = {math.degrees(theta):+.1f}°", fontsize=9)


# ----------------------------------------------------------------------------- grid maze

HAZARD_MAZE = ["A . . . . .", ". . . H . .", ". . H . . .", ". H . . . .", "H . . . . .", ". . . . . G"]


class GridMazeEnv(WorldEnv):
    """The ``grid_maze`` world: a grid of intersections with a start, a goal and hazards (thesis 3.1, fig. 3.2).

    Defaults: the 6×6 hazard maze of scenarios/ch3_maze_*.yaml (goal +1, hazard −1, step 0),
    with no transition limit (``gymnasium.make`` adds a TimeLimit of 1000 steps, the thesis's).
    The observation is the cell index (row·cols + col); actions 0–3 are N, E, S, W; a move
    along no path leaves the agent where it is.
    """

    id = "animat/GridMaze-v0"
    defaults: ClassVar[dict] = {"layout": HAZARD_MAZE, "rewards": {"goal": 1.0, "hazard": -1.0, "step": 0.0}}

    def __init__(self, render_mode: str | None = None, **params: Any):
        from .worlds.grid_maze import GridMaze

        self.world_type = GridMaze
        super().__init__(render_mode, **params)
        self.observation_space = spaces.Discrete(self.world.rows_ * self.world.cols)
        self.action_space = spaces.Discrete(4)

    def _obs(self) -> int:
        return int(self.world.out["cell"][0])

    def _draw(self, ax) -> None:
        w = self.world
        colours = {"open": (1, 1, 1), "start": (0.85, 0.9, 1.0), "goal": (0.5, 0.85, 0.5),
                   "hazard": (0.95, 0.55, 0.5), "wall": (0.25, 0.25, 0.25)}
        from .worlds.grid_maze import SYMBOLS

        img = np.array([[colours[SYMBOLS[s]] for s in r.split()] for r in w.params.layout])
        ax.imshow(img, interpolation="nearest")
        for i in range(w.kinds.size):
            r, c = divmod(i, w.cols)
            for a, (dr, dc) in enumerate(((-1, 0), (0, 1), (1, 0), (0, -1))):
                if w.next[i, a] > i:  # each path once
                    ax.plot([c, c + dc], [r, r + dr], color="0.7", lw=1, zorder=1)
        r, c = divmod(int(w.pos[0]), w.cols)
        ax.plot(c, r, "o", color="tab:blue", ms=14, zorder=3)
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(f"cell {int(w.pos[0])}, step {int(w.t[0])}", fontsize=9)


# ----------------------------------------------------------------------------- the X task


class XTaskEnv(WorldEnv):
    """The ``sampler`` world as an immediate binary task: the X task of thesis 4.3 (figs. 4.10–4.12).

    Each episode is one step: the observation is a point of the unit square (uniform), the action
    1 or 0, the reward 1 when it matches the target (1 inside the X of two diagonal bars 0.2 wide,
    48.6% of the square) and 0 otherwise; the episode then terminates. Other targets, boxes and
    rewards: the ``sampler`` params (``target=[{"circle": {...}}]``).
    """

    id = "animat/XTask-v0"
    defaults: ClassVar[dict] = {"sampling": "random", "target": [{"x_shape": {"width": 0.2}}]}

    def __init__(self, render_mode: str | None = None, **params: Any):
        from .worlds.sampler import Sampler

        self.world_type = Sampler
        super().__init__(render_mode, **params)
        p = self.world.params
        self.observation_space = spaces.Box(np.asarray(p.low, np.float32), np.asarray(p.high, np.float32),
                                            dtype=np.float32)
        self.action_space = spaces.Discrete(2)
        self._last: int | None = None

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        self._last = None
        return super().reset(seed=seed, options=options)

    def _command(self, action) -> None:
        self._last = int(action)
        self.world.cmd["action"][0] = float(action)

    def _obs(self) -> np.ndarray:
        return self.world.out["x"][0].astype(np.float32)

    def _draw(self, ax) -> None:
        from .worlds.sampler import inside

        w = self.world
        p = w.params
        lo, hi = np.asarray(p.low, float), np.asarray(p.high, float)
        if len(lo) == 2:
            g = 120
            xs = [lo[i] + (np.arange(g) + 0.5) * (hi[i] - lo[i]) / g for i in range(2)]
            pts = np.stack(np.meshgrid(*xs), axis=-1).reshape(-1, 2)
            region = inside(p.target, pts, lo, hi).reshape(g, g)
            ax.imshow(region, origin="lower", extent=(lo[0], hi[0], lo[1], hi[1]), cmap="Greys", vmin=0, vmax=3)
            x = w.out["x"][0]
            colour = "tab:blue" if self._last is None else ("tab:green" if w.out["correct"][0] else "tab:red")
            ax.plot(x[0], x[1], "o", color=colour, ms=10)
        shown = "no output yet" if self._last is None else f"output {self._last}"
        ax.set_title(f"target {int(w.out['target'][0])}, {shown}", fontsize=9)
        ax.set_xticks([])
        ax.set_yticks([])


# ----------------------------------------------------------------------------- N arms


class FourArmsEnv(WorldEnv):
    """The ``arms`` world: choose one of N arms, the reward is the arm's (thesis 3.1, fig. 3.1).

    Defaults: rewards 0, 0.2, 0.4, 0.6 (scenarios/ch3_four_arms.yaml). One step per episode; the
    observation is the single context 0.
    """

    id = "animat/FourArms-v0"
    defaults: ClassVar[dict] = {"rewards": [0.0, 0.2, 0.4, 0.6]}

    def __init__(self, render_mode: str | None = None, **params: Any):
        from .worlds.arms import Arms

        self.world_type = Arms
        super().__init__(render_mode, **params)
        self.observation_space = spaces.Discrete(1)
        self.action_space = spaces.Discrete(len(self.world.params.rewards))

    def _obs(self) -> int:
        return 0

    def _draw(self, ax) -> None:
        w = self.world
        r = np.asarray(w.params.rewards)
        chosen = w.out["chosen"][0]
        colours = ["tab:orange" if c else "0.7" for c in chosen]
        ax.bar(np.arange(len(r)), r, color=colours)
        ax.set_xticks(np.arange(len(r)))
        ax.set_title("arm rewards (orange: chosen)" if chosen.any() else "arm rewards", fontsize=9)


# ----------------------------------------------------------------------------- arena navigation


class ArenaGoalEnv(WorldEnv):
    """Local navigation in the pymunk ``arena`` (thesis ch. 6; Prescott & Mayhew 1992), with a goal region.

    The robot (a 0.15 m disc) drives among 7 random obstacles in a 5 m × 5 m arena (a fresh layout
    every episode) towards a goal region; the episode terminates in the goal. Observation:
    the three depth readings of a ``range_finder`` (rays at −45°, 0°, +45°, 1.5 m, as
    scenarios/ch6_local_navigation.yaml) divided by the range, then the ``goal_sensor``'s bearing
    (rad) and distance (m): Box(5) float32. Action: Box(2) in [−1, 1]² (SB3's advice), mapped
    linearly onto the unicycle command [v, ω] in [min_speed, max_speed] × [−max_turn, max_turn]
    (−0.2..0.5 m/s, ±2 rad/s; a differential drive: ± max_wheel per wheel). Reward: the arena's
    terms (collision −1, goal +1, turning −0.02 per rad/s). ``rays=[angles]`` and ``range=`` change
    the rays; other keywords are arena params.
    """

    id = "animat/ArenaGoal-v0"
    metadata: ClassVar[dict] = {"render_modes": RENDER_MODES, "render_fps": 10}
    defaults: ClassVar[dict] = {
        "size": [5.0, 5.0], "robot": {"shape": "circle", "radius": 0.15},
        "layout": {"random": {"count": 7, "size": [0.2, 0.5], "clearance": 0.45}, "per": "trial"},
        "goals": [{"at": [4.2, 4.2], "radius": 0.4, "ends": True}],
        "start": {"region": [[0.3, 0.3], [1.5, 1.5]], "clearance": 0.1},
        "drive": {"kind": "unicycle", "max_speed": 0.5, "min_speed": -0.2, "max_turn": 2.0},
        "dt": 0.1, "substeps": 2, "on_collision": "stop",
        "rewards": {"collision": -1.0, "goal": 1.0, "turn": -0.02},
    }

    def __init__(self, render_mode: str | None = None, rays: list[float] | None = None, range: float = 1.5,
                 **params: Any):
        from .worlds.arena import Arena

        self.world_type = Arena
        self._rays = list(rays) if rays is not None else [-45.0, 0.0, 45.0]
        self._range = range
        super().__init__(render_mode, **params)
        n = len(self._rays)
        size = float(np.hypot(*self.world.params.size))
        low = np.array([0.0] * n + [-math.pi, 0.0], np.float32)
        high = np.array([1.0] * n + [math.pi, size], np.float32)
        self.observation_space = spaces.Box(low, high, dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (2,), np.float32)

    def sensor_specs(self) -> dict:
        from .registry import MODULES  # by type name: the engine never imports the module library

        return {"eyes": (MODULES["range_finder"], {"angles": self._rays, "range": self._range}),
                "goal": (MODULES["goal_sensor"], {})}

    def _command(self, action) -> None:
        a = np.asarray(action, np.float64)
        d = self.world.params.drive
        if d.kind == "unicycle":  # [-1, 1] onto [min_speed, max_speed] and [-max_turn, max_turn]
            drive = [d.min_speed + (a[0] + 1.0) / 2.0 * (d.max_speed - d.min_speed), a[1] * d.max_turn]
        else:
            drive = a * d.max_wheel
        self.world.cmd["drive"][0] = drive

    def _obs(self) -> np.ndarray:
        g = self.sensors["goal"].out
        return np.concatenate([self.sensors["eyes"].out["depth"][0],
                               [g["bearing"][0], g["distance"][0]]]).astype(np.float32)

    def _draw(self, ax) -> None:
        import matplotlib.patches as mp

        from .plots.arena import draw_arena

        view = self.world.view()
        draw_arena(ax, view.params, view.obstacles(0))
        x, y, a = view.pose[0]
        r = view.robot_radius
        for angle, depth in zip(self._rays, self.sensors["eyes"].out["ranges"][0]):
            t = a + math.radians(angle)
            ax.plot([x, x + depth * math.cos(t)], [y, y + depth * math.sin(t)], color="tab:red", lw=0.8)
        ax.add_patch(mp.Circle((x, y), r, fc="tab:blue", ec="k"))
        ax.plot([x, x + 1.5 * r * math.cos(a)], [y, y + 1.5 * r * math.sin(a)], color="k", lw=1.5)
        out = self.world.out
        ax.set_title(f"t = {out['trial_time'][0]:.1f} s, collisions {int(out['trial_collisions'][0])}", fontsize=9)


# ----------------------------------------------------------------------------- registration

REGISTRY: dict[str, tuple[str, dict]] = {
    "animat/CartPole-v0": ("CartPoleEnv", {"max_episode_steps": 500, "reward_threshold": 475.0}),
    "animat/GridMaze-v0": ("GridMazeEnv", {"max_episode_steps": 1000}),
    "animat/XTask-v0": ("XTaskEnv", {}),
    "animat/FourArms-v0": ("FourArmsEnv", {}),
    "animat/ArenaGoal-v0": ("ArenaGoalEnv", {"max_episode_steps": 600}),
}
ENV_IDS = tuple(REGISTRY)


def register() -> None:
    """Register animat's environments with Gymnasium (done on import; repeating it is harmless)."""
    for env_id, (cls, kw) in REGISTRY.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(env_id, entry_point=f"animat.envs:{cls}", **kw)


register()
