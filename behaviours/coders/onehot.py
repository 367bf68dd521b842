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
        from .onehot_kernels import onehot  # numba's import only once a coder is built (not to validate)

        self._onehot = onehot

    def step(self, x, ctx):
        self._onehot(x["index"], ctx.active, self.out["out"])  # inactive rows keep their code
        return self.out
