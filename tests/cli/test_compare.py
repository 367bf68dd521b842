"""animat compare: several run directories' learning curves on one plot."""

import textwrap

import numpy as np
from typer.testing import CliRunner

from animat.cli.main import app
from animat.plots.curves import read_metrics_csv

WALK = textwrap.dedent("""\
    name: walk-{lam}
    seed: 3
    runs: 2
    world: {{type: random_walk, states: 5}}
    agent:
      modules:
        code: {{type: onehot, inputs: {{index: world.state}}, size: 5}}
        critic: {{type: td_critic, inputs: {{features: code.out, reward: world.reward, done: world.done}}, lam: {lam}}}
    schedule: {{trials: 4}}
    """)


def _run(tmp_path, lam):
    path = tmp_path / f"w{lam}.yaml"
    path.write_text(WALK.format(lam=lam))
    out = tmp_path / "runs"
    r = CliRunner().invoke(app, ["run", str(path), "--out", str(out), "-q", "--no-figures"])
    assert r.exit_code == 0, r.output
    return next((out / f"walk-{lam}").iterdir())


def test_two_runs_on_one_plot(tmp_path):
    a, b = _run(tmp_path, 0.0), _run(tmp_path, 0.9)
    fig = tmp_path / "c.png"
    r = CliRunner().invoke(app, ["compare", str(a), str(b), "--log", "-o", str(fig)])
    assert r.exit_code == 0, r.output
    assert fig.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    t = read_metrics_csv(a)
    assert t["run"].tolist() == [0, 0, 0, 0, 1, 1, 1, 1]
    assert t["phase"].tolist() == ["main"] * 8
    assert np.all(t["trial_steps"] >= 2)  # a walk from the centre of 5 states takes at least 2 steps


def test_errors_are_one_line(tmp_path):
    a = _run(tmp_path, 0.0)
    r = CliRunner().invoke(app, ["compare", str(a), "--metric", "balance", "-o", str(tmp_path / "c.png")])
    assert r.exit_code == 2
    assert r.output.strip() == ("walk-0.0: no column 'balance' in metrics.csv "
                                "(columns: run, phase, trial, trial_steps, trial_return, truncated)")
    r = CliRunner().invoke(app, ["compare", str(a), str(a), "--label", "x", "-o", str(tmp_path / "c.png")])
    assert r.exit_code == 2
    assert r.output.strip() == "--label: 2 labels expected (one per DIR), got 1"
    r = CliRunner().invoke(app, ["compare", str(tmp_path), "-o", str(tmp_path / "c.png")])
    assert r.exit_code == 2
    assert r.output.startswith(f"{tmp_path}: not a finished run directory")


SAME = WALK.replace("name: walk-{lam}", "name: walk").replace("seed: 3", "seed: {seed}").replace("runs: 2", "runs: 4")


def _same(tmp_path, lam, seed=3):
    path = tmp_path / f"s{lam}-{seed}.yaml"
    path.write_text(SAME.format(lam=lam, seed=seed))
    r = CliRunner().invoke(app, ["run", str(path), "--out", str(tmp_path / f"runs{lam}-{seed}"), "-q",
                                 "--no-figures"])
    assert r.exit_code == 0, r.output
    return next((tmp_path / f"runs{lam}-{seed}" / "walk").iterdir())


def test_two_runs_of_one_scenario_are_labelled_by_what_differs(tmp_path):
    from animat.compare import run_labels

    a, b = _same(tmp_path, 0.0), _same(tmp_path, 0.9)
    assert run_labels([a, b], ["walk", "walk"]) == ["walk (lam=0.0)", "walk (lam=0.9)"]
    r = CliRunner().invoke(app, ["compare", str(a), str(b), "-o", str(tmp_path / "c.png")], env={"COLUMNS": "200"})
    assert r.exit_code == 0, r.output
    assert "paired by seed: each run against walk (lam=0.0)" in r.output


def test_compare_reports_paired_differences_per_seed(tmp_path):
    import json

    a, b = _same(tmp_path, 0.0), _same(tmp_path, 0.9)
    r = CliRunner().invoke(app, ["compare", str(a), str(b), "-o", str(tmp_path / "c.png")], env={"COLUMNS": "200"})
    va = np.array(json.loads((a / "summary.json").read_text())["metrics"]["trial_return"]["values"])
    vb = np.array(json.loads((b / "summary.json").read_text())["metrics"]["trial_return"]["values"])
    d = vb - va  # run r against run r: the same seed
    half = 3.182 * d.std(ddof=1) / 2  # t(3), n = 4
    row = next(ln for ln in r.output.splitlines() if ln.startswith("│ trial_return"))
    cells = [c.strip() for c in row.strip("│").split("│")]
    assert cells[1:] == ["walk (lam=0.9)", f"{va.mean():.4g}", f"{vb.mean():.4g}", f"{d.mean():.4g}",
                         f"[{d.mean() - half:.4g}, {d.mean() + half:.4g}]", "4"]
    other = _same(tmp_path, 0.9, seed=4)  # other seeds: nothing to pair
    r = CliRunner().invoke(app, ["compare", str(a), str(other), "-o", str(tmp_path / "c.png")],
                           env={"COLUMNS": "200"})
    assert r.exit_code == 0 and "means (not paired)" in r.output
    assert "not paired: the runs do not share their seeds" in r.output


def test_format_json_and_csv_give_the_paired_differences_for_scripts(tmp_path):
    import csv
    import json

    from animat.compare import paired_table

    a, b = _run(tmp_path, 0.0), _run(tmp_path, 0.9)
    fig = tmp_path / "c.png"
    r = CliRunner().invoke(app, ["compare", str(a), str(b), "-o", str(fig), "--format", "json"])
    assert r.exit_code == 0, r.output
    doc = json.loads(r.output)  # the whole of stdout is one JSON document
    summaries = [json.loads((d / "summary.json").read_text()) for d in (a, b)]
    rows, note = paired_table(summaries)
    assert doc["figure"] == str(fig) and doc["labels"] == ["walk-0.0", "walk-0.9"] and doc["note"] == note
    assert [(p["metric"], p["delta"]) for p in doc["paired"]] == [(w["metric"], w["paired"]["mean"]) for w in rows]
    r = CliRunner().invoke(app, ["compare", str(a), str(b), "-o", str(fig), "--format", "csv"])
    assert r.exit_code == 0, r.output
    table = list(csv.DictReader(r.output.splitlines()))
    assert [(t["metric"], float(t["mean_run"])) for t in table] == [(w["metric"], w["mean_b"]) for w in rows]
