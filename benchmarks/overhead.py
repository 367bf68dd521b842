"""Engine overhead on Sutton's repeated-presentation random walk.

The scenario ``scenarios/ch2_random_walk_repeated.yaml`` (Sutton 1988, fig. 3) is
run at one λ by the engine and by a hand-written numpy loop of the same algorithm:
linear TD(λ) on one-hot features with accumulating traces (thesis eqs. 2.3.8–2.3.11),

    e_TD(t+1) = r(t+1) + γ V(t|t+1) − V(t|t)              (thesis eq. 2.3.8)
    Δv        = α e_TD(t+1) ē(t)                           (eqs. 2.3.10–2.3.11)
    ē(t)      = φ(t) + γλ ē(t−1)

with Δv summed over a set of 10 trials and applied after the set; a run stops when
the largest |Δv| of an applied update is below the stop threshold. Both use the same
batch layout (B runs in lock-step, each replaying its own fixed training set) and the
same walks (taken from the engine's world after build), so their final weights must
agree exactly. It also times the batched engine against one-run simulations of its first
runs, one after another.

Times are CPU seconds (``time.process_time``); engine and hand loop alternate over
``--repeats`` repeats. Prints ratios, ending with a ``RATIO`` line; never fails on a slow
machine. ``make bench`` runs it.
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from ratios import cpu, ratio_line

from animat.dsl import Scenario, load_scenario
from animat.scheduler import Simulation

SCENARIO = Path(__file__).resolve().parent.parent / "scenarios" / "ch2_random_walk_repeated.yaml"


@dataclass
class Params:
    """What the hand loop needs, read from the validated scenario."""

    states: int
    left: float
    right: float
    gamma: float
    lam: float
    lr: float
    initial_value: float
    set_size: int
    max_trials: int
    max_steps: int
    stop_below: float


@dataclass
class Result:
    """One timed run: its seconds, ticks, final weights and trials per run."""

    seconds: float
    ticks: int
    weights: np.ndarray  # (B, states)
    trials: np.ndarray  # (B,) trials run before the stop


def load(lam: float, runs: int) -> Scenario:
    """The scenario as one cell: λ fixed, the sweep (and what refers to its axis) removed."""
    sets = [f"agent.modules.critic.lam={lam}", f"runs={runs}",
            "sweep={}", "expect=[]", "figures=[]"]
    return load_scenario(str(SCENARIO), sets=sets)


def params_of(scenario: Scenario) -> Params:
    """The scenario's numbers that the hand loop uses (and a check of its shape)."""
    w, c, sched = scenario.world_params, scenario.module_params["critic"], scenario.spec.schedule
    assert c.update == "set" and c.lr.constant and len(sched.stop) == 1 and not sched.phases
    return Params(w.states, w.left, w.right, c.gamma, c.lam, c.lr.start, c.initial_value,
                  c.set_size, sched.trials, sched.max_steps, sched.stop[0].below)


def run_engine(scenario: Scenario, runs: np.ndarray) -> tuple[Result, Simulation, float]:
    """Build and run one Simulation; returns the result, the simulation and the build time."""
    t0 = cpu()
    sim = Simulation(scenario, runs)
    t1 = cpu()
    sim.run()
    t2 = cpu()
    res = Result(t2 - t1, sim.ticks, sim.modules["critic"].w.copy(), sim.trial_in_phase.copy())
    return res, sim, t1 - t0


def hand_loop(moves: np.ndarray, p: Params) -> Result:
    """TD(λ) with set updates for B runs in lock-step, in plain numpy.

    ``moves`` is (B, K, L): run b's walk k as ±1 moves, 0-padded. Positions run
    0..states+1 (the ends are terminal). Weights carry a zero column at each end, so
    V(terminal) = 0 falls out of the gather. Tick order as in the engine: learn from
    the current state, then end trials (set update, stop, reset; a reset row sits out
    the transition), then move the rest one step.
    """
    t0 = cpu()
    B, K, _ = moves.shape
    n, mid = p.states, (p.states + 1) // 2
    moves = np.pad(moves, ((0, 0), (0, 0), (0, 1)))  # a terminal row may gather at index L
    reward_at = np.zeros(n + 2)
    reward_at[0], reward_at[n + 1] = p.left, p.right
    terminal_at = np.zeros(n + 2, bool)
    terminal_at[[0, n + 1]] = True

    rows = np.arange(B)
    w = np.zeros((B, n + 2))
    w[:, 1:-1] = p.initial_value
    trace, pending = np.zeros((B, n + 2)), np.zeros((B, n + 2))
    pos, t, walk = np.full(B, mid), np.zeros(B, np.int64), np.zeros(B, np.int64)
    trials, in_set = np.zeros(B, np.int64), np.zeros(B, np.int64)
    prev_v = np.zeros(B)
    active = np.ones(B, bool)
    decay, ticks = p.gamma * p.lam, 0

    while active.any():
        done = terminal_at[pos]
        v = w[rows, pos]
        # at a trial's first tick the trace is zero, so the (meaningless) δ adds nothing
        delta = reward_at[pos] + p.gamma * v - prev_v
        pending += trace * (p.lr * delta)[:, None]
        trace *= decay
        trace[rows, pos] += ~done
        prev_v = v

        ended = active & (done | (t >= p.max_steps))
        if ended.any():
            trials += ended
            in_set += ended
            apply = ended & (in_set >= p.set_size)
            in_set[apply] = 0
            size = np.abs(pending[apply]).max(axis=1)
            w[apply] += pending[apply]
            pending[apply] = 0.0
            stop = np.zeros(B, bool)
            stop[apply] = size < p.stop_below
            active &= ~(ended & (stop | (trials >= p.max_trials)))
            trace[ended] = 0.0
            cont = ended & active
            pos[cont], t[cont] = mid, 0
            walk[cont] = (walk[cont] + 1) % K
            advance = active & ~ended
        else:
            advance = active
        pos += moves[rows, walk, t] * advance
        t += advance
        ticks += 1
    return Result(cpu() - t0, ticks, w[:, 1:-1].copy(), trials)


def sequential(scenario: Scenario, runs: np.ndarray) -> Result:
    """The same runs as one-run Simulations, one after another (run time only)."""
    parts = [run_engine(scenario, np.array([r]))[0] for r in runs]
    return Result(sum(r.seconds for r in parts), sum(r.ticks for r in parts),
                  np.concatenate([r.weights for r in parts]),
                  np.concatenate([r.trials for r in parts]))


def trial_end_share(scenario: Scenario, runs: np.ndarray) -> float:
    """The share of one engine run's CPU time spent ending trials (``Simulation._end_trials``: the
    modules' ``end_trial``, the recorder's trial-end record, stop criteria and resets)."""
    sim = Simulation(scenario, runs)
    inner, spent = sim._end_trials, [0.0]

    def timed(ended, ph):
        t0 = cpu()
        inner(ended, ph)
        spent[0] += cpu() - t0

    sim._end_trials = timed
    t0 = cpu()
    sim.run()
    return spent[0] / (cpu() - t0)


def profile_engine(scenario: Scenario, runs: np.ndarray, top: int = 10) -> None:
    """cProfile one engine run (build excluded); print the top entries by cumulative time."""
    sim = Simulation(scenario, runs)
    prof = cProfile.Profile()
    prof.runcall(sim.run)
    pstats.Stats(prof).sort_stats("cumulative").print_stats(top)


def us_per_tick(r: Result) -> float:
    """Microseconds of run time per tick."""
    return 1e6 * r.seconds / max(r.ticks, 1)


def report(engine: Result, build_s: float, hand: Result, seq: Result, n_seq: int,
           B: int) -> None:
    """Print the timing table and the ratios."""
    print(f"\n{'':24}{'seconds':>10}{'ticks':>10}{'µs/tick':>10}{'ticks/s':>12}")
    for name, r in (("engine (batched)", engine), ("hand loop", hand),
                    (f"engine, {n_seq} x 1 run", seq)):
        print(f"{name:24}{r.seconds:10.3f}{r.ticks:10d}{us_per_tick(r):10.1f}"
              f"{r.ticks / r.seconds:12.0f}")
    print(f"\nengine build (not timed above): {build_s * 1e3:.1f} ms")
    print(f"engine / hand loop: {engine.seconds / hand.seconds:.2f}x  (goal <= 1.2x)")
    speedup = (seq.seconds / n_seq) / (engine.seconds / B)
    print(f"batched vs sequential, seconds per run: {speedup:.1f}x faster batched "
          f"({seq.seconds / n_seq * 1e3:.0f} ms vs {engine.seconds / B * 1e3:.1f} ms)")


def main() -> None:
    """Parse arguments, run the three measurements, print the cross-checks and the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=100, help="runs in the batch (B)")
    ap.add_argument("--lam", type=float, default=0.3, help="λ of the TD(λ) critic")
    ap.add_argument("--seq-runs", type=int, default=10, help="runs timed one Simulation each")
    ap.add_argument("--repeats", type=int, default=3, help="timed repeats of engine and hand loop")
    ap.add_argument("--profile", action="store_true", help="cProfile the engine run (top 10)")
    args = ap.parse_args()

    scenario = load(args.lam, args.runs)
    p = params_of(scenario)
    runs = np.arange(args.runs)
    print(f"{SCENARIO.name}: λ={p.lam}, α={p.lr}, B={args.runs}")

    engine, sim, build_s = run_engine(scenario, runs)
    hand = hand_loop(sim.world.moves, p)
    ratios = [engine.seconds / hand.seconds]
    for _ in range(args.repeats - 1):
        e, _, _ = run_engine(scenario, runs)
        h = hand_loop(sim.world.moves, p)
        ratios.append(e.seconds / h.seconds)
        engine, hand = min(engine, e, key=lambda r: r.seconds), min(hand, h, key=lambda r: r.seconds)
    n_seq = min(args.seq_runs, args.runs)
    seq = sequential(scenario, runs[:n_seq])

    dw = float(np.abs(engine.weights - hand.weights).max())
    print(f"cross-check hand vs engine: max |Δw| = {dw:.3g}, trials per run equal: "
          f"{bool(np.array_equal(engine.trials, hand.trials))}, ticks equal: "
          f"{engine.ticks == hand.ticks}")
    dws = float(np.abs(engine.weights[:n_seq] - seq.weights).max())
    print(f"cross-check batched vs sequential ({n_seq} runs): max |Δw| = {dws:.3g}, "
          f"trials equal: {bool(np.array_equal(engine.trials[:n_seq], seq.trials))}")
    print(f"trials per run: mean {engine.trials.mean():.0f}, max {engine.trials.max()}")
    print(f"(best of {args.repeats} repeats per side, CPU seconds)")
    report(engine, build_s, hand, seq, n_seq, args.runs)
    print(f"trial-end path: {100 * trial_end_share(scenario, runs):.0f}% of the engine's run "
          "(end_trial hooks, trial-end record, stop criteria, resets)")
    if args.profile:
        profile_engine(scenario, runs)
    print(ratio_line(f"overhead_random_walk_B{args.runs}", ratios))


if __name__ == "__main__":
    main()
