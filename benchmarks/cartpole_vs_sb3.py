"""animat's pole balancers against Stable-Baselines3 on Gymnasium's CartPole-v1.

What is measured
    For each learner and seed: the environment steps and the wall-clock seconds
    until the mean return of the last 20 finished episodes first reaches 195, and
    475 (at least 20 episodes must have finished). On CartPole-v1 an episode's
    return is its length (+1 per step, 500 at most), so animat's per-trial
    ``trial_steps`` is the return whatever reward its critic is given. Reported
    per learner: how many seeds reached each level within the step budget, and the
    median (min–max) over the seeds that did. "not reached" means the budget ran
    out first.

Learners
    ``boxes``  The agent of ``scenarios/ch5_pole_boxes.yaml`` unchanged (162 boxes,
               ASE/ACE; Barto, Sutton & Anderson 1983) with its world swapped for
               ``{type: gymnasium, id: CartPole-v1, rewards: {terminated: -1.0,
               step: 0.0}}``: the critic gets the 1983 failure signal, −1 on the
               transition Gymnasium reports as ``terminated``, 0 otherwise (a
               time-limit truncation at 500 steps is not a failure). The boxes read
               ``world.obs``; the ASE's push (0/1) is the Discrete(2) action.
    ``gbf``    ``scenarios/ch5_pole_gym.yaml`` (the GBF actor/critic on Gymnasium's
               CartPole-v1), its agent and world as written. Skipped, with a
               printed line, while that file does not exist.
    ``ppo``, ``a2c``, ``dqn``
               SB3 with the rl-baselines3-zoo hyper-parameters for CartPole-v1
               (``hyperparams/{ppo,a2c,dqn}.yml``), MlpPolicy:

               - PPO: 8 envs, n_steps 32, batch_size 256, gae_lambda 0.8, gamma 0.98,
                 n_epochs 20, ent_coef 0, learning_rate lin_0.001, clip_range
                 lin_0.2; zoo n_timesteps 1e5.
               - A2C: 8 envs, ent_coef 0, SB3's defaults otherwise (n_steps 5,
                 RMSprop, learning rate 7e-4); zoo n_timesteps 5e5.
               - DQN: 1 env, learning_rate 2.3e-3, batch_size 64, buffer_size 1e5,
                 learning_starts 1000, gamma 0.99, target_update_interval 10,
                 train_freq 256, gradient_steps 128, exploration_fraction 0.16,
                 exploration_final_eps 0.04, net_arch [256, 256]; zoo n_timesteps 5e4.

               The zoo's schedules are kept as tuned, over the zoo's own
               n_timesteps, whatever ``--budget`` is: DQN's ε falls from 1 to 0.04
               over 0.16 × 5e4 = 8000 steps and then stays; PPO's learning rate and
               clip range fall linearly to 0 at 1e5 steps, after which PPO cannot
               learn, so PPO's budget is min(--budget, 1e5). A2C has no schedule.

Fairness
    ``torch.set_num_threads(1)``: every SB3 run uses one CPU thread, as animat's
    numpy loop does (on this 2-core machine that also keeps the two sides from
    competing for cores). Each SB3 seed runs alone, one after another, timed from
    building its environments and model to the episode that reaches the level.
    animat runs its seeds batched, in lock-step, in one process (its usual way):
    its clock starts before the batch is built, and a seed's seconds to a level
    are the batch's clock when that seed's episode reached it, divided by the
    number of seeds (the batch's time shared equally among its seeds). animat's
    batch stops a seed after 20 successive episodes of ≥ 475 steps (animat's stop
    criteria count successive trials, not a moving mean, so this comes at or after
    the moving mean's 475), and the whole batch when its tick count reaches
    ``--budget`` (each seed has then had at most ``--budget`` steps). An SB3 run
    stops at the step whose finished episode brings the mean of the last 20 to 475.

Seeds
    SB3: seed s = 0, 1, … for the model and ``make_vec_env``. animat: runs 0, 1, …
    of the scenario's own ``seed:`` (each run's streams derive from the two).

Running
    make bench-sb3                     # installs .[bench] into .venv, then runs this
    .venv/bin/python benchmarks/cartpole_vs_sb3.py --seeds 5 --budget 500000
    .venv/bin/python benchmarks/cartpole_vs_sb3.py --learners boxes,ppo --budget 20000 --out /tmp/t.md

Needs the extra ``bench`` (stable-baselines3, torch==2.13.0 CPU) for the SB3
learners; animat's learners need only ``gym``. Prints the table and writes it as
markdown (with the machine) to ``--out`` (default
``benchmarks/results/cartpole_vs_sb3.md``) and the per-seed numbers beside it as
JSON. Never fails because a learner is slow.
"""

from __future__ import annotations

import argparse
import json
import platform
import subprocess
import sys
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent
BOXES_SCENARIO = ROOT / "scenarios" / "ch5_pole_boxes.yaml"
GBF_SCENARIO = ROOT / "scenarios" / "ch5_pole_gym.yaml"
DEFAULT_OUT = ROOT / "benchmarks" / "results" / "cartpole_vs_sb3.md"

WINDOW = 20  # episodes in the moving mean
LEVELS = (195.0, 475.0)
LEARNERS = ("boxes", "gbf", "ppo", "a2c", "dqn")
ANIMAT = ("boxes", "gbf")
MIN_EPISODE = 8  # CartPole-v1 cannot fail in fewer steps from its start; bounds the trials a budget allows


# ----------------------------------------------------------------------------- the criterion


@dataclass
class SeedResult:
    """One learner's run on one seed: every finished episode, and when each level was reached."""

    learner: str
    seed: int
    returns: list[float]
    steps: list[int]  # environment steps (all envs of the run) when each episode finished
    seconds: list[float]  # wall-clock seconds when each episode finished
    budget: int
    reached: dict[str, dict[str, float] | None] = field(default_factory=dict)

    def judge(self) -> SeedResult:
        for level in LEVELS:
            i = first_reaching(np.asarray(self.returns, float), level)
            ok = i is not None and self.steps[i] <= self.budget
            self.reached[str(int(level))] = {"steps": int(self.steps[i]), "seconds": float(self.seconds[i]),
                                             "episodes": i + 1} if ok else None
        return self


def first_reaching(returns: np.ndarray, level: float, window: int = WINDOW) -> int | None:
    """Index of the first episode at which the mean of the last ``window`` returns is ≥ ``level``."""
    if len(returns) < window:
        return None
    means = np.convolve(returns, np.ones(window) / window, mode="valid")  # means[k] ends at episode k+window-1
    hits = np.flatnonzero(means >= level - 1e-9)
    return int(hits[0]) + window - 1 if len(hits) else None


# ----------------------------------------------------------------------------- animat


def boxes_scenario() -> dict:
    """ch5_pole_boxes.yaml's agent on Gymnasium's CartPole-v1, −1 on termination, 0 otherwise."""
    data = yaml.safe_load(BOXES_SCENARIO.read_text())
    data["world"] = {"type": "gymnasium", "id": "CartPole-v1", "rewards": {"terminated": -1.0, "step": 0.0}}
    modules = data["agent"]["modules"]
    modules["box"]["inputs"] = {**modules["box"]["inputs"], "x": "world.obs"}
    data["agent"]["commands"] = {"action": data["agent"]["commands"]["force"]}
    data["name"] = "bench-boxes-gym"
    return data


def for_benchmark(data: dict, seeds: int, budget: int) -> dict:
    """The scenario with the benchmark's runs and schedule (claims, figures and quick overrides dropped)."""
    data = dict(data)
    for key in ("expect", "figures", "quick", "sweep", "record", "metrics"):
        data.pop(key, None)
    if data.get("schedule", {}).get("phases"):
        print(f"  note: {data.get('name')}: its schedule phases are replaced by one learning phase")
    data["runs"] = seeds
    data["schedule"] = {
        "trials": budget // MIN_EPISODE + WINDOW,
        "max_steps": 500,  # CartPole-v1's time limit truncates there too
        "stop": [{"metric": "trial_steps", "above": LEVELS[-1] - 1, "for_trials": WINDOW}],
    }
    return data


def run_animat(name: str, data: dict, seeds: int, budget: int) -> list[SeedResult]:
    """Run the seeds batched in one process; per-seed episodes from the trial table."""
    from animat.dsl import load_scenario_text
    from animat.scheduler import Simulation

    scenario = load_scenario_text(yaml.safe_dump(for_benchmark(data, seeds, budget), sort_keys=False),
                                  file=f"<{name}>")
    world = scenario.spec.world
    if world.type != "gymnasium" or world.params().get("id") != "CartPole-v1":
        raise SystemExit(f"{name}: the benchmark needs world {{type: gymnasium, id: CartPole-v1}}, "
                         f"not {world.type} {world.params()}")
    clock = {"ticks": [0], "seconds": [0.0]}
    t0 = time.perf_counter()
    sim = Simulation(scenario, np.arange(seeds))
    clock["seconds"][0] = time.perf_counter() - t0  # build time: the clock at tick 0

    def progress(_trials: int, ticks: int) -> None:
        clock["ticks"].append(clock["ticks"][-1] + ticks)
        clock["seconds"].append(time.perf_counter() - t0)
        if clock["ticks"][-1] >= budget:
            sim.interrupt = True

    sim.progress = progress
    finished = sim.run()
    total = time.perf_counter() - t0
    clock["ticks"].append(sim.ticks)
    clock["seconds"].append(total)
    ticks, secs = np.asarray(clock["ticks"], float), np.asarray(clock["seconds"])
    table = sim.recorder.table()
    out = []
    for r in range(seeds):
        lengths = table["trial_steps"][table["run"] == r].astype(np.int64)
        steps = np.cumsum(lengths)
        # a trial of n steps ends n + 1 ticks after it starts: its n transitions, then the tick that sees the end
        end_tick = np.cumsum(lengths + 1)
        seconds = np.interp(end_tick, ticks, secs) / seeds
        out.append(SeedResult(name, r, lengths.astype(float).tolist(), steps.tolist(), seconds.tolist(),
                              budget).judge())
    state = "all seeds stopped" if finished else f"tick budget {budget} reached"
    print(f"  {name}: {seeds} seeds batched, {sim.ticks} ticks, {total:.1f} s in all ({state})", flush=True)
    return out


# ----------------------------------------------------------------------------- Stable-Baselines3


def zoo(algo: str, budget: int):
    """(class, make_vec_env kwargs, model kwargs, budget) with the rl-zoo CartPole-v1 hyper-parameters."""
    from stable_baselines3 import A2C, DQN, PPO

    if algo == "ppo":
        zoo_steps = 100_000
        run_budget = min(budget, zoo_steps)

        def linear(start: float):
            # zoo's lin_<start>: start × progress_remaining over the zoo's n_timesteps, 0 after
            return lambda remaining: start * max(0.0, 1.0 - (1.0 - remaining) * run_budget / zoo_steps)

        kw = dict(n_steps=32, batch_size=256, gae_lambda=0.8, gamma=0.98, n_epochs=20, ent_coef=0.0,
                  learning_rate=linear(0.001), clip_range=linear(0.2))
        return PPO, {"n_envs": 8}, kw, run_budget
    if algo == "a2c":
        return A2C, {"n_envs": 8}, dict(ent_coef=0.0), budget
    if algo == "dqn":
        zoo_steps = 50_000
        kw = dict(learning_rate=2.3e-3, batch_size=64, buffer_size=100_000, learning_starts=1000, gamma=0.99,
                  target_update_interval=10, train_freq=256, gradient_steps=128,
                  exploration_fraction=0.16 * zoo_steps / budget,  # ε falls over 8000 steps, as the zoo's
                  exploration_final_eps=0.04, policy_kwargs=dict(net_arch=[256, 256]))
        return DQN, {"n_envs": 1}, kw, budget
    raise ValueError(algo)


def warm_up(algo: str) -> None:
    """An untimed short run, so that no seed's clock pays for torch's first calls."""
    import torch
    from stable_baselines3.common.env_util import make_vec_env

    torch.set_num_threads(1)
    cls, env_kw, kw, _ = zoo(algo, 10_000)
    kw = {**kw, "learning_starts": 0} if algo == "dqn" else kw
    env = make_vec_env("CartPole-v1", seed=12345, **env_kw)
    cls("MlpPolicy", env, seed=12345, device="cpu", verbose=0, **kw).learn(total_timesteps=512)
    env.close()


def run_sb3(algo: str, seed: int, budget: int) -> SeedResult:
    import torch
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.env_util import make_vec_env

    torch.set_num_threads(1)
    cls, env_kw, kw, run_budget = zoo(algo, budget)

    class Episodes(BaseCallback):
        """Records each finished episode's return, the step count and the clock; stops at the last level."""

        def __init__(self, t0: float):
            super().__init__()
            self.t0 = t0
            self.returns: list[float] = []
            self.steps: list[int] = []
            self.seconds: list[float] = []

        def _on_step(self) -> bool:
            for info in self.locals["infos"]:
                if "episode" in info:  # Monitor's record of a finished episode
                    self.returns.append(float(info["episode"]["r"]))
                    self.steps.append(int(self.num_timesteps))
                    self.seconds.append(time.perf_counter() - self.t0)
            last = self.returns[-WINDOW:]
            return not (len(last) == WINDOW and np.mean(last) >= LEVELS[-1] - 1e-9)

    t0 = time.perf_counter()
    env = make_vec_env("CartPole-v1", seed=seed, **env_kw)
    model = cls("MlpPolicy", env, seed=seed, device="cpu", verbose=0, **kw)
    cb = Episodes(t0)
    model.learn(total_timesteps=run_budget, callback=cb)
    env.close()
    res = SeedResult(algo, seed, cb.returns, cb.steps, cb.seconds, run_budget).judge()
    print(f"  {algo} seed {seed}: {model.num_timesteps} steps, {time.perf_counter() - t0:.1f} s, "
          f"475 {'reached' if res.reached['475'] else 'not reached'}", flush=True)
    return res


# ----------------------------------------------------------------------------- the table


def spread(values: list[float], fmt: str) -> str:
    if not values:
        return "not reached"
    med = fmt.format(float(np.median(values)))
    return med if len(values) == 1 else f"{med} ({fmt.format(min(values))}–{fmt.format(max(values))})"


HEADER = ("learner", "reached 195", "steps to 195", "seconds to 195", "reached 475", "steps to 475",
          "seconds to 475")


def rows(results: dict[str, list[SeedResult]]) -> list[tuple[str, ...]]:
    out = []
    for name, seeds in results.items():
        row = [name]
        for level in ("195", "475"):
            got = [s.reached[level] for s in seeds if s.reached[level]]
            row += [f"{len(got)}/{len(seeds)}", spread([g["steps"] for g in got], "{:,.0f}"),
                    spread([g["seconds"] for g in got], "{:.2f}")]
        out.append(tuple(row))
    return out


def verdict(results: dict[str, list[SeedResult]]) -> list[str]:
    """animat's learners against the best SB3 algorithm, by median steps and median seconds to 475."""

    def summary(seeds: list[SeedResult], key: str) -> tuple[int, float]:
        got = [s.reached["475"][key] for s in seeds if s.reached["475"]]
        return len(got), float(np.median(got)) if got else float("inf")

    sb3 = [n for n in results if n not in ANIMAT]
    if not sb3:
        return ["no SB3 learner ran: no verdict"]

    def said(n: int, m: float, unit: str) -> str:
        return f"{n} seeds, median {m:,.2f} {unit}" if n else "no seed reached it"

    lines = []
    for key, unit in (("steps", "steps"), ("seconds", "s")):
        # best: most seeds reaching 475, then the lowest median
        best = min(sb3, key=lambda n: (-summary(results[n], key)[0], summary(results[n], key)[1]))
        bn, bm = summary(results[best], key)
        for name in (n for n in results if n in ANIMAT):
            n, m = summary(results[name], key)
            ok = n >= bn and n > 0 and m < bm
            lines.append(f"{name} against the best SB3 by {key} to 475 ({best}: {said(bn, bm, unit)}): "
                         f"{said(n, m, unit)}: {'met' if ok else 'NOT met'}")
    return lines


def machine() -> dict[str, str]:
    def lscpu(field_name: str) -> str:
        try:
            text = subprocess.run(["lscpu"], capture_output=True, text=True, check=False).stdout
        except OSError:
            return "?"
        for line in text.splitlines():
            if line.startswith(field_name + ":"):
                return line.split(":", 1)[1].strip()
        return "?"

    import os

    info = {"cpu": lscpu("Model name"), "cores": str(os.cpu_count()), "python": platform.python_version(),
            "numpy": np.__version__}
    for mod in ("gymnasium", "torch", "stable_baselines3"):
        try:
            info[mod] = __import__(mod).__version__
        except ImportError:
            info[mod] = "not installed"
    try:
        info["animat commit"] = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"],
                                               capture_output=True, text=True, check=False).stdout.strip() or "?"
    except OSError:
        info["animat commit"] = "?"
    return info


def markdown(table: list[tuple[str, ...]], lines: list[str], info: dict[str, str], args, notes: list[str]) -> str:
    md = ["# CartPole-v1: animat against Stable-Baselines3", "",
          f"Seeds: {args.seeds} per learner. Budget: {args.budget:,} environment steps per seed "
          "(PPO: min(budget, 100,000), where the zoo's schedules end). Criterion: the mean return of the last "
          f"{WINDOW} episodes ≥ 195 and ≥ 475. Median (min–max) over the seeds that reached it. animat's "
          "seconds are its batch's clock / seeds; SB3's are one seed alone, torch on 1 thread. "
          "See `benchmarks/cartpole_vs_sb3.py` for the setup.", "",
          "| " + " | ".join(HEADER) + " |", "|" + "---|" * len(HEADER)]
    md += ["| " + " | ".join(r) + " |" for r in table]
    md += ["", *(f"- {line}" for line in lines + notes), "", "Machine: " + ", ".join(f"{k} {v}" for k, v in
                                                                                 info.items()), ""]
    return "\n".join(md)


def print_table(table: list[tuple[str, ...]]) -> None:
    try:
        from rich.console import Console
        from rich.table import Table
    except ImportError:
        widths = [max(len(r[i]) for r in [HEADER, *table]) for i in range(len(HEADER))]
        for r in [HEADER, *table]:
            print("  ".join(c.ljust(w) for c, w in zip(r, widths)))
        return
    t = Table(title=f"CartPole-v1: steps and seconds until the mean return of the last {WINDOW} episodes ≥ level")
    for h in HEADER:
        t.add_column(h, justify="left" if h == "learner" else "right")
    for r in table:
        t.add_row(*r)
    Console(width=160).print(t)


# ----------------------------------------------------------------------------- main


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=5, help="seeds per learner (default 5)")
    ap.add_argument("--budget", type=int, default=500_000, help="environment steps per seed (default 500000)")
    ap.add_argument("--learners", default=",".join(LEARNERS), help=f"comma-separated, of {', '.join(LEARNERS)}")
    ap.add_argument("--out", type=Path, default=DEFAULT_OUT, help="markdown file (JSON beside it)")
    args = ap.parse_args(argv)
    learners = [s.strip() for s in args.learners.split(",") if s.strip()]
    unknown = [s for s in learners if s not in LEARNERS]
    if unknown:
        ap.error(f"unknown learners {unknown}; choose from {', '.join(LEARNERS)}")

    results: dict[str, list[SeedResult]] = {}
    notes: list[str] = []
    for name in learners:
        print(f"{name}:", flush=True)
        if name == "boxes":
            results[name] = run_animat(name, boxes_scenario(), args.seeds, args.budget)
        elif name == "gbf":
            if not GBF_SCENARIO.exists():
                line = (f"gbf skipped: {GBF_SCENARIO.relative_to(ROOT)} does not exist yet (the GBF agent on "
                        "Gymnasium's CartPole-v1)")
                print(f"  {line}", flush=True)
                notes.append(line)
                continue
            results[name] = run_animat(name, yaml.safe_load(GBF_SCENARIO.read_text()), args.seeds, args.budget)
        else:
            try:
                import stable_baselines3  # noqa: F401
                import torch  # noqa: F401
            except ImportError:
                raise SystemExit("the SB3 learners need the extra: .venv/bin/pip install -e '.[bench]'") from None
            warm_up(name)
            results[name] = [run_sb3(name, s, args.budget) for s in range(args.seeds)]

    table = rows(results)
    lines = verdict(results)
    print()
    print_table(table)
    for line in lines + notes:
        print(line)
    info = machine()
    print("machine: " + ", ".join(f"{k} {v}" for k, v in info.items()))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(markdown(table, lines, info, args, notes), encoding="utf-8")
    raw = {"machine": info, "seeds": args.seeds, "budget": args.budget, "notes": notes,
           "results": {n: [{k: v for k, v in asdict(s).items() if k not in ("returns", "steps", "seconds")}
                           | {"episodes": len(s.returns)} for s in seeds] for n, seeds in results.items()}}
    args.out.with_suffix(".json").write_text(json.dumps(raw, indent=1), encoding="utf-8")
    print(f"written: {args.out} and {args.out.with_suffix('.json').name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
