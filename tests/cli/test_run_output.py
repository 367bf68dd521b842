"""What `animat run` and `animat sweep` print: closing tables, interrupts, resume, -q, --version, modules."""

import json
import os
import re
import signal
import subprocess
import sys
import textwrap
import time
from importlib.metadata import version
from pathlib import Path

import numpy as np
import pytest
from conftest import cpu_seconds, wait_until
from typer.testing import CliRunner

from animat.cli.main import _summary_line, app
from animat.metrics import paired, stats

ROOT = Path(__file__).resolve().parents[2]
REPEATED = ROOT / "scenarios" / "ch2_random_walk_repeated.yaml"
runner = CliRunner()

WALK = textwrap.dedent("""\
    name: walk
    seed: 5
    runs: {runs}
    world: {{type: random_walk, states: 5}}
    agent:
      modules:
        code: {{type: onehot, inputs: {{index: world.state}}, size: 5}}
        critic: {{type: td_critic, inputs: {{features: code.out, reward: world.reward, done: world.done}}, lam: 0.5}}
    schedule: {{trials: 5}}
    """)


def animat(*args, **kw):
    return subprocess.run([sys.executable, "-m", "animat.cli.main", *args], capture_output=True, text=True,
                          timeout=300, **kw)


def _file(tmp_path, text: str, name: str = "s.yaml") -> Path:
    f = tmp_path / name
    f.write_text(text)
    return f


def test_ctrl_c_says_interrupted_first_judges_nothing_and_exits_promptly(tmp_path):
    out = tmp_path / "runs"
    args = ["run", str(REPEATED), "--out", str(out), "--workers", "1", "--set", "runs=100"]  # ~20 s uncut
    proc = subprocess.Popen([sys.executable, "-m", "animat.cli.main", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env={**os.environ, "COLUMNS": "200"})
    assert wait_until(lambda: list(out.glob("*/*/run.json")) or proc.poll() is not None)
    start = cpu_seconds(proc.pid)
    assert wait_until(lambda: cpu_seconds(proc.pid) > start + 1.5 or proc.poll() is not None)  # some trials done
    t0 = time.time()
    os.kill(proc.pid, signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    waited = time.time() - t0
    assert proc.returncode == 130, stderr
    lines = stdout.splitlines()
    bar = next(ln for ln in lines if re.search(r"\d+/\d+ trials", ln))
    assert "(interrupted)" in bar  # the progress bar stays where it stopped, not filled up
    done, total = (int(x) for x in re.search(r"(\d+)/(\d+)", bar).groups())
    assert 0 < done < total, bar
    first = next(i for i, ln in enumerate(lines) if ln.startswith("interrupted"))
    assert lines[first].startswith("interrupted after ") and "the numbers below are partial and no claim is judged" \
        in lines[first]
    table = [i for i, ln in enumerate(lines) if "partial (interrupted)" in ln]
    assert table and table[0] > first  # "interrupted" before any number
    assert "not run" in stdout  # the cells not reached are shown as such, not as NaN
    for verdict in ("FAIL", "pass", "expect"):
        assert verdict not in stdout
    (run_dir,) = out.glob("*/*")
    assert lines[-1] == f"resume with  animat run --resume {run_dir}"
    assert not (run_dir / "figures").exists()  # figures wait for the resumed, complete run
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["expect"] and all(v["pass"] is None for v in summary["expect"])  # nor does summary.json judge
    assert waited < 5.0  # was ~6.7 s while the figures of a partial run were drawn


def test_resume_refuses_what_it_cannot_honour(tmp_path):
    f = _file(tmp_path, WALK.format(runs=2))
    done = animat("run", str(f), "--out", str(tmp_path / "runs"), "-q", "--no-figures")
    run_dir = Path(done.stdout.strip())
    proc = animat("run", "--resume", str(run_dir), "--set", "runs=3")
    assert proc.returncode == 2
    assert ("--resume cannot honour --set runs=3: the checkpoints hold the state of the scenario as it was run"
            in proc.stderr)
    assert "it honours --workers, --quiet and --no-figures" in proc.stderr and "Traceback" not in proc.stderr
    proc = animat("run", str(f), "--resume", str(run_dir), "--quick", "--batch", "1")
    assert proc.returncode == 2
    for why in (f"a scenario file ({f})", "--quick: whether the run is quick", "--batch 1: the jobs were planned"):
        assert f"--resume cannot honour {why}" in proc.stderr


def test_resuming_a_complete_run_says_so(tmp_path):
    f = _file(tmp_path, WALK.format(runs=2))
    run_dir = Path(animat("run", str(f), "--out", str(tmp_path / "runs"), "-q", "--no-figures").stdout.strip())
    before = (run_dir / "summary.json").read_text()
    proc = animat("run", "--resume", str(run_dir), "--workers", "1")
    assert proc.returncode == 0
    assert proc.stdout == f"{run_dir}: already complete; nothing to resume (results: {run_dir / 'summary.json'})\n"
    assert (run_dir / "summary.json").read_text() == before


def test_quiet_prints_the_run_directory(tmp_path):
    f = _file(tmp_path, WALK.format(runs=2))
    res = runner.invoke(app, ["run", str(f), "--out", str(tmp_path / "runs"), "-q", "--no-figures"])
    assert res.exit_code == 0
    (run_dir,) = (tmp_path / "runs" / "walk").iterdir()
    assert res.output == f"{run_dir}\n"


def test_one_run_and_two_runs_say_what_they_cannot_tell(tmp_path):
    one = runner.invoke(app, ["run", str(_file(tmp_path, WALK.format(runs=1))), "--out", str(tmp_path), "--no-figures"])
    assert one.exit_code == 0
    assert "walk — 1 run," in one.output and "1 runs" not in one.output
    row = next(ln for ln in one.output.splitlines() if ln.startswith("│ trial_steps"))
    cells = [c.strip() for c in row.strip("│").split("│")]
    assert cells[2:] == ["—", "n too small", "1"]  # no sd of one value; no interval
    two = runner.invoke(app, ["run", str(_file(tmp_path, WALK.format(runs=2))), "--out", str(tmp_path), "--no-figures"])
    row = next(ln for ln in two.output.splitlines() if ln.startswith("│ trial_steps"))
    assert [c.strip() for c in row.strip("│").split("│")][3:] == ["n too small", "2"]
    three = runner.invoke(app, ["run", str(_file(tmp_path, WALK.format(runs=3))), "--out", str(tmp_path),
                                "--no-figures"])
    row = next(ln for ln in three.output.splitlines() if ln.startswith("│ trial_steps"))
    assert "[" in row and "n too small" not in row


def test_a_sweep_without_expect_prints_each_cell(tmp_path):
    f = _file(tmp_path, WALK.format(runs=3))
    res = runner.invoke(app, ["sweep", str(f), "--grid", "world.states=3,7", "--out", str(tmp_path), "--no-figures"])
    assert res.exit_code == 0
    summary = json.loads(next(tmp_path.glob("walk/*/summary.json")).read_text())
    assert "walk — 3 runs" in res.output and "2 cells (mean ± 95% interval over runs)" in res.output
    for i, states in enumerate((3, 7)):
        m = summary["cells"][i]["metrics"]["trial_steps"]
        half = (m["ci95"][1] - m["ci95"][0]) / 2
        row = next(ln for ln in res.output.splitlines() if ln.startswith(f"│    {i} │ {states}"))
        assert f"{m['mean']:.4g} ± {half:.4g}" in row and "trial_steps" in row


RATIOS = textwrap.dedent("""\
    name: ratios
    seed: 11
    runs: 4
    world: {type: random_walk, states: 5}
    agent:
      modules:
        code: {type: onehot, inputs: {index: world.state}, size: 5}
        critic: {type: td_critic, inputs: {features: code.out, reward: world.reward, done: world.done}, lam: 0.5}
    schedule: {trials: 8}
    sweep:
      world.states: [3, 5, 7]
    metrics:
      - {name: early, column: trial_steps, first: 4}
      - {name: late, column: trial_steps, last: 4}
    expect:
      - {metric: trial_steps, rule: "ratio < 1", where: {world.states: 3}, versus: {world.states: 5}}
      - {metric: trial_steps, rule: "ratio < 1", where: {world.states: 3}, versus: {world.states: 7}}
      - {metric: late, rule: "ratio < 10", versus_metric: early, where: {world.states: 5}}
    """)


def test_ratio_claims_say_what_they_are_against_with_the_paired_difference(tmp_path):
    f = _file(tmp_path, RATIOS)
    res = runner.invoke(app, ["run", str(f), "--out", str(tmp_path), "--no-figures"], env={"COLUMNS": "200"})
    assert res.exit_code == 0, res.output
    summary = json.loads(next(tmp_path.glob("ratios/*/summary.json")).read_text())
    rows = [ln for ln in res.output.splitlines() if ln.startswith("│ trial_steps")]
    assert "ratio < 1 vs states=5" in rows[0] and "ratio < 1 vs states=7" in rows[1]
    late = next(ln for ln in res.output.splitlines() if ln.startswith("│ late"))
    assert "ratio < 10 vs early" in late
    assert [e["metric"] for e in summary["expect"]] == ["late", "trial_steps", "trial_steps"]  # per cell, then across
    cells = {c["params"]["world.states"]: np.array(c["metrics"]["trial_steps"]["values"], float)
             for c in summary["cells"]}
    for row, versus, e in zip(rows, (5, 7), summary["expect"][1:]):
        d = cells[3] - cells[versus]  # run r of one cell against run r of the other: the same seeds
        assert e["paired"]["n"] == 4 and np.isclose(e["paired"]["mean"], d.mean())
        half = 3.182 * d.std(ddof=1) / 2  # t(3) = 3.182, sqrt(4) = 2
        assert np.allclose(e["paired"]["ci95"], [d.mean() - half, d.mean() + half])
        assert f"Δ {d.mean():.4g} [{d.mean() - half:.4g}, {d.mean() + half:.4g}]" in row
    five = summary["cells"][1]["metrics"]
    d = np.array(five["late"]["values"]) - np.array(five["early"]["values"])
    assert np.isclose(summary["expect"][0]["paired"]["mean"], d.mean())


def test_paired_difference_is_the_stats_of_per_seed_differences():
    a, b = np.array([3.0, 5.0, np.nan, 9.0]), np.array([1.0, 4.0, 2.0, 5.0])
    p = paired(a, b)
    assert p["n"] == 3 and p["mean"] == stats(np.array([2.0, 1.0, 4.0]))["mean"] == 7 / 3


def test_version():
    proc = animat("--version")
    assert proc.returncode == 0 and proc.stdout == f"animat {version('animat')}\n"


def test_modules_never_cut_a_word():
    from animat.registry import MODULES, WORLDS

    res = runner.invoke(app, ["modules"])
    assert res.exit_code == 0
    types = {**MODULES.available(), **WORLDS.available()}
    docs = {n: " ".join((c.__doc__ or "").strip().split("\n\n")[0].split()) for n, c in types.items()}
    lines = [ln for ln in res.output.splitlines() if ln.startswith("  ")]
    assert len(lines) == len(docs)
    for ln in lines:
        name, text = ln.split(None, 1)
        full = docs[name]
        if text.endswith(" …"):
            kept = text[:-2]
            assert full.startswith(kept) and full[len(kept)] == " "  # cut at a space, never inside a word
        else:
            assert text == full
    assert _summary_line("alpha beta gamma delta epsilon zeta eta theta iota kappa lambda mu", 30) == \
        "alpha beta gamma delta …"


def test_describe_prints_defaults_as_yaml():
    res = runner.invoke(app, ["describe", "cartpole"])
    assert res.exit_code == 0
    assert "default {cart: 0.0, pole: 0.0}" in res.output and "default {mode: rest, scale: 0.05}" in res.output
    assert "Friction(" not in res.output and "'rest'" not in res.output
    gbf = runner.invoke(app, ["describe", "gbf"]).output
    assert "default {centre: 0.5, spread: 0.01, width: 0.1}" in gbf and "GBFInit(" not in gbf


SWEPT = """\
name: fmt-check
runs: 3
world: {type: random_walk, states: 5}
agent:
  modules:
    code: {type: onehot, inputs: {index: world.state}, size: 5}
    critic: {type: td_critic, inputs: {features: code.out, reward: world.reward, done: world.done}}
schedule: {trials: 5}
metrics:
  - {name: rms_error, rms: [critic.weights, world.ideal]}
sweep:
  agent.modules.critic.lam: [0.1, 0.9]
expect:
  - {metric: rms_error, rule: "mean < 10", where: {agent.modules.critic.lam: 0.9}}
"""


def test_piped_output_with_columns_unset_prints_every_cell_whole(tmp_path):
    """Through a pipe (a script, a log, CI) the closing tables are as wide as they need: no value cut."""
    text = (SWEPT.replace("fmt-check", "a-scenario-whose-name-is-long-enough-to-be-cut-at-eighty-columns")
            .replace("rms_error", "an_error_measure_with_a_rather_long_name")
            .replace("0.9", "0.987654321").replace("[0.1,", "[0.123456789,"))
    path = _file(tmp_path, text)
    env = {k: v for k, v in os.environ.items() if k != "COLUMNS"}
    r = animat("run", str(path), "--out", str(tmp_path / "runs"), "--workers", "1", env=env)
    assert r.returncode == 0, r.stderr
    assert "…" not in r.stdout
    bar = next(ln for ln in r.stdout.splitlines() if "trials" in ln and "ticks" in ln)
    assert bar.startswith("a-scenario-whose-name-is-long-enough-to-be-cut-at-eighty-columns ")
    assert re.search(r"│ an_error_measure_with_a_rather_long_name │ mean < 10 +│ lam=0.987654321 │", r.stdout), r.stdout




@pytest.mark.parametrize("command", ["run", "sweep"])
def test_format_json_and_csv_print_only_the_results_for_scripts(tmp_path, command):
    import csv as csvlib

    path = _file(tmp_path, SWEPT)
    r = animat(command, str(path), "--out", str(tmp_path / "j"), "--workers", "1", "--format", "json")
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)  # the whole of stdout is one JSON document
    run_dir = Path(doc["run_dir"])
    assert doc["status"] == "complete" and doc["exit_code"] == 0
    assert doc["summary"] == json.loads((run_dir / "summary.json").read_text())
    r = animat(command, str(path), "--out", str(tmp_path / "c"), "--workers", "1", "--format", "csv")
    assert r.returncode == 0, r.stderr
    rows = list(csvlib.DictReader(r.stdout.splitlines()))
    summary = json.loads(next((tmp_path / "c").glob("*/*/summary.json")).read_text())
    expected = [(str(i), str(c["params"]["agent.modules.critic.lam"]), name, m["mean"])
                for i, c in enumerate(summary["cells"]) for name, m in c["metrics"].items()]
    assert [(w["cell"], w["agent.modules.critic.lam"], w["metric"], float(w["mean"])) for w in rows] == expected
    bad = animat(command, str(path), "--format", "xml")
    assert bad.returncode == 2 and bad.stderr.strip() == "--format: expected table, json or csv, got 'xml'"
