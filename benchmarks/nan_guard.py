"""The cost of the run-time NaN/inf guard (animat/scheduler.py, ``Simulation._finite``).

Each scenario (its ``--quick`` version) is simulated with the guard on and with it off (a guard
that never looks), alternately, ``--repeats`` times; the ratio of the fastest times is printed.
Both give the same numbers (the guard only reads). On a busy machine that ratio is noise, so the
guard is also timed on its own: one look (timed over 2,000 looks at the final state) × the looks
a run makes (one per 64 ticks and one per phase), as a share of the run's time. Usage::

    .venv/bin/python benchmarks/nan_guard.py [--repeats 3] [scenario.yaml ...]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from animat.dsl import load_scenario
from animat.scheduler import GUARD_EVERY, Simulation

ROOT = Path(__file__).resolve().parent.parent
DEFAULT = [ROOT / "scenarios" / "ch2_random_walk_single.yaml", ROOT / "scenarios" / "ch5_pole_boxes.yaml"]


def simulate(scenario, guarded: bool) -> tuple[float, np.ndarray, Simulation]:
    sim = Simulation(scenario, np.arange(scenario.spec.runs))
    if not guarded:
        sim._guarded = []  # the guard's loop then has nothing to look at
    t0 = time.perf_counter()
    assert sim.run()
    return time.perf_counter() - t0, sim.recorder.table()["trial_steps"], sim


def one_look(sim: Simulation, n: int = 2000) -> float:
    t0 = time.perf_counter()
    for _ in range(n):
        sim._finite()
    return (time.perf_counter() - t0) / n


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenarios", nargs="*", type=Path, default=DEFAULT)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    for path in args.scenarios:
        scenario = load_scenario(str(path), quick=True)
        times: dict[bool, list[float]] = {True: [], False: []}
        results = {}
        for _ in range(args.repeats):
            for guarded in (False, True):
                t, steps, sim = simulate(scenario, guarded)
                times[guarded].append(t)
                results[guarded] = steps
        assert np.array_equal(results[True], results[False])
        on, off = min(times[True]), min(times[False])
        look = one_look(sim)
        looks = sim.ticks // GUARD_EVERY + len(sim.phases)
        print(f"{path.name}: guard off {off:.3f} s, on {on:.3f} s, ratio {on / off:.3f} (best of {args.repeats}); "
              f"{len(sim._guarded)} ports, one look {look * 1e6:.1f} µs × {looks:,} looks = "
              f"{look * looks * 1e3:.2f} ms, {100 * look * looks / on:.2f} % of the run ({sim.ticks:,} ticks)")


if __name__ == "__main__":
    main()
