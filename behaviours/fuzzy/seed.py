"""Seeding a GBF network from rules: one unit per rule (thesis 4.3; Jang & Sun 1993).

A ``gbf`` coder with ``init: {rules: FILE}`` gets, for rule i over inputs j,

    c_ij = mean of the rule's term for input j        (``any`` where the rule names none)
    A_i  = diag(1/width_ij),  so H_i = A_iᵀA_i = diag(1/width_ij²)
    a_i  = ln weight_i − ln |A_i| = ln weight_i + Σ_j ln width_ij      (the scale logits)

The coder's activation (eqs. 4.2.8, 4.3.13) is g_i = p̂_i (2π)^(−N/2) |H_i|^½ exp(−½ dᵀH_i d)
with p̂ = softmax(a), so g_i = C · weight_i · Π_j μ_ij(x_j) with one constant C for
every unit: the normalised φ_i = g_i/Σ_k g_k is the rule's normalised weighted firing
strength, and a linear layer with weights v_i = the rule's consequent computes
Σ_i φ_i v_i, the zero-order Sugeno output (:mod:`.evaluator`) exactly. A seeded coder
uses these scales in its forward pass whether or not it learns them (``scales``).

A learner's linear layer over φ (``td_critic``, ``bernoulli_actor``, ``gaussian_actor``
mean weights, ``ase``) starts from the consequents with ``init: {rules: FILE, output: NAME}``.

Paths are relative to the scenario file: :func:`animat.dsl.validate.validate` hands
the scenario's directory to every component's ``Params`` as the validation context
``{"base": directory}``; without it (a module built by hand) they are relative to the
working directory. The resolved path is absolute, so a run directory's
``scenario.yaml`` names the file that was used.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import numpy as np
from pydantic import AfterValidator, BaseModel, ConfigDict, Field, ValidationInfo, model_validator

if TYPE_CHECKING:
    from .rules import RuleBase

_CACHE: dict[str, tuple[tuple[int, int], RuleBase]] = {}


def rule_base(path: str) -> RuleBase:
    """The rule base in ``path`` (parsed once per version of the file)."""
    st = os.stat(path)
    stamp = (st.st_mtime_ns, st.st_size)
    hit = _CACHE.get(path)
    if hit is None or hit[0] != stamp:
        from .rules import load_rules  # a file without rules does not pay for the rule parser

        hit = (stamp, load_rules(path))
        _CACHE[path] = hit
    return hit[1]


def _resolve(value: str, info: ValidationInfo) -> str:
    """Resolve against the scenario's directory, check the file is readable and its rules valid.

    A problem inside the rule file raises :class:`~animat.behaviours.fuzzy.rules.RuleError`,
    which validation reports at the rule file's own lines."""
    base = (info.context or {}).get("base") if info is not None else None
    path = Path(value).expanduser()
    if not path.is_absolute():
        path = Path(base or ".") / path
    try:
        path = path.resolve()
    except (OSError, RuntimeError):  # RuntimeError: a symlink loop (Python < 3.13)
        raise ValueError(f"cannot read rule file {path}: a symlink loop") from None
    if not path.is_file():
        raise ValueError(f"cannot read rule file {path}: no such file")
    rule_base(str(path))
    return str(path)


RulesPath = Annotated[str, AfterValidator(_resolve)]


class RuleInit(BaseModel):
    """``init:`` of a learner's linear layer: start its weights from a rule file's consequents."""

    model_config = ConfigDict(extra="forbid")
    rules: RulesPath | None = Field(None, description="rule file (docs/fuzzy-rules.md), relative to the "
                                    "scenario; null: no seeding")
    output: str | list[str] | None = Field(None, description="the rule output(s) whose consequents become the "
                                           "weights (one per action; default: the file's outputs)")

    @model_validator(mode="after")
    def _outputs_exist(self) -> RuleInit:
        if self.rules is None:
            if self.output is not None:
                raise ValueError("output: needs rules:")
            return self
        names = rule_base(self.rules).output_names
        from animat.dsl.errors import suggest

        for name in [self.output] if isinstance(self.output, str) else (self.output or []):
            if name not in names:
                raise ValueError(f"unknown output '{name}' of {self.rules}{suggest(name, names)} "
                                 f"(outputs: {', '.join(names)})")
        return self


def selected_outputs(init: RuleInit, count: int) -> tuple[list[str], str | None]:
    """The outputs a layer of ``count`` rows takes its consequents from, or a problem."""
    base = rule_base(init.rules)
    if init.output is None:
        if len(base.outputs) == count:
            return base.output_names, None
        return [], (f"init.output: {init.rules} has {len(base.outputs)} outputs "
                    f"({', '.join(base.output_names)}); name the {count} this layer starts from")
    names = [init.output] if isinstance(init.output, str) else list(init.output)
    if len(names) != count:
        return [], f"init.output: {count} output{'s' if count != 1 else ''} expected (one per row), got {len(names)}"
    return names, None


def consequent_problems(init: RuleInit, units: int, count: int = 1) -> list[str]:
    """What stops ``init`` seeding a (count, units) layer: unit and output counts."""
    if init.rules is None:
        return []
    base = rule_base(init.rules)
    out = []
    if len(base.rules) != units:
        out.append(f"init.rules: {units} features but {init.rules} has {len(base.rules)} rules "
                   "(the features must come from a coder seeded with the same rules: one unit per rule)")
    problem = selected_outputs(init, count)[1]
    if problem:
        out.append(problem)
    return out


def consequent_weights(init: RuleInit, count: int = 1) -> np.ndarray:
    """(count, R): row a holds every rule's consequent of the a-th selected output."""
    base = rule_base(init.rules)
    names, problem = selected_outputs(init, count)
    if problem:
        raise ValueError(problem)
    return np.array([[rule.consequents[o] for rule in base.rules] for o in names])


def gbf_parameters(rules: RuleBase) -> dict[str, np.ndarray]:
    """Centres c (R, N), square roots A (R, N, N) and scale logits a (R,) of the seeded units."""
    R, N = len(rules.rules), len(rules.inputs)
    means, widths = np.zeros((R, N)), np.zeros((R, N))
    for i, rule in enumerate(rules.rules):
        for j in range(N):
            term = rules.term_of(rule, j)
            means[i, j], widths[i, j] = term.mean, term.width
    A = np.zeros((R, N, N))
    A[:, np.arange(N), np.arange(N)] = 1.0 / widths
    weights = np.array([rule.weight for rule in rules.rules])
    logit = np.log(weights) + np.log(widths).sum(axis=1)  # ln w_i − ln|A_i|: p̂_i |H_i|^½ ∝ w_i
    return {"centres": means, "A": A, "logit": logit}


def gbf_problems(rules_path: str, units: int, inputs: int) -> list[str]:
    """What stops a (units, inputs) coder taking one unit per rule of ``rules_path``."""
    base = rule_base(rules_path)
    out = []
    if len(base.rules) != units:
        out.append(f"init.rules: units is {units} but {rules_path} has {len(base.rules)} rules (one unit per rule)")
    if len(base.inputs) != inputs:
        out.append(f"init.rules: the input x has {inputs} component{'s' if inputs != 1 else ''} but {rules_path} "
                   f"has {len(base.inputs)} input{'s' if len(base.inputs) != 1 else ''} "
                   f"({', '.join(base.input_names)})")
    return out

