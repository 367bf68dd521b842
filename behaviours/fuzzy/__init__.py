"""Fuzzy if-then rules and GBF networks (thesis section 4.3, "Relationship to fuzzy inference systems").

A rule file names linguistic variables (a range and Gaussian terms) and zero-order
Sugeno rules over them (:mod:`.rules`); :mod:`.evaluator` computes what the rules
say, independently of any network; :mod:`.seed` turns a rule base into the
parameters of a ``gbf`` coder and of the linear layer that reads it;
:mod:`.extract` reads a rule base back out of a trained network. The format is
documented in ``docs/fuzzy-rules.md``.
"""

from .evaluator import evaluate, firing_strengths
from .rules import RuleBase, RuleError, load_rules, load_rules_text

__all__ = ["RuleBase", "RuleError", "evaluate", "firing_strengths", "load_rules", "load_rules_text"]
