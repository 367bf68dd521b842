"""Random rule bases for the fuzzy tests: 1–3 inputs, 2–27 rules."""

import itertools

import numpy as np


def random_rules(n_inputs: int, n_rules: int, seed: int, outputs=("y", "z")) -> dict:
    """A rule base as plain data: 3 terms per input, rules over distinct term combinations,
    some inputs left out ('any'), weights in (0.2, 1] with the largest 1."""
    rng = np.random.default_rng(seed)
    inputs = {}
    for j in range(n_inputs):
        low, high = sorted(rng.uniform(-3, 3, 2))
        high += 0.5
        means = np.sort(rng.uniform(low, high, 3))
        inputs[f"v{j}"] = {"range": [float(low), float(high)],
                           "terms": {f"t{k}": {"mean": float(m), "width": float(rng.uniform(0.1, 1.0) * (high - low))}
                                     for k, m in enumerate(means)}}
    combos = list(itertools.product(range(4), repeat=n_inputs))  # 3 = 'any'
    rng.shuffle(combos)
    rules = []
    for combo in combos[:n_rules]:
        cond = {f"v{j}": f"t{k}" for j, k in enumerate(combo) if k < 3}
        rules.append({"if": cond, "then": {o: float(rng.normal(0, 5)) for o in outputs},
                      "weight": float(rng.uniform(0.2, 1.0))})
    rules[0]["weight"] = 1.0
    return {"inputs": inputs, "outputs": {o: {} for o in outputs}, "rules": rules}


CASES = [(1, 2), (1, 3), (2, 5), (2, 9), (2, 16), (3, 7), (3, 27)]
