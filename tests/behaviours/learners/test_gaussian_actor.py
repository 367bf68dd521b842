"""Williams' Gaussian unit against values worked out by hand (Williams 1992; thesis 3.2; docs/literature.md ch. 3)."""

from __future__ import annotations

import textwrap

import numpy as np
import pytest
from pydantic import ValidationError

import animat.behaviours.learners.gaussian_actor  # noqa: F401  (registers gaussian_actor)
import animat.worlds.landscape  # noqa: F401  (registers landscape)
from animat.behaviours.learners.gaussian_actor import GaussianActor
from animat.checks import check_module
from animat.dsl import load_scenario_text
from animat.module import BuildContext, StepContext
from animat.scheduler import Simulation
from animat.seeds import RunStreams


def actor(n: int = 1, **params) -> GaussianActor:
    mod = GaussianActor("actor", GaussianActor.Params.model_validate(params))
    runs = np.arange(1)
    dims = {"n": n, **mod.dims({})}
    mod.setup(BuildContext(1, 0, runs, {"features": (n,), "error": ()}, dims, RunStreams(0, runs, "module:actor")))
    mod.reset(np.ones(1, bool))
    return mod


def noise(mod: GaussianActor, *rows) -> None:
    """Replace the unit's normals by the given draws, one list per tick."""
    draws = iter(rows)
    mod.rng.normal = lambda k, mask=None: np.array([next(draws)], dtype=float)


def ctx(learn: bool = True, deterministic: bool = False) -> StepContext:
    return StepContext(learn, deterministic, np.ones(1, bool), np.zeros(1, np.int64), np.zeros(1, np.int64))


def tick(mod: GaussianActor, c: StepContext, error: float, phi=(1.0,)) -> dict:
    mod.step({"features": np.array([phi], dtype=float), "error": np.array([error])}, c)
    return {k: v[0].copy() for k, v in mod.out.items()}


BASE = {"initial_mean": 0.2, "lr_mean": 0.1, "lr_sigma": 0.2, "sigma": {"init": 0.5, "min": 0.01, "max": 5.0}}


def test_one_update_of_mean_and_sigma_by_hand():
    # φ = [1], μ = 0.2, σ = 0.5, α_μ = 0.1, α_σ = 0.2.
    # tick 0: the error (10) judges nothing: no update. z = 1.5 → y = 0.2 + 0.5·1.5 = 0.95
    #         ē_μ = y − μ = 0.75;  ē_σ = ((y − μ)² − σ²)/σ = (0.5625 − 0.25)/0.5 = 0.625
    # tick 1: e = 0.4: ΔW = 0.1·0.4·0.75 = 0.03 → μ = 0.23;  ΔS = 0.2·0.4·0.625 = 0.05 → σ = 0.55
    mod = actor(**BASE)
    noise(mod, [1.5], [0.0])
    o = tick(mod, ctx(), 10.0)
    assert o["mu"][0] == pytest.approx(0.2) and o["sigma"][0] == pytest.approx(0.5)
    assert o["action"][0] == pytest.approx(0.95)
    o = tick(mod, ctx(), 0.4)
    assert mod.w[0, 0, 0] == pytest.approx(0.23) and mod.s[0, 0, 0] == pytest.approx(0.55)
    assert o["mu"][0] == pytest.approx(0.23) and o["sigma"][0] == pytest.approx(0.55)
    assert o["action"][0] == pytest.approx(0.23)  # z = 0: the new action is the new mean


def test_vector_actions_and_features_by_hand():
    # A = 2, φ = (1, 0.5); W = 0, S = 0.5 everywhere → μ = (0, 0), σ = 0.5·1.5 = 0.75 in both dims.
    # tick 0: z = (1, −2) → y = (0.75, −1.5), y − μ = (0.75, −1.5)
    #   ē_μ = (y − μ) ⊗ φ = [[0.75, 0.375], [−1.5, −0.75]]
    #   ((y − μ)² − σ²)/σ = (0, (2.25 − 0.5625)/0.75) = (0, 2.25) → ē_σ = [[0, 0], [2.25, 1.125]]
    # tick 1: e = 0.4: W = 0.04·ē_μ = [[0.03, 0.015], [−0.06, −0.03]]
    #   S = 0.5 + 0.08·ē_σ = [[0.5, 0.5], [0.68, 0.59]]
    #   μ = (0.03 + 0.0075, −0.06 − 0.015) = (0.0375, −0.075);  σ = (0.75, 0.68 + 0.295) = (0.75, 0.975)
    mod = actor(n=2, actions=2, lr_mean=0.1, lr_sigma=0.2, sigma={"init": 0.5})
    noise(mod, [1.0, -2.0], [0.0, 0.0])
    o = tick(mod, ctx(), 0.0, phi=(1.0, 0.5))
    np.testing.assert_allclose(o["action"], [0.75, -1.5])
    np.testing.assert_allclose(o["sigma"], [0.75, 0.75])
    o = tick(mod, ctx(), 0.4, phi=(1.0, 0.5))
    np.testing.assert_allclose(mod.w[0], [[0.03, 0.015], [-0.06, -0.03]])
    np.testing.assert_allclose(mod.s[0], [[0.5, 0.5], [0.68, 0.59]])
    np.testing.assert_allclose(o["mu"], [0.0375, -0.075])
    np.testing.assert_allclose(o["sigma"], [0.75, 0.975])


def test_williams_bias_is_subtracted_from_the_error():
    # As the first test with b = 0.1: e − b = 0.3 → ΔW = 0.1·0.3·0.75 = 0.0225, ΔS = 0.2·0.3·0.625 = 0.0375
    mod = actor(**BASE, bias=0.1)
    noise(mod, [1.5], [0.0])
    tick(mod, ctx(), 0.0)  # first tick: no update, the bias included
    assert mod.w[0, 0, 0] == 0.2 and mod.s[0, 0, 0] == 0.5
    tick(mod, ctx(), 0.4)
    assert mod.w[0, 0, 0] == pytest.approx(0.2225) and mod.s[0, 0, 0] == pytest.approx(0.5375)


def test_bias_alone_penalises_an_action_that_did_as_expected():
    # e = 0 but b = 0.1: the action y = 0.95 above the mean is punished, ΔW = 0.1·(−0.1)·0.75 = −0.0075
    mod = actor(**BASE, bias=0.1)
    noise(mod, [1.5], [0.0])
    tick(mod, ctx(), 0.0)
    tick(mod, ctx(), 0.0)
    assert mod.w[0, 0, 0] == pytest.approx(0.1925)


@pytest.mark.parametrize(("error", "clipped"), [(2.0, 0.6), (-2.0, 0.4)])
def test_sigma_is_clipped_after_every_update(error, clipped):
    # ΔS = 0.2·(±2)·0.625 = ±0.25 → S = 0.75 or 0.25, clipped to [0.4, 0.6]
    mod = actor(**{**BASE, "sigma": {"init": 0.5, "min": 0.4, "max": 0.6}})
    noise(mod, [1.5], [0.0])
    tick(mod, ctx(), 0.0)
    o = tick(mod, ctx(), error)
    assert mod.s[0, 0, 0] == pytest.approx(clipped) and o["sigma"][0] == pytest.approx(clipped)


def test_sigma_of_an_unnormalised_code_is_clipped_when_formed():
    # φ = [2]: S φ = 0.5·2 = 1.0 > max = 0.6 → σ = 0.6
    mod = actor(**{**BASE, "sigma": {"init": 0.5, "min": 0.4, "max": 0.6}})
    noise(mod, [0.0])
    assert tick(mod, ctx(), 0.0, phi=(2.0,))["sigma"][0] == pytest.approx(0.6)


def test_sigma_stays_fixed_when_not_learned():
    mod = actor(**{**BASE, "sigma": {"init": 0.5, "learn": False}})
    noise(mod, [1.5], [0.0])
    tick(mod, ctx(), 0.0)
    tick(mod, ctx(), 0.4)
    assert mod.w[0, 0, 0] == pytest.approx(0.23) and mod.s[0, 0, 0] == 0.5


def test_sigma_bounds_are_validated():
    with pytest.raises(ValidationError, match="min <= init <= max"):
        GaussianActor.Params.model_validate({"sigma": {"init": 0.005, "min": 0.01}})


def test_deterministic_mode_emits_the_mean_and_draws_nothing():
    mod = actor(**BASE)

    def no_draws(k, mask=None):
        raise AssertionError("a deterministic unit drew a random number")

    mod.rng.normal = no_draws
    for _ in range(3):
        o = tick(mod, ctx(learn=False, deterministic=True), 1.0)
        assert o["action"][0] == o["mu"][0] == pytest.approx(0.2)


def test_no_learning_when_learn_is_false():
    mod = actor(**BASE)
    c = ctx(learn=False)
    seen = {tuple(tick(mod, c, e)["action"]) for e in (1.0, -2.0, 3.0, 0.5)}
    assert len(seen) == 4  # it still explores
    assert mod.w[0, 0, 0] == 0.2 and mod.s[0, 0, 0] == 0.5


def test_traces_carry_earlier_actions_and_reset_clears_them():
    # λ = 0.5, μ = 0.2, σ = 0.5.
    # tick 0: z = 1 → y = 0.7, y − μ = 0.5, ((0.25 − 0.25)/0.5) = 0 → ē_μ = 0.5, ē_σ = 0
    # tick 1: e = 0: no change. z = −2 → y = −0.8, y − μ = −1, (1 − 0.25)/0.5 = 1.5
    #         ē_μ = 0.5·0.5 − 1 = −0.75;  ē_σ = 0.5·0 + 1.5 = 1.5
    # tick 2: e = 0.4: ΔW = 0.1·0.4·(−0.75) = −0.03 → 0.17;  ΔS = 0.2·0.4·1.5 = 0.12 → 0.62
    mod = actor(**BASE, trace=0.5)
    noise(mod, [1.0], [-2.0], [0.0], [0.0])
    tick(mod, ctx(), 0.0)
    tick(mod, ctx(), 0.0)
    assert mod.trace_mu[0, 0, 0] == pytest.approx(-0.75) and mod.trace_sigma[0, 0, 0] == pytest.approx(1.5)
    tick(mod, ctx(), 0.4)
    assert mod.w[0, 0, 0] == pytest.approx(0.17) and mod.s[0, 0, 0] == pytest.approx(0.62)
    mod.reset(np.ones(1, bool))
    assert not mod.trace_mu.any() and not mod.trace_sigma.any() and not mod.has_prev[0]
    tick(mod, ctx(), 5.0)  # the first tick of a new trial judges nothing
    assert mod.w[0, 0, 0] == pytest.approx(0.17) and mod.s[0, 0, 0] == pytest.approx(0.62)


def test_learning_rate_schedule_is_per_run():
    mod = actor(**{**BASE, "lr_mean": {"linear": [0.1, 0.0], "over": 10}})
    c = ctx()
    c.t[:] = 10  # the mean's rate has annealed to zero; σ's has not
    noise(mod, [1.5], [0.0])
    tick(mod, c, 0.0)
    tick(mod, c, 0.4)
    assert mod.w[0, 0, 0] == 0.2 and mod.s[0, 0, 0] == pytest.approx(0.55)


def test_credit_is_the_gradient_of_log_density_through_the_mean():
    # credit = ∂ ln N(y; Wφ, σ²)/∂φ with σ held fixed = Σ_a W[a,:] (y_a − μ_a)/σ_a²; compare central differences
    rng = np.random.default_rng(7)
    mod = actor(n=3, actions=2, sigma={"init": 0.5, "min": 0.01, "max": 5.0})
    mod.w[0] = rng.normal(size=(2, 3))
    mod.s[0] = rng.uniform(0.2, 0.6, size=(2, 3))
    phi = rng.uniform(0.1, 1.0, size=3)
    o = tick(mod, ctx(learn=False), 0.0, phi=tuple(phi))
    y, sig, W = o["action"], o["sigma"], mod.w[0]

    def log_density(f):
        mu = W @ f
        return np.sum(-((y - mu) ** 2) / (2 * sig**2) - np.log(sig * np.sqrt(2 * np.pi)))

    h = 1e-6
    fd = [(log_density(phi + h * e) - log_density(phi - h * e)) / (2 * h) for e in np.eye(3)]
    np.testing.assert_allclose(o["credit"], fd, rtol=1e-6, atol=1e-8)
    np.testing.assert_allclose(o["credit"], W.T @ ((y - W @ phi) / sig**2))


def test_check_module_passes():
    check_module(GaussianActor)


# --------------------------------------------------------------------------- learning through the engine

SCENARIO = textwrap.dedent("""\
    name: gaussian-unit
    seed: {seed}
    runs: 16
    world: {{type: landscape, shape: {shape}, centre: {centre}, width: 1.0, height: 1.0}}
    agent:
      modules:
        critic: {{type: td_critic, inputs: {{features: world.context, reward: world.reward, done: world.done}},
                  lr: 0.2}}
        actor:
          type: gaussian_actor
          inputs: {{features: world.context, error: critic.td_error}}
          lr_mean: 0.1
          lr_sigma: 0.05
          sigma: {{init: 0.5, min: 0.01, max: 5.0}}
      commands: {{action: actor.action}}
    schedule: {{trials: {trials}, max_steps: 5}}
    """)


def learn(shape: str, centre: float, trials: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    sim = Simulation(load_scenario_text(SCENARIO.format(shape=shape, centre=centre, trials=trials, seed=seed)),
                     np.arange(16))
    assert sim.run()
    a = sim.modules["actor"]
    return a.w[:, 0, 0].copy(), a.s[:, 0, 0].copy()  # φ = [1]: μ = W, σ = S


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_on_a_peak_the_mean_climbs_and_sigma_narrows(seed):
    # Measured (64 runs × 6 seeds): after 1000 trials μ ≈ 0.97 (all runs in [0.86, 1.00]), σ ≈ 0.10 (≤ 0.12)
    mu, sigma = learn("peak", 1.0, 1000, seed)
    assert abs(np.median(mu) - 1.0) < 0.1 and np.all(np.abs(mu - 1.0) < 0.2)
    assert np.all(sigma < 0.25)  # half the initial 0.5


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_in_a_trough_sigma_widens(seed):
    # Measured (64 runs × 6 seeds): after 100 trials σ ≈ 1.5–1.75 (every run above 0.5, the least 0.56)
    # while the mean rolls out of the trough (median |μ| ≈ 1.0–1.5)
    mu, sigma = learn("trough", 0.0, 100, seed)
    assert np.median(sigma) > 1.0  # twice the initial 0.5
    assert np.mean(sigma > 0.5) >= 0.9
