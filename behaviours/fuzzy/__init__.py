"""Fuzzy if-then rules and GBF networks (thesis section 4.3, "Relationship to fuzzy inference systems").

A rule file names linguistic variables (a range and Gaussian terms) and zero-order
Sugeno rules over them (:mod:`.rules`); :mod:`.evaluator` computes what the rules
say, independently of any network; :mod:`.seed` turns a rule base into the
parameters of a ``gbf`` coder and of the linear layer that reads it;
:mod:`.extract` reads a rule base back out of a trained network. The format is
documented in ``docs/fuzzy-rules.md``.
"""

from __future__ import annotations

import importlib
from typing import Any

# imported on first use: a learner's params name the seeding (``.seed``) at import, and
# validating a file without rules should not build the rule file's pydantic models
_WHERE = {"evaluate": ".evaluator", "firing_strengths": ".evaluator", "RuleBase": ".rules",
          "RuleError": ".rules", "load_rules": ".rules", "load_rules_text": ".rules"}

__all__ = ["RuleBase", "RuleError", "evaluate", "firing_strengths", "load_rules", "load_rules_text"]


def __getattr__(name: str) -> Any:
    if name not in _WHERE:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(_WHERE[name], __name__), name)
