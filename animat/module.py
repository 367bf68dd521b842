"""The module contract and the registry.

A module is a small class with typed class attributes (compare Gymnasium's
``Env``): ``Params`` (a pydantic model: the YAML keys it accepts), ``inputs`` and
``outputs`` (ports whose shapes may name symbols bound at build time), and
``state`` (the names of the numpy arrays that make up what it has learned and
what it remembers within a trial). Every array has the batch axis first.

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

import importlib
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

    def reset(self, mask: np.ndarray) -> None:
        """A trial starts in the rows of ``mask``."""

    def step(self, x: dict[str, np.ndarray], ctx: StepContext) -> dict[str, np.ndarray]:
        """Learn from ``x`` (the signals that arrived), then act; write and return ``self.out``."""
        return self.out

    def end_trial(self, mask: np.ndarray, ctx: StepContext) -> None:
        """A trial ended in the rows of ``mask`` (before metrics are taken)."""


# ----------------------------------------------------------------------------- registry

MODULES: dict[str, type[Module]] = {}
WORLDS: dict[str, type] = {}
_loaded = False


def module(name: str) -> Callable[[type], type]:
    """Register a :class:`Module` subclass under the type name used in YAML."""

    def deco(cls: type) -> type:
        if name in MODULES and MODULES[name] is not cls:
            raise ValueError(f"module type '{name}' is registered twice")
        cls.type_name = name
        MODULES[name] = cls
        return cls

    return deco


def world(name: str) -> Callable[[type], type]:
    """Register a world class under the type name used in YAML."""

    def deco(cls: type) -> type:
        cls.type_name = name
        WORLDS[name] = cls
        return cls

    return deco


def load_builtins() -> None:
    """Register the built-in worlds and modules, then entry-point plug-ins (once)."""
    global _loaded
    if _loaded:
        return
    _loaded = True
    importlib.import_module("animat.worlds")
    importlib.import_module("animat.behaviours")
    from importlib.metadata import entry_points

    for group in ("animat.modules", "animat.worlds"):
        for ep in entry_points(group=group):
            try:
                obj = ep.load()
            except Exception as exc:  # a broken plug-in must not take the built-ins down with it
                import warnings

                warnings.warn(f"animat: skipping entry point {ep.name!r} ({ep.value}): {exc}", stacklevel=2)
                continue
            if isinstance(obj, type) and not getattr(obj, "type_name", ""):
                (module if group == "animat.modules" else world)(ep.name)(obj)


def resolve(kind: str, name: str, plugins: list[str]) -> type:
    """Find a module or world class by type name, or by ``package.module:Class`` when
    ``package`` is listed under ``plugins:``. Raises ``KeyError`` with a readable message."""
    from .dsl.errors import suggest

    load_builtins()
    table = MODULES if kind == "module" else WORLDS
    if ":" in name:
        modname, _, clsname = name.partition(":")
        package = modname.split(".")[0]
        if package not in plugins:
            raise KeyError(f"'{name}' is from package '{package}', which is not listed under plugins:")
        try:
            obj = getattr(importlib.import_module(modname), clsname)
        except (ImportError, AttributeError) as exc:
            raise KeyError(f"cannot import '{name}': {exc}") from None
        base = Module if kind == "module" else _world_base()
        if not (isinstance(obj, type) and issubclass(obj, base)):
            raise KeyError(f"'{name}' is not a {base.__name__} subclass")
        return obj
    if name not in table:
        hint = suggest(name, table)
        known = "" if hint else f" (known: {', '.join(sorted(table))})"
        raise KeyError(f"unknown {kind} type '{name}'{hint}{known}")
    return table[name]


def _world_base() -> type:
    from .worlds.base import World

    return World
