"""animat explain: the module graph as a picture, and one tick of a run re-run exactly."""

import textwrap
from pathlib import Path

import numpy as np
from typer.testing import CliRunner

from animat.cli.main import app
from animat.dsl import load_scenario
from animat.explain import layout
from animat.runs import load_npz

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()

MAZE = textwrap.dedent("""\
    name: maze-rec
    seed: 7
    runs: 3
    world:
      type: grid_maze
      layout: ["A . . .", ". H . .", ". . . G"]
    agent:
      modules:
        critic:
          type: td_critic
          inputs: {features: world.onehot, reward: world.reward, done: world.done}
          lr: 0.2
          initial_value: 1.0
        actor:
          type: preference_actor
          inputs: {context: world.cell, error: critic.td_error, allowed: world.allowed}
          actions: 4
          contexts: 12
          lr: 0.2
          noise: 0.1
          trace: 0.5
      commands: {action: actor.action}
    schedule: {trials: 5, max_steps: 200}
    record:
      - {port: world.cell, every: tick}
      - {port: actor.action, every: tick}
      - {port: critic.td_error, every: tick}
    """)


def test_layout_columns_wires_and_delays():
    pic = layout(load_scenario(str(ROOT / "scenarios" / "ch6_local_navigation.yaml")))
    cols = {n: pic.nodes[n].column for n in ("world", "eyes", "code", "critic", "actor", "steer", "learned")}
    assert cols == {"world": 0, "eyes": 1, "code": 2, "critic": 3, "actor": 4, "steer": 5, "learned": 6}
    assert pic.nodes["world commands"].column == 7 and pic.nodes["world commands"].inputs == ["drive"]
    assert ("learned", "command", "world commands", "drive", "command") in pic.edges
    assert ("world", "reward", "critic", "reward", "tick") in pic.edges
    assert pic.nodes["world"].outputs == ["reward", "done"]  # only the outputs something reads
    x = layout(load_scenario(str(ROOT / "scenarios" / "ch4_x_task.yaml")))
    assert ("out", "credit", "code", "credit", "prev") in x.edges  # code reads prev(out.credit)
    assert ("critic", "td_error", "code", "error", "prev") in x.edges


def test_explain_draws_svg_with_every_module(tmp_path):
    out = tmp_path / "x.svg"
    r = runner.invoke(app, ["explain", str(ROOT / "scenarios" / "ch4_x_task.yaml"), "-o", str(out)])
    assert r.exit_code == 0, r.output
    svg = out.read_text()
    for title in ("world (sampler)", "code (gbf)", "critic (td_critic)", "out (bernoulli_actor)", "world commands",
                  "prev(): one tick later"):
        assert title in svg
    png = tmp_path / "x.png"
    assert runner.invoke(app, ["explain", str(ROOT / "scenarios" / "ch4_x_task.yaml"), "-o", str(png)]).exit_code == 0
    assert png.read_bytes()[:4] == b"\x89PNG"
    bad = runner.invoke(app, ["explain", str(ROOT / "scenarios" / "ch4_x_task.yaml"), "-o", str(tmp_path / "x.txt")])
    assert bad.exit_code == 2 and "must end in .svg or .png" in bad.output


def _run_dir(tmp_path) -> Path:
    f = tmp_path / "maze.yaml"
    f.write_text(MAZE)
    r = runner.invoke(app, ["run", str(f), "--out", str(tmp_path / "runs"), "-q", "--no-figures"])
    assert r.exit_code == 0, r.output
    return next((tmp_path / "runs" / "maze-rec").iterdir())


def _probe(probes, port, run, trial, step):
    m = (probes[f"{port}/run"] == run) & (probes[f"{port}/trial"] == trial) & (probes[f"{port}/step"] == step)
    return probes[f"{port}/value"][m][0]


def test_explain_a_tick_shows_what_the_run_recorded(tmp_path):
    d = _run_dir(tmp_path)
    probes = load_npz(d / "probes.npz")
    out = tmp_path / "tick.svg"
    r = runner.invoke(app, ["explain", "--run", str(d), "--trial", "3", "--tick", "4", "--run-index", "1",
                            "-o", str(out)])
    assert r.exit_code == 0, r.output
    lines = r.output.splitlines()
    assert lines[0] == "run 1, phase main, trial 3, tick 4 (re-run from the scenario and seed)"
    cell = int(_probe(probes, "world.cell", 1, 2, 4))
    action = int(_probe(probes, "actor.action", 1, 2, 4))
    delta = float(_probe(probes, "critic.td_error", 1, 2, 4))
    text = {ln.split()[1]: ln for ln in lines if ln.startswith("  in ") or ln.startswith("  out ")}
    assert text["context"].split()[-1] == str(cell)
    assert text["action"].split()[-1] == str(action)
    assert text["td_error"].split()[-1] == f"{delta:.4g}"
    assert f"{delta:.4g}" in out.read_text()  # the value beside its port in the picture


def test_explain_a_tick_that_never_was(tmp_path):
    d = _run_dir(tmp_path)
    steps = np.loadtxt(d / "metrics.csv", delimiter=",", skiprows=1, usecols=3)
    first = int(steps[0])  # run 0, trial 1 lasted this many transitions: ticks 0..first
    r = runner.invoke(app, ["explain", "--run", str(d), "--trial", "1", "--tick", str(first + 1)])
    assert r.exit_code == 2
    assert f"trial 1 of run 0 (phase main) has ticks 0..{first}; there is no tick {first + 1}" in r.output
    r = runner.invoke(app, ["explain", "--run", str(d), "--trial", "9"])
    assert r.exit_code == 2 and "run 0 has no trial 9 in phase main" in r.output
    r = runner.invoke(app, ["explain", "--run", str(d), "--run-index", "3"])
    assert r.exit_code == 2 and "--run-index: 3 is not a run (the run has runs 0..2)" in r.output
