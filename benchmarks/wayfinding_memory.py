"""landmark_frames' memory and query time against landmark count and arena size (scenarios/README.md).

For each (landmarks, arena side) a random layout (no obstacles, landmarks ≥ 1 m apart) is toured from
``3 × landmarks`` random viewpoints with learning on (an 8 m, all-round landmark_sensor, no noise),
the robot stands on the goal place (the arena's centre) for 5 ticks, then the goal is located from 50
random viewpoints with learning off. Prints the units stored, the located fraction and the mean
query time (one row, one core).

    .venv/bin/python benchmarks/wayfinding_memory.py            # 10, 100, 1,000 landmarks; 2 sizes for 100
"""

from __future__ import annotations

import sys
import time

import numpy as np

from animat.checks import example_world, step_context
from animat.module import BuildContext
from animat.registry import MODULES
from animat.seeds import RunStreams


def _module(name: str, params: dict, inputs: dict, view):
    cls = MODULES[name]
    mod = cls(name, cls.Params.model_validate(params))
    dims = {s: d for port, shp in inputs.items() for s, d in zip(cls.inputs[port].shape, shp) if isinstance(s, str)}
    dims.update(mod.dims(inputs))
    runs = np.arange(1)
    mod.setup(BuildContext(1, 0, runs, inputs, dims, RunStreams(0, runs, f"module:{name}"), view))
    mod.reset(np.ones(1, bool))
    return mod


def measure(landmarks: int, side: float, queries: int = 50) -> dict:
    spec = {"type": "arena", "size": [side, side], "robot": {"radius": 0.15},
            "layout": {"random": {"count": 0}, "landmarks": {"count": landmarks, "clearance": 0.3, "spacing": 1.0},
                       "seed": 0, "per": "run"},
            "goals": [{"at": [side / 2, side / 2], "radius": 0.01, "ends": False}], "start": {"clearance": 0.1}}
    w = example_world(spec, np.arange(1), 1993)
    eyes = _module("landmark_sensor", {"range": 8.0, "slots": 64}, {}, w.view())
    frames = _module("landmark_frames", {"places": 1}, {"ids": (64,), "xy": (64, 2)}, w.view())
    ctx = step_context(1)

    def tick(learn: bool):
        ctx.learn = learn
        e = eyes.step({}, ctx)
        return frames.step({"ids": e["ids"], "xy": e["xy"], "place": w.out["place"]}, ctx)

    for _ in range(3 * landmarks):
        w.reset(np.ones(1, bool))
        tick(True)
    params = {k: v for k, v in spec.items() if k != "type"}
    w.configure(w.Params.model_validate({**params, "start": {"pose": [side / 2, side / 2, 0.0]}}))
    for _ in range(5):
        w.reset(np.ones(1, bool))
        tick(True)
    w.configure(w.Params.model_validate(params))
    located, spent = 0, 0.0
    for _ in range(queries):
        w.reset(np.ones(1, bool))
        t0 = time.perf_counter()
        out = tick(False)
        spent += time.perf_counter() - t0
        located += bool(out["located"][0])
    return {"landmarks": landmarks, "side": side, "units": int(frames.unit_alive.sum()),
            "capacity": frames.U, "located": located / queries, "query_ms": 1e3 * spent / queries}


def main(argv: list[str]) -> None:
    cases = [(10, 10.0), (100, 32.0), (100, 64.0), (1000, 100.0)]
    print("| landmarks | arena (m) | β-units stored | capacity | located | query time (ms) |")
    print("| --- | --- | --- | --- | --- | --- |")
    for n, side in cases:
        r = measure(n, side)
        print(f"| {r['landmarks']:,} | {side:g} × {side:g} | {r['units']:,} | {r['capacity']:,} | "
              f"{r['located']:.2f} | {r['query_ms']:.1f} |", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
