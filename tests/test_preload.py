"""``load:`` starts a module from another run's learned state; ``frozen:`` keeps it from learning."""

import textwrap

import numpy as np
import pytest

from animat.dsl import ScenarioError
from animat.dsl.validate import load_scenario_text
from animat.preload import check
from animat.rundir import Checkpoint, RunDir
from animat.runs import new_run_dir, run_scenario

TRAIN = textwrap.dedent("""\
    name: train
    seed: 5
    runs: 3
    world: {type: random_walk, states: STATES}
    agent:
      modules:
        code: {type: onehot, inputs: {index: world.state}, size: STATES}
        critic: {type: td_critic, inputs: {features: code.out, reward: world.reward, done: world.done}, lam: 0.5,
                 lr: 0.1LOAD}
    schedule: {trials: TRIALS}
    """)


def scenario(tmp_path, states=5, trials=30, load="", name="train", runs=3):
    text = (TRAIN.replace("STATES", str(states)).replace("TRIALS", str(trials)).replace("LOAD", load)
            .replace("name: train", f"name: {name}").replace("runs: 3", f"runs: {runs}"))
    sc = load_scenario_text(text, str(tmp_path / f"{name}.yaml"))
    check(sc)  # as the CLI does after validation: the load: sources read, their shapes checked
    return sc, text


def run(tmp_path, sc, text):
    out = new_run_dir(sc, tmp_path / "runs")
    run_scenario(sc, {"file": str(tmp_path / "x.yaml"), "text": text}, out, workers=1, progress=False, figures=False)
    return out


def final_w(out) -> np.ndarray:
    rd = RunDir(out)
    ck = Checkpoint.load(rd.checkpoints()[0])
    return ck.component("critic", "state")["w"]


def test_a_loaded_module_starts_where_the_source_ended_and_frozen_it_stays_there(tmp_path):
    trained = run(tmp_path, *scenario(tmp_path))
    w = final_w(trained)
    assert np.ptp(w, axis=0).max() > 0  # the three runs learned different weights
    rel = trained.relative_to(tmp_path)
    sc, text = scenario(tmp_path, trials=5, load=f", load: {{run: {rel}}}, frozen: true", name="reuse")
    np.testing.assert_array_equal(sc.preload["critic"]["w"], w)  # run r from the source's run r
    reused = run(tmp_path, sc, text)
    np.testing.assert_array_equal(final_w(reused), w)  # frozen: five trials changed nothing
    sc, text = scenario(tmp_path, trials=5, load=f", load: {{run: {rel}, from_run: 1}}", name="learns")
    np.testing.assert_array_equal(sc.preload["critic"]["w"], np.stack([w[1]] * 3))
    learned = final_w(run(tmp_path, sc, text))
    assert not np.array_equal(learned, sc.preload["critic"]["w"])  # not frozen: it goes on learning


def test_frozen_without_load_keeps_the_initial_weights_and_changes_no_other_number(tmp_path):
    free, text = scenario(tmp_path, trials=10)
    frozen, ftext = scenario(tmp_path, trials=10, load=", frozen: true", name="frozen")
    a, b = run(tmp_path, free, text), run(tmp_path, frozen, ftext)
    assert np.all(final_w(b) == final_w(b)[0, 0])  # every weight still its initial value
    assert not np.array_equal(final_w(a), final_w(b))
    walks = [(RunDir(d).metrics_csv.read_text().splitlines()) for d in (a, b)]
    steps = [[line.split(",")[2] for line in w[1:]] for w in walks]  # the walk itself does not depend on V
    assert steps[0] == steps[1]


def test_a_module_of_another_size_is_refused_at_the_load_key(tmp_path):
    trained = run(tmp_path, *scenario(tmp_path))
    rel = trained.relative_to(tmp_path)
    with pytest.raises(ScenarioError) as info:
        scenario(tmp_path, states=7, load=f", load: {{run: {rel}}}", name="bigger")
    msg = str(info.value)
    assert f"{tmp_path / 'bigger.yaml'}:9:29: agent.modules.critic.load: " in msg
    assert (f"agent.modules.critic.load: critic.w has shape (7,) per run here but (5,) in {tmp_path / rel}: "
            "the two modules are not the same size") in msg


def test_a_missing_module_a_missing_directory_and_too_few_runs_are_located(tmp_path):
    trained = run(tmp_path, *scenario(tmp_path))
    rel = trained.relative_to(tmp_path)
    with pytest.raises(ScenarioError) as info:
        scenario(tmp_path, load=f", load: {{run: {rel}, module: judge}}", name="a")
    assert f"agent.modules.critic.load.module: the run in {tmp_path / rel} has no module 'judge'" in str(info.value)
    with pytest.raises(ScenarioError) as info:
        scenario(tmp_path, load=", load: {run: nowhere}", name="b")
    assert f"agent.modules.critic.load.run: cannot read the run directory {tmp_path / 'nowhere'}" in str(info.value)
    with pytest.raises(ScenarioError) as info:
        scenario(tmp_path, load=f", load: {{run: {rel}}}", name="c", runs=4)
    assert "has 3 run(s), fewer than runs: 4 (run r takes the source's run r)" in str(info.value)


def test_a_phase_can_freeze_some_modules_and_names_are_checked(tmp_path):
    text = TRAIN.replace("STATES", "5").replace("LOAD", "").replace("schedule: {trials: TRIALS}", textwrap.dedent("""\
        schedule:
          phases:
            - {name: still, trials: 10, frozen: [critic]}
            - {name: learns, trials: 1}"""))
    sc = load_scenario_text(text, str(tmp_path / "p.yaml"))
    from animat.scheduler import Simulation

    sim = Simulation(sc, np.arange(3))
    w0 = sim.modules["critic"].w.copy()
    sim.phases = sim.phases[:1]  # the first phase only: the critic must not have learned
    sim.run()
    np.testing.assert_array_equal(sim.modules["critic"].w, w0)
    sim = Simulation(sc, np.arange(3))
    sim.run()
    assert not np.array_equal(sim.modules["critic"].w, w0)  # the second phase learns
    with pytest.raises(ScenarioError) as info:
        load_scenario_text(text.replace("frozen: [critic]", "frozen: [critc]"), str(tmp_path / "q.yaml"))
    assert "schedule.phases[0].frozen[0]: unknown module 'critc'; did you mean 'critic'?" in str(info.value)


ARENA = textwrap.dedent("""\
    name: commands
    runs: 2
    world: {type: arena, size: [6.0, 6.0], start: {pose: [3.0, 3.0, 0.0]}, limit: 20}
    agent:
      modules:
        still: {type: wander, cruise: 0.0, max_turn: 0.0}
        ahead: {type: wander, cruise: 0.4, max_turn: 0.0}
      commands: {drive: still.command}
    schedule:
      max_steps: 20
      phases:
        - {name: drive, trials: 1, commands: {drive: ahead.command}}
        - {name: park, trials: 1}
    metrics:
      - {name: moved, port: world.trial_distance, summary: mean, phase: drive}
      - {name: parked, port: world.trial_distance, summary: mean, phase: park}
    """)


def test_a_phase_can_drive_the_world_from_its_own_commands(tmp_path):
    sc = load_scenario_text(ARENA, str(tmp_path / "c.yaml"))
    out = run(tmp_path, sc, ARENA)
    import json

    metrics = json.loads(RunDir(out).summary_json.read_text())["metrics"]
    assert metrics["moved"]["mean"] == pytest.approx(0.4 * 0.1 * 20, rel=1e-9)  # 20 ticks at 0.4 m/s
    assert metrics["parked"]["mean"] == 0.0
    with pytest.raises(ScenarioError) as info:
        load_scenario_text(ARENA.replace("commands: {drive: ahead.command}", "commands: {drive: ahead.comand}"),
                           str(tmp_path / "d.yaml"))
    assert "schedule.phases[0].commands.drive: unknown port 'ahead.comand'; did you mean 'ahead.command'?" in str(
        info.value)
