"""Nothing a run writes lies outside its run directory: a figure's ``file:`` and a metric's name are
plain file names (exit 2, located), and the figure writer refuses any other name; text with a
file name's non-UTF-8 bytes is still written."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from animat.dsl import ScenarioError, load_scenario
from animat.rundir import RunDirError, atomic_write, inside, name_problem

WALK = """\
name: walk
seed: 7
runs: 2
world: {{type: random_walk, states: 5}}
agent:
  modules:
    code: {{type: onehot, inputs: {{index: world.state}}, size: 5}}
    critic:
      type: td_critic
      inputs: {{features: code.out, reward: world.reward, done: world.done}}
      lr: 0.1
schedule: {{trials: 3}}
metrics:
  - {{name: {metric}, rms: [critic.weights, world.ideal], summary: last}}
figures:
  - {{kind: learning_curve, metric: {metric}{file}}}
"""


def scenario_file(tmp: Path, metric: str = "rms_error", file: str | None = None) -> Path:
    path = tmp / "walk.yaml"
    path.write_text(WALK.format(metric=metric, file="" if file is None else f", file: '{file}'"))
    return path


def animat(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "animat.cli.main", *args], cwd=cwd, capture_output=True,
                          text=True, timeout=120)


@pytest.mark.parametrize("file", ["/tmp/victim.png", "../../victim.png", "sub/x.png", "..", ".hidden.png",
                                  "victim.txt", "a\\\\b.png"])
def test_a_figure_file_that_is_not_a_plain_png_name_is_a_located_error(tmp_path, file):
    path = scenario_file(tmp_path, file=file)
    with pytest.raises(ScenarioError) as err:
        load_scenario(str(path))
    (p,) = err.value.problems
    assert (p.line, p.path) == (16, "figures[0].file"), str(err.value)


def test_an_absolute_figure_file_is_refused_by_validate_and_run_and_the_file_is_untouched(tmp_path):
    victim = tmp_path / "victim.png"
    victim.write_text("keep me")
    path = scenario_file(tmp_path, file=str(victim))
    for cmd in (["validate", str(path)], ["run", str(path), "--out", str(tmp_path / "runs"), "-q"]):
        r = animat(*cmd, cwd=tmp_path)
        assert r.returncode == 2, (cmd, r.stdout, r.stderr)
        assert f"{path}:16:" in r.stderr and "figures[0].file: a folder in the name" in r.stderr
        assert "Traceback" not in r.stderr
    assert victim.read_text() == "keep me"
    assert not (tmp_path / "runs").exists()


def test_a_metric_name_with_a_folder_is_a_located_error(tmp_path):
    path = scenario_file(tmp_path, metric="../../../../m")
    r = animat("run", str(path), "--out", str(tmp_path / "runs"), "-q", cwd=tmp_path)
    assert r.returncode == 2
    assert f"{path}:14:" in r.stderr and "metrics[0].name: a metric name may name a figure file" in r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["walk.yaml"]


def test_a_plain_figure_file_is_written_in_figures(tmp_path):
    path = scenario_file(tmp_path, file="curve.png")
    r = animat("run", str(path), "--out", str(tmp_path / "runs"), "-q", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    (fig,) = tmp_path.glob("runs/walk/*/figures/*.png")
    assert fig.name == "curve.png"


def test_the_figure_writer_refuses_a_name_that_leaves_figures(tmp_path, capsys):
    """A kind whose default name would leave figures/ (built past validation) is not drawn."""
    from animat.plots import draw_figures
    from animat.registry import FIGURES

    path = scenario_file(tmp_path)
    scenario = load_scenario(str(path))
    bad = FIGURES["learning_curve"].model_construct(kind="learning_curve", metric="rms_error",
                                                    file="../../escaped.png", title="", xlabel="",
                                                    ylabel="", log=False, ylim=None)
    scenario.figures = [bad]
    figdir = tmp_path / "run" / "figures"
    assert draw_figures(scenario, {}, {}, figdir) == []
    assert "figure ../../escaped.png was not drawn: RunDirError" in capsys.readouterr().err
    assert not list(tmp_path.rglob("escaped.png"))


def test_inside_and_name_problem():
    assert inside(Path("/r/figures"), "a.png") == Path("/r/figures/a.png")
    for name in ("", "/etc/passwd", "../a", "a/b", ".", "..", ".lock", "x\x00y", "é" * 200):
        assert name_problem(name) is not None, name
        with pytest.raises(RunDirError, match="refused"):
            inside(Path("/r"), name)
    assert name_problem("trial-steps.v2.png") is None


def test_atomic_write_writes_text_with_a_file_names_non_utf8_bytes(tmp_path):
    name = b"run-\xff".decode("utf-8", "surrogateescape")  # what os.listdir gives for that byte
    atomic_write(tmp_path / "page.html", f"<code>{name}</code>")
    assert (tmp_path / "page.html").read_text(encoding="utf-8") == "<code>run-\\xff</code>"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["page.html"]
