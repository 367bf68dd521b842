"""The whole animat (thesis ch. 1 and 8): way-finding over learned local navigation, homing and
way-finding tests on unseen layouts. The fast scenario in the default suite (its expect:, the pairing
of the strategies' tests, the replay of a test); the full reproduction under slow."""

import json
from pathlib import Path

import numpy as np
import pytest

from animat.dsl import load_scenario
from animat.runs import new_run_dir, run_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
FAST = SCENARIOS / "ch8_wayfinding_navigation_fast.yaml"
FULL = SCENARIOS / "ch8_wayfinding_navigation.yaml"


def _run(path: Path, out: Path, sets=(), **kw):
    scenario = load_scenario(str(path), list(sets))
    run_dir = new_run_dir(scenario, out)
    source = {"file": str(path), "text": path.read_text(), "sets": list(sets), "quick": False}
    return scenario, run_dir, run_scenario(scenario, source, run_dir, progress=False, **kw)


@pytest.fixture(scope="module")
def fast_run(tmp_path_factory):
    return _run(FAST, tmp_path_factory.mktemp("ch8nav"), workers=1, figures=True)


def _tests(run_dir: Path, phase: str) -> dict[str, np.ndarray]:
    """The rows of metrics.csv of test phase ``phase``, by column."""
    lines = (run_dir / "metrics.csv").read_text().splitlines()
    head = lines[0].split(",")
    rows = [dict(zip(head, line.split(","), strict=True)) for line in lines[1:]]
    rows = [r for r in rows if r["phase"] == phase]
    return {k: np.array([r[k] for r in rows]) for k in head}


def test_the_fast_scenario_passes_its_claims(fast_run):
    _, run_dir, outcome = fast_run
    assert outcome.status == "complete"
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["expect"] and all(e["pass"] for e in summary["expect"]), summary["expect"]


@pytest.mark.parametrize("phase", ["home", "wayfind"])
def test_every_strategy_is_tested_from_the_same_starts(fast_run, phase):
    _, run_dir, _ = fast_run
    t = _tests(run_dir, phase)
    shortest = t["shortest"].astype(float).reshape(4, -1)  # cells × (runs × tests), the same order in each
    assert np.isfinite(shortest[0]).sum() >= 4
    for cell in shortest[1:]:  # the test starts at the same place whichever strategy then drives
        np.testing.assert_array_equal(cell, shortest[0])


def test_way_finding_tests_start_far_from_the_goal_and_homing_cannot_follow(fast_run):
    """Passive transport: the way-finding tests start anywhere (not where an excursion from the goal
    ends), and the home vector, the last trial's, does not lead there."""
    _, run_dir, _ = fast_run
    way, home = _tests(run_dir, "wayfind"), _tests(run_dir, "home")
    assert not np.array_equal(way["shortest"], home["shortest"])
    assert np.nanmedian(way["shortest"].astype(float)) > 2.0
    success = way["way_success"].astype(float).reshape(4, -1)  # cells: arbiter, frames, routes, homing
    homing, frames = success[3], success[1]
    assert np.nanmean(homing) < np.nanmean(frames)


def test_a_test_is_replayed_with_the_model_in_control_and_its_estimate(fast_run, tmp_path):
    from animat.plots.arena import replay
    from animat.rundir import load_npz

    scenario, run_dir, _ = fast_run
    probes = load_npz(run_dir / "probes.npz")
    gif = tmp_path / "home.gif"
    frames = replay(scenario, probes, gif, 0, run=0, phase="home", cell=0, every=10, colour="choose.winner",
                    labels=["none", "frames", "routes", "homing"], estimate="choose.goal",
                    colour_when=("by_arbiter.winner", 3))
    poses = probes["cell0/world.pose/value"][(probes["cell0/world.pose/phase"] == 3)
                                             & (probes["cell0/world.pose/trial"] == 0)]
    assert frames == len(poses[::10]) and gif.stat().st_size > 0
    assert (run_dir / "figures" / "arbiter-trajectories.png").stat().st_size > 0
    with pytest.raises(ValueError, match="--estimate: frames.goal is not recorded"):
        replay(scenario, probes, tmp_path / "x.gif", 0, run=0, phase="home", cell=0, estimate="frames.goal")


@pytest.mark.slow
def test_full_whole_animat(tmp_path):
    _, run_dir, outcome = _run(FULL, tmp_path, workers=2, figures=True)
    assert outcome.status == "complete"
    summary = json.loads((run_dir / "summary.json").read_text())
    assert all(e["pass"] for e in summary["expect"]), summary["expect"]


@pytest.mark.slow
def test_heterarchy_robustness_over_degraded_cues(tmp_path):
    """ch8_heterarchy_robustness_fast.yaml (about 200 CPU-s): its claims, and each condition changes what it
    says — moved landmarks cost the landmark schemata, not path integration; transport costs homing only."""
    _, run_dir, outcome = _run(SCENARIOS / "ch8_heterarchy_robustness_fast.yaml", tmp_path, workers=2, figures=True)
    assert outcome.status == "complete"
    summary = json.loads((run_dir / "summary.json").read_text())
    assert all(e["pass"] for e in summary["expect"]), summary["expect"]
    cells = {c["params"]["agent.commands.drive"]: c["metrics"] for c in summary["cells"]}
    mean = {k: {m: v[m]["mean"] for m in ("home_success", "moved_success", "way_success")} for k, v in cells.items()}
    assert mean["by_frames.command"]["moved_success"] < mean["by_frames.command"]["home_success"]
    assert mean["by_homing.command"]["way_success"] < 0.2 < mean["by_homing.command"]["moved_success"]
