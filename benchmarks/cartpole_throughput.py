"""BOXES ASE/ACE on the cart-pole: the engine against a hand-written numpy loop, per agent step.

The workload is ``scenarios/ch5_pole_boxes.yaml`` (Barto, Sutton & Anderson 1983): the
162-box partition, the ACE (a ``td_critic`` with the exponential trace) and the ASE (noisy
threshold unit), with every run going to a fixed number of trials (``--trials``, each at
most ``--max-steps`` steps; the stop criterion is removed). An *agent step* is one run
advancing one tick, so the cost per agent step is what a run costs whatever the batch does
with the rows that have finished.

The hand side is the same algorithm written directly in numpy (:func:`hand_loop`): the
Euler cart-pole with Gymnasium's expressions, ``searchsorted`` for the boxes, the ACE and
the ASE over ``(L, 162)`` arrays of the L runs still going (a run that has done its
trials leaves the arrays), and each run's ASE noise drawn from that run's own stream
(``animat.seeds.generator(seed, run, "module:ase")``, 512 normals at a time, as the
engine's ``RunStreams`` does). Same seeds, same numbers: the script checks that both sides
give every run the same trial lengths, trial for trial, before it prints a time.

Both sides run in this process, alternately, ``--repeats`` times; times are CPU seconds
(``time.process_time``). It ends with one ``RATIO`` line per batch size: the engine's CPU
time per agent step over the hand loop's. Never fails on a slow machine.
"""

from __future__ import annotations

import argparse
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from ratios import cpu, ratio_line

from animat.dsl import Scenario, load_scenario
from animat.scheduler import Simulation
from animat.seeds import generator

SCENARIO = Path(__file__).resolve().parent.parent / "scenarios" / "ch5_pole_boxes.yaml"
CHUNK = 512  # normals drawn per refill, as animat.seeds.RunStreams


def load(runs: int, trials: int, max_steps: int) -> Scenario:
    sets = [f"runs={runs}", f"schedule.trials={trials}", f"schedule.max_steps={max_steps}",
            "schedule.stop=[]", "metrics=[]", "expect=[]", "figures=[]"]
    return load_scenario(str(SCENARIO), sets=sets)


@dataclass
class Result:
    seconds: float
    agent_steps: int  # run-ticks that did work
    row_ticks: int  # ticks × rows of the batch (the engine's lock-step cost)
    lengths: list[list[int]]  # per run, its trial lengths


def run_engine(scenario: Scenario, runs: np.ndarray) -> Result:
    sim = Simulation(scenario, runs)
    t0 = cpu()
    sim.run()
    seconds = cpu() - t0
    table = sim.recorder.table()
    lengths = [table["trial_steps"][table["run"] == r].astype(int).tolist() for r in runs]
    # a row does work on each of its transitions and on the tick that ends each trial
    steps = sum(sum(v) + len(v) for v in lengths)
    return Result(seconds, steps, sim.ticks * len(runs), lengths)


def hand_loop(scenario: Scenario, runs: np.ndarray) -> Result:
    """BOXES + ACE + ASE for the given runs, written out in numpy (same tick order as the engine).

    A tick: box of the current state; the ACE's δ = r + γ p(t) − p(t−1) (p = 0 at failure) and
    v += β δ x̄; the ASE's w += α δ e, y = f(w·x + noise), e ← δ_e e + (1 − δ_e) y x; the ACE's
    x̄ ← λ x̄ + (1 − λ) x; then trial ends (reset to rest; a reset run sits out the transition);
    then one Euler step of the cart-pole for the rest.
    """
    t0 = cpu()
    spec, wp = scenario.spec, scenario.world_params
    box, ace, ase = (scenario.module_params[k] for k in ("box", "ace", "ase"))
    trials, max_steps = spec.schedule.trials, spec.schedule.max_steps
    edges = [np.asarray(c, float) for c in box.edges]
    sizes = [len(c) + 1 for c in box.edges]
    strides = [math.prod(sizes[d + 1:]) for d in range(4)]
    n = math.prod(sizes)
    gamma, lam, beta, gain = ace.gamma, ace.lam, ace.lr.start, 1.0 - ace.lam
    alpha, delta_e, sigma = ase.lr.start, ase.trace, ase.noise
    M, ml = wp.masspole + wp.masscart, wp.masspole * wp.length
    g, l, mp, tau, fmag = wp.gravity, wp.length, wp.masspole, wp.tau, wp.force_mag
    x_lim, th_lim = wp.limits.x, wp.limits.theta_deg * 2 * math.pi / 360
    r_fail, r_step = wp.rewards.failure, wp.rewards.step

    L = len(runs)
    who = np.arange(L)  # the run of each live row
    gens = [generator(spec.seed, int(r), "module:ase") for r in runs]
    noise = np.empty((L, CHUNK))
    used = CHUNK
    s = np.zeros((L, 4))
    r = np.zeros(L)
    done = np.zeros(L, bool)
    t = np.zeros(L, np.int64)
    done_trials = np.zeros(L, np.int64)
    v, xbar = np.zeros((L, n)), np.zeros((L, n))
    w, e = np.full((L, n), ase.initial), np.zeros((L, n))
    prev_p = np.zeros(L)
    has_prev = np.zeros(L, bool)
    lengths: list[list[int]] = [[] for _ in runs]
    steps = 0
    rows = np.arange(L)
    while L:
        if used == CHUNK:
            for i in range(L):
                noise[i] = gens[who[i]].standard_normal(CHUNK)
            used = 0
        idx = np.zeros(L, np.int64)
        for d in range(4):
            idx += np.searchsorted(edges[d], s[:, d], side="right") * strides[d]
        # ACE
        p = np.where(done, 0.0, v[rows, idx])
        td = (p * gamma + r - prev_p) * has_prev
        v += xbar * (beta * td)[:, None]
        p = np.where(done, 0.0, v[rows, idx])
        # ASE (learn, then act)
        w += ((alpha * td) * has_prev)[:, None] * e
        act = w[rows, idx] + sigma * noise[:, used]
        used += 1
        push = (act >= 0.0).astype(float)
        y = 2.0 * push - 1.0
        e *= delta_e
        e[rows, idx] += (1.0 - delta_e) * y
        # ACE trace: x̄ ← λ x̄ + (1 − λ) x, none left at a failure
        grow = ~done
        xbar[grow] *= lam
        xbar[rows[grow], idx[grow]] += gain
        xbar[done] = 0.0
        prev_p = p
        has_prev[:] = True
        steps += L
        # trial ends
        ended = done | (t >= max_steps)
        if ended.any():
            for i in np.flatnonzero(ended):
                lengths[who[i]].append(int(t[i]))
            done_trials += ended
            go = ~(ended & (done_trials >= trials))
            if not go.all():  # runs that have done their trials leave the arrays
                who, s, r, done, t, done_trials = who[go], s[go], r[go], done[go], t[go], done_trials[go]
                v, xbar, w, e, prev_p, has_prev = v[go], xbar[go], w[go], e[go], prev_p[go], has_prev[go]
                noise, push, ended = noise[go], push[go], ended[go]
                L = len(who)
                rows = np.arange(L)
            s[ended], t[ended], r[ended], done[ended] = 0.0, 0, 0.0, False
            xbar[ended], e[ended], has_prev[ended] = 0.0, 0.0, False
            move = ~ended
        else:
            move = None
        # one Euler step of the cart-pole (Gymnasium's expressions, in its order)
        force = np.where(push >= 0.5, fmag, -fmag)
        theta, theta_dot = s[:, 2], s[:, 3]
        costheta, sintheta = np.cos(theta), np.sin(theta)
        temp = (force + ml * np.square(theta_dot) * sintheta) / M
        thetaacc = (g * sintheta - costheta * temp) / (l * (4.0 / 3.0 - mp * np.square(costheta) / M))
        xacc = temp - ml * thetaacc * costheta / M
        new = np.empty_like(s)
        new[:, 0] = s[:, 0] + tau * s[:, 1]
        new[:, 1] = s[:, 1] + tau * xacc
        new[:, 2] = s[:, 2] + tau * s[:, 3]
        new[:, 3] = s[:, 3] + tau * thetaacc
        fail = (new[:, 0] < -x_lim) | (new[:, 0] > x_lim) | (new[:, 2] < -th_lim) | (new[:, 2] > th_lim)
        if move is None:
            s, done, t = new, fail, t + 1
            r = np.where(fail, r_fail, r_step)
        else:
            s[move], done[move], t[move] = new[move], fail[move], t[move] + 1
            r[move] = np.where(fail[move], r_fail, r_step)
    return Result(cpu() - t0, steps, 0, lengths)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=10, help="seeds (runs) batched together (default 10)")
    ap.add_argument("--trials", type=int, default=30, help="trials per run (default 30)")
    ap.add_argument("--max-steps", type=int, default=4000, help="steps per trial at most (default 4000)")
    ap.add_argument("--repeats", type=int, default=3, help="timed repeats per side (default 3)")
    ap.add_argument("--batch", type=int, nargs="+", default=None,
                    help="batch sizes (default: --runs and 1); B = 1 runs the first run alone")
    a = ap.parse_args()
    scenario = load(a.runs, a.trials, a.max_steps)
    print(f"BOXES ASE/ACE cart-pole: {a.trials} trials of at most {a.max_steps} steps per run, "
          f"CPU seconds, {a.repeats} repeats")
    print(f"{'B':>4}{'engine µs/step':>16}{'hand µs/step':>14}{'ratio':>8}{'agent steps':>13}"
          f"{'active row-ticks':>18}")
    lines = []
    for B in a.batch or [a.runs, 1]:
        runs = np.arange(B)
        ratios, best_e, best_h = [], None, None
        for _ in range(a.repeats):
            eng = run_engine(scenario, runs)
            hand = hand_loop(scenario, runs)
            if eng.lengths != hand.lengths:
                bad = next(i for i in range(B) if eng.lengths[i] != hand.lengths[i])
                raise SystemExit(f"cross-check failed: run {bad} has trial lengths {eng.lengths[bad][:10]}... "
                                 f"in the engine and {hand.lengths[bad][:10]}... by hand")
            ratios.append((eng.seconds / eng.agent_steps) / (hand.seconds / hand.agent_steps))
            best_e = eng if best_e is None or eng.seconds < best_e.seconds else best_e
            best_h = hand if best_h is None or hand.seconds < best_h.seconds else best_h
        trials_each = {len(v) for v in best_e.lengths}
        print(f"{B:4d}{1e6 * best_e.seconds / best_e.agent_steps:16.2f}"
              f"{1e6 * best_h.seconds / best_h.agent_steps:14.2f}{best_e.seconds / best_h.seconds:7.2f}x"
              f"{best_e.agent_steps:13d}{100 * best_e.agent_steps / best_e.row_ticks:17.0f}%"
              f"   (cross-check: trial lengths identical, {trials_each} trials per run)")
        lines.append(ratio_line(f"cartpole_boxes_B{B}", ratios))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
