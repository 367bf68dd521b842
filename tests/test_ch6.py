"""Chapter 6: adaptive local navigation in the pymunk arena (Prescott & Mayhew 1992).

The fast scenario in the default suite (its expect:, its figures, a replay of one recorded
trial), determinism of the whole scenario batched and one run at a time, resume after an
interrupt, the viewer's message without pygame; the full ten-seed scenarios (steering only, and
speed and steering) under slow."""

import json
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from animat.cli.main import app
from animat.dsl import ScenarioError, load_scenario, load_scenario_text
from animat.runs import finish, new_run_dir, plan_jobs, run_job, run_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
FAST = SCENARIOS / "ch6_local_navigation_fast.yaml"
runner = CliRunner()


def _run(path: Path, out: Path, sets=None, **kw):
    scenario = load_scenario(str(path), sets or [])
    run_dir = new_run_dir(scenario, out)
    source = {"file": str(path), "text": path.read_text(), "sets": sets or [], "quick": False}
    return run_dir, run_scenario(scenario, source, run_dir, progress=False, **kw)


@pytest.fixture(scope="module")
def fast_run(tmp_path_factory):
    return _run(FAST, tmp_path_factory.mktemp("ch6"), workers=1, figures=True)


def test_fast_scenario_learns_and_beats_the_reflex_and_random_steering(fast_run):
    run_dir, outcome = fast_run
    assert outcome.status == "complete"
    verdicts = outcome.summary["expect"]
    assert len(verdicts) == 5 and all(e["pass"] for e in verdicts), verdicts
    learned = outcome.summary["cells"][0]
    assert learned["params"] == {"agent.commands.drive": "learned.command"}
    m = learned["metrics"]
    assert m["cpm_last"]["mean"] < m["cpm_first"]["mean"]
    assert m["speed"]["mean"] > 0.0 and m["distance"]["mean"] > 1.0


def test_replay_reports_its_progress_frame_by_frame(fast_run, tmp_path):
    from animat.plots.arena import replay
    from animat.runs import load_npz, resume_source

    run_dir, _ = fast_run
    scenario = load_scenario_text(resume_source(run_dir)["text"], str(FAST))
    calls = []
    frames = replay(scenario, load_npz(run_dir / "probes.npz"), tmp_path / "t.gif", 49, every=30,
                    progress=lambda i, n: calls.append((i, n)))
    assert frames == 11 and calls == [(i, 11) for i in range(11)]


def test_fast_scenario_draws_its_figures_and_replays_a_trial(fast_run, tmp_path):
    run_dir, outcome = fast_run
    figs = set(outcome.summary["figures"])
    assert {"collisions-per-metre.png", "trajectories-train.png", "trajectories-test.png", "steering.png"} <= figs
    gif = tmp_path / "trial.gif"
    res = runner.invoke(app, ["replay", str(run_dir), "--trial", "50", "--every", "10", "-o", str(gif)])
    assert res.exit_code == 0, res.output
    assert "31 frames" in res.output  # every 10th of the first pose and 300 transitions
    assert gif.read_bytes()[:6] in (b"GIF89a", b"GIF87a")
    res = runner.invoke(app, ["replay", str(run_dir), "--trial", "2", "-o", str(gif)])
    assert res.exit_code == 2
    assert "trial 2 of run 0 (phase the first) has no recorded world.pose" in res.output
    assert "trials of run 0 (phase the first) with a recorded world.pose: 1, 50 (--trial is 1-based)" in res.output
    res = runner.invoke(app, ["replay", str(run_dir), "--run", "1", "-o", str(gif)])
    assert res.exit_code == 2 and "no trial of run 1 (phase the first) has one; runs recorded: 0" in res.output
    res = runner.invoke(app, ["replay", str(run_dir), "--phase", "tset", "-o", str(gif)])
    assert res.exit_code == 2 and "--phase: unknown phase 'tset' (phases: train, test)" in res.output


TINY = ["runs=2", "schedule.phases.0.trials=3", "schedule.phases.1.trials=2", "schedule.max_steps=40",
        "sweep.agent.commands.drive=[learned.command]"]


def test_the_scenario_is_bit_identical_batched_and_one_run_at_a_time(tmp_path):
    a, _ = _run(FAST, tmp_path / "a", TINY, workers=1, figures=False)
    b, _ = _run(FAST, tmp_path / "b", TINY, workers=1, batch=1, figures=False)
    assert (a / "metrics.csv").read_text() == (b / "metrics.csv").read_text()
    assert len((a / "metrics.csv").read_text().splitlines()) == 1 + 2 * 5


def test_an_interrupted_run_resumes_to_the_same_numbers(tmp_path):
    sets = ["runs=2", "schedule.phases.0.trials=6", "schedule.phases.1.trials=2", "schedule.max_steps=150",
            "sweep.agent.commands.drive=[learned.command]", "figures=[]"]
    whole, _ = _run(FAST, tmp_path / "whole", sets, workers=1, figures=False)
    scenario = load_scenario(str(FAST), sets)
    out = new_run_dir(scenario, tmp_path / "cut")
    jobs = plan_jobs(scenario)
    holder = {"interrupt": False, "sim": None}
    ticks = []

    def progress(trials, n):  # interrupt in the middle of the fifth trial (the spaces are rebuilt on resume)
        ticks.append(n)
        if sum(ticks) > 700:
            holder["sim"].interrupt = True

    assert run_job(scenario.doc, jobs[0], out, progress=progress, holder=holder) == "interrupted"
    finish(scenario, jobs, out, "interrupted", figures=False)
    assert 1 < len((out / "metrics.csv").read_text().splitlines()) < 1 + 2 * 8
    source = {"file": str(FAST), "text": FAST.read_text(), "sets": sets, "quick": False}
    resumed = run_scenario(scenario, source, out, workers=1, progress=False, figures=False)
    assert resumed.status == "complete"
    assert (out / "metrics.csv").read_text() == (whole / "metrics.csv").read_text()


def test_view_without_pygame_says_what_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "pygame", None)  # import pygame raises ImportError
    res = runner.invoke(app, ["run", str(FAST), "--view"])
    assert res.exit_code == 2
    assert "animat run --view needs pygame (the 'view' extra): pip install 'animat[view]'" in res.output


def test_a_trajectories_figure_needs_an_arena():
    text = """\
name: t
world: {type: random_walk, states: 5}
agent:
  modules:
    code: {type: onehot, inputs: {index: world.state}, size: 5}
record: [{port: world.state, every: tick}]
figures:
  - {kind: trajectories, points: world.state}
"""
    with pytest.raises(ScenarioError) as err:
        load_scenario_text(text, "t.yaml")
    assert ("t.yaml:8:5: figures[0]: a trajectories figure needs a world with the capability 'trajectories' "
            "(random_walk has none)") in str(err.value)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["ch6_local_navigation.yaml", "ch6_local_navigation_speed.yaml"])
def test_full_local_navigation(tmp_path, name):
    run_dir, outcome = _run(SCENARIOS / name, tmp_path, workers=1, figures=True)
    assert outcome.status == "complete"
    summary = json.loads((run_dir / "summary.json").read_text())
    assert all(e["pass"] for e in summary["expect"]), summary["expect"]
