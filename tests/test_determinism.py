"""Same scenario and seed give bit-identical metrics: twice, batched or one by one,
in a pool, and after an interrupt and resume."""

from pathlib import Path

import numpy as np

from animat.dsl import load_scenario, load_scenario_text
from animat.runs import finish, new_run_dir, plan_jobs, run_job, run_scenario

ROOT = Path(__file__).resolve().parents[1]
REPEATED = ROOT / "scenarios" / "ch2_random_walk_repeated.yaml"
# a short, single-cell version of Sutton's repeated presentation with online noise-free updates
SETS = ["runs=6", "schedule.trials=300", "sweep.agent.modules.critic.lam=[0.0, 0.7]",
        "agent.modules.critic.lr=0.05"]


def run(tmp_path: Path, name: str, **kw) -> Path:
    scenario = load_scenario(str(REPEATED), SETS)
    out = new_run_dir(scenario, tmp_path / name)
    source = {"file": str(REPEATED), "text": REPEATED.read_text(), "sets": SETS, "quick": False}
    outcome = run_scenario(scenario, source, out, progress=False, figures=False, **kw)
    assert outcome.status == "complete"
    return out


def csv(path: Path) -> str:
    return (path / "metrics.csv").read_text()


def test_same_seed_twice_is_bit_identical(tmp_path):
    a, b = run(tmp_path, "a", workers=1), run(tmp_path, "b", workers=1)
    assert csv(a) == csv(b)
    assert len(csv(a).splitlines()) > 100


def test_batched_equals_one_by_one_and_pool(tmp_path):
    batched = run(tmp_path, "batched", workers=1)
    sequential = run(tmp_path, "sequential", workers=1, batch=1)
    pooled = run(tmp_path, "pooled", workers=2, batch=2)
    assert csv(batched) == csv(sequential) == csv(pooled)


def test_a_different_seed_gives_different_numbers(tmp_path):
    a = run(tmp_path, "a", workers=1)
    scenario = load_scenario(str(REPEATED), SETS + ["seed=2"])
    out = new_run_dir(scenario, tmp_path / "c")
    run_scenario(scenario, {"file": "", "text": "", "sets": []}, out, workers=1, progress=False, figures=False)
    assert csv(a) != csv(out)


def test_resume_reaches_the_uninterrupted_numbers(tmp_path):
    whole = run(tmp_path, "whole", workers=1)
    scenario = load_scenario(str(REPEATED), SETS)
    out = new_run_dir(scenario, tmp_path / "cut")
    source = {"file": str(REPEATED), "text": REPEATED.read_text(), "sets": SETS, "quick": False}
    jobs = plan_jobs(scenario)
    holder = {"interrupt": False, "sim": None}
    calls = []

    def progress(trials, ticks):  # interrupt the first job part-way through
        calls.append(ticks)
        if sum(calls) > 400:
            holder["sim"].interrupt = True

    assert run_job(scenario.doc, jobs[0], out, progress=progress, holder=holder) == "interrupted"
    partial = finish(scenario, jobs, out, "interrupted", figures=False)
    assert partial.status == "interrupted" and partial.exit_code == 130
    assert 0 < len(csv(out).splitlines()) < len(csv(whole).splitlines())
    state = np.load(out / "checkpoints" / "job-0000.npz")
    assert str(state["meta/status"]) == "interrupted"
    resumed = run_scenario(scenario, source, out, workers=1, progress=False, figures=False)
    assert resumed.status == "complete"
    assert csv(out) == csv(whole)


MAZE = ROOT / "scenarios" / "ch3_maze_optimistic.yaml"
# declared first and reading the critic through prev(), so it is built and steps first: streams
# keyed by creation order would shift every other module's numbers
SPARE = ("    spare: {type: gaussian_actor, inputs: {features: world.onehot, error: prev(critic.td_error)},"
         " sigma: {init: 0.5}}\n")


def test_adding_a_module_changes_no_other_modules_numbers():
    """The stream-key promise (animat/seeds.py): a module's random stream is keyed by its name, so a
    new module that draws random numbers every tick leaves every other module's numbers as they were."""
    from animat.scheduler import Simulation

    def play(extra: str):
        text = MAZE.read_text().replace("agent:\n  modules:\n", "agent:\n  modules:\n" + extra, 1)
        scenario = load_scenario_text(text, str(MAZE), ["runs=3", "schedule.phases.0.trials=15", "figures=[]",
                                                        "record=[{port: actor.action, every: tick}, "
                                                        "{port: critic.value, every: tick}]"])
        sim = Simulation(scenario, np.arange(3))
        assert sim.run()
        return sim, sim.recorder.table(), sim.recorder.probe_arrays()

    base_sim, base, base_probes = play("")
    more_sim, more, more_probes = play(SPARE)
    assert list(more_sim.modules)[0] == "spare" and "spare" not in base_sim.modules
    spare = more_sim.modules["spare"].out["action"]
    assert np.all(np.isfinite(spare)) and np.any(spare != 0.0)  # it did draw
    for col in base:
        np.testing.assert_array_equal(base[col], more[col], err_msg=col)
    for key in base_probes:
        np.testing.assert_array_equal(base_probes[key], more_probes[key], err_msg=key)
    assert len(base_probes["actor.action/value"]) > 100
