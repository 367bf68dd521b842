"""The tick loop: B runs in lock-step through trials and phases.

One tick, for every row (run) that is active in the current phase:

1. The world's outputs hold the observation at time t, the reward r(t) of the
   transition that led there and ``done`` (t is terminal).
2. Modules step in topological order; each first learns from what arrived, then
   acts. ``prev(...)`` buffers are then copied from their sources.
3. Rows whose trial ended (``done``, the world's ``truncated`` if it has one, or
   ``max_steps`` transitions) get
   ``end_trial`` (per-trial updates), their metrics are recorded, stop criteria
   are judged; rows that go on are reset (world first, then modules) and sit out
   this tick's transition, so the next tick shows them the trial's first state.
4. The world advances the remaining rows by one transition (the world is the
   delay that closes the sensorimotor loop).

Worked timing for an actor/critic: at tick t+1 the critic computes V(t+1) with
the weights it had at t, forms δ = r(t+1) + γV(t+1) − V(t), updates its weights
with its trace and recomputes V(t+1) with the new weights for the next tick
(thesis 2.3.8); the actor, after the critic in topological order, receives δ,
updates with the eligibility of its action at t, then chooses its action for t+1
with the updated weights. At a terminal tick V(t+1) is 0 and traces are reset
after the update.

Rows that finish a phase early wait (inactive, unchanged) until every row has
finished it; since rows never interact this changes no number. The hot loop does
no validation and builds no dicts: ports are preallocated arrays wired at build.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import SimpleNamespace

import numpy as np

from .dsl.schema import PhaseSpec
from .graph import Ref, parse_ref
from .metrics import Recorder, TrialEnd
from .module import BuildContext, StepContext
from .preload import apply as apply_loaded
from .preload import states
from .row_params import module_rows, with_rows
from .rundir import Checkpoint
from .seeds import RunStreams

GUARD_EVERY = 64  # ticks between two looks for NaN/inf in the output ports


class NonFiniteError(RuntimeError):
    """A port became NaN or inf: the message names the module, port, run and tick."""


@dataclass
class Phase:
    name: str
    trials: int
    max_steps: int
    learn: bool
    deterministic: bool
    world_params: object
    stops: list
    frozen: frozenset = frozenset()  # modules that do not learn in this phase
    commands: dict = field(default_factory=dict)  # world command -> Ref, this phase's own
    skip: frozenset = frozenset()  # modules that do not step in this phase
    streams: str = "run"  # "trial": every random stream restarts at each trial of the phase
    module_params: dict = field(default_factory=dict)  # module -> its params in this phase (the others: its own)


class Simulation:
    """A built scenario for a batch of runs (global run indices ``runs``).

    ``rows``: one dict per row of param path → value, for params the modules take per row
    (:mod:`animat.row_params`); ``runs`` may then repeat (several settings on the same seeds), and the
    records' ``run`` column holds the row's index in the batch instead of its run. ``prune``: modules that
    do not step, end trials or reset in any phase (a sweep cell's unread ones: :mod:`animat.pruning`)."""

    def __init__(self, scenario, runs: np.ndarray, rows: list[dict[str, float]] | None = None,
                 prune: frozenset[str] = frozenset()):
        spec, graph = scenario.spec, scenario.graph
        self.scenario = scenario
        self.runs = np.asarray(runs, dtype=np.int64)
        B = self.B = len(self.runs)
        if rows is not None and len(rows) != B:
            raise ValueError(f"{len(rows)} rows of params for a batch of {B} runs")
        self.labels = self.runs if rows is None else np.arange(B, dtype=np.int64)
        per_module = module_rows(rows) if rows else {}
        seed = spec.seed
        self._base_params: dict = {}  # the params each module has outside the phases that override them
        self.world = scenario.world_cls("world", scenario.world_params)
        self.world.setup(BuildContext(B, seed, self.runs, {}, self.world.dims({}),
                                      RunStreams(seed, self.runs, "world")))
        self.modules = {}
        preload = states(scenario)
        # what sensors may see (docs/architecture.md, "The world contract")
        view = self.world.view() if "view" in self.world.capabilities else None
        for name in graph.order:
            params = scenario.module_params[name]
            if name in per_module:
                params = with_rows(params, per_module[name])
            mod = scenario.module_classes[name](name, params)
            self._base_params[name] = params
            mod.setup(BuildContext(B, seed, self.runs, graph.in_shapes[name], graph.dims[name],
                                   RunStreams(seed, self.runs, f"module:{name}"), view))
            if name in preload:  # load: another run's learned state (animat/preload.py)
                apply_loaded(mod, preload[name], self.runs)
            self.modules[name] = mod
        self._rngs = {"world": self.world.rng, **{n: m.rng for n, m in self.modules.items()}}
        # only modules that override a hook are called for it
        from .module import Module

        self.pruned = frozenset(prune)
        self._resets = [m.reset for n, m in self.modules.items()
                        if type(m).reset is not Module.reset and n not in self.pruned]
        self.ctx = StepContext(True, False, np.zeros(B, bool), np.zeros(B, np.int64), np.zeros(B, np.int64))
        # a module frozen (always, or in some phase) has a context of its own: the same rows and counters,
        # with its learn flag set at each phase start (_sync_contexts)
        self._frozen = {n for n, m in spec.agent.modules.items() if m.frozen}
        sometimes = self._frozen | {n for p in spec.schedule.phases for n in p.frozen}
        self._own_ctx = {n: StepContext(False, False, self.ctx.active, self.ctx.t, self.ctx.trial)
                         for n in self.modules if n in sometimes}
        self._ctx_of = {n: self._own_ctx.get(n, self.ctx) for n in self.modules}
        self._all_end_trial_hooks = [(n, m.end_trial, self._ctx_of[n]) for n, m in self.modules.items()
                                     if type(m).end_trial is not Module.end_trial]
        self._end_trial_hooks = [(hook, c) for _, hook, c in self._all_end_trial_hooks]

        # wiring: every input is the producer's own output array, or a prev() buffer
        self.prev: dict[Ref, np.ndarray] = {}
        self.prev_pairs: list[tuple[np.ndarray, np.ndarray]] = []
        self._steps = []  # (name, step, inputs, context) in topological order
        for name in graph.order:
            x = {port: self.port_array(ref) for port, ref in graph.sources[name].items()}
            self._steps.append((name, self.modules[name].step, x, self._ctx_of[name]))
        self.plan = [(step, x, c) for _, step, x, c in self._steps]
        self._commands = dict(graph.commands)
        self._bind_commands({})

        phases = spec.schedule.phases or [PhaseSpec(name="main", trials=spec.schedule.trials)]
        self.phases = [
            Phase(p.name, p.trials, p.max_steps or spec.schedule.max_steps, p.learn, p.deterministic,
                  (scenario.phase_world_params[i] if spec.schedule.phases else scenario.world_params),
                  list(spec.schedule.stop) + list(p.stop), frozenset(p.frozen),
                  {c: parse_ref(t) for c, t in p.commands.items()}, frozenset(p.skip) | self.pruned, p.streams,
                  self._phase_params(scenario, i, per_module) if spec.schedule.phases else {})
            for i, p in enumerate(phases)
        ]
        self._overridden = sorted({n for ph in self.phases for n in ph.module_params})
        for ph in self.phases:  # a phase's prev() command gets its buffer now: the checkpoint layout is fixed
            for ref in ph.commands.values():
                self.port_array(ref)
        self._ports: dict[str, np.ndarray] = {}
        self.recorder = Recorder(scenario, self.runs, self.port_array_scalar, self.labels)
        self._stop_source = {c.name: c.source for c in scenario.metric_columns()}
        self.phase = 0
        self.in_phase = False
        self.ticks = 0
        z = lambda dtype=np.int64: np.zeros(B, dtype)  # noqa: E731
        self.trial_in_phase, self.steps, self.ret = z(), z(), z(np.float64)
        self.truncated = z(bool)
        self.events = {e: z() for e in self.world.events}
        self.streaks = [z() for _ in range(max((len(p.stops) for p in self.phases), default=0))]
        # scratch for a trial end, over the ended rows (the recorder copies what it keeps)
        self._end_buf = {c: z(dtype) for c, dtype in (("rows", np.int64), ("truncated", bool), ("trial", np.int64),
                                                       ("run", np.int64), ("steps", np.int64), ("ret", np.float64),
                                                       ("done_in_phase", np.int64), ("finished", bool))}
        self._compiled = None
        self.interrupt = False
        self.progress = None  # callable(trials_done_delta, ticks_delta) or None
        self.failure: str | None = None  # why the run stopped: a port became NaN or inf
        self._guarded = [(cname, port, arr) for cname, comp in {"world": self.world, **self.modules}.items()
                         for port, arr in comp.out.items()
                         if arr.dtype.kind in "fc" and getattr(getattr(comp, "outputs", {}).get(port), "finite", True)]

    @staticmethod
    def _phase_params(scenario, i: int, per_module: dict) -> dict:
        """Phase ``i``'s module param overrides, with this batch's per-row values where a module has them."""
        own = scenario.phase_module_params[i] if scenario.phase_module_params else {}
        return {n: with_rows(pp, per_module[n]) if n in per_module else pp for n, pp in own.items()}

    def port_array(self, ref: Ref) -> np.ndarray:
        src = self.world.out[ref.port] if ref.module == "world" else self.modules[ref.module].out[ref.port]
        if not ref.delayed:
            return src
        if ref not in self.prev:
            self.prev[ref] = np.zeros_like(src)
            self.prev_pairs.append((self.prev[ref], src))
        return self.prev[ref]

    # ------------------------------------------------------------------ running

    def run(self) -> bool:
        """Run (or continue) every phase; False when interrupted at a tick boundary, or stopped by
        the NaN/inf guard (then ``failure`` says why)."""
        if self.failure is not None:
            return False
        while self.phase < len(self.phases):
            if not self.in_phase:
                self._start_phase()
            if not self._ticks():
                return False
            self.phase += 1
            self.in_phase = False
        return True

    def _start_phase(self) -> None:
        ph = self.phases[self.phase]
        self._configure(ph)
        self._sync_contexts(ph)
        everyone = np.ones(self.B, bool)
        self.ctx.active[:] = True
        self.trial_in_phase[:] = 0
        for s in self.streaks:
            s[:] = 0
        self._reset_rows(everyone)
        self.in_phase = True

    def _configure(self, ph: Phase) -> None:
        """The phase's world params, and its module params (modules read their params at every step)."""
        self.world.configure(ph.world_params)
        for name in self._overridden:
            self.modules[name].params = ph.module_params.get(name, self._base_params[name])

    def _bind_commands(self, own: dict) -> None:
        """The world reads each command from agent.commands' port, or from the phase's own."""
        for cmd, ref in {**self._commands, **own}.items():
            self.world.cmd[cmd] = self.port_array(ref)

    def wrap_steps(self, wrap) -> None:
        """Replace each module's step by ``wrap(i, name, step)`` (i its place in the topological order), in
        every phase (a tracer's hook)."""
        self._steps = [(n, wrap(i, n, step), x, c) for i, (n, step, x, c) in enumerate(self._steps)]
        self.plan = [(step, x, c) for _, step, x, c in self._steps]

    def _sync_contexts(self, ph: Phase) -> None:
        """The phase's flags into the shared context and every frozen module's own, its commands, and the
        modules that step in it."""
        self._bind_commands(ph.commands)
        self.plan = [(step, x, c) for name, step, x, c in self._steps if name not in ph.skip]
        self._end_trial_hooks = [(hook, c) for name, hook, c in self._all_end_trial_hooks if name not in ph.skip]
        self.ctx.learn, self.ctx.deterministic = ph.learn, ph.deterministic
        for name, c in self._own_ctx.items():
            c.learn = ph.learn and name not in self._frozen and name not in ph.frozen
            c.deterministic = ph.deterministic

    def _kernels(self) -> SimpleNamespace:
        """The compiled bookkeeping of ticks and trial ends (numba's import when a run starts, not to validate)."""
        if self._compiled is None:
            from . import scheduler_kernels as k

            self._compiled = SimpleNamespace(**{name: getattr(k, name) for name in (
                "trial_ends", "advancing", "count_transition", "ended_rows", "close_trials", "stop_streak",
                "clear_rows")})
        return self._compiled

    def _reset_rows(self, mask: np.ndarray, idx: np.ndarray | None = None) -> None:
        """Start a trial in the rows of ``mask`` (``idx``: the same rows as indices, when known)."""
        if self.phases[self.phase].streams == "trial":
            for rng in self._rngs.values():
                rng.restart(mask, self.phase, self.trial_in_phase)
        self.world.reset(mask)
        for reset in self._resets:
            reset(mask)
        if idx is None:
            idx = mask.nonzero()[0]
        for buf in self.prev.values():
            buf[idx] = 0
        self._kernels().clear_rows(idx, self.steps, self.ret, self.truncated)
        for c in self.events.values():
            c[idx] = 0

    def _ticks(self) -> bool:
        ph = self.phases[self.phase]
        ctx, world, plan, prev_pairs = self.ctx, self.world, self.plan, self.prev_pairs
        active, steps, ret = ctx.active, self.steps, self.ret
        done, reward = world.out["done"], world.out["reward"]
        events = [(world.out[e], c) for e, c in self.events.items()]
        tick_records = self.recorder.tick_records
        max_steps, learn = ph.max_steps, ph.learn
        progress, ticks0 = self.progress, self.ticks
        ended, advance = np.zeros(self.B, bool), np.zeros(self.B, bool)
        cut = world.out.get("truncated", np.zeros(self.B, bool))  # a world's own time limit (Gymnasium's)
        k = self._kernels()
        check_at = self.ticks + GUARD_EVERY
        while np.count_nonzero(active):  # count_nonzero: a C call, where .any() goes through Python
            for step, x, c in plan:
                step(x, c)
            for dst, src in prev_pairs:
                np.copyto(dst, src)
            if tick_records:
                self.recorder.on_tick(self.phase, active, self.trial_in_phase, steps)
            if k.trial_ends(steps, max_steps, done, cut, active, ended):
                self._end_trials(ended, ph)
            k.advancing(active, ended, advance)
            world.step(advance)
            k.count_transition(advance, learn, steps, ctx.t, ret, reward)
            for flag, count in events:
                count += advance & flag
            self.ticks += 1
            if self.ticks >= check_at:
                check_at = self.ticks + GUARD_EVERY
                if not self._finite():
                    return False
            if self.interrupt:
                return False
            if progress is not None and self.ticks - ticks0 >= 200:
                progress(0, self.ticks - ticks0)
                ticks0 = self.ticks
        if progress is not None:
            progress(0, self.ticks - ticks0)
        return self._finite()

    def _finite(self) -> bool:
        """The NaN/inf guard: every float output port (but those declared ``finite=False``) holds
        finite numbers; otherwise ``failure`` says which module, port, run and tick, and the run stops.
        A sum is one pass in C; only a non-finite sum (or an overflow) looks at the elements."""
        for cname, port, arr in self._guarded:
            total = arr.sum()
            if total - total == 0:  # finite (inf - inf and nan - nan are nan)
                continue
            bad = ~np.isfinite(arr.reshape(self.B, -1)).all(axis=1) if arr.ndim else None
            if bad is None or not bad.any():
                continue  # the sum overflowed; every value is finite
            row = int(np.flatnonzero(bad)[0])
            value = arr.reshape(self.B, -1)[row]
            what = "NaN" if np.isnan(value).any() else "inf"
            phase = self.phases[self.phase]
            self.failure = (f"{what} in {cname}.{port} of run {int(self.runs[row])} at tick {self.ticks} (phase "
                            f"{phase.name}, trial {int(self.ctx.trial[row]) + 1}); output ports are checked every "
                            f"{GUARD_EVERY} ticks and at the end of each phase, so it appeared after tick "
                            f"{max(self.ticks - GUARD_EVERY, 0)}")
            return False
        return True

    def _end_trials(self, ended: np.ndarray, ph: Phase) -> None:
        ctx, k, buf = self.ctx, self._kernels(), self._end_buf
        n = k.ended_rows(ended, self.world.out["done"], self.truncated, buf["rows"], buf["truncated"])
        idx, truncated = buf["rows"][:n], buf["truncated"][:n]
        for end_trial, hook_ctx in self._end_trial_hooks:
            end_trial(ended, hook_ctx)
        # the record's columns, then one more trial counted (the record keeps the trial that ended)
        trial, run, steps, ret, done_in_phase, finished = (buf[c][:n] for c in (
            "trial", "run", "steps", "ret", "done_in_phase", "finished"))
        k.close_trials(idx, ph.trials, self.trial_in_phase, ctx.trial, self.labels, self.steps, self.ret, trial,
                       run, steps, ret, done_in_phase, finished)
        self.recorder.on_trial_end(TrialEnd(idx, run, self.phase, trial, steps, ret, truncated,
                                            {e: c[idx] for e, c in self.events.items()}))
        for i, stop in enumerate(ph.stops):
            if stop.metric == "trials":
                v = done_in_phase
            elif stop.metric:
                v = self.recorder.last(self._stop_source[stop.metric])
            else:
                v = self.port_array_scalar(stop.port)[idx]
            below = stop.below is not None
            k.stop_streak(v, below, stop.below if below else stop.above, stop.for_trials, idx, self.streaks[i],
                          finished)
        if self.progress is not None:  # trials skipped by a stop criterion count as done
            skipped = int((ph.trials - done_in_phase)[finished].sum())
            self.progress(n + skipped, 0)
        done_now = np.count_nonzero(finished)
        if not done_now:  # the common case: every ended row goes on to its next trial
            self._reset_rows(ended, idx)
            return
        ctx.active[idx[finished]] = False
        if done_now < n:
            rows = idx[~finished]
            cont = np.zeros(self.B, bool)
            cont[rows] = True
            self._reset_rows(cont, rows)

    def port_array_scalar(self, text: str) -> np.ndarray:
        """The output array ``"module.port"`` names (ports are allocated once, at build: kept by name)."""
        arr = self._ports.get(text)
        if arr is None:
            mod, _, port = text.partition(".")
            arr = self._ports[text] = (self.world.out if mod == "world" else self.modules[mod].out)[port]
        return arr

    def trials_left(self) -> int:
        """An upper bound on the trials still to run (for progress bars)."""
        left = sum(p.trials for p in self.phases[self.phase:]) * self.B
        if self.in_phase:
            left -= int(self.trial_in_phase.sum())
        return left

    # ------------------------------------------------------------------ checkpoints

    def state_dict(self) -> Checkpoint:
        """Everything needed to continue exactly: components, streams, buffers, counters, records."""
        ck = Checkpoint()
        comps = {"world": self.world, **self.modules}
        for cname, comp in comps.items():
            ck.put_component(cname, "state", comp.state_dict())
            ck.put_component(cname, "out", comp.out, copy=True)
            ck.put_component(cname, "rng", self._rngs[cname].state_dict())
        for i, buf in enumerate(self.prev.values()):
            ck.put("prev", i, buf.copy())
        for k in ("trial_in_phase", "steps", "ret", "truncated"):
            ck.put("sched", k, getattr(self, k).copy())
        ck.put("sched", "active", self.ctx.active.copy())
        ck.put("sched", "t", self.ctx.t.copy())
        ck.put("sched", "trial", self.ctx.trial.copy())
        ck.put("sched", "counters", np.array([self.phase, int(self.in_phase), self.ticks]))
        for e, c in self.events.items():
            ck.put("events", e, c.copy())
        for i, s in enumerate(self.streaks):
            ck.put("streak", i, s.copy())
        for k, v in self.recorder.state_dict().items():
            ck.put("rec", k, v)
        return ck

    def load_state_dict(self, ck: Checkpoint | dict[str, np.ndarray]) -> None:
        if not isinstance(ck, Checkpoint):
            ck = Checkpoint(ck)
        phase, in_phase, _ = (int(v) for v in ck.item("sched", "counters"))
        if in_phase:  # the phase's world params first, so that loaded state is not reset by them
            ph = self.phases[phase]
            self._configure(ph)
            self._sync_contexts(ph)
        self.load_components(ck)
        for cname in ("world", *self.modules):
            self._rngs[cname].load_state_dict(ck.component(cname, "rng"))
        for k in ("trial_in_phase", "steps", "ret", "truncated"):
            getattr(self, k)[...] = ck.item("sched", k)
        self.ctx.active[...] = ck.item("sched", "active")
        self.ctx.t[...], self.ctx.trial[...] = ck.item("sched", "t"), ck.item("sched", "trial")
        self.phase, in_phase, self.ticks = (int(v) for v in ck.item("sched", "counters"))
        self.in_phase = bool(in_phase)
        for e, c in self.events.items():
            c[...] = ck.item("events", e)
        for i, s in enumerate(self.streaks):
            s[...] = ck.item("streak", i)
        self.recorder.load_state_dict(ck.group("rec"))

    def load_components(self, ck: Checkpoint, partial: bool = False) -> None:
        """Components' state and outputs and the ``prev()`` buffers from ``ck`` (``partial``: those it has)."""
        comps = {"world": self.world, **self.modules}
        for cname, comp in comps.items():
            comp.load_state_dict(ck.component(cname, "state"))
            for k, v in comp.out.items():
                if not partial or ck.has(cname, "out", k):
                    v[...] = ck.get(cname, "out", k)
        for i, buf in enumerate(self.prev.values()):
            if not partial or ck.has_item("prev", i):
                buf[...] = ck.item("prev", i)
