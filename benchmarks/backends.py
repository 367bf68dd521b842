"""The Ray backend against the local pool: wall time of one sweep on each, and Ray's cost per task.

The workload is a 12-cell sweep (λ × α, 4 × 3) of TD(λ) on the bounded random walk
(the critic of ``scenarios/ch2_random_walk_single.yaml``: one-hot features, thesis eqs.
2.3.8–2.3.11), ``--runs`` runs of ``--trials`` walks per cell: one job (one Ray task)
per cell. It runs on the local pool and on a local Ray, both with ``--workers``
processes, ``--repeats`` times each (alternating), and checks that the two give
byte-identical metrics.csv. Ray's start (``ray.init``) is timed once, apart.

Printed, as ``RATIO <name> <median> (min <min>, max <max>)`` over the repeats:

- ``ray_over_pool_wall``: the sweep's wall time on Ray divided by that on the pool;
- ``ray_extra_ms_per_task``: (Ray − pool) wall time × workers / tasks, in ms — what Ray adds
  to each task on a worker (scheduling, the object store, returning the files);
- ``pool_empty_task_ms`` and ``ray_empty_task_ms``: wall time × workers / tasks of the same
  sweep with one run of one walk per cell — the whole fixed cost of a task on each backend
  (validating the scenario and building the simulation included).

Then a tuning study (``animat tune``, random search, ``--settings`` settings of TD(λ)'s rate
and λ on the same walk, 4 seeds × ``--tune-trials`` walks a setting) is run three ways:
one setting at a time in this process, ``--workers`` settings at once on the local pool, and
on Ray; the three must find the same settings with the same objectives. Printed:
``RATIO tune_pool_over_one_wall`` and ``RATIO tune_ray_over_one_wall`` (each study's wall time,
confirmation excluded, over the one-process study's; with ``--repeats`` repeats).

Not a test: it never fails because a machine is slow (it fails only if the numbers differ).
``python benchmarks/backends.py [--workers 2 --repeats 3 --runs 20 --trials 300 --settings 8
--tune-trials 800]`` (``--settings 0``: no tuning study).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import textwrap
import time
from pathlib import Path

from animat.backends import make_backend
from animat.backends.ray import RayBackend
from animat.dsl import load_scenario
from animat.runs import new_run_dir, run_scenario

SWEEP = textwrap.dedent("""\
    name: bench-backends
    seed: 1988
    runs: {runs}
    world: {{type: random_walk, states: 5}}
    agent:
      modules:
        code: {{type: onehot, inputs: {{index: world.state}}, size: 5}}
        critic: {{type: td_critic, inputs: {{features: code.out, reward: world.reward, done: world.done}},
                 gamma: 1.0, lam: 0.0, lr: 0.1, initial_value: 0.5}}
    schedule: {{trials: {trials}}}
    metrics:
      - {{name: rms_error, rms: [critic.weights, world.ideal]}}
    sweep:
      agent.modules.critic.lam: [0.0, 0.3, 0.7, 1.0]
      agent.modules.critic.lr: [0.05, 0.1, 0.2]
    """)


def timed(folder: Path, text: str, backend) -> tuple[float, str, int]:
    """(wall seconds, metrics.csv, tasks) of one sweep on ``backend``."""
    folder.mkdir(parents=True, exist_ok=True)
    file = folder / "sweep.yaml"
    file.write_text(text)
    scenario = load_scenario(str(file))
    out = new_run_dir(scenario, folder / backend.name)
    t0 = time.perf_counter()
    outcome = run_scenario(scenario, {"file": str(file), "text": text}, out, progress=False, figures=False,
                           backend=backend)
    wall = time.perf_counter() - t0
    assert outcome.status == "complete", outcome.status
    return wall, (out / "metrics.csv").read_text(), len(scenario.cells)


STUDY = textwrap.dedent("""\
    name: bench-tune
    seed: 1988
    runs: 4
    world: {{type: random_walk, states: 5}}
    agent:
      modules:
        code: {{type: onehot, inputs: {{index: world.state}}, size: 5}}
        critic: {{type: td_critic, inputs: {{features: code.out, reward: world.reward, done: world.done}},
                 gamma: 1.0, lam: 0.3, lr: {{linear: [0.1, 0.0], over: {over}}}, initial_value: 0.5}}
    schedule: {{trials: {trials}}}
    metrics:
      - {{name: rms_error, rms: [critic.weights, world.ideal], summary: last}}
    tune:
      space:
        agent.modules.critic.lr: {{log: [0.01, 0.5]}}
        agent.modules.critic.lam: {{uniform: [0.0, 1.0]}}
      objective: {{metric: rms_error, direction: minimize}}
      settings: {settings}
      sampler: random
    """)


def tuned(folder: Path, text: str, backend, workers: int) -> tuple[float, list]:
    """(wall seconds of the settings, [(trial number, params, objective)]) of one tuning study."""
    from animat.signals import Interrupts
    from animat.tune import load_plan
    from animat.tune.parallel import run_studies
    from animat.tune.study import prepare_study, storage_url

    folder.mkdir(parents=True)
    file = folder / "tune.yaml"
    file.write_text(text)
    plan, subjects = load_plan(str(file), text, [], [])
    t0 = time.perf_counter()
    with Interrupts() as holder:
        study = prepare_study(plan, subjects[0], storage_url(folder))
        status = run_studies(plan, subjects, [study], [folder], holder, lambda _: None, backend=backend,
                             slots=workers)
    wall = time.perf_counter() - t0
    assert status == "complete", status
    return wall, [(t.number, t.params, t.value) for t in study.trials]


def ratio_line(name: str, values: list[float]) -> str:
    return f"RATIO {name} {statistics.median(values):.3f} (min {min(values):.3f}, max {max(values):.3f})"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--trials", type=int, default=300)
    ap.add_argument("--settings", type=int, default=8)
    ap.add_argument("--tune-trials", type=int, default=800)
    args = ap.parse_args(argv)
    pool = make_backend("local", workers=args.workers)
    ray = RayBackend(num_cpus=args.workers)
    t0 = time.perf_counter()
    ray.connect()
    print(f"ray.init (local, {args.workers} CPUs): {time.perf_counter() - t0:.1f} s (not in the timings below)")
    work = SWEEP.format(runs=args.runs, trials=args.trials)
    empty = SWEEP.format(runs=1, trials=1)
    walls: dict[str, list[float]] = {"pool": [], "ray": [], "pool_empty": [], "ray_empty": []}
    tasks = 0
    try:
        with tempfile.TemporaryDirectory() as tmp:
            timed(Path(tmp), empty, ray)  # warm: Ray's worker processes start on first use
            for r in range(args.repeats):
                csvs = {}
                for name, backend in (("pool", pool), ("ray", ray)) if r % 2 == 0 else (("ray", ray), ("pool", pool)):
                    folder = Path(tmp) / f"{name}-{r}"
                    wall, csvs[name], tasks = timed(folder, work, backend)
                    walls[name].append(wall)
                    walls[f"{name}_empty"].append(timed(folder / "empty", empty, backend)[0])
                if csvs["pool"] != csvs["ray"]:
                    print("metrics.csv differs between the pool and Ray", file=sys.stderr)
                    return 1
                print(f"repeat {r + 1}: pool {walls['pool'][-1]:.2f} s, ray {walls['ray'][-1]:.2f} s "
                      f"({tasks} tasks, {args.runs} runs × {args.trials} trials each); metrics.csv identical")
            study = STUDY.format(settings=args.settings, trials=args.tune_trials, over=args.tune_trials * 10)
            ways = [("one", make_backend("local", workers=1), 1), ("pool", pool, args.workers),
                    ("ray", ray, args.workers)]
            for r in range(args.repeats if args.settings else 0):
                found = {}
                for name, backend, workers in ways[r % 3:] + ways[:r % 3]:  # each first in turn
                    wall, found[name] = tuned(Path(tmp) / f"tune-{name}-{r}", study, backend, workers)
                    walls[f"tune_{name}"] = walls.get(f"tune_{name}", []) + [wall]
                if not found["one"] == found["pool"] == found["ray"]:
                    print("the tuning studies differ between the backends", file=sys.stderr)
                    return 1
                print(f"tune repeat {r + 1}: one process {walls['tune_one'][-1]:.2f} s, pool "
                      f"{walls['tune_pool'][-1]:.2f} s, ray {walls['tune_ray'][-1]:.2f} s ({args.settings} settings, "
                      f"{args.workers} at once, 4 runs × {args.tune_trials} trials each); same settings and objectives")
    finally:
        ray.close()
    per_task = args.workers / tasks * 1000
    print(ratio_line("ray_over_pool_wall", [r / p for r, p in zip(walls["ray"], walls["pool"])]))
    print(ratio_line("ray_extra_ms_per_task", [(r - p) * per_task for r, p in zip(walls["ray"], walls["pool"])]))
    print(ratio_line("pool_empty_task_ms", [w * per_task for w in walls["pool_empty"]]))
    print(ratio_line("ray_empty_task_ms", [w * per_task for w in walls["ray_empty"]]))
    if walls.get("tune_one"):
        print(ratio_line("tune_pool_over_one_wall", [p / o for p, o in zip(walls["tune_pool"], walls["tune_one"])]))
        print(ratio_line("tune_ray_over_one_wall", [r / o for r, o in zip(walls["tune_ray"], walls["tune_one"])]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
