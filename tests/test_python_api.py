"""The Python API (animat/api.py, docs/python.md): every example of the page runs; animat.run gives the
command's numbers byte for byte; errors are the located problems; a temporary run directory goes with
its Run."""

import gc
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

import animat
from animat.rundir import RunDirError

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "python.md"
WALK = ROOT / "scenarios" / "ch2_random_walk_repeated.yaml"


def test_every_example_of_python_md_runs_in_order(monkeypatch, capsys):
    monkeypatch.chdir(ROOT)
    blocks = re.findall(r"```python\n(.*?)```", DOC.read_text(), re.S)
    assert len(blocks) >= 6
    namespace: dict = {}
    for block in blocks:
        exec(compile(block, str(DOC), "exec"), namespace)
    out = capsys.readouterr().out
    assert "complete" in out and "did you mean 'lam'" in out
    assert namespace["run"].status == "complete" and namespace["again"].metrics.equals(namespace["run"].metrics)


def test_run_writes_what_the_command_writes_byte_for_byte(tmp_path):
    cli = subprocess.run([sys.executable, "-m", "animat.cli.main", "run", str(WALK), "--set", "runs=10",
                          "--out", str(tmp_path / "cli"), "-q", "--no-figures"], capture_output=True, text=True,
                         timeout=300)
    assert cli.returncode == 0, cli.stderr
    (cli_dir,) = (tmp_path / "cli").glob("*/*")
    api = animat.run(str(WALK), runs=10, out=tmp_path / "api", figures=False)
    assert api.dir.parent.parent == tmp_path / "api"
    assert (api.dir / "metrics.csv").read_bytes() == (cli_dir / "metrics.csv").read_bytes()
    a, b = (json.loads((d / "summary.json").read_text()) for d in (api.dir, cli_dir))
    a.pop("elapsed_s"), b.pop("elapsed_s")
    assert a == b
    import pandas as pd

    assert api.metrics.equals(pd.read_csv(cli_dir / "metrics.csv", dtype={"phase": str}))
    assert list(api.cells["agent.modules.critic.lam"]) == [0.0, 0.1, 0.3, 0.5, 0.7, 0.9, 1.0]
    assert api.verdicts["pass"].tolist() == [e["pass"] for e in b["expect"]]


def test_a_scenario_with_problems_raises_its_located_problems_and_runs_nothing(tmp_path):
    with pytest.raises(animat.ScenarioError) as exc:
        animat.run(str(WALK), {"agent.modules.critic.lamda": 0.5}, out=tmp_path)
    (problem,) = exc.value.problems
    assert (problem.file, problem.line, problem.path) == ("--set", 1, "agent.modules.critic.lamda")
    assert not any(tmp_path.iterdir())
    with pytest.raises(animat.ScenarioError, match=r"<string>:1:1"):
        animat.run("name: x\n")
    with pytest.raises(FileNotFoundError, match="nowhere.yaml: cannot read the scenario"):
        animat.run("nowhere.yaml")
    with pytest.raises(TypeError, match="a mapping"):
        animat.run(str(WALK), "runs=3")


def test_a_temporary_run_directory_is_removed_with_its_run():
    run = animat.run(str(WALK), {"sweep.agent.modules.critic.lam": [0.5], "expect": []}, runs=2, figures=False)
    where = run.dir
    assert (where / "summary.json").exists()
    del run
    gc.collect()
    assert not where.exists()


def test_load_run_refuses_what_is_not_a_finished_run_directory(tmp_path):
    with pytest.raises(RunDirError, match="not a finished run directory"):
        animat.load_run(tmp_path)
    (tmp_path / "summary.json").write_text("[1]")
    with pytest.raises(RunDirError, match="not an animat summary"):
        animat.load_run(tmp_path)
