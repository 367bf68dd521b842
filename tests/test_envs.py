"""Gymnasium both ways: animat/CartPole-v0 under Gymnasium's env checker, and the `gymnasium` world."""

from __future__ import annotations

import sys
import textwrap
import warnings

import numpy as np
import pytest

from animat.dsl import ScenarioError, load_scenario_text
from animat.scheduler import Simulation
from animat.seeds import generator


@pytest.fixture
def gym():
    return pytest.importorskip("gymnasium")


@pytest.fixture
def envs(gym):
    import animat.envs

    return animat.envs


def _checker_warnings(env, **kw) -> set[str]:
    from gymnasium.utils.env_checker import check_env

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env, **kw)
    return {str(w.message) for w in caught}


# ----------------------------------------------------------------------------- animat as a Gymnasium env


def test_env_checker_passes(gym, envs):
    env = gym.make("animat/CartPole-v0", render_mode="rgb_array")
    ours = _checker_warnings(env.unwrapped)  # the render check too
    theirs = _checker_warnings(gym.make("CartPole-v1").unwrapped, skip_render_check=True)  # needs pygame
    # the only warnings are those CartPole-v1 itself gets: its velocity bounds are infinite
    assert ours <= theirs, ours - theirs
    assert all("infinity" in w for w in ours)


OTHER_IDS = ("animat/GridMaze-v0", "animat/XTask-v0", "animat/FourArms-v0", "animat/ArenaGoal-v0")


@pytest.mark.parametrize("env_id", OTHER_IDS)
def test_every_registered_world_passes_the_env_checker(gym, envs, env_id):
    assert set(envs.ENV_IDS) == {"animat/CartPole-v0", *OTHER_IDS}
    env = gym.make(env_id, render_mode="rgb_array")
    assert _checker_warnings(env.unwrapped) == set()  # not one warning, the render check included
    assert "rgb_array" in env.metadata["render_modes"]


@pytest.mark.parametrize("env_id", ("animat/CartPole-v0", *OTHER_IDS))
def test_rgb_array_frames_show_the_state(gym, envs, env_id):
    env = gym.make(env_id, render_mode="rgb_array")
    env.reset(seed=2)
    env.action_space.seed(2)
    first = env.render()
    assert first.dtype == np.uint8 and first.ndim == 3 and first.shape[2] == 3 and first.shape[0] > 100
    assert len(np.unique(first.reshape(-1, 3), axis=0)) > 3  # a picture, not a blank
    for _ in range(5):
        _, _, term, trunc, _ = env.step(env.action_space.sample())
        if term or trunc:
            break
    assert not np.array_equal(env.render(), first)  # the frame follows the state


@pytest.mark.parametrize("env_id", OTHER_IDS)
def test_seeded_resets_replay_the_same_episode(gym, envs, env_id):
    def episode(seed: int) -> list:
        env = gym.make(env_id)
        obs, _ = env.reset(seed=seed)
        env.action_space.seed(seed)
        seen = [np.asarray(obs).tolist()]
        for _ in range(20):
            obs, r, term, trunc, _ = env.step(env.action_space.sample())
            seen.append((np.asarray(obs).tolist(), r))
            if term or trunc:
                obs, _ = env.reset()
                seen.append(np.asarray(obs).tolist())
        return seen

    assert episode(5) == episode(5)
    if env_id != "animat/FourArms-v0":  # one context: every observation of the arms is 0
        assert episode(5) != episode(6)


def test_human_rendering_needs_pygame(gym, envs, monkeypatch):
    if envs.HUMAN:
        monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
        env = gym.make("animat/GridMaze-v0", render_mode="human")
        env.reset(seed=0)
        assert env.step(1)[0] in env.observation_space and env.render() is None
        env.close()
    else:
        assert envs.RENDER_MODES == ["rgb_array"]
        with pytest.raises(ValueError, match=r"'human' needs pygame: pip install 'animat\[view\]'"):
            envs.GridMazeEnv(render_mode="human")


def test_maze_env_is_the_grid_maze_world(gym, envs):
    env = gym.make("animat/GridMaze-v0")
    assert env.spec.max_episode_steps == 1000  # the thesis's limit of a trial
    assert env.reset(seed=0)[0] == 0  # the start A, top left
    assert env.step(0)[:3] == (0, 0.0, False)  # north: no path, stays
    assert env.step(1)[:3] == (1, 0.0, False)  # east
    for a in (2, 2):  # south, south: (1, 1), (2, 1); the next south is the hazard (3, 1)
        obs, r, term, _, _ = env.step(a)
    assert (obs, r, term) == (13, 0.0, False)
    obs, r, term, _, _ = env.step(2)
    assert (obs, r, term) == (19, -1.0, False)  # entering a hazard is punished; the episode goes on


def test_x_task_env_scores_one_output(gym, envs):
    from animat.worlds.sampler import inside

    env = gym.make("animat/XTask-v0")
    env.reset(seed=3)
    rewards = []
    for _ in range(200):
        x, _ = env.reset()
        spec = env.unwrapped.world.params
        target = bool(inside(spec.target, x[None].astype(float), np.zeros(2), np.ones(2))[0])
        obs, r, term, trunc, _ = env.step(1)
        assert term and not trunc and r == float(target)
        np.testing.assert_array_equal(obs, x)
        rewards.append(r)
    assert 0.40 < np.mean(rewards) < 0.58  # the X covers 48.6% of the square


def test_arena_env_drives_the_robot_to_its_goal(gym, envs):
    env = gym.make("animat/ArenaGoal-v0", layout={"random": {"count": 0}})
    obs, _ = env.reset(seed=1)
    assert obs.shape == (5,) and np.all(obs[:3] <= 1.0)
    for _ in range(400):  # steer at the goal: turn by its bearing, full speed ahead
        bearing = float(obs[3])
        obs, r, term, trunc, _ = env.step(np.array([1.0, np.clip(2 * bearing, -1, 1)], np.float32))
        if term or trunc:
            break
    assert term and not trunc and 0.9 < r <= 1.0  # the goal's +1, less a little turning cost


def test_registered_on_import(gym, envs):
    spec = gym.spec("animat/CartPole-v0")
    assert spec.max_episode_steps == 500 and spec.entry_point == "animat.envs:CartPoleEnv"
    envs.register()  # again: harmless
    env = gym.make("animat/CartPole-v0")
    assert env.action_space == gym.spaces.Discrete(2)
    v1 = gym.make("CartPole-v1")
    assert env.observation_space == v1.observation_space  # Gymnasium's bounds, float32
    with warnings.catch_warnings(), pytest.raises(ValueError, match="render_mode 'ansi' is not one of"):
        warnings.simplefilter("ignore")  # gymnasium.make warns first that "ansi" is not declared
        gym.make("animat/CartPole-v0", render_mode="ansi")


def test_random_policy_episode(gym, envs):
    env = gym.make("animat/CartPole-v0")
    env.action_space.seed(0)
    obs, info = env.reset(seed=0)
    assert obs in env.observation_space and info == {} and np.all(np.abs(obs) < 0.05)
    total, steps = 0.0, 0
    while True:
        obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
        total += reward
        steps += 1
        assert obs in env.observation_space and obs.dtype == np.float32
        if terminated or truncated:
            break
    assert terminated and not truncated and 5 < steps < 200
    assert total == steps  # +1 for every step, the failing one included
    x, _, theta, _ = obs
    assert abs(x) > 2.4 or abs(theta) > 12 * 2 * np.pi / 360


def test_follows_cartpole_v1_from_the_same_state(gym, envs):
    ours, theirs = gym.make("animat/CartPole-v0"), gym.make("CartPole-v1")
    ours.reset(seed=4)
    theirs.reset(seed=4)
    theirs.unwrapped.state = ours.unwrapped.state.copy()
    actions = np.random.default_rng(1).integers(0, 2, 400)
    for a in actions:
        a_obs, a_r, a_term, a_trunc, _ = ours.step(int(a))
        b_obs, b_r, b_term, b_trunc, _ = theirs.step(int(a))
        np.testing.assert_array_equal(a_obs, b_obs)
        np.testing.assert_allclose(ours.unwrapped.state, theirs.unwrapped.state, rtol=0, atol=1e-12)
        assert (a_r, a_term, a_trunc) == (b_r, b_term, b_trunc)
        if a_term:
            break
    assert a_term


def test_seeding_time_limit_and_rewards(gym, envs):
    env = gym.make("animat/CartPole-v0")
    a = env.reset(seed=9)[0]
    b = env.reset()[0]
    assert not np.array_equal(a, b)
    np.testing.assert_array_equal(env.reset(seed=9)[0], a)
    np.testing.assert_array_equal(env.reset()[0], b)  # an unseeded reset continues the seeded stream
    short = gym.make("animat/CartPole-v0", max_episode_steps=3)
    short.reset(seed=0)
    flags = [short.step(i % 2)[2:4] for i in range(3)]
    assert flags == [(False, False), (False, False), (False, True)]
    sb = gym.make("animat/CartPole-v0", sutton_barto_reward=True)
    sb.reset(seed=0)
    rewards = []
    while True:
        _, r, term, _, _ = sb.step(1)
        rewards.append(r)
        if term:
            break
    assert rewards[-1] == -1.0 and set(rewards[:-1]) == {0.0}


# ----------------------------------------------------------------------------- Gymnasium inside animat

LEARNER = textwrap.dedent("""\
    name: gym
    world: {type: gymnasium, id: CartPole-v1}
    agent:
      modules:
        critic: {type: td_critic, inputs: {features: world.obs, reward: world.reward, done: world.done}}
        actor: {type: bernoulli_actor, inputs: {features: world.obs, error: critic.td_error}}
      commands: {action: actor.action}
    schedule: {trials: 6}
    """)

CONSTANT = textwrap.dedent('''\
    from typing import ClassVar

    import numpy as np
    from pydantic import Field

    from animat.module import Module, Out, Params


    class ConstantParams(Params):
        value: int = Field(1, description="the action")


    class Constant(Module):
        """Always the same action."""

        Params = ConstantParams
        outputs: ClassVar = {"action": Out((), np.int64)}
        example: ClassVar = {"params": {}, "inputs": {}}

        def step(self, x, ctx):
            np.copyto(self.out["action"], self.params.value, where=ctx.active)
            return self.out
    ''')


@pytest.fixture
def constant_actor(tmp_path, monkeypatch):
    pkg = tmp_path / "animat_test_gym"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "policies.py").write_text(CONSTANT)
    monkeypatch.syspath_prepend(str(tmp_path))
    yield "animat_test_gym"
    for name in [m for m in sys.modules if m.startswith("animat_test_gym")]:
        del sys.modules[name]


def constant_scenario(package: str, trials: int = 4) -> str:
    return textwrap.dedent(f"""\
        name: constant
        seed: 3
        world: {{type: gymnasium, id: CartPole-v1}}
        plugins: [{package}]
        agent:
          modules:
            push: {{type: "{package}.policies:Constant", value: 1}}
          commands: {{action: push.action}}
        schedule: {{trials: {trials}}}
        """)


def test_gymnasium_world_ports_follow_the_spaces(gym):
    s = load_scenario_text(LEARNER)
    assert s.graph.shapes[("world", "obs")] == (4,)
    world = Simulation(s, np.arange(1)).world
    assert world.inputs["action"].shape == () and np.dtype(world.inputs["action"].dtype) == np.int64
    pend = load_scenario_text(textwrap.dedent("""\
        name: pendulum
        world: {type: gymnasium, id: Pendulum-v1}
        agent:
          modules:
            critic: {type: td_critic, inputs: {features: world.obs, reward: world.reward, done: world.done}}
            actor: {type: gaussian_actor, inputs: {features: world.obs, error: critic.td_error}, actions: 1}
          commands: {action: actor.action}
        schedule: {trials: 2}
        """))
    assert pend.graph.shapes[("world", "obs")] == (3,)
    sim = Simulation(pend, np.arange(2))
    assert sim.world.inputs["action"].shape == ("action",) and sim.world.dims({})["action"] == 1
    assert sim.run()
    table = sim.recorder.table()
    np.testing.assert_array_equal(table["trial_steps"], 200)  # Pendulum-v1's time limit
    assert table["truncated"].all() and np.all(table["trial_return"] < 0)


def test_gymnasium_world_learner_runs(gym):
    sim = Simulation(load_scenario_text(LEARNER), np.arange(2))
    assert sim.run()
    table = sim.recorder.table()
    assert len(table["trial_steps"]) == 12
    np.testing.assert_array_equal(table["trial_return"], table["trial_steps"])  # +1 per step
    assert np.all(table["trial_steps"] >= 8) and not table["truncated"].any()


def test_gymnasium_world_seeds_each_run_from_its_stream(gym, constant_actor):
    s = load_scenario_text(constant_scenario(constant_actor))
    sim = Simulation(s, np.arange(3))
    assert sim.run()
    table = sim.recorder.table()
    for run in range(3):
        seed = int(generator(s.spec.seed, run, "world").integers(2**31))
        env = gym.make("CartPole-v1")
        lengths = []
        for trial in range(4):
            env.reset(seed=seed if trial == 0 else None)
            n, done = 0, False
            while not done:
                _, _, term, trunc, _ = env.step(1)
                n, done = n + 1, term or trunc
            lengths.append(n)
        np.testing.assert_array_equal(table["trial_steps"][table["run"] == run], lengths)
    # a run alone gives what it gives in the batch
    alone = Simulation(s, np.array([1]))
    assert alone.run()
    np.testing.assert_array_equal(alone.recorder.table()["trial_steps"], table["trial_steps"][table["run"] == 1])


def test_gymnasium_world_checkpoint_resumes(gym):
    s = load_scenario_text(LEARNER)
    a = Simulation(s, np.arange(2))
    assert a.run()
    whole = a.recorder.table()["trial_steps"]
    b = Simulation(s, np.arange(2))
    b.interrupt = True  # stop after the first tick, checkpoint, resume in a fresh simulation
    assert not b.run()
    state = b.state_dict()
    assert state.get("world", "state", "envs").size > 0
    c = Simulation(s, np.arange(2))
    c.load_state_dict(state)
    assert c.run()
    np.testing.assert_array_equal(c.recorder.table()["trial_steps"], whole)


def test_gymnasium_world_refuses_what_cannot_be_a_port(gym):
    with pytest.raises(ScenarioError, match=r"world\.id: its observation space Tuple\(.*\) is neither a Box nor "
                       "Discrete"):
        load_scenario_text(LEARNER.replace("CartPole-v1", "Blackjack-v1"))
    with pytest.raises(ScenarioError, match=r"world\.id: cannot make this Gymnasium environment: .*Nope"):
        load_scenario_text(LEARNER.replace("CartPole-v1", "Nope-v9"))


def test_gymnasium_world_needs_the_extra(monkeypatch):
    from animat.worlds import gymnasium_world

    monkeypatch.setitem(sys.modules, "gymnasium", None)  # import gymnasium now raises ImportError
    gymnasium_world._SPACES.clear()
    try:
        with pytest.raises(ScenarioError) as info:
            load_scenario_text(LEARNER)
    finally:
        gymnasium_world._SPACES.clear()
    assert "world: the world type gymnasium needs the extra: pip install 'animat[gym]'" in str(info.value)
