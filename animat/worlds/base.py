"""The world contract (docs/architecture.md, "The world contract").

A world owns named command inputs and named outputs, among them ``reward`` (the
reward r(t) of the transition that led to the current observation), ``done``
(the current state is terminal) and optionally ``truncated`` (its own time limit
ended the trial). Boolean ``events`` (e.g. ``goal``) are counted per trial by the
recorder. What else it offers is declared in ``capabilities`` (see
``WORLD_CAPABILITIES``). Validation checks the declarations
(:meth:`World.contract_problems`); :func:`animat.checks.check_world` checks the
behaviour. The scheduler calls::

    reset(mask)   start a trial in the rows of ``mask``: publish the first observation
    step(mask)    advance the rows of ``mask`` one transition, reading ``self.cmd``

Outputs are preallocated ``(B, *shape)`` arrays in ``self.out``, written in place.
Per-run randomness comes from ``self.rng`` (:class:`animat.seeds.RunStreams`).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import ClassVar

import numpy as np

from ..module import BuildContext, Component

WORLD_CAPABILITIES = {
    "view": "a view() method: the read-only view that sensors get as ctx.world",
    "trajectories": "recorded poses can be drawn over its layout (trajectories figures, replay, run --view)",
    "maze_policy": "a grid of cells with four moves (maze_policy figures)",
}


class World(Component, ABC):
    """Base class of every world; see the module docstring for the contract."""

    events: ClassVar[tuple[str, ...]] = ()
    capabilities: ClassVar[frozenset[str]] = frozenset()
    example: ClassVar[dict] = {}  # params to build it with for check_world

    @classmethod
    def contract_problems(cls) -> list[str]:
        """What the class's declarations break of the world contract (none for a good world)."""
        problems = []
        for port, kind, need in (("reward", "floating", True), ("done", "bool", True), ("truncated", "bool", False)):
            spec = cls.outputs.get(port)
            if spec is None:
                if need:
                    problems.append(f"publishes no '{port}' output (every world must)")
                continue
            dtype = np.dtype(spec.dtype)
            ok = dtype == np.bool_ if kind == "bool" else np.issubdtype(dtype, np.floating)
            if tuple(spec.shape) != () or not ok:
                problems.append(f"its '{port}' output must be a {kind} scalar per run, "
                                f"not shape {tuple(spec.shape)} of {dtype}")
        for e in cls.events:
            spec = cls.outputs.get(e)
            if spec is None or tuple(spec.shape) != () or np.dtype(spec.dtype) != np.bool_:
                problems.append(f"event '{e}' must name a bool scalar output")
        unknown = sorted(set(cls.capabilities) - set(WORLD_CAPABILITIES))
        if unknown:
            problems.append(f"unknown capabilities {unknown} (known: {', '.join(WORLD_CAPABILITIES)})")
        if ("view" in cls.capabilities) != callable(getattr(cls, "view", None)):
            problems.append("declares the capability 'view' without a view() method, or the other way round")
        return problems

    @classmethod
    def params_problems(cls, params) -> list[tuple[tuple, str]]:
        """What valid params get wrong taken together (the arena: a goal outside it, an obstacle on the
        start), as pairs of a path under ``world`` and a message; validation locates them. None here."""
        return []

    def setup(self, ctx: BuildContext) -> None:
        self.cmd: dict[str, np.ndarray] = {}
        super().setup(ctx)
        self.derive()

    def derive(self) -> None:
        """Recompute what is derived from ``self.params`` (tables, constants); called after
        ``build`` and after every ``configure``, so that it lives in one place."""

    def configure(self, params) -> None:
        """Switch to new params (a phase's world overrides); shapes may not change."""
        self.params = params
        self.derive()

    @abstractmethod
    def reset(self, mask: np.ndarray) -> None:
        """Start a trial in the rows of ``mask`` and publish their first observation."""

    @abstractmethod
    def step(self, mask: np.ndarray) -> None:
        """Advance the rows of ``mask`` by one transition."""
