"""The learners' shared base (behaviours/learner.py): rate, per-trial arrays, initial weights, rule seeding."""

import numpy as np
import pytest
import yaml

from animat.behaviours.coders.gbf import GBF
from animat.behaviours.coders.mlp import MLP
from animat.behaviours.learner import Learner
from animat.behaviours.learners.ase import ASE
from animat.behaviours.learners.bernoulli_actor import BernoulliActor
from animat.behaviours.learners.gaussian_actor import GaussianActor
from animat.behaviours.learners.preference_actor import PreferenceActor
from animat.behaviours.learners.td_critic import TDCritic
from animat.checks import standalone, step_context

LEARNERS = [TDCritic, ASE, BernoulliActor, GaussianActor, PreferenceActor, GBF, MLP]
B = 4


def example(cls, batch=B):
    return standalone(cls, cls.example["params"], cls.example["inputs"], batch=batch)


@pytest.mark.parametrize("cls", LEARNERS, ids=lambda c: c.type_name)
def test_reset_clears_the_per_trial_arrays_of_the_masked_rows_only(cls):
    mod = example(cls)
    assert issubclass(cls, Learner)
    assert set(cls.per_trial) <= set(cls.state), "a per-trial array must be in state (checkpoints keep it)"
    kept = {k: v.copy() for k, v in mod.state_dict().items() if k not in cls.per_trial}
    for name in cls.per_trial:
        arr = getattr(mod, name)
        arr[...] = True if arr.dtype == bool else 7.0
    mask = np.array([True, False, True, False])
    mod.reset(mask)
    for name in cls.per_trial:
        arr = getattr(mod, name)
        assert not arr[mask].any(), name
        assert (arr[~mask] == (True if arr.dtype == bool else 7.0)).all(), name
    for k, v in kept.items():  # weights and the rest are what they were
        assert np.array_equal(getattr(mod, k), v), k


def test_rate_is_the_param_now_a_float_or_one_value_per_row():
    mod = standalone(TDCritic, {"lr": 0.25}, {"features": (3,), "reward": ()}, batch=2)
    assert mod.rate("lr", step_context(2)) == 0.25
    mod = standalone(GaussianActor, {"lr_sigma": {"linear": [0.4, 0.0], "over": 4, "per": "trial"}},
                     {"features": (3,), "error": ()}, batch=2)
    c = step_context(2)
    c.trial[:] = [0, 2]
    np.testing.assert_allclose(mod.rate("lr_sigma", c), [0.4, 0.2])


def test_seed_weights_initial_then_exceptions():
    mod = standalone(TDCritic, {"initial_value": 0.5, "initial_values": {2: -1.0}},
                     {"features": (4,), "reward": ()}, batch=2)
    assert mod.w.tolist() == [[0.5, 0.5, -1.0, 0.5]] * 2
    mod = standalone(PreferenceActor, {"actions": 3, "contexts": 2, "initial": 0.3}, {"context": (), "error": ()})
    assert mod.w.shape == (1, 2, 3) and (mod.w == 0.3).all()


def _rules(tmp_path):
    """Two rules over one input, outputs y and z (docs/fuzzy-rules.md)."""
    data = {"inputs": {"x": {"range": [0, 1], "terms": {"lo": {"mean": 0.0, "width": 0.5},
                                                         "hi": {"mean": 1.0, "width": 0.5}}}},
            "outputs": {"y": {}, "z": {}},
            "rules": [{"if": {"x": "lo"}, "then": {"y": 1.5, "z": -2.0}},
                      {"if": {"x": "hi"}, "then": {"y": -0.5, "z": 4.0}}]}
    path = tmp_path / "r.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return str(path)


def test_rules_replace_the_initial_value_one_row_per_selected_output(tmp_path):
    path = _rules(tmp_path)
    td = standalone(TDCritic, {"initial_value": 9.0, "init": {"rules": path, "output": "z"}},
                    {"features": (2,), "reward": ()}, batch=3)
    assert td.w.tolist() == [[-2.0, 4.0]] * 3
    params = {"actions": 2, "initial_mean": 9.0, "init": {"rules": path, "output": ["z", "y"]}}
    actor = standalone(GaussianActor, params, {"features": (2,), "error": ()}, batch=2)
    assert actor.w.tolist() == [[[-2.0, 4.0], [1.5, -0.5]]] * 2


def test_check_reports_a_rule_file_that_does_not_fit_the_layer(tmp_path):
    path = _rules(tmp_path)
    ase = ASE("a", ASE.Params.model_validate({"init": {"rules": path, "output": "y"}}))
    assert ase.check({"n": 2}) == []
    assert ase.check({"n": 3}) == [
        f"init.rules: 3 features but {path} has 2 rules (the features must come from a coder seeded with the same "
        "rules: one unit per rule)"]
    actor = GaussianActor("g", GaussianActor.Params.model_validate({"actions": 1, "init": {"rules": path}}))
    assert actor.check({"n": 2}) == [f"init.output: {path} has 2 outputs (y, z); name the 1 this layer starts from"]
    assert PreferenceActor("p", PreferenceActor.Params.model_validate({"actions": 2})).check({}) == []
