"""What a rule base computes: zero-order Sugeno inference, written out plainly.

This is the oracle the GBF seeding is tested against, so it shares no code with
``behaviours/coders/gbf.py``. For rules r = 1 … R with weights w_r, constant
consequents y_r and membership functions μ_rj (the term rule r uses for input j,
``any`` where it names none), the product t-norm gives the firing strength

    α_r(x) = Π_j μ_rj(x_j),      μ(x) = exp(−½ ((x − mean)/width)²)

and the output is the normalised weighted average (Jang & Sun 1993; thesis 4.3,
"Relationship to fuzzy inference systems")

    y(x) = Σ_r w_r α_r(x) y_r / Σ_r w_r α_r(x).

The strengths are products of exponentials: far outside every term (many widths
away) they underflow to 0 and y is then NaN.
"""

from __future__ import annotations

import numpy as np

from .rules import RuleBase


def membership(x: np.ndarray, mean: float, width: float) -> np.ndarray:
    """μ(x) = exp(−½ ((x − mean)/width)²)."""
    return np.exp(-0.5 * ((x - mean) / width) ** 2)


def firing_strengths(rules: RuleBase, x: np.ndarray) -> np.ndarray:
    """α (B, R): the product over inputs of each rule's memberships at the points ``x`` (B, N)."""
    x = np.atleast_2d(np.asarray(x, float))
    alpha = np.ones((x.shape[0], len(rules.rules)))
    for r, rule in enumerate(rules.rules):
        for j in range(len(rules.inputs)):
            term = rules.term_of(rule, j)
            alpha[:, r] *= membership(x[:, j], term.mean, term.width)
    return alpha


def evaluate(rules: RuleBase, x: np.ndarray, outputs: list[str] | str | None = None) -> np.ndarray:
    """y (B,) for one output (its name), or (B, K) for a list of K outputs (default: all, in file order)."""
    names = [outputs] if isinstance(outputs, str) else (outputs or rules.output_names)
    weighted = firing_strengths(rules, x) * np.array([rule.weight for rule in rules.rules])
    y = np.array([[rule.consequents[o] for o in names] for rule in rules.rules])  # (R, K)
    out = (weighted @ y) / weighted.sum(axis=1, keepdims=True)
    return out[:, 0] if isinstance(outputs, str) else out
