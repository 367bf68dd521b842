"""Random streams: one ``SeedSequence`` per scenario, one Generator per run and component.

A component's stream is keyed by the run index and the component's stable name
(``module:critic``, ``world``), never by creation order, so adding a module does
not change any other module's numbers, and a run draws the same numbers whether
it is batched with others or run alone.
"""

from __future__ import annotations

import json
import zlib
from types import SimpleNamespace

import numpy as np


def stable_id(name: str) -> int:
    return zlib.crc32(name.encode("utf-8"))


def generator(seed: int, run: int, name: str, *key: int) -> np.random.Generator:
    """The Generator of component ``name`` in run ``run`` (with ``key``: of one trial, e.g. (phase, trial))."""
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed,
                                                                      spawn_key=(run, stable_id(name), *key))))


class RunStreams:
    """Per-run random numbers drawn in lock-step for a batch of runs.

    Each row has its own Generator; values are served from a per-row buffer so
    one vectorised call serves the whole batch. A row's values depend only on
    that row's own sequence of draws, hence batching never changes them. Rows
    outside ``mask`` draw nothing.
    """

    CHUNK = 512

    def __init__(self, seed: int, runs: np.ndarray, name: str):
        self.seed, self.name = seed, name
        self.runs = np.asarray(runs, dtype=np.int64)
        self.gens = [generator(seed, int(r), name) for r in self.runs]
        B = len(self.runs)
        self._buf = {"uniform": np.empty((B, self.CHUNK)), "normal": np.empty((B, self.CHUNK))}
        self._pos = {k: np.full(B, self.CHUNK, dtype=np.int64) for k in self._buf}
        self._all = np.ones(B, bool)
        self._kernels = None

    def __len__(self) -> int:
        return len(self.gens)

    def uniform(self, k: int = 1, mask: np.ndarray | None = None) -> np.ndarray:
        """``(B, k)`` uniforms in [0, 1); rows outside ``mask`` get values but consume none."""
        return self._draw("uniform", k, mask)

    def normal(self, k: int = 1, mask: np.ndarray | None = None) -> np.ndarray:
        """``(B, k)`` standard normals; rows outside ``mask`` consume none."""
        return self._draw("normal", k, mask)

    def _draw(self, kind: str, k: int, mask: np.ndarray | None) -> np.ndarray:
        buf, pos = self._buf[kind], self._pos[kind]
        if self._kernels is None:
            from . import seeds_kernels  # numba's import on the first draw (not to validate)

            self._kernels = SimpleNamespace(needs_refill=seeds_kernels.needs_refill,  # functions: deep-copyable
                                            serve=seeds_kernels.serve)
        if mask is None:
            mask = self._all
        if self._kernels.needs_refill(pos, k, self.CHUNK, mask):
            need = (pos + k > self.CHUNK) & mask
            for b in need.nonzero()[0]:
                rest = self.CHUNK - pos[b]
                buf[b, :rest] = buf[b, pos[b]:]
                g = self.gens[b]
                fresh = self.CHUNK - rest
                buf[b, rest:] = g.random(fresh) if kind == "uniform" else g.standard_normal(fresh)
                pos[b] = 0
        out = np.empty((len(pos), k))
        self._kernels.serve(buf, pos, k, self.CHUNK, mask, out)
        return out

    def restart(self, mask: np.ndarray, phase: int, trials: np.ndarray) -> None:
        """Give each row of ``mask`` the stream of its trial ``trials[row]`` of phase ``phase`` (a phase with
        ``streams: trial``): what a trial draws then depends on neither the earlier trials' lengths nor the
        other modules, so variants that differ after some tick still start every trial alike."""
        for b in np.flatnonzero(mask):
            self.gens[b] = generator(self.seed, int(self.runs[b]), self.name, phase, int(trials[b]))
            for pos in self._pos.values():
                pos[b] = self.CHUNK

    def generator(self, row: int) -> np.random.Generator:
        """The raw Generator of one row, for irregular draws (e.g. at build or reset)."""
        return self.gens[row]

    def state_dict(self) -> dict[str, np.ndarray]:
        out = {f"{k}_buf": v.copy() for k, v in self._buf.items()}
        out.update({f"{k}_pos": v.copy() for k, v in self._pos.items()})
        out["gens"] = np.array(json.dumps([g.bit_generator.state for g in self.gens]))
        return out

    def load_state_dict(self, d: dict[str, np.ndarray]) -> None:
        for k in self._buf:
            self._buf[k][...] = d[f"{k}_buf"]
            self._pos[k][...] = d[f"{k}_pos"]
        for g, s in zip(self.gens, json.loads(str(d["gens"])), strict=True):
            g.bit_generator.state = s
