"""The located errors of the scenario language live in :mod:`animat.errors` (a low module that
the wiring and the registry use too); this name is kept for the many callers that import it."""

from ..errors import Path, Problem, ScenarioError, dotted, suggest

__all__ = ["Path", "Problem", "ScenarioError", "dotted", "suggest"]
