"""Arena throughput: agent ticks per second with a 16-ray range finder, batched over 8 runs.

The workload is the chapter-6 local-navigation agent (scenarios/ch6_local_navigation.yaml)
with its sensor widened to 16 rays over 180° and its CMAC hashed (16 depths, 8 tilings of 3
tiles, a table of 4096): eyes → CMAC → TD(λ) critic + Gaussian actor (Williams 1992) →
unicycle, under the escape reflex and a priority arbiter, in a 5 m arena with 7 random
obstacles, learning on. One "agent tick" is one row (run) advancing one tick, so B rows in
lock-step give B agent ticks per scheduler tick.

It reports agent ticks per second batched (B = 8 in one Simulation) and one run at a time
(8 Simulations of B = 1 in turn), and the share of the run's time spent inside pymunk
(``Space.step``, ``Space.segment_query_first`` and the shape/point queries), measured by timing
wrappers around those calls (their own cost, about 0.2 µs a call, is counted as pymunk's).

Prints numbers; never fails on a slow machine.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
import pymunk

from animat.dsl import load_scenario
from animat.scheduler import Simulation

SCENARIO = Path(__file__).resolve().parent.parent / "scenarios" / "ch6_local_navigation.yaml"
WRAPPED = ("step", "segment_query_first", "shape_query", "point_query_nearest", "reindex_shapes_for_body")


def load(trials: int, steps: int, rays: int):
    sets = ["runs=8", "sweep={}", "expect=[]", "figures=[]", "record=[]",
            f"schedule.phases=[{{name: train, trials: {trials}}}]", f"schedule.max_steps={steps}",
            "agent.modules.eyes.angles=null", f"agent.modules.eyes.rays={rays}", "agent.modules.eyes.fov=180",
            "agent.modules.code.tiles=3", "agent.modules.code.hash_size=4096",
            "metrics=[{name: cpm, port: world.collisions_per_m}]"]
    return load_scenario(str(SCENARIO), sets=sets)


class PymunkClock:
    """Timing wrappers around pymunk.Space's expensive calls (installed on the class)."""

    def __init__(self):
        self.seconds = 0.0
        self.calls = 0
        self._orig = {name: getattr(pymunk.Space, name) for name in WRAPPED}

    def __enter__(self):
        clock = self
        for name, fn in self._orig.items():
            def timed(*a, _fn=fn, **k):
                t0 = time.perf_counter()
                try:
                    return _fn(*a, **k)
                finally:
                    clock.seconds += time.perf_counter() - t0
                    clock.calls += 1
            setattr(pymunk.Space, name, timed)
        return self

    def __exit__(self, *exc):
        for name, fn in self._orig.items():
            setattr(pymunk.Space, name, fn)
        return False


def timed_run(scenario, runs: np.ndarray, clock: PymunkClock | None = None) -> tuple[float, int, Simulation]:
    sim = Simulation(scenario, runs)
    t0 = time.perf_counter()
    if clock is None:
        sim.run()
    else:
        with clock:
            sim.run()
    return time.perf_counter() - t0, sim.ticks, sim


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=4, help="trials per run (default 4)")
    ap.add_argument("--steps", type=int, default=300, help="ticks per trial (default 300)")
    ap.add_argument("--rays", type=int, default=16, help="range-finder rays (default 16)")
    a = ap.parse_args()
    scenario = load(a.trials, a.steps, a.rays)
    B = 8
    runs = np.arange(B)

    plain, ticks, sim = timed_run(scenario, runs)
    clock = PymunkClock()
    wrapped, _, _ = timed_run(scenario, runs, clock)
    seq = 0.0
    seq_ticks = 0
    for r in runs:
        s, t, one = timed_run(scenario, np.array([r]))
        seq += s
        seq_ticks += t
        same = np.array_equal(one.world.out["pose"][0], sim.world.out["pose"][r])
        if not same:
            print(f"warning: run {r} alone ended at a different pose than in the batch")
    agent_ticks = ticks * B
    print(f"arena throughput: {a.rays} rays, {B} runs, {a.trials} trials x {a.steps} ticks, learning on")
    print(f"{'':28s}{'seconds':>10s}{'agent ticks':>14s}{'µs/agent tick':>16s}{'agent ticks/s':>15s}")
    print(f"{'batched (B = 8)':28s}{plain:10.3f}{agent_ticks:14d}{1e6 * plain / agent_ticks:16.1f}"
          f"{agent_ticks / plain:15.0f}")
    print(f"{'one run at a time (8 x 1)':28s}{seq:10.3f}{seq_ticks:14d}{1e6 * seq / seq_ticks:16.1f}"
          f"{seq_ticks / seq:15.0f}")
    print(f"pymunk share of the batched run: {100 * clock.seconds / wrapped:.0f}% "
          f"({clock.calls} calls, {1e6 * clock.seconds / clock.calls:.2f} µs a call, timed run {wrapped:.3f} s)")
    print(f"batched vs one at a time: {seq / plain:.2f}x")


if __name__ == "__main__":
    main()
