"""Any installed Gymnasium environment as an animat world (needs the extra ``animat[gym]``).

Description
    ``world: {type: gymnasium, id: CartPole-v1}`` runs one
    ``gymnasium.make(id, **kwargs)`` per run (row of the batch), so the
    registered wrappers apply (``TimeLimit``: 500 steps for CartPole-v1). Each run
    draws one integer seed from its own world stream when the world is built and
    passes it to its environment's first ``reset``; later resets pass no seed,
    so the environment's generator goes on (Gymnasium's seeding convention). A
    run's numbers therefore depend on the scenario's seed and the run index only,
    never on the batch it is in.

    Spaces become ports: a ``Box`` observation is the output ``obs`` (its shape,
    as float); a ``Discrete(n)`` observation is ``obs`` () as an integer 0..n−1
    (``start`` of the space subtracted) and ``onehot`` (n,), its one-hot code
    (``animat/GridMaze-v0``: the cell); a ``Discrete(n)`` action is the command ``action`` (), an integer
    0..n−1 (rounded and clipped; ``start`` of the space is added), and a ``Box``
    action is the command ``action`` of the box's shape (float, clipped to the
    box). Other spaces are refused at validation.

Commands
    ======  ===============  ==================================================
    action  () int           Discrete(n): 0..n−1 (a float command is rounded)
            (shape,) float   Box: clipped to [low, high]
    ======  ===============  ==================================================

Outputs
    =========  =============  ===========================================================
    obs        (shape,) float  the observation (Box), as float64
               () int          the observation (Discrete), 0..n−1
    onehot     (n,) float      Discrete observations only: one-hot code of obs
    reward     float           the reward of the last ``step`` (or ``rewards``' value); 0 at the
                               start of a trial
    done       bool            Gymnasium's ``terminated``: the state is terminal
    truncated  bool            Gymnasium's ``truncated`` (a time limit): the trial ends,
                               the state is not terminal
    =========  =============  ===========================================================

Reward
    The environment's own by default. ``rewards: {terminated: -1.0, step: 0.0}``
    replaces it: ``terminated`` on the transition that Gymnasium reports as
    ``terminated``, ``step`` on every other one (a truncated one included, since
    its state is not terminal). This is the 1983 pole balancer's failure signal
    on CartPole-v1 (whose own reward is +1 on every step, the failing one too):
    what the cartpole world's ``rewards: {failure: -1.0, step: 0.0}`` gives, and
    Gymnasium's ``sutton_barto_reward=True``, for any environment. The
    per-trial ``trial_return`` then sums the replaced reward; on CartPole-v1 the
    environment's return is still ``trial_steps``.

Arguments
    ``id`` (the registered id, e.g. ``CartPole-v1``; ``module:Id`` imports the
    module first, as ``gymnasium.make`` does), ``kwargs`` (passed to
    ``gymnasium.make``) and ``rewards`` (above). Shapes are read from a
    throwaway environment at validation (cached per id and kwargs).

Checkpoints
    An environment's internal state is opaque, so ``state_dict`` pickles the
    environments (classic-control environments pickle; one that does not makes
    the checkpoint unresumable, and loading it says so).
"""

from __future__ import annotations

import json
import pickle
from typing import Any, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator, model_validator

from ..module import In, Out, Params, world
from .base import World

NEEDS_EXTRA = "gymnasium needs the extra: pip install 'animat[gym]'"


def _gymnasium():
    try:
        import gymnasium
    except ImportError:
        raise ValueError(f"the world type {NEEDS_EXTRA}") from None
    return gymnasium


def _installed() -> bool:
    try:
        _gymnasium()
    except ValueError:
        return False
    return True


def _key(kwargs: dict) -> str:
    return json.dumps(kwargs, sort_keys=True, default=repr)


_SPACES: dict[tuple[str, str], dict[str, Any]] = {}  # (id, kwargs as JSON) -> what _read_spaces found


def _spaces(env_id: str, kwargs: dict) -> dict[str, Any]:
    """:func:`_read_spaces`, once per id and kwargs."""
    key = (env_id, _key(kwargs))
    if key not in _SPACES:
        _SPACES[key] = _read_spaces(env_id, kwargs)
    return _SPACES[key]


def _read_spaces(env_id: str, kwargs: dict) -> dict[str, Any]:
    """What the ports need from an environment's spaces (raises ValueError for what cannot be a port)."""
    gym = _gymnasium()
    try:
        env = gym.make(env_id, **kwargs)
    except Exception as exc:  # unknown id, bad kwargs, missing dependency of the env
        raise ValueError(f"cannot make this Gymnasium environment: {exc}") from None
    try:
        obs, act = env.observation_space, env.action_space
    finally:
        env.close()
    if isinstance(obs, gym.spaces.Box):
        info: dict[str, Any] = {"obs_shape": tuple(int(n) for n in obs.shape), "obs_n": None}
    elif isinstance(obs, gym.spaces.Discrete):
        info = {"obs_shape": (), "obs_n": int(obs.n), "obs_start": int(obs.start)}
    else:
        raise ValueError(f"its observation space {obs} is neither a Box nor Discrete")
    if isinstance(act, gym.spaces.Discrete):
        info.update(discrete=True, n=int(act.n), start=int(act.start), act_shape=())
    elif isinstance(act, gym.spaces.Box):
        info.update(discrete=False, act_shape=tuple(int(n) for n in act.shape), low=act.low.astype(np.float64),
                    high=act.high.astype(np.float64), act_dtype=act.dtype)
    else:
        raise ValueError(f"its action space {act} is neither Discrete nor Box")
    return info


class RewardOverride(BaseModel):
    model_config = ConfigDict(extra="forbid")
    terminated: float = Field(description="reward of the transition Gymnasium reports as terminated "
                              "(e.g. -1.0: the 1983 pole balancer's failure signal)")
    step: float = Field(0.0, description="reward of every other transition (truncated ones included)")


class GymnasiumParams(Params):
    kwargs: dict[str, Any] = Field(default_factory=dict, description="keyword arguments of gymnasium.make")
    id: str = Field(description="registered Gymnasium id, e.g. CartPole-v1 (module:Id imports module first)")
    rewards: RewardOverride | None = Field(None, description="replace the environment's reward: terminated on "
                                           "a terminating transition, step on every other (default: keep it)")

    @field_validator("id")
    @classmethod
    def _makes(cls, env_id: str, info: ValidationInfo) -> str:
        if _installed() and "kwargs" in info.data:  # the id made, its spaces fit ports (reported at world.id)
            _spaces(env_id, info.data["kwargs"])
        return env_id

    @model_validator(mode="after")
    def _extra(self) -> GymnasiumParams:
        _gymnasium()  # reported at world
        return self


def _symbols(prefix: str, shape: tuple) -> tuple[str, ...]:
    return (prefix,) if len(shape) == 1 else tuple(f"{prefix}_{i}" for i in range(len(shape)))


@world("gymnasium")
class GymnasiumWorld(World):
    """Any installed Gymnasium environment by id: one instance per run, Box/Discrete spaces as ports."""

    Params = GymnasiumParams
    example: ClassVar = {"id": "CartPole-v1"}
    # the ports depend on the environment: set per instance from its spaces (these are the CartPole-v1 ones)
    inputs: ClassVar = {"action": In((), np.int64, doc="Discrete: 0..n-1; Box: a vector in the box")}
    outputs: ClassVar = {
        "obs": Out(("obs",), np.float64, "the observation"),
        "reward": Out((), np.float64, "reward of the last step"),
        "done": Out((), np.bool_, "terminated: the state is terminal"),
        "truncated": Out((), np.bool_, "truncated: the trial was cut (a time limit)"),
    }

    def __init__(self, name: str, params: GymnasiumParams):
        super().__init__(name, params)
        info = self.info = _spaces(params.id, params.kwargs)
        obs = _symbols("obs", info["obs_shape"])
        if info["discrete"]:
            action = In((), np.int64, doc=f"0..{info['n'] - 1}")
        else:
            action = In(_symbols("action", info["act_shape"]), np.float64, doc="a vector in the action box")
        self.inputs = {"action": action}
        if info["obs_n"] is None:
            self.outputs = {**type(self).outputs, "obs": Out(obs, np.float64, "the observation")}
        else:
            self.outputs = {**type(self).outputs, "obs": Out((), np.int64, f"the observation, 0..{info['obs_n'] - 1}"),
                            "onehot": Out(("states",), np.float64, "one-hot code of obs")}

    def dims(self, in_shapes):
        info = self.info
        out = dict(zip(_symbols("obs", info["obs_shape"]), info["obs_shape"]))
        if info["obs_n"] is not None:
            out["states"] = info["obs_n"]
        if info["discrete"]:
            out["actions"] = info["n"]
        else:
            out.update(zip(_symbols("action", info["act_shape"]), info["act_shape"]))
        return out

    def build(self, ctx) -> None:
        self.envs: list = []
        self._seeds = np.array([int(self.rng.generator(b).integers(2**31)) for b in range(ctx.batch)], np.int64)
        self._seeded = np.zeros(ctx.batch, bool)
        self._make()

    def _make(self) -> None:
        gym = _gymnasium()
        for env in self.envs:
            env.close()
        p = self.params
        self.envs = [gym.make(p.id, **p.kwargs) for _ in range(self.batch)]

    def configure(self, params) -> None:
        changed = (params.id, _key(params.kwargs)) != (self.params.id, _key(self.params.kwargs))
        super().configure(params)
        if changed:  # new environments, seeded afresh from each run's stream
            self.info = _spaces(params.id, params.kwargs)
            self._seeds = np.array([int(self.rng.generator(b).integers(2**31)) for b in range(self.batch)], np.int64)
            self._seeded[:] = False
            self._make()

    def close(self) -> None:
        for env in self.envs:
            env.close()

    def reset(self, mask: np.ndarray) -> None:
        out = self.out
        for b in np.flatnonzero(mask):
            seed = None if self._seeded[b] else int(self._seeds[b])
            obs, _ = self.envs[b].reset(seed=seed)
            self._seeded[b] = True
            self._observe(b, obs)
        out["reward"][mask] = 0.0
        out["done"][mask] = False
        out["truncated"][mask] = False

    def step(self, mask: np.ndarray) -> None:
        info, out = self.info, self.out
        rows = np.flatnonzero(mask)
        if not len(rows):
            return
        cmd = self.cmd["action"][rows]
        if info["discrete"]:
            actions = np.clip(np.rint(cmd), 0, info["n"] - 1).astype(np.int64) + info["start"]
        else:
            actions = np.clip(cmd, info["low"], info["high"]).astype(info["act_dtype"])
        override = self.params.rewards
        for b, a in zip(rows, actions):
            obs, reward, terminated, truncated, _ = self.envs[b].step(int(a) if info["discrete"] else a)
            if override is not None:
                reward = override.terminated if terminated else override.step
            self._observe(b, obs)
            out["reward"][b] = float(reward)
            out["done"][b] = bool(terminated)
            out["truncated"][b] = bool(truncated)

    def _observe(self, b: int, obs) -> None:
        if self.info["obs_n"] is None:
            self.out["obs"][b] = obs
        else:
            k = int(obs) - self.info["obs_start"]
            self.out["obs"][b] = k
            self.out["onehot"][b] = 0.0
            self.out["onehot"][b, k] = 1.0

    # ------------------------------------------------------------------ checkpoints

    def state_dict(self) -> dict[str, np.ndarray]:
        try:
            blob = pickle.dumps(self.envs)
        except Exception:  # an environment that does not pickle: the checkpoint cannot resume it
            blob = b""
        return {"envs": np.frombuffer(blob, np.uint8).copy(), "seeds": self._seeds.copy(),
                "seeded": self._seeded.copy()}

    def load_state_dict(self, d: dict[str, np.ndarray]) -> None:
        blob = np.asarray(d["envs"], np.uint8).tobytes()
        if not blob:
            raise RuntimeError(f"the {self.params.id} environments could not be pickled, so this checkpoint "
                               "cannot resume them; run again from the start")
        self.close()
        self.envs = pickle.loads(blob)
        self._seeds[...] = d["seeds"]
        self._seeded[...] = d["seeded"]
