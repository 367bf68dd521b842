"""A phase's ``streams: trial`` (each trial's random numbers from (run, phase, trial)) and ``skip:``
(modules that do not step in a phase)."""

import textwrap

import numpy as np
import pytest

from animat.dsl import ScenarioError
from animat.dsl.validate import load_scenario_text
from animat.scheduler import Simulation

WALK = textwrap.dedent("""\
    name: streams
    seed: 3
    runs: 2
    world: {type: arena, size: [6.0, 6.0], start: {clearance: 0.1}, limit: 40}
    agent:
      modules:
        go: {type: wander, cruise: 0.3, max_turn: 2.0, hold: 1}
        odo: {type: odometry}
      commands: {drive: go.command}
    schedule:
      max_steps: MAX
      phases:
        - {name: first, trials: 2, max_steps: FIRST}
        - {name: test, trials: 2STREAMS}
    metrics:
      - {name: distance, port: world.trial_distance}
    """)


def distances(max_first: int, streams: str, runs=(0, 1)) -> np.ndarray:
    """Each test trial's distance, by run and trial (the wander's draws decide it)."""
    text = (WALK.replace("MAX", "40").replace("FIRST", str(max_first))
            .replace("STREAMS", f", streams: {streams}" if streams else ""))
    sim = Simulation(load_scenario_text(text), np.array(runs))
    sim.run()
    t = sim.recorder.table()
    test = t["phase"] == 1
    order = np.lexsort((t["trial"][test], t["run"][test]))
    return t["distance"][test][order]


def test_with_streams_trial_a_test_trial_does_not_depend_on_how_long_earlier_trials_were():
    # the first phase's trials last 10 or 20 ticks: the wander's stream is at another place after it
    a, b = distances(10, "trial"), distances(20, "trial")
    np.testing.assert_array_equal(a, b)
    c, d = distances(10, ""), distances(20, "")
    assert not np.array_equal(c, d)  # the default (run) streams run on through the phases


def test_streams_trial_is_the_same_batched_or_alone():
    both, alone = distances(10, "trial"), distances(10, "trial", runs=(1,))
    np.testing.assert_array_equal(both[2:], alone)


SKIP = textwrap.dedent("""\
    name: skip
    runs: 2
    world: {type: arena, size: [6.0, 6.0], start: {pose: [3.0, 3.0, 0.0]}, limit: 20}
    agent:
      modules:
        go: {type: wander, cruise: 0.4, max_turn: 0.0}
        odo: {type: odometry, origin: zero}
        clock: {type: timer, ticks: 5}
      commands: {drive: go.command}
    schedule:
      max_steps: 20
      phases:
        - {name: quiet, trials: 1, skip: SKIPPED}
        - {name: busy, trials: 1}
    """)


def test_a_skipped_module_does_not_step_in_that_phase_and_steps_in_the_next():
    sc = load_scenario_text(SKIP.replace("SKIPPED", "[odo, clock]"))
    sim = Simulation(sc, np.arange(2))
    sim.phases = sim.phases[:1]
    sim.run()
    assert np.all(sim.modules["clock"].out["tick"] == 0)  # never stepped
    assert np.all(sim.modules["odo"].out["pose"] == 0.0)
    sim = Simulation(sc, np.arange(2))
    sim.run()
    assert np.all(sim.modules["clock"].out["tick"] == 20)  # the busy phase: 20 transitions, ticks 0 … 20
    assert sim.modules["odo"].out["pose"][0, 0] == pytest.approx(0.4 * 0.1 * 20)


def test_a_module_that_something_stepping_reads_cannot_be_skipped():
    with pytest.raises(ScenarioError) as info:
        load_scenario_text(SKIP.replace("SKIPPED", "[go]"), "s.yaml")
    assert "s.yaml:13:39: schedule.phases[0].skip[0]: 'go' cannot be skipped in phase 'quiet': the world's " \
           "command 'drive' comes from go.command" in str(info.value)
    with pytest.raises(ScenarioError) as info:
        load_scenario_text(SKIP.replace("SKIPPED", "[clok]"), "s.yaml")
    assert "schedule.phases[0].skip[0]: unknown module 'clok'; did you mean 'clock'?" in str(info.value)
    reads = SKIP.replace("SKIPPED", "[clock]").replace(
        "clock: {type: timer, ticks: 5}",
        "clock: {type: timer, ticks: 5}\n    gate: {type: priority, inputs: {cmd_1: go.command, "
        "active_1: clock.before}}")
    with pytest.raises(ScenarioError) as info:
        load_scenario_text(reads, "s.yaml")
    assert "'clock' cannot be skipped in phase 'quiet': gate read its outputs and step (skip them too)" in str(
        info.value)
