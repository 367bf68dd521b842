"""One tick of the X-task GBF actor/critic: the engine against hand-written numpy.

The network is the agent of the chapter 4 X task (thesis 4.3): an 8-unit 2-D ``gbf``
coder in reinforcement mode (full receptive fields adapted through their square root
A, spring between the centres) feeding a ``td_critic`` and a ``bernoulli_actor``. The
coder learns from the actor's credit ∂ln π/∂φ and the critic's TD error one tick late,
through ``prev(...)``. One tick:

    φ_i      = g_i / Σ_j g_j,  ln g_i = ln|A_i| − ½|A_i d_i|² + const,  d_i = x − c_i
    δ        = r + γ V(t) − V(t−1),  v += α_v δ φ(t−1)                    (critic, λ = 0)
    w       += α_w δ (y − p) φ(t−1),  p = σ(w·φ),  y ~ Bernoulli(p)      (actor)
    credit   = (y − p) w
    β_i      = φ_i (credit_i − credit·φ),  ē_c = β H d,  ē_A = β A (S − d dᵀ)   (at the stored point)
    c       += α_c δ ē_c,  A += α_A δ ē_A  (with the delayed δ),  c += α_c κ Σ_j (c_i − c_j) e^{−|c_i − c_j|²/2r²}

The engine side is a ``Simulation`` built from the scenario below; a timed tick is the
inner part of the scheduler's loop (``for step, x, ctx in sim.plan: step(x, ctx)`` and the
``prev`` copies), with no world step and no trial ends. Both sides read the same fixed
random inputs, written once into the world's output buffers, so the world costs nothing
on either side. The hand side is the same algorithm written directly for this network
in numpy: preallocated arrays, scalar learning rates, 2×2 determinants and inverses in
closed form, only the outputs the network uses. A cross-check runs both from the same
initial parameters (and the engine's own random numbers) for a few ticks first.

Times are CPU seconds (``time.process_time``). Prints ratios, ending with one ``RATIO`` line per
batch size (the ratio of each interleaved pair of blocks); never fails on a slow machine.
"""

from __future__ import annotations

import argparse
import copy
import cProfile
import pstats
from dataclasses import dataclass

import numpy as np
from ratios import cpu, ratio_line

from animat.dsl import Scenario, load_scenario_text
from animat.dsl.schedules import Schedule
from animat.scheduler import Simulation

# The chapter 4 X-task scenario (reinforcement GBF): its world and agent verbatim; one phase, no metrics,
# records or figures (the timed loop runs no trial ends).
SCENARIO = """
name: gbf_step_bench
seed: 101
world:
  type: sampler
  sampling: random
  target: [{x_shape: {width: 0.2}}]
  grid_points: 100
agent:
  modules:
    code:
      type: gbf
      inputs: {x: world.x, credit: prev(out.credit), error: prev(critic.td_error)}
      units: 8
      learning: reinforcement
      receptive_field: full
      init: {centre: 0.5, spread: 0.01, width: 0.2}
      lr_centre: {linear: [0.002, 0.0], over: 40000}
      lr_shape: {linear: [0.02, 0.0], over: 40000}
      spring: 0.5
      spring_range: 0.1
    critic:
      type: td_critic
      inputs: {features: code.phi, reward: world.reward, done: world.done}
      lr: {linear: [0.1, 0.0], over: 40000}
      initial_value: 0.5
    out:
      type: bernoulli_actor
      inputs: {features: code.phi, error: critic.td_error}
      lr: {linear: [0.5, 0.0], over: 40000}
  commands: {action: out.action}
schedule:
  max_steps: 1
  trials: 40000
"""

SIGN = np.array([[1.0, -1.0], [-1.0, 1.0]])  # cofactor signs: A⁻ᵀ = SIGN ⊙ A[::-1, ::-1] / |A| for 2×2 A


def rate(s: Schedule, t: int) -> float:
    """A constant or linear schedule at step ``t``, in plain Python (every row is at the same step)."""
    if s.constant:
        return s.start
    assert s.kind == "linear"
    return s.start + (s.end - s.start) * min(t / s.over, 1.0)


@dataclass
class Params:
    """What the hand step needs, read from the validated scenario."""

    units: int
    lr_centre: Schedule
    lr_shape: Schedule
    spring: float
    spring_range: float
    min_width: float
    gamma: float
    lr_critic: Schedule
    lr_actor: Schedule


def params_of(scenario: Scenario) -> Params:
    """The scenario's numbers, and a check that it is the network the hand step is written for."""
    g, c, a = (scenario.module_params[k] for k in ("code", "critic", "out"))
    assert g.learning == "reinforcement" and g.receptive_field == "full" and not g.scales
    assert g.trace == 0.0 and g.node_generation is None and g.reconstruction == "centres"
    assert c.lam == 0.0 and c.update == "step" and c.baseline is None and a.trace == 0.0
    return Params(g.units, g.lr_centre, g.lr_shape, g.spring, g.spring_range, g.min_width,
                  c.gamma, c.lr, a.lr)


class Hand:
    """The network for B runs in lock-step, as one would write it directly in numpy (N = 2).

    The delayed credit and error need no copies: the coder reads the actor's ``credit``
    and the critic's ``delta`` at the start of a tick, before this tick overwrites them.
    The coder's stored φ is ``phi`` itself, for the same reason. Tick 0 has no previous
    tick (no TD error, no actor update); tick 1 builds the first eligibility; updates of
    the coder start at tick 2, as in the engine.
    """

    def __init__(self, B: int, p: Params):
        M, N = p.units, 2
        self.p, self.k = p, 0
        z = np.zeros
        self.c, self.A = z((B, M, N)), z((B, M, N, N))
        self.elig_c, self.elig_A = z((B, M, N)), z((B, M, N, N))
        self.hd, self.dA = z((B, M, N)), z((B, M, N, N))  # stored gradients at the last point
        self.d, self.Ad, self.logg, self.phi = z((B, M, N)), z((B, M, N)), z((B, M)), z((B, M))
        self.det, self.tmp_c, self.tmp_A = z((B, M)), z((B, M, N)), z((B, M, N, N))
        self.diff, self.near = z((B, M, M, N)), z((B, M, M))
        self.v, self.v_trace, self.value, self.prev_value = z((B, M)), z((B, M)), z(B), z(B)
        self.delta, self.notdone, self.e = z(B), z(B), z(B)
        self.w, self.w_trace, self.credit, self.s, self.y = z((B, M)), z((B, M)), z((B, M)), z(B), z(B)
        self.cap2 = (1.0 / p.min_width) ** 2
        self.spread = -1.0 / (2 * p.spring_range ** 2)

    def step(self, x: np.ndarray, r: np.ndarray, done: np.ndarray, u: np.ndarray, t: int = 0) -> None:
        """One tick at inputs x (B, 2), r (B,), done (B,) with uniforms u (B,); ``t`` drives the schedules."""
        p, k = self.p, self.k
        c, A, phi, delta, credit = self.c, self.A, self.phi, self.delta, self.credit
        lr_c, lr_A = rate(p.lr_centre, t), rate(p.lr_shape, t)

        # coder: learn from the delayed error and credit (still in delta and credit)
        if k >= 2:
            e = np.multiply(delta, lr_c, out=self.e)
            c += np.multiply(self.elig_c, e[:, None, None], out=self.tmp_c)
            np.multiply(delta, lr_A, out=e)
            A += np.multiply(self.elig_A, e[:, None, None, None], out=self.tmp_A)
            norm2 = np.einsum("bmij,bmij->bmi", A, A)
            if norm2.max() > self.cap2:  # keep every axis at least min_width wide
                A *= np.minimum(1.0, np.sqrt(self.cap2 / norm2))[..., None]
        if k >= 1:
            beta = phi * (credit - np.einsum("bm,bm->b", credit, phi)[:, None])
            np.multiply(self.hd, beta[..., None], out=self.elig_c)
            np.multiply(self.dA, beta[..., None, None], out=self.elig_A)

        # coder: forward pass, φ by log-sum-exp, and the gradients stored for the next tick
        d, Ad = self.d, self.Ad
        np.subtract(x[:, None, :], c, out=d)
        np.einsum("bmij,bmj->bmi", A, d, out=Ad)
        np.einsum("bmji,bmj->bmi", A, Ad, out=self.hd)  # H d = Aᵀ (A d)
        det = np.multiply(A[..., 0, 0], A[..., 1, 1], out=self.det)
        det -= A[..., 0, 1] * A[..., 1, 0]
        logg = np.log(np.abs(det), out=self.logg)
        logg -= 0.5 * np.einsum("bmi,bmi->bm", Ad, Ad)
        logg -= logg.max(axis=1, keepdims=True)
        np.exp(logg, out=phi)
        phi /= phi.sum(axis=1, keepdims=True)
        # ∂ln g/∂A = A (H⁻¹ − d dᵀ) = A⁻ᵀ − (A d) dᵀ
        np.multiply(A[..., ::-1, ::-1], SIGN / det[..., None, None], out=self.dA)
        self.dA -= Ad[..., :, None] * d[..., None, :]
        # spring, at the same centres
        diff = np.subtract(c[:, :, None, :], c[:, None, :, :], out=self.diff)
        near = np.einsum("bijn,bijn->bij", diff, diff, out=self.near)
        near *= self.spread
        np.exp(near, out=near)
        c += (lr_c * p.spring) * np.einsum("bij,bijn->bin", near, diff)

        # critic: TD error, update, new prediction
        np.logical_not(done, out=self.notdone)
        v, value = self.v, self.value
        np.einsum("bi,bi->b", v, phi, out=value)
        value *= self.notdone
        lr_v = rate(p.lr_critic, t)
        if k >= 1:
            np.multiply(value, p.gamma, out=delta)
            delta += r
            delta -= self.prev_value
            v += (lr_v * delta)[:, None] * self.v_trace
            np.einsum("bi,bi->b", v, phi, out=value)
            value *= self.notdone
        else:
            delta[:] = 0.0
        np.multiply(phi, self.notdone[:, None], out=self.v_trace)
        self.prev_value[:] = value

        # actor: update, sample, eligibility, credit
        w = self.w
        if k >= 1:
            w += (rate(p.lr_actor, t) * delta)[:, None] * self.w_trace
        s = np.einsum("bi,bi->b", w, phi, out=self.s)
        np.negative(s, out=s)
        np.exp(s, out=s)
        s += 1.0
        np.reciprocal(s, out=s)  # p = σ(w·φ)
        np.less(u, s, out=self.y)
        ymp = np.subtract(self.y, s, out=s)  # y − p
        np.multiply(phi, ymp[:, None], out=self.w_trace)
        np.multiply(w, ymp[:, None], out=credit)
        self.k = k + 1


# ----------------------------------------------------------------------------- the two sides


def build(scenario: Scenario, B: int, seed: int = 0) -> tuple[Simulation, np.ndarray]:
    """A Simulation of B runs, every row active and learning, on fixed random inputs.

    Inputs: x uniform in the unit square, reward 0 or 1 at random, ``done`` in every other
    row (row 0 is never terminal), written once into the world's outputs. Returns the
    simulation and a (B,) buffer of uniforms for the hand side.
    """
    sim = Simulation(scenario, np.arange(B))
    sim.ctx.active[:] = True
    sim.ctx.learn, sim.ctx.deterministic = True, False
    rng = np.random.default_rng(seed)
    out = sim.world.out
    out["x"][:] = rng.random((B, 2))
    out["reward"][:] = rng.random(B) < 0.5
    out["done"][:] = np.arange(B) % 2 == 1
    return sim, np.zeros(B)


def hand_from(sim: Simulation, p: Params) -> Hand:
    """A hand-side network holding the engine's current (initial) parameters."""
    code, critic, actor = (sim.modules[k] for k in ("code", "critic", "out"))
    h = Hand(sim.B, p)
    h.c[:], h.A[:] = code.c, code.A
    h.v[:], h.w[:] = critic.w, actor.w
    return h


def engine_ticks(sim: Simulation, n: int) -> float:
    """Seconds for n engine ticks: the plan, then the prev() copies, as in the scheduler."""
    plan, pairs, copyto = sim.plan, sim.prev_pairs, np.copyto
    t0 = cpu()
    for _ in range(n):
        for step, x, ctx in plan:
            step(x, ctx)
        for dst, src in pairs:
            copyto(dst, src)
    return cpu() - t0


def hand_ticks(h: Hand, sim: Simulation, u: np.ndarray, rng: np.random.Generator, n: int) -> float:
    """Seconds for n hand ticks on the same inputs, drawing one uniform per row per tick."""
    out = sim.world.out
    x, r, done, step, draw = out["x"], out["reward"], out["done"], h.step, rng.random
    t0 = cpu()
    for _ in range(n):
        draw(out=u)
        step(x, r, done, u)
    return cpu() - t0


def cross_check(scenario: Scenario, p: Params, B: int, ticks: int = 10) -> dict[str, float]:
    """Max |engine − hand| after ``ticks`` ticks from the same parameters and random numbers."""
    sim, u = build(scenario, B)
    h = hand_from(sim, p)
    code, critic, actor = (sim.modules[k] for k in ("code", "critic", "out"))
    c0 = code.c.copy()
    streams = copy.deepcopy(actor.rng)  # the actor's draws, replayed for the hand side
    out = sim.world.out
    worst = dict.fromkeys(("phi", "centres", "A", "critic w", "actor w", "credit"), 0.0)
    for _ in range(ticks):
        engine_ticks(sim, 1)
        u[:] = streams.uniform(1)[:, 0]
        h.step(out["x"], out["reward"], out["done"], u)
        for key, a, b in (("phi", code.out["phi"], h.phi), ("centres", code.c, h.c), ("A", code.A, h.A),
                          ("critic w", critic.w, h.v), ("actor w", actor.w, h.w),
                          ("credit", actor.out["credit"], h.credit)):
            worst[key] = max(worst[key], float(np.abs(a - b).max()))
    worst["centres moved"] = float(np.abs(code.c - c0).max())
    return worst


def time_both(scenario: Scenario, p: Params, B: int, ticks: int,
              repeats: int) -> tuple[float, float, bool, list[float]]:
    """Best µs per tick of each side over ``repeats`` interleaved blocks, after a warm-up, and the
    engine/hand ratio of each pair of blocks."""
    sim, u = build(scenario, B)
    h = hand_from(sim, p)
    rng = np.random.default_rng(1)
    warm = max(ticks // 5, 50)
    engine_ticks(sim, warm)
    hand_ticks(h, sim, u, rng, warm)
    block = max(ticks // repeats, 1)
    e_best = h_best = np.inf
    ratios = []
    for _ in range(repeats):
        e = engine_ticks(sim, block) / block
        hs = hand_ticks(h, sim, u, rng, block) / block
        e_best, h_best = min(e_best, e), min(h_best, hs)
        ratios.append(e / hs)
    code = sim.modules["code"]
    finite = bool(np.isfinite(code.c).all() and np.isfinite(code.A).all() and np.isfinite(h.c).all()
                  and np.isfinite(h.A).all())
    return 1e6 * e_best, 1e6 * h_best, finite, ratios


def profile_engine(scenario: Scenario, B: int, ticks: int, top: int = 10) -> None:
    """cProfile ``ticks`` engine ticks at batch B after a warm-up; print the top entries by tottime."""
    sim, _ = build(scenario, B)
    engine_ticks(sim, 100)
    prof = cProfile.Profile()
    prof.runcall(engine_ticks, sim, ticks)
    pstats.Stats(prof).sort_stats("tottime").print_stats(top)


def main() -> None:
    """Parse arguments, cross-check, time both sides at each batch size, print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ticks", type=int, default=5000, help="timed ticks per side and batch size")
    ap.add_argument("--repeats", type=int, default=5, help="timed blocks per side (best one reported)")
    ap.add_argument("--batch", type=int, nargs="+", default=[1, 10, 100], help="batch sizes B")
    ap.add_argument("--profile", action="store_true", help="cProfile the engine tick at B = 10 (top 10 by tottime)")
    args = ap.parse_args()

    scenario = load_scenario_text(SCENARIO)
    p = params_of(scenario)
    print(f"X-task GBF actor/critic: {p.units} units, 2-D, spring κ={p.spring}; "
          f"{args.ticks} ticks per side in {args.repeats} blocks (best block)")
    for B in args.batch:
        w = cross_check(scenario, p, B)
        print(f"cross-check B={B:<4} 10 ticks: max |Δφ| = {w['phi']:.2g}, |Δc| = {w['centres']:.2g}, "
              f"|ΔA| = {w['A']:.2g}, |Δv| = {w['critic w']:.2g}, |Δw| = {w['actor w']:.2g}, "
              f"|Δcredit| = {w['credit']:.2g} (centres moved {w['centres moved']:.2g})")

    print(f"\n{'B':>5}{'engine µs/tick':>16}{'hand µs/tick':>14}{'ratio':>8}")
    lines = []
    for B in args.batch:
        e, h, finite, ratios = time_both(scenario, p, B, args.ticks, args.repeats)
        note = "" if finite else "   (non-finite parameters!)"
        print(f"{B:5d}{e:16.1f}{h:14.1f}{e / h:7.2f}x{note}")
        lines.append(ratio_line(f"gbf_step_B{B}", ratios))
    if args.profile:
        print("\ncProfile of the engine tick, B = 10:")
        profile_engine(scenario, 10, args.ticks)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
