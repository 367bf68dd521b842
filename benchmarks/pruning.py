"""Pruning a sweep cell's unread modules (animat/pruning.py): the chapter-6 controller comparison,
``scenarios/ch6_local_navigation_fast.yaml`` (a sweep over what drives the robot: the learner, the
reflex alone, a random wander), each cell run with and without pruning, alternately, in CPU time.

Checks first that both give the same per-trial records, then prints, per cell and for the whole
sweep, the pruned run's time over the unpruned one's (below 1: pruning saves)::

    RATIO pruning_<cell> ...      RATIO pruning_sweep ...

    .venv/bin/python benchmarks/pruning.py [--trials 20] [--repeats 3]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from ratios import cpu, ratio_line

from animat.dsl import load_scenario
from animat.pruning import pruned
from animat.scheduler import Simulation

FILE = str(Path(__file__).resolve().parent.parent / "scenarios" / "ch6_local_navigation_fast.yaml")


def timed(scenario, prune) -> tuple[float, dict]:
    sim = Simulation(scenario, np.arange(scenario.spec.runs), prune=prune)
    t0 = cpu()
    sim.run()
    return cpu() - t0, sim.recorder.table()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=20, help="training trials per run")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    whole = load_scenario(FILE, [f"schedule.phases.0.trials={args.trials}"])
    cells = [(p["agent.commands.drive"].split(".")[0], whole.cell(p)) for p in whole.cells]
    prunes = {name: pruned(whole, cell) for name, cell in cells}
    for name, cell in cells:
        _, a = timed(cell, frozenset())
        _, b = timed(cell, prunes[name])
        assert all(np.array_equal(a[k], b[k]) for k in a), f"{name}: pruning changed a number"
        print(f"{name}: pruned {sorted(prunes[name]) or 'nothing'}")
    ratios: dict[str, list[float]] = {name: [] for name, _ in cells}
    sweep = []
    for _ in range(args.repeats):
        full = lean = 0.0
        for name, cell in cells:
            t_full, _ = timed(cell, frozenset())
            t_lean, _ = timed(cell, prunes[name])
            ratios[name].append(t_lean / t_full)
            full, lean = full + t_full, lean + t_lean
        sweep.append(lean / full)
        print(f"sweep: {full:.1f} s unpruned, {lean:.1f} s pruned (CPU)")
    for name, _ in cells:
        print(ratio_line(f"pruning_{name}", ratios[name]))
    print(ratio_line("pruning_sweep", sweep))


if __name__ == "__main__":
    main()
