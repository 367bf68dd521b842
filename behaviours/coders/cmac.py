"""CMAC: coarse coding by T offset tilings (Albus 1975; Sutton's tile coding; thesis eq. 4.1.2).

Each of the T tilings is a grid over ``low..high`` with ``tiles[d]`` tiles of
width w_d = (high_d − low_d)/tiles_d along dimension d, displaced against the
others. The input lies in one tile of every tiling; each active tile gets 1/T,
so the code sums to one (eq. 4.1.2: "normalised so that the sum of activation
across all the elements of the vector is unity").

Tile coordinates (exact integer arithmetic after one floor, as in Sutton's
``tiles3``). With x clipped to [low, high] per dimension,

    q_d      = floor((x_d − low_d) · T · tiles_d / (high_d − low_d))      0 ≤ q_d ≤ T·tiles_d
    o_{t,d}  = (t · k_d) mod T,   k_d = 2d + 1 (``asymmetric``) or 1 (``uniform``)
    c_{t,d}  = (q_d + o_{t,d}) // T                                       0 ≤ c_{t,d} ≤ tiles_d

so tiling t is displaced by o_{t,d}/T of a tile width along d (tile boundaries at
low_d + (m − o_{t,d}/T)·w_d). ``asymmetric`` is Sutton's displacement t·(1, 3, 5, …)/T
(docs/literature.md ch. 4), reduced modulo one tile (the same partition, relabelled so the
coordinates stay in 0..tiles); ``uniform`` displaces every tiling along the
diagonal by t/T, as in the thesis's figures 4.2–4.4, whose uneven interpolation
off the diagonal (fig. 4.4) the asymmetric displacement avoids. Each tiling has
tiles_d + 1 tiles along d: the displaced tilings overhang the range.

Index of the active tile of tiling t (``active[t]``), one-to-one (``hash_size: null``):

    S          = Π_d (tiles_d + 1)                      tiles per tiling
    stride_d   = Π_{e>d} (tiles_e + 1)                  row-major, first dimension slowest
    active[t]  = t·S + Σ_d c_{t,d} · stride_d           size = T·S

With ``hash_size: H`` the table has H entries and (t, c_{t,0}, …, c_{t,N−1}) is
hashed (our hash, all arithmetic on unsigned 64-bit integers, mod 2^64):

    h ← t
    for d = 0 … N−1:   h ← mix(h · K + c_{t,d} + 1)       K = 0x9E3779B97F4A7C15
    active[t] = h mod H

    mix(z) = splitmix64's finaliser:  z ← (z ⊕ (z ≫ 30)) · 0xBF58476D1CE4E5B9
                                      z ← (z ⊕ (z ≫ 27)) · 0x94D049BB133111EB
                                      z ← z ⊕ (z ≫ 31)

Distinct tiles may collide (Albus's pseudo-random many-to-one mapping of
cells to weights, thesis 4.2); a collision adds, so ``out`` still sums to one.

``raw: true`` is Sutton's mode "for testing": only ``coords`` is computed, and
``out`` and ``active`` stay zero. ``coords`` (the c_{t,d}) is written in either mode.

Ports
    in:  x (n,) float — the input point
    out: out (size,) 1/T at each active tile, active (T,) the index in ``out`` of each tiling's tile,
         coords (T, n) the tile coordinates c_{t,d}
"""

from __future__ import annotations

import math
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field, model_validator

from animat.module import In, Module, Out, Params, StepContext, module

MAX_TABLE = 1 << 20  # largest one-to-one table per run (8 MiB of float64); beyond it, ask for hash_size

def tile_hash(tiling: np.ndarray, coords: np.ndarray, size: int) -> np.ndarray:
    """The table index of tiles (``tiling`` (T,), ``coords`` (..., T, N) int): see the module docstring."""
    from .cmac_hash import hash_tiles  # numba's import (about 0.5 s) only where a hashed CMAC runs

    c = np.ascontiguousarray(coords, np.int64)
    flat = c.reshape(-1, *c.shape[-2:])
    out = np.empty(flat.shape[:2], np.int64)
    hash_tiles(np.broadcast_to(np.asarray(tiling, np.int64), flat.shape[1:2]).copy(), flat, size, out)
    return out.reshape(coords.shape[:-1])


def _per_dim(value: float | int | list, n: int) -> list:
    return list(value) if isinstance(value, list) else [value] * n


class CMACParams(Params):
    tilings: int = Field(ge=1, description="number of tilings T (Sutton: a power of two, at least 4 × inputs)")
    tiles: int | list[int] = Field(description="tiles per dimension of each tiling over low..high "
                                   "(one number for every dimension, or a list)")
    low: float | list[float] = Field(description="lower end of the coded range (one number or a list)")
    high: float | list[float] = Field(description="upper end of the coded range (one number or a list)")
    hash_size: int | None = Field(None, ge=1, description="size of a hashed table; null: one entry per tile "
                                  "(T·Π(tiles+1))")
    displacement: Literal["asymmetric", "uniform"] = Field(
        "asymmetric", description="tiling t is displaced by t·(1, 3, 5, …)/T tile widths (asymmetric, Sutton) "
        "or t·(1, 1, …)/T (uniform, the thesis's figures 4.2–4.4)")
    raw: bool = Field(False, description="compute only the tile coordinates (coords); out and active stay zero")

    @model_validator(mode="after")
    def _consistent(self) -> CMACParams:
        lists = {k: len(v) for k in ("tiles", "low", "high") if isinstance(v := getattr(self, k), list)}
        if len(set(lists.values())) > 1:
            raise ValueError("tiles, low and high give different numbers of dimensions: "
                             + ", ".join(f"{k} {n}" for k, n in lists.items()))
        n = next(iter(lists.values()), 1)
        tiles = _per_dim(self.tiles, n)
        if any(k < 1 for k in tiles):
            raise ValueError(f"tiles must be at least 1, got {self.tiles}")
        for d, (lo, hi) in enumerate(zip(_per_dim(self.low, n), _per_dim(self.high, n))):
            if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
                raise ValueError(f"dimension {d}: expected finite low < high, got low {lo}, high {hi}")
        return self


@module("cmac")
class CMAC(Module):
    """Tile coding: T offset tilings, one active tile each, 1/T per active tile (thesis eq. 4.1.2)."""

    Params = CMACParams
    inputs: ClassVar = {"x": In(("n",), doc="input point")}
    outputs: ClassVar = {
        "out": Out(("size",), doc="1/T at the active tile of each tiling (collisions add)"),
        "active": Out(("tilings",), np.int64, doc="index in out of the active tile of each tiling"),
        "coords": Out(("tilings", "n"), np.int64, doc="tile coordinates of x in each tiling"),
    }
    example: ClassVar = {"params": {"tilings": 4, "tiles": [3, 2], "low": -1.0, "high": 1.0},
                         "inputs": {"x": (2,)}}

    def _n(self, in_shapes) -> int | None:
        p = self.params
        for v in (p.tiles, p.low, p.high):
            if isinstance(v, list):
                return len(v)
        return in_shapes["x"][0] if "x" in in_shapes else None

    def dims(self, in_shapes):
        p, n = self.params, self._n(in_shapes)
        out = {"tilings": p.tilings}
        if p.hash_size is not None:
            out["size"] = p.hash_size
        elif n is not None:
            out["size"] = p.tilings * math.prod(k + 1 for k in _per_dim(p.tiles, n))
        return out

    def check(self, dims):
        p, n = self.params, dims["n"]
        problems = [f"{k}: {len(v)} values for {n} inputs" for k in ("tiles", "low", "high")
                    if isinstance(v := getattr(p, k), list) and len(v) != n]
        if not problems and p.hash_size is None and dims["size"] > MAX_TABLE:
            problems.append(f"tiles: the one-to-one table would have {dims['size']} entries (more than "
                            f"{MAX_TABLE}); give hash_size")
        return problems

    def build(self, ctx) -> None:
        p = self.params
        B, n, T = ctx.batch, ctx.dims["n"], p.tilings
        tiles = np.asarray(_per_dim(p.tiles, n), dtype=np.int64)
        self._low = np.asarray(_per_dim(p.low, n), dtype=np.float64)
        self._high = high = np.asarray(_per_dim(p.high, n), dtype=np.float64)
        self._scale = T * tiles / (high - self._low)
        self._qmax = T * tiles
        k = 2 * np.arange(n) + 1 if p.displacement == "asymmetric" else np.ones(n, np.int64)
        self._offset = (np.arange(T)[:, None] * k[None, :]) % T  # (T, n)
        sizes = tiles + 1
        self._strides = np.array([math.prod(sizes[d + 1:].tolist()) for d in range(n)], dtype=np.int64)
        self._base = np.arange(T, dtype=np.int64) * int(np.prod(sizes))  # t·S
        self._tiling = np.arange(T, dtype=np.int64)
        self._size = ctx.dims["size"]
        self._weight = 1.0 / T
        self._xc = np.zeros((B, n))
        self._q = np.zeros((B, n), np.int64)
        self._c = np.zeros((B, T, n), np.int64)
        self._idx = np.zeros((B, T), np.int64)

    def step(self, x, ctx: StepContext):
        p, out, active = self.params, self.out, ctx.active
        xc = np.clip(x["x"], self._low, self._high, out=self._xc)
        xc -= self._low
        xc *= self._scale
        np.floor(xc, out=xc)
        q = self._q
        q[:] = xc
        np.clip(q, 0, self._qmax, out=q)  # rounding at x = high; a NaN input (cast to INT_MIN) lands in tile 0
        c = self._c
        np.add(q[:, None, :], self._offset[None], out=c)
        c //= p.tilings
        np.copyto(out["coords"], c, where=active[:, None, None])
        if p.raw:
            return out
        idx = self._idx
        if p.hash_size is None:
            np.matmul(c, self._strides, out=idx)
            idx += self._base
        else:
            idx[:] = tile_hash(self._tiling, c, p.hash_size)
        rows = active.nonzero()[0]
        code = out["out"]
        code[rows[:, None], out["active"][rows]] = 0.0  # the row's only non-zeros were its old tiles
        flat = (rows[:, None] * self._size + idx[rows]).ravel()
        np.add.at(code.reshape(-1), flat, self._weight)
        out["active"][rows] = idx[rows]
        return out
