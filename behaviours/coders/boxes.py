"""Boxes: hard quantisation of a continuous input into one cell of a grid (thesis eq. 4.1.1).

Each input dimension d is cut at the sorted interior points ``edges[d]``; k cuts
give k+1 cells along d, cell j holding the values in [cut_{j−1}, cut_j) (a value
on a cut belongs to the cell above it; the end cells run out to ±∞). The cell of
x is the product of its per-dimension cells, numbered row-major with the first
dimension slowest,

    i* = Σ_d j_d · Π_{e>d} (k_e + 1),       φ_i = δ(i, i*)            (eq. 4.1.1)

so ``out`` is the unit vector of the winning cell (the Kronecker delta of the
thesis) and ``index`` is i*. Unequal cells are the point: Barto, Sutton &
Anderson (1983, after Michie & Chambers 1968) spend their 162 boxes where the
cart-pole is critical (thesis 4.2, "Boundary methods"): cuts x ±0.8 m,
ẋ ±0.5 m/s, θ 0, ±1°, ±6°, θ̇ ±50°/s give 3·3·6·3 = 162 cells.

With ``bounds`` (an outer [low, high] per dimension) and ``clip: false`` a value
outside its bounds is in no cell: ``index`` is −1 and ``out`` the zero vector (as
onehot codes a terminal state). With ``clip: true`` (the default), or without
bounds, values beyond the outer cuts fall in the end cells.

Cost per tick: one ``np.searchsorted`` per input dimension over the whole batch;
``out`` is updated sparsely (the previous 1 of each active row is cleared and the
new one set), so it costs O(B) whatever the number of cells.

Ports
    in:  x (n,) float — the input point
    out: out (cells,) one-hot code of the cell, index () the cell i* (−1: outside the bounds)
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np
from pydantic import Field, field_validator, model_validator

from animat.module import In, Module, Out, Params, StepContext, module


def set_onehot(code: np.ndarray, index: np.ndarray, new: np.ndarray, active: np.ndarray) -> None:
    """Write the one-hot ``code`` (B, M) and its ``index`` (B,) for the active rows, in place.

    ``code`` must hold at most one 1 per row, at ``index`` (or none where ``index`` < 0); the old 1
    is cleared and the new one set, so the cost does not grow with M. Rows outside ``active``
    keep their code. A negative ``new`` index gives the zero vector.
    """
    rows = active.nonzero()[0]
    old = index[rows]
    keep = old >= 0
    code[rows[keep], old[keep]] = 0.0
    fresh = new[rows]
    keep = fresh >= 0
    code[rows[keep], fresh[keep]] = 1.0
    index[rows] = fresh


class BoxesParams(Params):
    edges: list[list[float]] = Field(min_length=1, description="per input dimension, its interior cut points "
                                     "in increasing order (k cuts give k+1 cells)")
    bounds: list[list[float]] | None = Field(None, description="per input dimension, its outer [low, high] "
                                             "(.inf allowed); only used with clip: false")
    clip: bool = Field(True, description="values beyond the outer cuts (or the bounds) fall in the end cells; "
                       "false: a value outside its bounds is in no cell (index −1, zero code)")

    @field_validator("edges")
    @classmethod
    def _sorted(cls, edges: list[list[float]]) -> list[list[float]]:
        for d, cuts in enumerate(edges):
            if any(not math.isfinite(c) for c in cuts):
                raise ValueError(f"edges[{d}]: cut points must be finite")
            if any(b <= a for a, b in zip(cuts, cuts[1:])):
                raise ValueError(f"edges[{d}]: cut points must be strictly increasing, got {cuts}")
        return edges

    @model_validator(mode="after")
    def _bounds_fit(self) -> BoxesParams:
        if self.bounds is None:
            return self
        if len(self.bounds) != len(self.edges):
            raise ValueError(f"bounds has {len(self.bounds)} pairs but edges has {len(self.edges)} lists")
        for d, (pair, cuts) in enumerate(zip(self.bounds, self.edges)):
            if len(pair) != 2 or not pair[0] < pair[1]:
                raise ValueError(f"bounds[{d}]: expected [low, high] with low < high, got {pair}")
            if cuts and not (pair[0] < cuts[0] and cuts[-1] < pair[1]):
                raise ValueError(f"bounds[{d}]: the cut points {cuts} must lie inside {pair}")
        return self


@module("boxes")
class Boxes(Module):
    """Hard quantisation: feature i is 1 when x lies in box i (thesis eq. 4.1.1)."""

    Params = BoxesParams
    inputs: ClassVar = {"x": In(("n",), doc="input point")}
    outputs: ClassVar = {
        "out": Out(("cells",), doc="one-hot code of the cell holding x"),
        "index": Out((), np.int64, doc="the cell of x, row-major (first dimension slowest); −1 outside the bounds"),
    }
    example: ClassVar = {"params": {"edges": [[-0.5, 0.5], [0.0], []]}, "inputs": {"x": (3,)}}

    def dims(self, in_shapes):
        return {"cells": math.prod(len(cuts) + 1 for cuts in self.params.edges)}

    def check(self, dims):
        n, k = dims["n"], len(self.params.edges)
        if k != n:
            return [f"edges: {n} edge lists for {n} inputs expected, got {k}"]
        return []

    def build(self, ctx) -> None:
        p = self.params
        self._cuts = np.asarray([c for cuts in p.edges for c in cuts], dtype=np.float64)
        self._starts = np.cumsum([0] + [len(cuts) for cuts in p.edges]).astype(np.int64)
        sizes = [len(cuts) + 1 for cuts in p.edges]
        self._strides = np.asarray([math.prod(sizes[d + 1:]) for d in range(len(sizes))], dtype=np.int64)
        self._check_bounds = p.bounds is not None and not p.clip
        self._bounds = np.asarray(p.bounds if self._check_bounds else np.zeros((len(sizes), 2)), dtype=np.float64)
        from .boxes_kernels import box_codes  # numba's import only once a coder is built (not to validate)

        self._box_codes = box_codes

    def step(self, x, ctx: StepContext):
        self._box_codes(x["x"], self._cuts, self._starts, self._strides, self._bounds, self._check_bounds,
                        ctx.active, self.out["out"], self.out["index"])
        return self.out
