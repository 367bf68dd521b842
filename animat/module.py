"""The module contract (the registry of type names is :mod:`animat.registry`).

A module is a small class with typed class attributes (compare Gymnasium's
``Env``): ``Params`` (a pydantic model: the YAML keys it accepts), ``inputs`` and
``outputs`` (ports whose shapes may name symbols bound at build time), and
``state`` (the names of the numpy arrays that make up what it has learned and
what it remembers within a trial). Every array has the batch axis first.
``row_params`` names the params (``lr``, ``init.width``) whose code works as well with one value
per row, a ``(B,)`` array, as with one number: rows of a batch may then differ in them
(:mod:`animat.row_params`; ``animat tune`` evaluates many settings as rows of one batch).

Lifecycle, called by the scheduler (see :mod:`animat.scheduler` for the tick)::

    build(ctx)            shapes known, RNG streams handed over; allocate state
    reset(mask)           a trial starts in the rows of ``mask``: clear traces, not weights
    step(x, ctx) -> out   learn from what arrived, then act (Barto, Sutton & Anderson 1983)
    end_trial(mask, ctx)  a trial ended in those rows: apply per-trial updates
    state_dict() / load_state_dict(d)   exact round trip of ``state``

``ctx`` carries the phase flags (``learn``, ``deterministic``), the ``active``
mask of rows that are running, and per-run counters for schedules. A row
outside ``active`` must not change: multiply updates by the mask.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict

Shape = tuple  # of ints and symbol names


@dataclass(frozen=True)
class In:
    """An input port. ``shape`` excludes the batch axis; strings are symbols bound at build."""

    shape: Shape = ()
    dtype: Any = np.float64
    optional: bool = False
    doc: str = ""


@dataclass(frozen=True)
class Out:
    """An output port, written in place every tick into a preallocated ``(B, *shape)`` array.
    ``finite=False``: NaN or ±inf are meaningful values of the port (a sentinel such as "no contact"),
    so the run-time guard (:mod:`animat.scheduler`) does not stop a run for them."""

    shape: Shape = ()
    dtype: Any = np.float64
    doc: str = ""
    finite: bool = True


class Params(BaseModel):
    """Base of every component's ``Params``: unknown keys are errors, defaults are validated
    (so a default learning rate is a schedule like a given one)."""

    model_config = ConfigDict(extra="forbid", validate_default=True)


class NoParams(Params):
    pass


@dataclass
class BuildContext:
    """What a component learns at build time."""

    batch: int
    seed: int
    runs: np.ndarray  # global run indices of the rows
    in_shapes: dict[str, tuple]  # connected inputs only
    dims: dict[str, int]  # resolved shape symbols
    rng: Any  # RunStreams for this component
    world: Any = None  # the world's read-only view (``World.view()``) for sensors; None if it has none


@dataclass
class StepContext:
    """Per-tick flags and counters shared by every component (mutated in place by the scheduler)."""

    learn: bool
    deterministic: bool
    active: np.ndarray  # (B,) bool
    t: np.ndarray  # (B,) learning steps so far, for schedules with per: step
    trial: np.ndarray  # (B,) trials so far, for schedules with per: trial

    def count(self, per: str) -> np.ndarray:
        return self.t if per == "step" else self.trial


class Component:
    """What modules and worlds share: params, ports, state arrays and their round trip."""

    Params: ClassVar[type[BaseModel]] = NoParams
    inputs: ClassVar[dict[str, In]] = {}
    outputs: ClassVar[dict[str, Out]] = {}
    state: ClassVar[tuple[str, ...]] = ()
    row_params: ClassVar[tuple[str, ...]] = ()  # params that may take one value per row (animat/row_params.py)
    type_name: ClassVar[str] = ""

    def __init__(self, name: str, params: BaseModel):
        self.name = name
        self.params = params
        self.out: dict[str, np.ndarray] = {}

    def dims(self, in_shapes: dict[str, tuple]) -> dict[str, int]:
        """Extra shape symbols derived from params (override when a port's size is computed)."""
        return {}

    def check(self, dims: dict[str, int]) -> list[str]:
        """Problems of params that only show once shapes are known (reported at validation)."""
        return []

    def check_inputs(self, connected: set[str]) -> list[str]:
        """Problems of params given which optional inputs are connected (reported at validation)."""
        return []

    def setup(self, ctx: BuildContext) -> None:
        """Allocate the output buffers, then call :meth:`build`."""
        self.batch = ctx.batch
        self.rng = ctx.rng
        for port, spec in self.outputs.items():
            shape = tuple(ctx.dims[s] if isinstance(s, str) else s for s in spec.shape)
            self.out[port] = np.zeros((ctx.batch, *shape), dtype=spec.dtype)
        self.build(ctx)

    def build(self, ctx: BuildContext) -> None:
        """Allocate state; shapes are in ``ctx.dims`` and ``ctx.in_shapes``."""

    def state_dict(self) -> dict[str, np.ndarray]:
        return {k: np.array(getattr(self, k), copy=True) for k in self.state}

    def load_state_dict(self, d: dict[str, np.ndarray]) -> None:
        for k in self.state:
            cur = getattr(self, k)
            if isinstance(cur, np.ndarray):
                cur[...] = d[k]
            else:
                setattr(self, k, d[k])


class Module(Component):
    """Base class of every agent module; see the module docstring for the contract."""

    example: ClassVar[dict] = {}  # {"params": {...}, "inputs": {port: shape}} for check_module
    build_params: ClassVar[tuple[str, ...]] = ()  # params read only when built: a phase may not override them

    def check_against_world(self, world_params: Any) -> list[tuple[str, str]]:
        """Problems of params against the world's params (the scenario's, and each phase's), as (param key,
        message), reported at validation at that key (a capacity smaller than the world's landmarks)."""
        return []

    def reset(self, mask: np.ndarray) -> None:
        """A trial starts in the rows of ``mask``."""

    def step(self, x: dict[str, np.ndarray], ctx: StepContext) -> dict[str, np.ndarray]:
        """Learn from ``x`` (the signals that arrived), then act; write and return ``self.out``."""
        return self.out

    def end_trial(self, mask: np.ndarray, ctx: StepContext) -> None:
        """A trial ended in the rows of ``mask`` (before metrics are taken)."""


def per_row(value, ndim: int):
    """A param that may hold one value per row (a ``row_params`` entry), shaped to multiply an array of
    ``ndim`` dimensions, batch first: a scalar stays a scalar, a ``(B,)`` array becomes ``(B, 1, ...)``."""
    if isinstance(value, np.ndarray) and value.ndim == 1:
        return value.reshape((-1,) + (1,) * (ndim - 1))
    return value


# ----------------------------------------------------------------------------- naming

# Classes named in this process by the decorators below; :mod:`animat.registry` looks names up
# here and in the entry points of ``pyproject.toml`` (where the built-ins are registered).
DECLARED: dict[str, dict[str, type]] = {"module": {}, "world": {}}


def _declare(kind: str, name: str) -> Callable[[type], type]:
    def deco(cls: type) -> type:
        old = DECLARED[kind].get(name)
        if old is not None and old is not cls and (old.__module__, old.__qualname__) != (cls.__module__,
                                                                                        cls.__qualname__):
            raise ValueError(f"{kind} type '{name}' is registered twice: {old.__module__}:{old.__qualname__} "
                             f"and {cls.__module__}:{cls.__qualname__}")
        cls.type_name = name
        DECLARED[kind][name] = cls
        return cls

    return deco


def module(name: str) -> Callable[[type], type]:
    """Name a :class:`Module` subclass for YAML. A built-in also needs its entry point in
    ``pyproject.toml`` (``animat.modules``); a class in a test or notebook needs only this."""
    return _declare("module", name)


def world(name: str) -> Callable[[type], type]:
    """Name a world class for YAML (a built-in also needs its ``animat.worlds`` entry point)."""
    return _declare("world", name)
