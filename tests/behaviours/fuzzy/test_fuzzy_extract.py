"""Reading rules back: extract∘seed is the identity; rotated fields are measured, not hidden."""

import numpy as np
import pytest
import yaml
from fuzzy_cases import CASES, random_rules

from animat.behaviours.coders.gbf import GBF
from animat.behaviours.fuzzy import evaluate, load_rules
from animat.behaviours.fuzzy.extract import network_rules, rotation
from animat.module import BuildContext
from animat.seeds import RunStreams


def seeded(path, n_inputs, n_rules):
    code = GBF("code", GBF.Params.model_validate({"units": n_rules, "learning": "reinforcement",
                                                  "init": {"rules": path}}))
    runs = np.arange(1)
    code.setup(BuildContext(1, 0, runs, {"x": (n_inputs,)}, {"N": n_inputs, "units": n_rules},
                            RunStreams(0, runs, "module:code")))
    return {k: code.out[k][0] for k in ("centres", "info", "scales", "alive")}


@pytest.mark.parametrize("n_inputs, n_rules", CASES)
def test_extract_of_seed_gives_the_rules_back(tmp_path, n_inputs, n_rules):
    data = random_rules(n_inputs, n_rules, seed=n_inputs + 100 * n_rules)
    path = tmp_path / "r.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    rb = load_rules(str(path))
    net = seeded(str(path), n_inputs, n_rules)
    cons = {o: np.array([r.consequents[o] for r in rb.rules]) for o in rb.output_names}
    back, shapes = network_rules(net["centres"], net["info"], net["scales"], net["alive"], cons, template=rb)
    assert [r.conditions for r in back.rules] == [r.conditions for r in rb.rules]  # term names and 'any'
    assert [r.consequents for r in back.rules] == [r.consequents for r in rb.rules]
    np.testing.assert_allclose([r.weight for r in back.rules], [r.weight for r in rb.rules], rtol=1e-12)
    for v, w in zip(back.inputs, rb.inputs):
        assert (v.name, v.low, v.high, v.any_width) == (w.name, w.low, w.high, w.any_width)
        for name, t in v.terms.items():
            assert t.mean == pytest.approx(w.terms[name].mean, rel=1e-12)
            assert t.width == pytest.approx(w.terms[name].width, rel=1e-12)
    assert all(s.tilt_deg == 0.0 and s.coupling == 0.0 for s in shapes)
    # without the template the names are new, but the rules still compute the same function
    plain, _ = network_rules(net["centres"], net["info"], net["scales"], net["alive"], cons)
    x = np.stack([np.random.default_rng(0).uniform(v.low, v.high, 20) for v in rb.inputs], axis=1)
    np.testing.assert_allclose(evaluate(plain, x), evaluate(rb, x), rtol=0, atol=1e-9)


def test_rotation_of_a_turned_field():
    theta = np.radians(30)
    R = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])
    cov = R @ np.diag([0.3 ** 2, 0.05 ** 2]) @ R.T
    tilt, coupling = rotation(np.linalg.inv(cov))
    assert tilt == pytest.approx(30.0, abs=1e-9)
    H = np.linalg.inv(cov)
    assert coupling == pytest.approx(1 - np.linalg.det(H) / (H[0, 0] * H[1, 1]), rel=1e-12)
    assert 0.0 < coupling < 1.0
    assert rotation(np.diag([4.0, 9.0])) == (0.0, 0.0)
    # the projected width is the marginal's: sqrt((H⁻¹)_jj)
    back, _ = network_rules(np.array([[0.5, 0.5]]), H[None], np.ones(1), np.ones(1, bool), {"y": np.ones(1)})
    assert back.inputs[0].terms["u1"].width == pytest.approx(np.sqrt(cov[0, 0]), rel=1e-12)
