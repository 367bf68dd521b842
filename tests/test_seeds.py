"""RunStreams serves each row exactly its own Generator's sequence, whatever the masks and draw sizes."""

from __future__ import annotations

import numpy as np
import pytest

from animat.seeds import RunStreams, generator


@pytest.mark.parametrize("kind", ["uniform", "normal"])
def test_each_row_gets_its_own_generators_numbers_in_order(kind):
    runs = np.array([3, 0, 7, 11])
    streams = RunStreams(5, runs, "module:x")
    rng = np.random.default_rng(0)
    drawn: dict[int, list[float]] = {b: [] for b in range(len(runs))}
    for _ in range(500):  # about 1,000 numbers a row: the 512-number buffers refill part-used, under masks
        k = int(rng.integers(1, 6))
        mask = rng.uniform(size=len(runs)) < 0.6 if rng.uniform() < 0.8 else None
        out = getattr(streams, kind)(k, mask)
        assert out.shape == (len(runs), k)
        for b in range(len(runs)):
            if mask is None or mask[b]:
                drawn[b].extend(out[b].tolist())
    for b, r in enumerate(runs):
        g = generator(5, int(r), "module:x")
        want = g.random(len(drawn[b])) if kind == "uniform" else g.standard_normal(len(drawn[b]))
        assert drawn[b] == want.tolist()
