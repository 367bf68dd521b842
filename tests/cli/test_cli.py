"""The CLI: typer's runner for the commands, real subprocesses for each exit code."""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

from typer.testing import CliRunner

from animat.cli.main import app

ROOT = Path(__file__).resolve().parents[2]
REPEATED = ROOT / "scenarios" / "ch2_random_walk_repeated.yaml"
runner = CliRunner()

SMALL = textwrap.dedent("""\
    name: small
    runs: 3
    world: {type: random_walk, states: 5}
    agent:
      modules:
        code: {type: onehot, inputs: {index: world.state}, size: 5}
        critic: {type: td_critic, inputs: {features: code.out, reward: world.reward, done: world.done}, lam: 0.5}
    schedule: {trials: 5}
    expect:
      trial_steps: {mean: ">= 1"}
    """)


def animat(*args, **kw):
    return subprocess.run([sys.executable, "-m", "animat.cli.main", *args], capture_output=True, text=True,
                          timeout=300, **kw)


def test_help_is_fast():
    t0 = time.perf_counter()
    proc = animat("--help")
    assert proc.returncode == 0 and "reproduce" in proc.stdout
    assert time.perf_counter() - t0 < 3.0  # a subprocess start included; the import itself is lazy
    bad = animat("--bogus")
    assert bad.returncode == 2 and "No such option: --bogus" in bad.stderr and "Traceback" not in bad.stderr


def test_help_does_not_import_numpy():
    code = "import sys; sys.argv=['animat','--help']\nimport animat.cli.main as m\nprint('numpy' in sys.modules)"
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.stdout.strip() == "False"


def test_validate_ok_and_invalid(tmp_path):
    good = tmp_path / "good.yaml"
    good.write_text(SMALL)
    res = runner.invoke(app, ["validate", str(good)])
    assert res.exit_code == 0
    assert "ok — 2 modules (code, critic), world random_walk, 3 runs" in res.output
    bad = tmp_path / "bad.yaml"
    bad.write_text(SMALL.replace("lam: 0.5", "lam: 5"))
    res = runner.invoke(app, ["validate", str(bad)])
    assert res.exit_code == 2
    assert f"{bad}:7:106: agent.modules.critic.lam: Input should be less than or equal to 1 (got 5)" in res.output
    assert "Traceback" not in res.output


def test_modules_and_describe():
    res = runner.invoke(app, ["modules"])
    assert res.exit_code == 0 and "td_critic" in res.output and "random_walk" in res.output
    res = runner.invoke(app, ["describe", "td_critic"])
    assert res.exit_code == 0
    assert "lam" in res.output and "trace decay λ" in res.output and "td_error" in res.output
    res = runner.invoke(app, ["describe", "td_critc"])
    assert res.exit_code == 2 and "did you mean 'td_critic'?" in res.output


def test_exit_0_writes_the_run_directory(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text(SMALL)
    proc = animat("run", str(f), "--out", str(tmp_path / "runs"), "--quiet")
    assert proc.returncode == 0, proc.stderr
    (run_dir,) = (tmp_path / "runs" / "small").iterdir()
    summary = json.loads((run_dir / "summary.json").read_text())
    assert set(summary) >= {"scenario", "status", "seed", "runs", "metrics", "expect", "cells"}
    assert summary["status"] == "complete" and summary["runs"] == 3
    m = summary["metrics"]["trial_steps"]
    assert set(m) == {"mean", "sd", "ci95", "n", "values"} and m["n"] == 3
    assert summary["expect"][0] == {"metric": "trial_steps", "rule": "mean >= 1", "observed": m["mean"],
                                    "pass": True}
    files = ("scenario.yaml", "metrics.csv", "checkpoints/job-0000.npz", "figures/00-learning_curve-trial_steps.png")
    for name in files:
        assert (run_dir / name).exists(), name
    assert len((run_dir / "metrics.csv").read_text().splitlines()) == 1 + 3 * 5


def test_exit_1_when_an_expectation_fails(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text(SMALL.replace('">= 1"', '"<= 0"'))
    proc = animat("run", str(f), "--out", str(tmp_path), "--quiet")
    assert proc.returncode == 1
    assert "FAIL" in proc.stdout


def test_exit_2_on_invalid_input_without_traceback(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text(SMALL.replace("type: td_critic", "type: td_critc"))
    proc = animat("run", str(f), "--out", str(tmp_path))
    assert proc.returncode == 2
    assert "unknown module type 'td_critc'; did you mean 'td_critic'?" in proc.stderr
    assert "Traceback" not in proc.stderr
    assert not list(tmp_path.glob("small*"))  # nothing is written for an invalid file
    proc = animat("run", str(tmp_path / "missing.yaml"))
    assert proc.returncode == 2 and "missing.yaml:1:1: file: cannot read: No such file or directory" in proc.stderr


def test_exit_130_on_sigint_then_resume(tmp_path):
    out = tmp_path / "runs"
    # 100 runs: about 4 s of work, so that the Ctrl-C a second in still finds it running (10 runs, fine
    # until the critic was compiled, were done in about a second)
    args = ["run", str(REPEATED), "--out", str(out), "--quiet", "--no-figures", "--workers", "1",
            "--set", "runs=100", "--set", "sweep.agent.modules.critic.lam=[0.3]", "--set", "expect=[]"]
    proc = subprocess.Popen([sys.executable, "-m", "animat.cli.main", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while time.time() < deadline and not list(out.glob("*/*/run.json")):
        time.sleep(0.05)
    time.sleep(1.0)  # let it run some ticks
    os.kill(proc.pid, signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    (run_dir,) = out.glob("*/*")
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["status"] == "interrupted"
    assert f"animat run --resume {run_dir}" in stdout
    assert (run_dir / "checkpoints" / "job-0000.npz").exists()
    resumed = animat("run", "--resume", str(run_dir), "--quiet", "--no-figures")
    assert resumed.returncode == 0, resumed.stderr
    assert json.loads((run_dir / "summary.json").read_text())["status"] == "complete"
    whole = animat(*args[:3], str(tmp_path / "whole"), *args[4:])
    assert whole.returncode == 0
    (whole_dir,) = (tmp_path / "whole").glob("*/*")
    assert (whole_dir / "metrics.csv").read_text() == (run_dir / "metrics.csv").read_text()


def test_sweep_grid(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text(SMALL)
    proc = animat("sweep", str(f), "--grid", "agent.modules.critic.lam=0.0,1.0", "--out", str(tmp_path),
                  "--quiet", "--workers", "2")
    assert proc.returncode == 0, proc.stderr
    summary = json.loads(next(tmp_path.glob("small/*/summary.json")).read_text())
    assert [c["params"] for c in summary["cells"]] == [{"agent.modules.critic.lam": 0.0},
                                                       {"agent.modules.critic.lam": 1.0}]
    assert len(summary["expect"]) == 2  # the per-cell rule is judged in each cell
    header = next(tmp_path.glob("small/*/metrics.csv")).read_text().splitlines()[0]
    assert header.startswith("cell,agent.modules.critic.lam,run,phase,trial,trial_steps")
