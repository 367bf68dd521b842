"""Wiring helpers: join ports (``concat``), take parts of one (``select``), and numbered input
slots of any count (:class:`NumberedPorts`, used by ``concat`` and the arbiters ``priority`` and
``blend``).

- ``concat``: ``in_1``, ``in_2``, … (any number, each a vector; at least ``in_1``) joined in slot
  order into one vector ``out``: a coder of a world output and a sensor's reading as one input.
- ``select``: components of one vector port, by ``index``: an integer (``0``, ``-1``: a scalar
  output), a list of integers (``[0, 2]``) or a slice written as Python's (``"0:2"``, ``"::2"``,
  ``"1:"``): a vector output, in the order given.

Neither has state or learns; both copy the active rows only.
"""

from __future__ import annotations

import re
from typing import Any, ClassVar

import numpy as np
from pydantic import Field, field_validator

from animat.module import In, Module, Out, Params, module

SLOT = re.compile(r"^(?P<stem>[a-z]+)_(?P<k>[1-9][0-9]*)$")


class NumberedPorts(dict):
    """Input ports ``<stem>_1``, ``<stem>_2``, … of any count, for a module that takes any number of
    behaviours or vectors. The mapping lists the first ``listed`` slots of each stem (what ``animat
    describe``, the editor schema and ``check_module`` see) and answers for every higher one too;
    ``make(stem, k)`` gives the port of slot ``k``."""

    def __init__(self, listed: int, **makers: Any):
        self.makers = makers
        super().__init__({f"{stem}_{k}": make(k) for stem, make in makers.items() for k in range(1, listed + 1)})
        self.pattern = "^(" + "|".join(makers) + ")_[1-9][0-9]*$"  # every slot's name, for the schema export

    def _make(self, port: object) -> In | None:
        m = SLOT.match(port) if isinstance(port, str) else None
        if m is None or m["stem"] not in self.makers:
            return None
        return self.makers[m["stem"]](int(m["k"]))

    def __missing__(self, port: str) -> In:
        spec = self._make(port)
        if spec is None:
            raise KeyError(port)
        return spec

    def __contains__(self, port: object) -> bool:
        return dict.__contains__(self, port) or self._make(port) is not None

    def get(self, port: str, default: Any = None) -> Any:
        return self[port] if port in self else default


def slots(stem: str, connected) -> list[int]:
    """The slot numbers of ``stem`` among the ``connected`` port names, in order."""
    return sorted(int(m["k"]) for p in connected if (m := SLOT.match(p)) and m["stem"] == stem)


class ConcatParams(Params):
    pass


@module("concat")
class Concat(Module):
    """Join vectors in_1, in_2, … (any number) into one: out = [in_1, in_2, …]."""

    Params = ConcatParams
    inputs: ClassVar = NumberedPorts(4, **{"in": lambda k: In((f"n{k}",), optional=k > 1, doc=f"vector {k}")})
    outputs: ClassVar = {"out": Out(("size",), doc="the inputs one after another, in slot order")}
    example: ClassVar = {"params": {}, "inputs": {"in_1": (2,), "in_2": (3,), "in_3": (1,)}}

    def dims(self, in_shapes):
        return {"size": sum(in_shapes[f"in_{k}"][0] for k in slots("in", in_shapes))}

    def build(self, ctx) -> None:
        self._ports, self._cuts = [], []
        start = 0
        for k in slots("in", ctx.in_shapes):
            n = ctx.in_shapes[f"in_{k}"][0]
            self._ports.append(f"in_{k}")
            self._cuts.append(slice(start, start + n))
            start += n

    def step(self, x, ctx):
        out, m = self.out["out"], ctx.active[:, None]
        for port, cut in zip(self._ports, self._cuts):
            np.copyto(out[:, cut], x[port], where=m)
        return self.out


def parse_index(index: int | list[int] | str) -> int | list[int] | slice:
    """``select``'s index as Python would read it: an int, a list of ints, or ``"start:stop:step"``."""
    if isinstance(index, str):
        parts = index.split(":")
        if len(parts) not in (2, 3) or not all(re.fullmatch(r"\s*(-?[0-9]+)?\s*", p) for p in parts):
            raise ValueError(f"expected an integer, a list of integers or a slice such as '0:2', got {index!r}")
        nums = [int(p) if p.strip() else None for p in parts]
        if len(nums) == 3 and nums[2] == 0:
            raise ValueError("a slice's step cannot be zero")
        return slice(*nums)
    return index


class SelectParams(Params):
    index: int | list[int] | str = Field(description="an integer (scalar out), a list of integers or a slice "
                                         "'start:stop[:step]' as in Python (vector out); negatives count from the end")

    @field_validator("index")
    @classmethod
    def _index(cls, v):
        parse_index(v)
        if isinstance(v, list) and not v:
            raise ValueError("give at least one index")
        return v


@module("select")
class Select(Module):
    """Components of a vector port: x[index] for an integer, a list or a slice ('0:2')."""

    Params = SelectParams
    inputs: ClassVar = {"x": In(("n",), doc="the vector to take components of")}
    outputs: ClassVar = {"out": Out(("k",), doc="x[index]: a scalar () when index is one integer, else (k,)")}
    example: ClassVar = {"params": {"index": [2, 0]}, "inputs": {"x": (4,)}}

    def __init__(self, name: str, params: SelectParams):
        super().__init__(name, params)
        if isinstance(params.index, int):  # one component: a scalar port, as world.goal_ego[0] would be
            self.outputs = {"out": Out((), doc="x[index]")}

    def _picked(self, n: int) -> list[int]:
        i = parse_index(self.params.index)
        if isinstance(i, slice):
            return list(range(n))[i]
        return [i] if isinstance(i, int) else list(i)

    def dims(self, in_shapes):
        if "x" not in in_shapes or isinstance(self.params.index, int):
            return {}
        return {"k": len(self._picked(in_shapes["x"][0])) or 1}  # an empty slice: check() reports it

    def check(self, dims):
        n = dims["n"]
        bad = [j for j in self._picked(n) if not -n <= j < n]
        if bad:
            return [f"index: {bad[0]} is outside the input's {n} components (0..{n - 1}, or −{n}..−1)"]
        if not self._picked(n):
            return [f"index: the slice {self.params.index!r} takes nothing of the input's {n} components"]
        return []

    def build(self, ctx) -> None:
        n = ctx.in_shapes["x"][0]
        self._idx = np.array([j % n for j in self._picked(n)], np.int64)
        self._buf = np.zeros((ctx.batch, len(self._idx)))

    def step(self, x, ctx):
        np.take(x["x"], self._idx, axis=1, out=self._buf)
        out = self.out["out"]
        if out.ndim == 1:
            np.copyto(out, self._buf[:, 0], where=ctx.active)
        else:
            np.copyto(out, self._buf, where=ctx.active[:, None])
        return self.out
