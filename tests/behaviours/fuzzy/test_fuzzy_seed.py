"""A GBF net seeded from rules computes the rules' Sugeno output (Jang & Sun 1993; thesis 4.3)."""

import numpy as np
import pytest
import yaml
from fuzzy_cases import CASES, random_rules

from animat.behaviours.coders.gbf import GBF
from animat.behaviours.fuzzy import evaluate, load_rules, load_rules_text
from animat.behaviours.learners.ase import ASE
from animat.behaviours.learners.bernoulli_actor import BernoulliActor
from animat.behaviours.learners.gaussian_actor import GaussianActor
from animat.behaviours.learners.td_critic import TDCritic
from animat.module import BuildContext, StepContext
from animat.seeds import RunStreams

B = 5


def write(tmp_path, data, name="r.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return str(path)


def build(cls, name, params, in_shapes, dims):
    mod = cls(name, cls.Params.model_validate(params))
    runs = np.arange(B)
    mod.setup(BuildContext(B, 0, runs, in_shapes, dims, RunStreams(0, runs, f"module:{name}")))
    return mod


def ctx(learn=False):
    return StepContext(learn, False, np.ones(B, bool), np.zeros(B, np.int64), np.zeros(B, np.int64))


def points(rb, n, seed):
    rng = np.random.default_rng(seed)
    return np.stack([rng.uniform(v.low, v.high, n) for v in rb.inputs], axis=1)


@pytest.mark.parametrize("learning, scales", [("none", False), ("reinforcement", False), ("reinforcement", True),
                                              ("adaptive_covariance", False)])
@pytest.mark.parametrize("n_inputs, n_rules", CASES)
def test_seeded_net_output_equals_the_fuzzy_system(tmp_path, n_inputs, n_rules, learning, scales):
    path = write(tmp_path, random_rules(n_inputs, n_rules, seed=10 * n_inputs + n_rules))
    rb = load_rules(path)
    params = {"units": n_rules, "learning": learning, "scales": scales, "init": {"rules": path}}
    code = build(GBF, "code", params, {"x": (n_inputs,)}, {"N": n_inputs, "units": n_rules})
    critic = build(TDCritic, "critic", {"init": {"rules": path, "output": "z"}},
                   {"features": (n_rules,), "reward": ()}, {"n": n_rules})
    actor = build(GaussianActor, "actor", {"actions": 2, "init": {"rules": path, "output": ["y", "z"]}},
                  {"features": (n_rules,), "error": ()}, {"n": n_rules, "actions": 2})
    for k in range(4):  # learning is off: every tick is a fresh check on B new points
        x = points(rb, B, seed=k)
        phi = code.step({"x": x}, ctx())["phi"]
        want = evaluate(rb, x)
        np.testing.assert_allclose(phi @ np.array([r.consequents["y"] for r in rb.rules]), want[:, 0],
                                   rtol=0, atol=1e-12)
        value = critic.step({"features": phi, "reward": np.zeros(B)}, ctx())["value"]
        np.testing.assert_allclose(value, want[:, 1], rtol=0, atol=1e-12)
        mu = actor.step({"features": phi, "error": np.zeros(B)}, ctx())["mu"]
        np.testing.assert_allclose(mu, want, rtol=0, atol=1e-12)


def test_bernoulli_and_ase_weights_are_the_consequents(tmp_path):
    data = random_rules(2, 6, seed=3, outputs=("push",))
    path = write(tmp_path, data)
    want = [r["then"]["push"] for r in data["rules"]]
    for cls in (BernoulliActor, ASE):
        mod = build(cls, "out", {"init": {"rules": path}}, {"features": (6,), "error": ()}, {"n": 6})
        np.testing.assert_array_equal(mod.w, np.tile(want, (B, 1)))


def test_scaling_every_weight_changes_nothing(tmp_path):
    data = random_rules(2, 9, seed=4)
    rb = load_rules(write(tmp_path, data))
    for r in data["rules"]:
        r["weight"] *= 7.5
    scaled = load_rules(write(tmp_path, data, "s.yaml"))
    x = points(rb, 50, seed=1)
    np.testing.assert_allclose(evaluate(scaled, x), evaluate(rb, x), rtol=1e-13)


def test_the_scales_are_used_when_not_learned(tmp_path):
    """Unequal rule weights reach φ through the seeded scale logits even with scales: false."""
    text = ("inputs: {a: {range: [0, 1], terms: {lo: {mean: 0.2, width: 0.3}, hi: {mean: 0.8, width: 0.1}}}}\n"
            "outputs: {y: {}}\nrules:\n  - if a is lo then y is 0 with weight 0.25\n  - if a is hi then y is 1\n")
    path = tmp_path / "w.yaml"
    path.write_text(text)
    code = build(GBF, "code", {"units": 2, "learning": "none", "init": {"rules": str(path)}}, {"x": (1,)},
                 {"N": 1, "units": 2})
    x = np.full((B, 1), 0.5)
    phi = code.step({"x": x}, ctx())["phi"]
    g_lo, g_hi = 0.25 * np.exp(-0.5 * (0.3 / 0.3) ** 2), np.exp(-0.5 * (0.3 / 0.1) ** 2)
    np.testing.assert_allclose(phi[:, 1], g_hi / (g_lo + g_hi), rtol=1e-13)
    np.testing.assert_allclose(code.out["scales"].sum(axis=1), 1.0)
    assert load_rules_text(text).rules[0].weight == 0.25
