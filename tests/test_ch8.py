"""Chapters 7–8: way-finding in the arena (Prescott & Mayhew 1993). Short versions of the scenarios in
the default suite — exact recall without noise, error growing with noise, the whole scenario the same
batched and one run at a time, resume after an interrupt with growing memory — and the full
reproductions (10 runs × 200 viewpoints, every expect:) under slow."""

import json
from pathlib import Path

import numpy as np
import pytest

from animat.dsl import load_scenario
from animat.runs import finish, new_run_dir, plan_jobs, run_job, run_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
FRAMES = SCENARIOS / "ch8_landmark_frames.yaml"
SHORT = ["runs=2", "schedule.phases.2.trials=40", "sweep.agent.modules.eyes.noise_distance=[0.0, 0.05]", "expect=[]"]


def _run(path: Path, out: Path, sets, **kw):
    scenario = load_scenario(str(path), sets)
    run_dir = new_run_dir(scenario, out)
    source = {"file": str(path), "text": path.read_text(), "sets": sets, "quick": False}
    return run_dir, run_scenario(scenario, source, run_dir, progress=False, figures=False, **kw)


def _cells(outcome) -> dict[float, dict]:
    return {c["params"]["agent.modules.eyes.noise_distance"]: c["metrics"] for c in outcome.summary["cells"]}


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    return _run(FRAMES, tmp_path_factory.mktemp("ch8"), SHORT, workers=1)


def test_without_noise_the_goal_is_located_exactly_and_noise_costs_accuracy(short_run):
    _, outcome = short_run
    assert outcome.status == "complete"
    cells = _cells(outcome)
    exact, noisy = cells[0.0], cells[0.05]
    assert max(exact["max_error"]["values"]) < 1e-6  # every located query, every chain length
    # measured on these 2 runs × 40 viewpoints: located 0.89, chains up to 10–11, mean error 0.84 m at 5 %
    assert exact["located_fraction"]["mean"] >= 0.8 and exact["longest_chain"]["mean"] >= 4
    assert 0.05 < noisy["location_error"]["mean"] < 3.0  # metres: noise now costs accuracy
    assert noisy["located_fraction"]["mean"] >= 0.8
    # memory grows with landmarks: at most 12 β-units for each of 40 landmarks and the goal
    assert 40 <= exact["units"]["mean"] <= 12 * 41 and exact["landmark_units"]["mean"] <= 40


TINY = ["runs=2", "schedule.phases.0.trials=60", "schedule.phases.2.trials=10",
        "sweep.agent.modules.eyes.noise_distance=[0.05]", "expect=[]"]


def test_the_scenario_is_bit_identical_batched_and_one_run_at_a_time(tmp_path):
    a, _ = _run(FRAMES, tmp_path / "a", TINY + ["agent.modules.frames.choose=random"], workers=1)
    b, _ = _run(FRAMES, tmp_path / "b", TINY + ["agent.modules.frames.choose=random"], workers=1, batch=1)
    assert (a / "metrics.csv").read_text() == (b / "metrics.csv").read_text()
    assert len((a / "metrics.csv").read_text().splitlines()) == 1 + 2 * 75


def test_an_interrupted_run_resumes_to_the_same_numbers_with_its_memory(tmp_path):
    whole, _ = _run(FRAMES, tmp_path / "whole", TINY, workers=1)
    scenario = load_scenario(str(FRAMES), TINY)
    out = new_run_dir(scenario, tmp_path / "cut")
    jobs = plan_jobs(scenario)
    holder = {"interrupt": False, "sim": None}
    ticks = []

    def progress(trials, n):  # interrupt during the tour, with part of the network learned
        ticks.append(n)
        if sum(ticks) > 60:
            holder["sim"].interrupt = True

    assert run_job(scenario.doc, jobs[0], out, progress=progress, holder=holder) == "interrupted"
    finish(scenario, jobs, out, "interrupted", figures=False)
    assert 1 < len((out / "metrics.csv").read_text().splitlines()) < 1 + 2 * 75
    source = {"file": str(FRAMES), "text": FRAMES.read_text(), "sets": TINY, "quick": False}
    resumed = run_scenario(scenario, source, out, workers=1, progress=False, figures=False)
    assert resumed.status == "complete"
    assert (out / "metrics.csv").read_text() == (whole / "metrics.csv").read_text()


HOMING = SCENARIOS / "ch7_homing.yaml"
HOMING_SHORT = ["runs=2", "schedule.trials=3", "expect=[]",
                "sweep={agent.modules.pi.drift: [0.0, 0.03], agent.modules.pi.noise_turn: [0.0]}"]


def test_homing_brings_the_robot_back_and_drift_sends_it_astray(tmp_path):
    run_dir, outcome = _run(HOMING, tmp_path, HOMING_SHORT, workers=1)
    assert outcome.status == "complete"
    cells = {c["params"]["agent.modules.pi.drift"]: c["metrics"] for c in outcome.summary["cells"]}
    exact, drifting = cells[0.0], cells[0.03]
    # measured on these 2 runs × 3 excursions: every excursion about 30 m, the robot believes itself home in each;
    # mean error 0.52 m without drift (the collisions'), 5.2 m with 0.03 rad/m; the one excursion without a
    # collision stopped 0.097 m from the nest
    assert min(exact["path_length"]["values"]) > 25.0 and exact["arrived"]["mean"] == 1.0
    assert exact["homing_error"]["mean"] < 1.5 and drifting["homing_error"]["mean"] > 3.0
    rows = (run_dir / "metrics.csv").read_text().splitlines()
    head = rows[0].split(",")
    clean = [float(r.split(",")[head.index("homing_error")]) for r in rows[1:]
             if r.startswith("0,") and float(r.split(",")[head.index("collision")]) == 0.0]
    # without noise, drift or a collision, the robot stops where the integrator says the nest is: within arrive
    assert clean and max(clean) <= 0.1 + 1e-9


def _paired_upper(a: list[float], b: list[float]) -> float:
    """The upper end of a 95 % t-interval on the mean of the paired differences a − b."""
    from animat.metrics import _T95

    d = np.asarray(a) - np.asarray(b)
    return float(d.mean() + _T95[len(d) - 2] * d.std(ddof=1) / np.sqrt(len(d)))  # df = n − 1


@pytest.mark.slow
@pytest.mark.parametrize("name", ["ch8_landmark_frames.yaml", "ch8_frame_choice.yaml", "ch7_topological_routes.yaml",
                                  "ch7_homing.yaml"])
def test_full_wayfinding(tmp_path, name):
    run_dir, outcome = _run(SCENARIOS / name, tmp_path, [], workers=1)
    assert outcome.status == "complete"
    summary = json.loads((run_dir / "summary.json").read_text())
    assert all(e["pass"] for e in summary["expect"]), summary["expect"]
    if name == "ch8_frame_choice.yaml":  # paired by run: same layout, tour and viewpoints
        cells = {c["params"]["agent.modules.frames.choose"]: c["metrics"] for c in summary["cells"]}
        err = {k: v["location_error"]["values"] for k, v in cells.items()}
        assert _paired_upper(err["smallest_beta"], err["random"]) < 0.0


def _range_run(tmp_path, sets):
    return _run(SCENARIOS / "ch8_landmark_frames_range.yaml", tmp_path, sets, workers=1)


@pytest.mark.slow
def test_full_range(tmp_path):
    """ch8_landmark_frames_range.yaml whole (2 cells × 5 runs × 200 queries, about 25 CPU-s): its expect."""
    run_dir, outcome = _range_run(tmp_path, [])
    summary = json.loads((run_dir / "summary.json").read_text())
    assert outcome.status == "complete" and summary["expect"], summary
    assert all(e["pass"] for e in summary["expect"]), summary["expect"]


def test_at_range_goals_beyond_sight_are_located_by_long_chains_and_error_grows_with_the_chain(tmp_path):
    """The range file on 2 runs (its claims are the full file's, a slow test): in each cell the recorded
    queries mostly chain several β-units and their error grows with the chain (no plateau)."""
    from animat.rundir import load_npz

    run_dir, outcome = _range_run(tmp_path, ["runs=2", "expect=[]"])
    assert outcome.status == "complete"
    probes = load_npz(run_dir / "probes.npz")
    for cell in ("cell0", "cell1"):  # levels, best_first
        located = probes[f"{cell}/frames.located/value"].astype(bool).ravel()
        chain = probes[f"{cell}/frames.chain/value"].ravel()[located]
        error = probes[f"{cell}/score.error/value"].ravel()[located]
        assert np.median(chain) >= 3 and (chain == 1).mean() < 0.25  # most estimates chain several β-units
        # bands wide enough for 2 runs (400 queries a cell; best first rarely stops at 2–4 links): ≥ 15 each
        bands = [(chain >= lo) & (chain <= hi) for lo, hi in [(1, 1), (2, 4), (5, 8), (9, 99)]]
        assert min(b.sum() for b in bands) >= 15, (cell, [int(b.sum()) for b in bands])
        medians = [np.median(error[b]) for b in bands]
        assert medians == sorted(medians), (cell, medians)
