"""Warnings (animat/dsl/likely_mistakes.py, animat/dsl/indices.py): legal scenarios that probably say
something their author did not mean, located, printed once on stderr, silenced by ``warnings: ignore``
or ``--quiet``."""

from __future__ import annotations

import subprocess
import sys

import pytest

from animat.dsl import ScenarioError, load_scenario

BASE = """\
name: walk
seed: 1
runs: 2
world:
  type: grid_maze
  layout:
    - "A . . G"
agent:
  modules:
    q:
      type: q_learning
      inputs: {features: world.onehot, reward: world.reward, done: world.done}
      actions: 4
{extra_module}  commands: {action: q.action}
schedule:
  phases:
    - name: train
      trials: 5
{stop}record:
  - {port: q.weights, runs: [1]}
figures:
  - {kind: maze_policy, policy: q.weights, values: q.weights, run: 0, file: v.png}
"""

SPARE = """\
    spare:
      type: sarsa
      inputs: {features: world.onehot, reward: world.reward, done: world.done}
      actions: 4
"""


def write(tmp_path, extra_module: str = "", stop: str = "", head: str = ""):
    path = tmp_path / "walk.yaml"
    path.write_text(head + BASE.replace("{extra_module}", extra_module).replace("{stop}", stop))
    return path


def messages(path, sets=()):
    return [str(p) for p in load_scenario(str(path), list(sets)).warnings]


def test_an_unread_module_an_empty_figure_and_a_stop_that_cannot_fire_are_warned_where_they_are(tmp_path):
    path = write(tmp_path, SPARE, "      stop: [{metric: trial_steps, below: 3, for_trials: 9}]\n")
    assert messages(path) == [
        f"{path}:14:5: agent.modules.spare: nothing reads the outputs of 'spare' (no module's input, command, "
        "metric, record, stop or figure names them): it steps for nothing; read one of "
        + ", ".join(f"spare.{p}" for p in ("action", "command", "q", "value", "td_error", "greedy", "weights"))
        + ", or remove it",
        f"{path}:23:58: schedule.phases[0].stop[0].for_trials: this stop needs 9 trials in a row but phase "
        "'train' has 5: it can never fire, so the phase never ends early",
        f"{path}:27:5: figures[0]: this maze_policy figure would be empty: it draws run 0, and the record of "
        "q.weights keeps runs [1] only",
    ]


def test_a_module_read_by_a_sweep_cell_is_not_warned(tmp_path):
    path = write(tmp_path, SPARE)
    path.write_text(path.read_text() + "sweep:\n  agent.commands.action: [q.action, spare.action]\n")
    assert not any("nothing reads" in m for m in messages(path))


def test_a_trial_index_past_a_phase_is_an_error_in_the_file_and_a_warning_past_an_override(tmp_path):
    path = write(tmp_path)
    path.write_text(path.read_text().replace("runs: [1]}", "runs: [0], trials: [4]}").replace("run: 0,", "run: 0, "))
    assert messages(path) == []
    shortened = messages(path, ["schedule.phases.0.trials=3"])
    assert shortened == [f"{path}:20:43: record[0].trials[0]: trial 4 (0-based) is past the end of phase 'train', "
                         "which an override shortened to 3 trials: nothing would be recorded for it"]
    path.write_text(path.read_text().replace("trials: [4]}", "trials: [7]}"))
    with pytest.raises(ScenarioError, match=r"record\[0\]\.trials\[0\]: trial 7 \(0-based\) is past the end of "
                       r"phase 'train', which has 5 trials \(trials count from 0 within a phase\)"):
        load_scenario(str(path))


def test_warnings_ignore_silences_them(tmp_path):
    path = write(tmp_path, SPARE, head="warnings: ignore\n")
    assert messages(path) == []


def test_validate_prints_them_on_stderr_and_run_quiet_does_not(tmp_path):
    path = write(tmp_path, SPARE)
    r = subprocess.run([sys.executable, "-m", "animat.cli.main", "validate", str(path)], capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stderr.startswith(f"{path}:14:5: warning: agent.modules.spare: nothing reads the outputs of 'spare'")
    r = subprocess.run([sys.executable, "-m", "animat.cli.main", "run", str(path), "--out", str(tmp_path / "o"),
                        "-q", "--no-figures"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert "warning" not in r.stderr
