"""``check_module`` and ``check_world``: the conformance checkers every registered module and
world must pass (``check_world`` is at the end of this file).

Like Gymnasium's ``env_checker``, it ships with the library so plug-in authors
run it too. It builds the module from its ``example`` (params and input shapes),
feeds random inputs and checks:

- output arrays have the declared shapes and dtypes, are preallocated and are
  written in place (``step`` returns ``self.out``);
- rows outside ``ctx.active`` do not change (state or outputs);
- ``reset(mask)`` touches only the masked rows;
- ``state_dict``/``load_state_dict`` round-trip exactly: restoring a state and
  replaying the same inputs gives the same outputs;
- the same seed gives the same numbers, and a row gives the same numbers
  whether it is batched with others or alone (batch independence).
"""

from __future__ import annotations

import numpy as np

from .graph import _fmt
from .module import BuildContext, Module, StepContext
from .seeds import RunStreams


class ConformanceError(AssertionError):
    pass


def _inputs(cls: type[Module], B: int, rng: np.random.Generator, steps: int) -> list[dict[str, np.ndarray]]:
    shapes = cls.example.get("inputs", {})
    seq = []
    for _ in range(steps):
        x = {}
        for port, spec in cls.inputs.items():
            if port not in shapes:
                continue
            shape = (B, *shapes[port])
            dt = np.dtype(spec.dtype)
            if dt == np.bool_:
                x[port] = rng.random(shape) < 0.2
            elif np.issubdtype(dt, np.integer):
                x[port] = rng.integers(-1, 5, size=shape)
            else:
                x[port] = rng.normal(size=shape)
        seq.append(x)
    return seq


def standalone(cls: type[Module], params: dict | None = None, inputs: dict | None = None, batch: int = 1,
               seed: int = 0, name: str = "m", world: dict | None = None) -> Module:
    """Build one module outside a scenario (for tests): ``params`` as in YAML, ``inputs`` the
    shapes of its connected inputs (without the batch axis), ``world`` a world spec
    (``{"type": ..., params}``) whose view a sensor reads. Returns it reset."""
    mod = _make(cls, params or {}, inputs or {}, np.arange(batch), seed, name, world)
    mod.reset(np.ones(batch, bool))
    return mod


def numeric_gradient(f, arr: np.ndarray, eps: float = 1e-6) -> np.ndarray:
    """Central differences of the scalar ``f()`` with respect to every entry of ``arr``, which is
    perturbed in place and restored (for gradient checks of learning rules)."""
    g = np.zeros_like(arr)
    for idx in np.ndindex(arr.shape):
        old = arr[idx]
        arr[idx] = old + eps
        up = f()
        arr[idx] = old - eps
        down = f()
        arr[idx] = old
        g[idx] = (up - down) / (2 * eps)
    return g


def step_context(batch: int = 1, learn: bool = True, deterministic: bool = False,
                 active: np.ndarray | None = None) -> StepContext:
    """A :class:`StepContext` with every row active (or ``active``) and zero counters."""
    return StepContext(learn, deterministic, np.ones(batch, bool) if active is None else np.asarray(active),
                       np.zeros(batch, np.int64), np.zeros(batch, np.int64))


def _build(cls: type[Module], runs: np.ndarray, seed: int = 3) -> Module:
    return _make(cls, cls.example.get("params", {}), cls.example.get("inputs", {}), runs, seed, "m",
                 cls.example.get("world"))


def example_world(spec: dict, runs: np.ndarray, seed: int):
    """Build and reset the world of an ``example["world"]`` (``{"type": ..., params}``), for a sensor
    module that reads the world's view (docs/architecture.md, worlds)."""
    from .registry import resolve

    wcls = resolve("world", spec["type"], [])
    w = wcls("world", wcls.Params.model_validate({k: v for k, v in spec.items() if k != "type"}))
    w.setup(BuildContext(len(runs), seed, runs, {}, w.dims({}), RunStreams(seed, runs, "world")))
    w.reset(np.ones(len(runs), bool))
    return w


def _make(cls: type[Module], raw: dict, inputs: dict, runs: np.ndarray, seed: int, name: str,
          world: dict | None = None) -> Module:
    params = cls.Params.model_validate(raw)
    mod = cls(name, params)
    in_shapes = {p: tuple(s) for p, s in inputs.items()}
    dims = {}
    for port, shp in in_shapes.items():
        for s, d in zip(cls.inputs[port].shape, shp):
            if isinstance(s, str):
                dims[s] = d
    dims.update(mod.dims(in_shapes))
    w = example_world(world, runs, seed) if world else None
    view = w.view() if w is not None and "view" in w.capabilities else None
    mod.setup(BuildContext(len(runs), seed, runs, in_shapes, dims, RunStreams(seed, runs, f"module:{name}"), view))
    return mod


def _ctx(B: int, learn: bool = True, active: np.ndarray | None = None) -> StepContext:
    return StepContext(learn, False, np.ones(B, bool) if active is None else active,
                       np.zeros(B, np.int64), np.zeros(B, np.int64))


def _play(mod: Module, seq, ctx: StepContext, rows: slice | np.ndarray = slice(None)) -> list[dict]:
    outs = []
    for x in seq:
        xs = {k: np.ascontiguousarray(v[rows]) for k, v in x.items()}
        ret = mod.step(xs, ctx)
        if ret is not mod.out:
            raise ConformanceError(f"{mod.type_name}.step must return self.out (the preallocated outputs)")
        outs.append({k: v.copy() for k, v in mod.out.items()})
        ctx.t += ctx.active
    return outs


def _same(a: dict, b: dict, what: str, name: str) -> None:
    for k in a:
        if not np.array_equal(a[k], b[k], equal_nan=True):
            raise ConformanceError(f"{name}: {what} (port or state '{k}' differs)")


def check_module(cls: type[Module], steps: int = 12) -> None:
    """Raise :class:`ConformanceError` naming the first broken promise of ``cls``."""
    name = getattr(cls, "type_name", cls.__name__)
    if not cls.example:
        raise ConformanceError(f"{name}: give an `example` (params and input shapes) for check_module")
    missing = [p for p, s in cls.inputs.items() if not s.optional and p not in cls.example.get("inputs", {})]
    if missing:
        raise ConformanceError(f"{name}: example gives no shape for required inputs {missing}")
    B = 3
    runs = np.arange(B)
    seq = _inputs(cls, B, np.random.default_rng(0), steps)

    mod = _build(cls, runs)
    buffers = {k: v for k, v in mod.out.items()}
    for port, spec in cls.outputs.items():
        arr = mod.out.get(port)
        if arr is None:
            raise ConformanceError(f"{name}: output '{port}' was not allocated")
        if arr.shape[0] != B:
            raise ConformanceError(f"{name}: output '{port}' has no batch axis first ({arr.shape})")
        if arr.dtype != np.dtype(spec.dtype):
            raise ConformanceError(f"{name}: output '{port}' has dtype {arr.dtype}, declared {np.dtype(spec.dtype)}")
    mod.reset(np.ones(B, bool))
    a = _play(mod, seq, _ctx(B))
    for port, arr in mod.out.items():
        if arr is not buffers[port]:
            raise ConformanceError(f"{name}: output '{port}' was replaced instead of written in place")
        want = (B, *(tuple(s for s in arr.shape[1:])))
        if arr.shape != want:
            raise ConformanceError(f"{name}: output '{port}' changed shape to {_fmt(arr.shape)}")

    # same seed, same numbers
    mod2 = _build(cls, runs)
    mod2.reset(np.ones(B, bool))
    b = _play(mod2, seq, _ctx(B))
    for x, y in zip(a, b):
        _same(x, y, "the same seed gave different outputs", name)

    # batch independence: row 1 alone equals row 1 in the batch
    solo = _build(cls, np.array([1]))
    solo.reset(np.ones(1, bool))
    c = _play(solo, seq, _ctx(1), rows=slice(1, 2))
    for x, y in zip(a, c):
        _same({k: v[1:2] for k, v in x.items()}, y, "a row batched with others differs from the row alone", name)

    # inactive rows do not change
    mod3 = _build(cls, runs)
    mod3.reset(np.ones(B, bool))
    _play(mod3, seq[:3], _ctx(B))
    before = {k: np.array(v, copy=True) for k, v in mod3.state_dict().items()}
    out_before = {k: v.copy() for k, v in mod3.out.items()}
    active = np.array([True, False, True])
    _play(mod3, seq[3:6], _ctx(B, active=active))
    after = mod3.state_dict()
    for k in before:
        batched = before[k].ndim and before[k].shape[:1] == (B,)
        if batched and not np.array_equal(before[k][1], after[k][1], equal_nan=True):
            raise ConformanceError(f"{name}: state '{k}' of an inactive row changed during step")
    for k in out_before:
        if not np.array_equal(out_before[k][1], mod3.out[k][1], equal_nan=True):
            raise ConformanceError(f"{name}: output '{k}' of an inactive row changed during step")

    # reset touches only masked rows
    before = {k: np.array(v, copy=True) for k, v in mod3.state_dict().items()}
    mod3.reset(np.array([False, True, False]))
    after = mod3.state_dict()
    for k in before:
        if before[k].ndim and before[k].shape[:1] == (B,):
            for row in (0, 2):
                if not np.array_equal(before[k][row], after[k][row], equal_nan=True):
                    raise ConformanceError(f"{name}: reset changed state '{k}' of a row outside the mask")

    # state round trip: restore and replay gives the same outputs
    mod4 = _build(cls, runs)
    mod4.reset(np.ones(B, bool))
    _play(mod4, seq[:4], _ctx(B))
    saved = mod4.state_dict()
    rng_saved = mod4.rng.state_dict()
    first = _play(mod4, seq[4:8], _ctx(B))
    mod5 = _build(cls, runs)
    mod5.load_state_dict(saved)
    mod5.rng.load_state_dict(rng_saved)
    second = _play(mod5, seq[4:8], _ctx(B))
    for x, y in zip(first, second):
        _same(x, y, "state_dict/load_state_dict did not restore the module exactly", name)


# ----------------------------------------------------------------------------- worlds


def _world(cls, runs: np.ndarray, seed: int = 3):
    params = cls.Params.model_validate(cls.example)
    w = cls("world", params)
    dims = w.dims({})
    w.setup(BuildContext(len(runs), seed, runs, {}, dims, RunStreams(seed, runs, "world")))
    for port, spec in cls.inputs.items():  # zero commands, as an unconnected optional command reads
        shape = tuple(dims[s] if isinstance(s, str) else s for s in spec.shape)
        w.cmd[port] = np.zeros((len(runs), *shape), dtype=spec.dtype)
    return w


def _world_play(w, steps: int, active: np.ndarray | None = None) -> list[dict]:
    """Step ``w`` ``steps`` times (resetting rows whose trial ended, as the scheduler does)."""
    B = w.batch
    outs = []
    for _ in range(steps):
        mask = np.ones(B, bool) if active is None else active
        w.step(mask)
        outs.append({k: v.copy() for k, v in w.out.items()})
        ended = (w.out["done"] | w.out.get("truncated", np.zeros(B, bool))) & mask
        if ended.any():
            w.reset(ended)
    return outs


def check_world(cls, steps: int = 8) -> None:
    """Raise :class:`ConformanceError` naming the first broken promise of world class ``cls``:
    the declarations of the world contract (``World.contract_problems``), outputs preallocated
    with their declared shapes, the same seed giving the same numbers, a row batched equal to
    the row alone, and rows outside the mask unchanged by ``step``."""
    name = getattr(cls, "type_name", "") or cls.__name__
    problems = cls.contract_problems()
    if problems:
        raise ConformanceError(f"{name}: {problems[0]}")
    B = 3
    runs = np.arange(B)
    w = _world(cls, runs)
    w.reset(np.ones(B, bool))
    for port, spec in cls.outputs.items():
        arr = w.out.get(port)
        shape = tuple(w.dims({}).get(s, s) if isinstance(s, str) else s for s in spec.shape)
        if arr is None or arr.shape != (B, *shape) or arr.dtype != np.dtype(spec.dtype):
            got = "missing" if arr is None else f"{arr.shape} of {arr.dtype}"
            raise ConformanceError(f"{name}: output '{port}' is {got}, declared {(B, *shape)} of "
                                   f"{np.dtype(spec.dtype)}")
    if "view" in cls.capabilities and w.view() is None:
        raise ConformanceError(f"{name}: declares 'view' but view() returned None")
    a = _world_play(w, steps)

    w2 = _world(cls, runs)
    w2.reset(np.ones(B, bool))
    for x, y in zip(a, _world_play(w2, steps)):
        _same(x, y, "the same seed gave different outputs", name)

    solo = _world(cls, runs[1:2])
    solo.reset(np.ones(1, bool))
    for x, y in zip(a, _world_play(solo, steps)):
        _same({k: v[1:2] for k, v in x.items()}, y, "a row batched with others differs from the row alone", name)

    w3 = _world(cls, runs)
    w3.reset(np.ones(B, bool))
    before = {k: v.copy() for k, v in w3.out.items()}
    active = np.array([True, False, True])
    _world_play(w3, steps, active)
    for k, v in before.items():
        if not np.array_equal(v[1], w3.out[k][1], equal_nan=True):
            raise ConformanceError(f"{name}: output '{k}' of a row outside the mask changed during step")
