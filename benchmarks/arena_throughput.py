"""Arena throughput: agent ticks per second with a 16-ray range finder, batched over 8 runs.

The workload is the chapter-6 local-navigation agent (scenarios/ch6_local_navigation.yaml)
with its sensor widened to 16 rays over 180° and its CMAC hashed (16 depths, 8 tilings of 3
tiles, a table of 4096): eyes → CMAC → TD(λ) critic + Gaussian actor (Williams 1992) →
unicycle, under the escape reflex and a priority arbiter, in a 5 m arena with 7 random
obstacles, learning on. One "agent tick" is one row (run) advancing one tick, so B rows in
lock-step give B agent ticks per scheduler tick.

It compares the batched engine (B = 8 in one Simulation) with raw pymunk doing the same work
(:func:`raw_pymunk`: the same 8 layouts, one space per run rebuilt every trial, and per agent tick
the same ray queries and pymunk steps, with nothing else around them), in CPU seconds per agent
tick over ``--repeats`` alternating repeats, ending with a ``RATIO`` line. It also prints (with
``--one-at-a-time``) 8 Simulations of B = 1 in turn, and the share of the run's time spent inside pymunk
(``Space.step``, ``Space.segment_query_first`` and the shape/point queries), measured by timing
wrappers around those calls (their own cost, about 0.2 µs a call, is counted as pymunk's).

Prints numbers; never fails on a slow machine.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
import pymunk
from ratios import cpu, ratio_line

from animat.dsl import load_scenario
from animat.scheduler import Simulation

SCENARIO = Path(__file__).resolve().parent.parent / "scenarios" / "ch6_local_navigation.yaml"
FILTER = pymunk.ShapeFilter(group=1)  # the robot's shapes are skipped by the queries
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
                t0 = cpu()
                try:
                    return _fn(*a, **k)
                finally:
                    clock.seconds += cpu() - t0
                    clock.calls += 1
            setattr(pymunk.Space, name, timed)
        return self

    def __exit__(self, *exc):
        for name, fn in self._orig.items():
            setattr(pymunk.Space, name, fn)
        return False


def timed_run(scenario, runs: np.ndarray, clock: PymunkClock | None = None) -> tuple[float, int, Simulation]:
    """CPU seconds and scheduler ticks of one Simulation's run (build excluded)."""
    sim = Simulation(scenario, runs)
    t0 = cpu()
    if clock is None:
        sim.run()
    else:
        with clock:
            sim.run()
    return cpu() - t0, sim.ticks, sim


def static_copy(space: pymunk.Space) -> list[tuple]:
    """The static shapes of an engine row's space as plain data: ('segment', a, b, r), ('circle', r, offset)
    or ('poly', vertices)."""
    out = []
    for sh in space.static_body.shapes:
        if isinstance(sh, pymunk.Segment):
            out.append(("segment", tuple(sh.a), tuple(sh.b), sh.radius))
        elif isinstance(sh, pymunk.Circle):
            out.append(("circle", sh.radius, tuple(sh.offset)))
        else:
            out.append(("poly", [tuple(v) for v in sh.get_vertices()]))
    return out


def raw_space(statics: list[tuple], radius: float, pose: np.ndarray) -> tuple[pymunk.Space, pymunk.Body]:
    """A pymunk space of the same static shapes and a circular robot at ``pose``, written directly."""
    space = pymunk.Space()
    body = pymunk.Body(1.0, pymunk.moment_for_circle(1.0, 0.0, radius))
    body.position, body.angle = (float(pose[0]), float(pose[1])), float(pose[2])
    robot = pymunk.Circle(body, radius)
    robot.filter = FILTER
    shapes = []
    for kind, *args in statics:
        if kind == "segment":
            shapes.append(pymunk.Segment(space.static_body, *args))
        elif kind == "circle":
            shapes.append(pymunk.Circle(space.static_body, args[0], args[1]))
        else:
            shapes.append(pymunk.Poly(space.static_body, args[0]))
    space.add(*shapes, body, robot)
    return space, body


def raw_pymunk(sim: Simulation, trials: int, steps: int) -> tuple[float, int]:
    """The same spaces, ray queries and steps as the engine, in raw pymunk: per run, a space with the
    run's layout rebuilt every trial; per agent tick the range finder's ray queries from the robot's
    centre, then ``substeps`` steps with the velocity set each substep. The robot drives at 0.4 m/s
    turning 0.5 rad/s (no learning, no reflex). CPU seconds and agent ticks."""
    p = sim.world.params
    eyes = sim.modules["eyes"]
    angles, R = [float(a) for a in eyes._angles], eyes.params.range
    sub, n_sub, radius = p.dt / p.substeps, p.substeps, p.robot.radius
    statics = [static_copy(r.space) for r in sim.world.rows]
    poses = sim.world.s.copy()
    read = np.zeros((sim.B, len(angles)))
    v, w = 0.4, 0.5
    t0 = cpu()
    for _ in range(trials):
        rows = [raw_space(statics[b], radius, poses[b]) for b in range(sim.B)]
        for _ in range(steps):
            for b, (space, body) in enumerate(rows):
                x0, y0 = body.position
                a0 = body.angle
                for j, a in enumerate(angles):
                    hit = space.segment_query_first((x0, y0), (x0 + R * math.cos(a0 + a), y0 + R * math.sin(a0 + a)),
                                                    0.0, FILTER)
                    read[b, j] = R if hit is None else R * hit.alpha
                for _ in range(n_sub):
                    a = body.angle
                    body.velocity = (v * math.cos(a), v * math.sin(a))
                    body.angular_velocity = w
                    space.step(sub)
    return cpu() - t0, trials * steps * sim.B


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=4, help="trials per run (default 4)")
    ap.add_argument("--steps", type=int, default=300, help="ticks per trial (default 300)")
    ap.add_argument("--rays", type=int, default=16, help="range-finder rays (default 16)")
    ap.add_argument("--repeats", type=int, default=3, help="timed repeats of engine and raw pymunk (default 3)")
    ap.add_argument("--one-at-a-time", action="store_true", help="also time 8 one-run Simulations in turn")
    a = ap.parse_args()
    scenario = load(a.trials, a.steps, a.rays)
    B = 8
    runs = np.arange(B)

    # untimed warm-up: numba's first call in a process (loading the cached ray caster and CMAC hash) costs
    # about a second, once per process
    timed_run(load(1, 5, a.rays), runs)
    ratios, plain, raw = [], np.inf, np.inf
    for _ in range(a.repeats):
        e, ticks, sim = timed_run(scenario, runs)
        h, raw_ticks = raw_pymunk(sim, a.trials, a.steps)
        ratios.append((e / (ticks * B)) / (h / raw_ticks))
        plain, raw = min(plain, e), min(raw, h)
    clock = PymunkClock()
    wrapped, _, _ = timed_run(scenario, runs, clock)
    agent_ticks = ticks * B
    print(f"arena throughput: {a.rays} rays, {B} runs, {a.trials} trials x {a.steps} ticks, learning on; "
          f"CPU seconds, best of {a.repeats}")
    print(f"{'':28s}{'seconds':>10s}{'agent ticks':>14s}{'µs/agent tick':>16s}{'agent ticks/s':>15s}")
    print(f"{'batched (B = 8)':28s}{plain:10.3f}{agent_ticks:14d}{1e6 * plain / agent_ticks:16.1f}"
          f"{agent_ticks / plain:15.0f}")
    print(f"{'raw pymunk (same queries)':28s}{raw:10.3f}{raw_ticks:14d}{1e6 * raw / raw_ticks:16.1f}"
          f"{raw_ticks / raw:15.0f}")
    if a.one_at_a_time:
        seq = 0.0
        seq_ticks = 0
        for r in runs:
            s_, t, one = timed_run(scenario, np.array([r]))
            seq += s_
            seq_ticks += t
            if not np.array_equal(one.world.out["pose"][0], sim.world.out["pose"][r]):
                print(f"warning: run {r} alone ended at a different pose than in the batch")
        print(f"{'one run at a time (8 x 1)':28s}{seq:10.3f}{seq_ticks:14d}{1e6 * seq / seq_ticks:16.1f}"
              f"{seq_ticks / seq:15.0f}")
        print(f"batched vs one at a time: {seq / plain:.2f}x")
    print(f"pymunk share of the batched run: {100 * clock.seconds / wrapped:.0f}% "
          f"({clock.calls} calls, {1e6 * clock.seconds / clock.calls:.2f} µs a call, timed run {wrapped:.3f} s)")
    print(ratio_line(f"arena_{a.rays}rays_vs_pymunk", ratios))


if __name__ == "__main__":
    main()
