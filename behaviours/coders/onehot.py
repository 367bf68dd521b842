"""One-hot coding of a discrete state (the orthogonal vectors of Sutton 1988).

Input ``index`` (int); output ``out`` with a 1 at ``index`` and zeros elsewhere.
An index outside ``0..size-1`` (a terminal state, say) gives the zero vector.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from pydantic import Field

from animat.module import In, Module, Out, Params, module


class OneHotParams(Params):
    size: int = Field(ge=1, description="number of states (length of the code)")


@module("onehot")
class OneHot(Module):
    """Orthogonal coding: feature i is 1 when the input index is i."""

    Params = OneHotParams
    inputs: ClassVar = {"index": In((), np.int64, doc="state index")}
    outputs: ClassVar = {"out": Out(("size",), doc="one-hot code")}
    example: ClassVar = {"params": {"size": 4}, "inputs": {"index": ()}}

    def dims(self, in_shapes):
        return {"size": self.params.size}

    def build(self, ctx) -> None:
        n = self.params.size
        self._table = np.vstack([np.eye(n), np.zeros((1, n))])  # row n: the zero code
        self._code = np.zeros((ctx.batch, n))
        self._safe = np.zeros(ctx.batch, np.uint64)
        self._n = np.uint64(n)

    def step(self, x, ctx):
        # as unsigned, a negative index is above n too: min(index, n) is the index or the zero row
        safe = np.minimum(x["index"].view(np.uint64), self._n, out=self._safe)
        if np.count_nonzero(ctx.active) == len(safe):
            self._table.take(safe, axis=0, out=self.out["out"])
        else:
            self._table.take(safe, axis=0, out=self._code)
            np.copyto(self.out["out"], self._code, where=ctx.active[:, None])  # inactive rows keep their code
        return self.out
