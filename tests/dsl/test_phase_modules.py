"""A phase's module param overrides (``schedule.phases[i].modules``, animat/dsl/phase_modules.py) and its
landmark changes: each changes what it says, in the phase that says it, and nothing else."""

import textwrap

import numpy as np
import pytest

from animat.dsl import ScenarioError
from animat.dsl.validate import load_scenario_text
from animat.scheduler import Simulation

TEXT = textwrap.dedent("""\
    name: conditions
    seed: 5
    runs: 2
    world: {type: arena, size: [6.0, 6.0], start: {clearance: 0.1},
            landmarks: [{id: 0, at: [1.0, 1.0]}, {id: 1, at: [5.0, 1.0]}, {id: 2, at: [3.0, 5.0]}]}
    agent:
      modules:
        go: {type: wander, cruise: 0.3, max_turn: 2.0, hold: 1}
        north: {type: compass}
        eyes: {type: landmark_sensor, slots: 3, range: 20.0}
      commands: {drive: go.command}
    schedule:
      max_steps: 10
      phases:
        - {name: before, trials: 1}
        - {name: noisy, trials: 1OVERRIDE}
        - {name: after, trials: 1}
    record:
      - {port: north.heading, every: tick}
      - {port: world.pose, every: tick}
      - {port: eyes.xy, every: tick}
      - {port: eyes.ids, every: tick}
    metrics:
      - {name: distance, port: world.trial_distance}
    """)


def run(override: str = "") -> tuple[Simulation, dict]:
    sim = Simulation(load_scenario_text(TEXT.replace("OVERRIDE", override)), np.array([0, 1]))
    sim.run()
    arrays = sim.recorder.probe_arrays()
    return sim, {p: {k: arrays[f"{p}/{k}"] for k in ("phase", "value")}
                 for p in ("north.heading", "world.pose", "eyes.xy", "eyes.ids")}


def by_phase(rec: dict, port: str, phase: int) -> np.ndarray:
    r = rec[port]
    return r["value"][r["phase"] == phase]


def test_a_phase_sets_a_module_param_for_that_phase_only():
    _, rec = run(", modules: {north: {noise: 0.5}}")
    for phase, noisy in ((0, False), (1, True), (2, False)):
        heading = by_phase(rec, "north.heading", phase)
        true = by_phase(rec, "world.pose", phase)[:, 2]
        assert np.array_equal(heading, true) != noisy, phase
    _, plain = run()
    for port in ("world.pose", "eyes.xy"):  # the compass's noise changed nothing else
        np.testing.assert_array_equal(by_phase(rec, port, 1), by_phase(plain, port, 1))


def test_moving_a_named_landmark_in_a_phase_moves_only_it_from_that_phase_on():
    sim, rec = run(", world: {landmark_changes: [{ids: [1], move: 2.0}]}")
    _, plain = run()
    w = sim.world
    assert w.params.landmark_changes == []  # the last phase is back to the scenario's world
    for phase in (0, 2):
        np.testing.assert_array_equal(by_phase(rec, "eyes.xy", phase), by_phase(plain, "eyes.xy", phase))
    seen = {name: by_id(by_phase(r, "eyes.ids", 1), by_phase(r, "eyes.xy", 1)) for name, r in (("moved", rec),
                                                                                                  ("plain", plain))}
    for i in (0, 2):
        np.testing.assert_array_equal(seen["moved"][i], seen["plain"][i])
    np.testing.assert_allclose(np.hypot(*(seen["moved"][1] - seen["plain"][1]).T), 2.0, rtol=1e-9)


def by_id(ids: np.ndarray, xy: np.ndarray) -> dict[int, np.ndarray]:
    """Each landmark's egocentric position per tick (the slots are ordered by distance)."""
    return {i: np.array([row_xy[row_ids == i][0] for row_ids, row_xy in zip(ids, xy, strict=True)])
            for i in (0, 1, 2)}


@pytest.mark.parametrize("override, message", [
    (", modules: {nort: {noise: 0.5}}",
     "schedule.phases[1].modules.nort: unknown module 'nort'; did you mean 'north'?"),
    (", modules: {north: {noise: -1}}", "schedule.phases[1].modules.north.noise: "),
    (", modules: {north: {inputs: {}}}", "schedule.phases[1].modules.north.inputs: a phase overrides params only; "
                                         "'inputs' is the same in every phase"),
    (", modules: {eyes: {slots: 2}}", "schedule.phases[1].modules.eyes: a phase may not change eyes's port shapes"),
])
def test_bad_overrides_are_located(override, message):
    with pytest.raises(ScenarioError) as exc:
        load_scenario_text(TEXT.replace("OVERRIDE", override))
    assert message in str(exc.value), str(exc.value)
