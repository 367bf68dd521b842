"""A way-finder's capacity too small (docs/writing-a-module.md, "Variable-size memory"): where the scenario
alone shows it, a located validation error; where only the run can, a CapacityError that fails the job (exit 1)
with the module, the param and a value to set, the other jobs complete and the run directory consistent."""

import json
import os
import subprocess
import sys

import pytest

from animat.behaviours.wayfinding.capacity import arena_identities, ordinal
from animat.dsl import load_scenario_text
from animat.dsl.errors import ScenarioError

SCENARIO = """name: capacity
seed: 1
runs: 2
world:
  type: arena
  size: [10.0, 10.0]
  layout:
    landmarks: {count: 12, clearance: 0.3, spacing: 1.0}
    seed: 0
    per: run
  goals: [{at: [3.0, 3.0], radius: 0.3, ends: false}]
  start: {clearance: 0.1}
  rewards: {collision: 0.0, goal: 0.0}
agent:
  modules:
    eyes: {type: landmark_sensor, range: 6.0, slots: 12}
    odo: {type: odometry, origin: start}
    topo:
      type: topological_map
      inputs: {ids: eyes.ids, pose: odo.pose, place: world.place}
      places: 400
    frames:
      type: landmark_frames
      inputs: {ids: eyes.ids, xy: eyes.xy, place: world.place}
      landmarks: 12
    wand: {type: wander, cruise: 0.4, max_turn: 1.5, hold: 5}
  commands: {drive: wand.command}
schedule:
  max_steps: 50
  trials: 2
"""


def test_identities_an_arena_shows():
    s = load_scenario_text(SCENARIO)
    assert arena_identities(s.world_params) == 12
    looks = load_scenario_text(SCENARIO.replace("spacing: 1.0}", "spacing: 1.0, kinds: 4}"))
    assert arena_identities(looks.world_params) == 4  # a sensor reporting kinds sees at most 4
    assert [ordinal(n) for n in (1, 2, 3, 4, 11, 12, 13, 21, 22, 101)] == [
        "1st", "2nd", "3rd", "4th", "11th", "12th", "13th", "21st", "22nd", "101st"]


def test_fewer_landmark_units_than_the_arenas_identities_is_a_validation_error():
    with pytest.raises(ScenarioError) as exc:
        load_scenario_text(SCENARIO.replace("landmarks: 12\n", "landmarks: 10\n"), "s.yaml")
    assert str(exc.value) == ("s.yaml:25:18: agent.modules.frames.landmarks: 10 landmark units cannot hold the 12 "
                              "landmark identities the arena shows; give at least 12, or leave landmarks out (the "
                              "default: one unit per identity)")
    # a phase that adds landmarks is checked too
    phased = SCENARIO.replace("  trials: 2\n", "  phases:\n    - {name: a, trials: 1}\n    - name: b\n      trials: 1\n"
                              "      world: {layout: {landmarks: {count: 20}, seed: 0, per: run}}\n")
    with pytest.raises(ScenarioError, match=r"agent.modules.frames.landmarks: 12 landmark units cannot hold the 20 "):
        load_scenario_text(phased, "s.yaml")
    load_scenario_text(SCENARIO.replace("spacing: 1.0}", "spacing: 1.0, kinds: 4}").replace(
        "landmarks: 12\n", "landmarks: 4\n"))  # look-alikes: 4 units can hold what a kind sensor reports


def test_a_capacity_the_run_exceeds_fails_its_job_with_what_to_set(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(SCENARIO + "sweep:\n  agent.modules.topo.places: [2, 400]\n")
    env = {**os.environ, "COLUMNS": "200"}

    def animat(*args):
        return subprocess.run([sys.executable, "-m", "animat.cli.main", *args], capture_output=True, text=True,
                              env=env, timeout=300)

    proc = animat("run", str(path), "--out", str(tmp_path / "runs"), "--quiet")
    message = ("topological_map 'topo': places: 2 is too small: run 0 recognised a 3rd place in its 1st trial; set "
               "agent.modules.topo.places to 72 or more (the default for this arena: 6 × its 12 landmark identities)")
    assert proc.returncode == 1, proc.stderr
    assert proc.stderr.strip().splitlines() == [f"job 0 (cell 0) failed: {message}"]
    run_dir = next((tmp_path / "runs" / "capacity").iterdir())
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["status"] == "failed" and [f["error"] for f in summary["failures"]] == [f"CapacityError: {message}"]
    assert [c["status"] for c in summary["cells"]] == ["failed", "complete"]
    rows = (run_dir / "metrics.csv").read_text().splitlines()
    assert len(rows) == 1 + 2 * 2 and all(r.startswith("1,") for r in rows[1:])  # the other cell's 2 runs × 2 trials
    # resuming runs the failed job again (it fails the same way) and keeps the complete one
    again = animat("run", "--resume", str(run_dir), "--quiet")
    assert again.returncode == 1 and again.stderr.strip().splitlines() == [f"job 0 (cell 0) failed: {message}"]
    assert (run_dir / "metrics.csv").read_text().splitlines() == rows
