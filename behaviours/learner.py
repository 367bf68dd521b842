"""What the learners share: a learning rate, per-trial traces, initial weights and rule seeding.

The learners of ``behaviours/learners/`` (``td_critic``, ``ase``, ``bernoulli_actor``,
``gaussian_actor``, ``preference_actor``) are linear layers over features with eligibility
traces (thesis eqs. 2.3.8–2.3.14); the coders that learn by the consumer's error (``gbf``, ``mlp``)
keep traces too. What they do alike is here, once:

rate
    ``self.rate("lr", ctx)`` is the named ``Rate`` param at this tick: a float for a constant,
    a ``(B,)`` array for a schedule (:mod:`animat.dsl.schedules`).
per-trial arrays
    ``per_trial`` names the arrays a trial start clears in the rows of its mask (zero, or
    False): the traces and the ``has_prev`` flag (whether the row has acted in this trial, so
    that the first tick of a trial learns nothing). :meth:`Learner.reset` clears them.
initial weights and rule seeding
    :meth:`Learner.seed_weights` fills a weight array with the initial value, then the
    exceptions, then, with ``init: {rules: FILE}`` in the params, with the rules' consequents
    (:mod:`animat.behaviours.fuzzy.seed`: a layer over a ``gbf`` coder seeded with the same
    file computes the rules' Sugeno output, thesis 4.3). :func:`seed_field` declares that
    ``init`` param, and :meth:`Learner.check` reports a rule file that does not fit the
    features ``n`` (one unit per rule) or the ``seed_rows`` rows of the layer.

The update equations themselves (how a trace decays, when the weights move) differ from learner
to learner and stay in each module, in its own order of operations.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from pydantic import Field

from animat.behaviours.fuzzy.seed import RuleInit, consequent_problems, consequent_weights
from animat.module import Module, StepContext, per_row


def seed_field(replaces: str, weights: str = "the weights", output: str = "NAME", note: str = "") -> Any:
    """The ``init:`` param of a learner whose ``weights`` may start from a rule file's consequents
    (read by :meth:`Learner.seed_weights`); ``replaces`` names the initial-value param it overrides."""
    return Field(default_factory=RuleInit, description=f"start {weights} from a fuzzy rule file's consequents, "
                 f"{{rules: FILE, output: {output}}} (docs/fuzzy-rules.md){note}; replaces {replaces}")


class Learner(Module):
    """Base of the learners: ``rate``, the ``per_trial`` arrays cleared at a trial start, and
    initial weights with optional rule seeding (thesis 4.3; see the module docstring)."""

    per_trial: ClassVar[tuple[str, ...]] = ("trace", "has_prev")

    def rate(self, name: str, ctx: StepContext, out: np.ndarray | None = None) -> float | np.ndarray:
        """The learning rate ``params.<name>`` now (per row when it is a schedule), written into ``out``
        (B,) when given."""
        return getattr(self.params, name).now(ctx, out)

    def reset(self, mask: np.ndarray) -> None:
        """A trial starts in the rows of ``mask``: clear the ``per_trial`` arrays, keep the weights."""
        for name in self.per_trial:
            getattr(self, name)[mask] = 0

    @property
    def seed_rows(self) -> int:
        """Rows of the layer that rule seeding fills, one rule output each (one by default)."""
        return 1

    def seed_weights(self, w: np.ndarray, initial: float, exceptions: dict[int, float] | None = None) -> None:
        """``w`` (B, ..., n) gets ``initial`` everywhere, then ``exceptions`` (feature -> weight), then,
        with ``init.rules`` in the params, every rule's consequent (the ``seed_rows`` selected outputs)."""
        w[:] = per_row(initial, w.ndim)  # one number, or one per row (a ``row_params`` entry)
        for i, v in (exceptions or {}).items():
            w[..., i] = v
        init = getattr(self.params, "init", None)
        if isinstance(init, RuleInit) and init.rules is not None:
            w[:] = consequent_weights(init, self.seed_rows).reshape(w.shape[1:])

    def check(self, dims: dict[str, int]) -> list[str]:
        """A rule file that cannot seed this layer: its rules must be the features ``n``."""
        init = getattr(self.params, "init", None)
        if not isinstance(init, RuleInit):
            return []
        return consequent_problems(init, dims["n"], self.seed_rows)
