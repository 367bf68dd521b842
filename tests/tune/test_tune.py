"""animat tune: real Optuna studies in SQLite on a small scenario (TD(λ) on the random walk)."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

optuna = pytest.importorskip("optuna")

from animat.dsl import ScenarioError, load_scenario  # noqa: E402
from animat.runs import new_run_dir, run_scenario  # noqa: E402
from animat.tune import load_plan, tune  # noqa: E402
from animat.tune.study import evaluate_setting, storage_url  # noqa: E402

WALK = """\
name: {name}
seed: 7
runs: 4
world: {{type: random_walk, states: 5}}
agent:
  modules:
    code: {{type: onehot, inputs: {{index: world.state}}, size: 5}}
    critic:
      type: td_critic
      inputs: {{features: code.out, reward: world.reward, done: world.done}}
      lam: {lam}
      lr: {{linear: [0.1, 0.0], over: {over}}}
      initial_value: {initial}
schedule: {{trials: {trials}}}
metrics:
  - {{name: rms_error, rms: [critic.weights, world.ideal], summary: last}}
"""

TUNE = """\
tune:
  space:
    agent.modules.critic.lr: {{log: [0.01, 0.5]}}
    agent.modules.critic.initial_value: {{uniform: [0.0, 1.0]}}
  objective: {{metric: rms_error, direction: minimize}}
  settings: {settings}
  runs: 4
  sampler: {sampler}
  startup: 3
{extra}"""


def write(tmp: Path, name: str = "walk", lam: float = 0.3, trials: int = 30, settings: int = 4,
          sampler: str = "tpe", extra: str = "", tuned: bool = True, initial: bool = True) -> Path:
    text = WALK.format(name=name, lam=lam, over=trials * 10, trials=trials, initial=0.5)
    if not initial:
        text = text.replace("      initial_value: 0.5\n", "")
    if tuned:
        text += TUNE.format(settings=settings, sampler=sampler, extra=extra)
    path = tmp / f"{name}.yaml"
    path.write_text(text)
    return path


def run_tune(path: Path, out: Path, variants: list[Path] = ()):
    text = path.read_text()
    plan, subjects = load_plan(str(path), text, [], [str(v) for v in variants])
    source = {"file": str(path), "text": text, "sets": [], "variants": [str(v) for v in variants]}
    out.mkdir(parents=True)
    return plan, subjects, tune(plan, subjects, source, out, progress=False, echo=lambda _: None)


def trials_csv(path: Path) -> list[dict]:
    with open(path) as fh:
        return list(csv.DictReader(fh))


def test_tune_writes_the_study_trials_best_and_a_confirmation(tmp_path):
    path = write(tmp_path)
    plan, _, outcome = run_tune(path, tmp_path / "out")
    out = outcome.path
    assert outcome.status == "complete"
    assert (out / "study.db").exists()
    rows = trials_csv(out / "trials.csv")
    assert [r["state"] for r in rows] == ["complete"] * 4
    # the first setting is the file's own values (baseline: true)
    assert float(rows[0]["agent.modules.critic.lr"]) == 0.1
    assert float(rows[0]["agent.modules.critic.initial_value"]) == 0.5
    # the study in study.db holds the same numbers
    study = optuna.load_study(study_name="walk", storage=storage_url(out))
    assert [t.value for t in study.trials] == [float(r["value"]) for r in rows]
    best = min(rows, key=lambda r: float(r["value"]))
    scenario = load_scenario(str(out / "best.yaml"))
    critic = scenario.module_params["critic"]
    assert critic.lr.start == float(best["agent.modules.critic.lr"])
    assert critic.lr.end == 0.0 and critic.lr.over == 300  # a schedule keeps its end and length
    assert critic.initial_value == float(best["agent.modules.critic.initial_value"])
    assert {f.name for f in (out / "figures").iterdir()} == {"objective.png", "slices.png", "importances.png"}
    # best.yaml is ready to run: it reproduces the confirmation run exactly
    again = run_scenario(scenario, {"file": "best.yaml", "text": (out / "best.yaml").read_text()},
                         new_run_dir(scenario, tmp_path / "again"), progress=False, figures=False)
    confirmed = json.loads((out / "confirm" / "summary.json").read_text())
    assert again.summary["metrics"]["rms_error"]["values"] == confirmed["metrics"]["rms_error"]["values"]
    row = outcome.rows[0]
    assert row.confirmed["values"] == confirmed["metrics"]["rms_error"]["values"]
    assert row.tuned == float(best["value"])


def test_confirmation_seeds_are_disjoint_from_the_tuning_seeds(tmp_path):
    path = write(tmp_path)
    plan, _, outcome = run_tune(path, tmp_path / "out")
    out = outcome.path
    assert (plan.tune_seed, plan.confirm_seed) == (8, 7)  # default: tuned on the scenario's seed + 1
    tuned = [json.loads((d / "summary.json").read_text()) for d in (out / "settings").iterdir()]
    assert {s["seed"] for s in tuned} == {8} and {s["runs"] for s in tuned} == {4}
    confirmed = json.loads((out / "confirm" / "summary.json").read_text())
    assert (confirmed["seed"], confirmed["runs"]) == (7, 4)
    # the same setting scores differently on the two seed sets: they are different runs
    best = outcome.rows[0].setting
    same = [s for s in tuned if s["metrics"]["rms_error"]["mean"] == outcome.rows[0].tuned]
    assert same and same[0]["metrics"]["rms_error"]["values"] != confirmed["metrics"]["rms_error"]["values"]
    assert best  # a setting was chosen


def test_tuning_seed_equal_to_the_confirmation_seed_is_refused(tmp_path):
    path = write(tmp_path, extra="  seed: 7\n")
    with pytest.raises(ScenarioError) as exc:
        load_plan(str(path), path.read_text(), [], [])
    (p,) = exc.value.problems
    assert (p.path, p.line) == ("tune.seed", 26)
    assert "must differ from the confirmation seed" in p.message


def test_bad_space_is_a_located_error(tmp_path):
    path = write(tmp_path, extra="")
    text = path.read_text().replace("initial_value: {uniform: [0.0, 1.0]}", "initial_valu: {uniform: [0.0, 1.0]}")
    text = text.replace("lr: {log: [0.01, 0.5]}", "lr: {uniform: [-0.5, 0.5]}")
    path.write_text(text)
    with pytest.raises(ScenarioError) as exc:
        load_plan(str(path), text, [], [])
    messages = {(p.line, p.message.split(":")[0]) for p in exc.value.problems}
    assert (20, "'agent.modules.critic.initial_valu' is set in no scenario tuned (" + str(path) + ")") in messages
    path.write_text(text.replace("    agent.modules.critic.initial_valu: {uniform: [0.0, 1.0]}\n", ""))
    with pytest.raises(ScenarioError) as exc:
        load_plan(str(path), path.read_text(), [], [])
    (p,) = exc.value.problems
    assert p.line == 19 and p.path == "tune.space.agent.modules.critic.lr"
    assert p.message.startswith("-0.5 makes walk invalid: agent.modules.critic.lr: values should be >= 0.0")


def test_cli_rejects_a_bad_tune_section_with_exit_2(tmp_path):
    path = write(tmp_path, extra="  settings: 0\n")
    path.write_text(path.read_text().replace("  settings: 4\n", ""))
    r = subprocess.run([sys.executable, "-m", "animat.cli.main", "tune", str(path), "--out", str(tmp_path / "o")],
                       capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    assert f"{path}:25:13: tune.settings: Input should be greater than or equal to 1 (got 0)" in r.stderr


def test_the_median_pruner_stops_settings_below_the_median_after_the_first_pack(tmp_path):
    path = write(tmp_path, settings=12, sampler="random", extra="  packs: 2\n  baseline: false\n")
    plan, _, outcome = run_tune(path, tmp_path / "out")
    rows = trials_csv(outcome.path / "trials.csv")
    study = optuna.load_study(study_name="walk", storage=storage_url(outcome.path))
    pruned = [t for t in study.trials if t.state.name == "PRUNED"]
    assert pruned, [r["state"] for r in rows]
    for t in pruned:  # worse (larger error) than the median of the earlier settings' first packs
        earlier = [u.intermediate_values[1] for u in study.trials[:t.number] if 1 in u.intermediate_values]
        assert len(earlier) >= 5 and t.intermediate_values[1] > np.median(earlier)
        assert t.user_attrs["packs"] == 1
    assert all(int(r["packs"]) == 2 for r in rows if r["state"] == "complete")


def test_variants_share_budget_seeds_and_space_where_it_applies(tmp_path):
    a = write(tmp_path, name="walk-a", lam=0.0, tuned=False)
    b = write(tmp_path, name="walk-b", lam=0.9, tuned=False, initial=False)  # no initial_value: not searched
    tuning = tmp_path / "compare.yaml"
    tuning.write_text("name: walk-compare\n" + TUNE.format(settings=3, sampler="tpe", extra=""))
    plan, subjects, outcome = run_tune(tuning, tmp_path / "out", variants=[a, b])
    assert [s.name for s in subjects] == ["walk-a", "walk-b"]
    assert subjects[1].skipped == ["agent.modules.critic.initial_value"]
    out = outcome.path
    values = {}
    for name in ("walk-a", "walk-b"):
        assert len(trials_csv(out / name / "trials.csv")) == 3
        s = json.loads((out / name / "confirm" / "summary.json").read_text())
        assert (s["seed"], s["runs"]) == (7, 4)
        values[name] = np.array(s["metrics"]["rms_error"]["values"])
    first, second = outcome.rows
    assert first.paired is None
    diff = values["walk-b"] - values["walk-a"]
    assert second.paired["mean"] == pytest.approx(diff.mean())
    half = 3.182 * diff.std(ddof=1) / 2  # t(0.975, 3) × sd / √4
    assert second.paired["ci95"] == pytest.approx([diff.mean() - half, diff.mean() + half])
    table = (out / "variants.md").read_text()
    assert "| walk-a | 3 (0) |" in table and "| walk-b | 3 (0) |" in table


def _study_trials(out: Path, name: str) -> list:
    return optuna.load_study(study_name=name, storage=storage_url(out)).trials


def test_an_interrupted_tune_resumes_and_finishes_the_same_setting(tmp_path):
    """Ctrl-C (SIGINT) in the middle of a setting exits 130; --resume re-runs that setting from its
    checkpoints with the same params and reaches the number an uninterrupted evaluation reaches."""
    # a setting must outlast the 0.3 s below, on a fast machine too: 800 trials did until the critic
    # was compiled, and then finished in about that time (every setting done before the Ctrl-C)
    path = write(tmp_path, trials=4000, settings=3)
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "animat.cli.main", "tune", str(path), "--out", str(out), "-q"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 300
    found = []
    while time.monotonic() < deadline and not found:  # the first setting is told (trials.csv written) ...
        found = [p.parent for p in out.glob("walk/*/trials.csv") if len(p.read_text().splitlines()) == 2]
        time.sleep(0.1)
    (run_dir,) = found
    time.sleep(0.3)  # ... and the second is running (it takes seconds; on a fast machine it may be the third)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    assert f"animat tune --resume {run_dir}" in stdout
    trials = _study_trials(run_dir, "walk")
    states = [t.state.name for t in trials]
    k = states.index("FAIL")  # the setting the Ctrl-C stopped
    assert k >= 1 and states == ["COMPLETE"] * k + ["FAIL", "WAITING"], states
    assert not (run_dir / "best.yaml").exists()

    r = subprocess.run([sys.executable, "-m", "animat.cli.main", "tune", "--resume", str(run_dir), "-q"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    trials = _study_trials(run_dir, "walk")
    assert [t.state.name for t in trials] == ["COMPLETE"] * k + ["FAIL"] + ["COMPLETE"] * (3 - k)
    resumed = trials[k + 1]
    assert resumed.user_attrs["resumes"] == 1 and resumed.params == trials[k].params
    assert len(trials_csv(run_dir / "trials.csv")) == 4 and (run_dir / "best.yaml").exists()
    # the resumed setting's number is the one an uninterrupted evaluation of its params gives
    plan, subjects = load_plan(str(path), path.read_text(), [], [])
    fresh = evaluate_setting(plan, subjects[0], resumed.params, tmp_path / "fresh", {"interrupt": False, "sim": None})
    assert fresh.value == resumed.value


@pytest.mark.skipif(os.name != "posix", reason="signals")
def test_join_evaluates_settings_of_the_same_study(tmp_path):
    path = write(tmp_path, settings=2)
    plan, subjects, outcome = run_tune(path, tmp_path / "out")
    source = {"file": str(path), "text": path.read_text(), "sets": ["tune.settings=4"], "variants": []}
    plan, subjects = load_plan(str(path), source["text"], source["sets"], [])
    joined = tune(plan, subjects, source, outcome.path, progress=False, echo=lambda _: None, join=True)
    assert joined.status == "complete" and joined.rows == []
    states = [t.state.name for t in _study_trials(outcome.path, "walk")]
    assert states == ["COMPLETE"] * 4


def test_the_chapter_4_tuning_file_is_valid_with_one_space_for_three_variants():
    path = Path(__file__).resolve().parents[2] / "scenarios" / "tune" / "ch4_x_task.yaml"
    plan, subjects = load_plan(str(path), path.read_text(), [], [])
    assert [s.name for s in subjects] == ["ch4-x-task", "ch4-x-task-variance-only", "ch4-x-task-priors"]
    assert [s.skipped for s in subjects] == [["agent.modules.code.lr_scale"]] * 2 + [[]]
    assert (plan.tune_seed, plan.confirm_seed, plan.confirm_runs, plan.spec.runs) == (1994, 1993, 10, 4)
    assert subjects[0].narrowing(plan.spec.objective.where) == ["sweep.agent.modules.code.units=[8]"]
    assert subjects[2].narrowing(plan.spec.objective.where) == []  # units: 8 is its fixed value


def test_a_batch_of_settings_scores_each_exactly_as_alone(tmp_path):
    alone = write(tmp_path, name="alone", settings=6, sampler="random", extra="  pruner: none\n")
    batched = write(tmp_path, name="batched", settings=6, sampler="random",
                    extra="  pruner: none\n  batch: 4\n")
    rows = {}
    for path in (alone, batched):
        plan, _, outcome = run_tune(path, tmp_path / path.stem)
        rows[path.stem] = trials_csv(outcome.path / "trials.csv")
    keys = ("agent.modules.critic.lr", "agent.modules.critic.initial_value", "value")
    assert [[r[k] for k in keys] for r in rows["batched"]] == [[r[k] for k in keys] for r in rows["alone"]]
    assert len({r["value"] for r in rows["alone"]}) == 6  # six different settings
    batches = sorted(d.name for d in (outcome.path / "settings").iterdir())
    assert len(batches) == 2 and all(b.startswith("batch-") for b in batches)  # 4 settings, then the last 2


def test_a_batch_needs_params_the_modules_take_per_row(tmp_path):
    path = write(tmp_path, extra="  pruner: none\n  batch: 2\n")
    path.write_text(path.read_text().replace("agent.modules.critic.initial_value: {uniform: [0.0, 1.0]}",
                                             "world.states: {int: [5, 7]}"))
    with pytest.raises(ScenarioError) as exc:
        load_plan(str(path), path.read_text(), [], [])
    (p,) = exc.value.problems
    assert (p.path, p.line) == ("tune.batch", 27)
    assert p.message == ("walk: 'world.states' is not a module param (agent.modules.NAME.PARAM): it cannot differ "
                         "between rows; give batch: 1")
    path.write_text(path.read_text().replace("  pruner: none\n", ""))
    with pytest.raises(ScenarioError) as exc:
        load_plan(str(path), path.read_text(), [], [])
    assert "batch: 2 evaluates settings together, so none can be pruned alone: give pruner: none and packs: 1" \
        in exc.value.problems[0].message


def test_the_chapter_5_tuning_file_tunes_every_learner_on_the_same_short_task():
    path = Path(__file__).resolve().parents[2] / "scenarios" / "tune" / "ch5_pole.yaml"
    plan, subjects = load_plan(str(path), path.read_text(), [], [])
    assert [s.name for s in subjects] == ["ch5-pole-boxes", "ch5-pole-gbf", "ch5-pole-mlp"]
    assert [sorted(p.split(".")[2] for p in s.space) for s in subjects] == [
        ["ace", "ase"], ["ace", "acode", "ase", "vcode"], ["actor", "anet", "critic", "vnet"]]
    for s in subjects:  # tune.set: each variant on 30 trials of at most 2,000 steps, scored the same way
        schedule = s.doc.data["schedule"]
        assert (schedule["trials"], schedule["max_steps"], schedule["stop"]) == (30, 2000, [])
        assert s.doc.data["metrics"] == [{"name": "mean_balance", "column": "trial_steps", "summary": "mean"}]
    assert (plan.tune_seed, plan.confirm_seed, plan.spec.batch) == (1994, 1983, 20)


def test_a_bad_tune_set_entry_is_an_error_at_its_line(tmp_path):
    path = write(tmp_path, extra="  set:\n    - schedule.trials=30\n    - agent.modules.critic.lam=2.0\n")
    with pytest.raises(ScenarioError) as exc:
        load_plan(str(path), path.read_text(), [], [])
    (p,) = exc.value.problems
    assert (p.file, p.line, p.path) == (str(path), 28, "tune.set[1]")
    assert p.message.startswith(f"{path}: agent.modules.critic.lam: Input should be less than or equal to 1")


@pytest.mark.skipif(os.name != "posix", reason="signals")
def test_an_interrupted_batch_of_settings_resumes_to_the_numbers_of_each_alone(tmp_path):
    """Ctrl-C in the middle of a batch (tune.batch) exits 130 with the batch's settings queued again in
    order; --resume finishes the batch from its checkpoint, each setting to the number it has alone."""
    path = write(tmp_path, trials=3200, settings=4, extra="  pruner: none\n  batch: 2\n")  # batches outlast 0.3 s
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "animat.cli.main", "tune", str(path), "--out", str(out), "-q"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 300
    found = []
    while time.monotonic() < deadline and not found:  # the first batch is told ...
        found = [p.parent for p in out.glob("walk/*/trials.csv") if len(p.read_text().splitlines()) == 3]
        time.sleep(0.1)
    (run_dir,) = found
    time.sleep(0.3)  # ... and the second is running
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    states = [t.state.name for t in _study_trials(run_dir, "walk")]
    assert states == ["COMPLETE"] * 2 + ["FAIL"] * 2 + ["WAITING"] * 2, states
    (batch,) = [d for d in (run_dir / "settings").iterdir() if not (d / "parts").exists()]
    assert list((batch / "checkpoints").iterdir())  # the interrupted batch left its checkpoint

    r = subprocess.run([sys.executable, "-m", "animat.cli.main", "tune", "--resume", str(run_dir), "-q"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    trials = _study_trials(run_dir, "walk")
    assert [t.state.name for t in trials] == ["COMPLETE"] * 2 + ["FAIL"] * 2 + ["COMPLETE"] * 2
    assert [t.params for t in trials[4:]] == [t.params for t in trials[2:4]]  # the same batch, in order
    assert (batch / "parts").exists()  # finished where it stopped, not started again elsewhere
    plan, subjects = load_plan(str(path), path.read_text(), [], [])
    for t in trials[4:]:
        alone = evaluate_setting(plan, subjects[0], t.params, tmp_path / "alone", {"interrupt": False, "sim": None})
        assert alone.value == t.value
