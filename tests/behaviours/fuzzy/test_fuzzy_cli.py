"""Rule files from scenarios (paths relative to the scenario, located errors) and `animat fuzzy`."""

import textwrap

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from animat.behaviours.fuzzy import load_rules
from animat.cli.main import app
from animat.dsl import ScenarioError, load_scenario

runner = CliRunner()

RULES = textwrap.dedent("""\
    inputs:
      x: {range: [0, 1], terms: {low: {mean: 0.25, width: 0.1}, high: {mean: 0.75, width: 0.2}}}
      y: {range: [0, 1], terms: {low: {mean: 0.25, width: 0.15}, high: {mean: 0.75, width: 0.1}}}
    outputs:
      out: {terms: {inside: 2, outside: -2}}
    rules:
      - if x is low and y is low then out is inside
      - if x is high and y is high then out is inside
      - if x is low and y is high then out is outside with weight 0.5
      - {if: {x: high}, then: {out: outside}}
    """)

SCENARIO = textwrap.dedent("""\
    name: seeded
    seed: 1
    runs: 2
    world: {type: sampler, target: [{x_shape: {width: 0.2}}]}
    agent:
      modules:
        code:
          type: gbf
          inputs: {x: world.x, credit: prev(out.credit), error: prev(critic.td_error)}
          units: 4
          learning: reinforcement
          init: {rules: rules/r.yaml}
        critic:
          type: td_critic
          inputs: {features: code.phi, reward: world.reward, done: world.done}
          initial_value: 0.5
        out:
          type: bernoulli_actor
          inputs: {features: code.phi, error: critic.td_error}
          init: {rules: rules/r.yaml}
      commands: {action: out.action}
    schedule:
      max_steps: 1
      phases: [{name: test, trials: 5, learn: false, deterministic: true}]
    """)


@pytest.fixture
def project(tmp_path):
    (tmp_path / "rules").mkdir()
    (tmp_path / "rules" / "r.yaml").write_text(RULES)
    (tmp_path / "s.yaml").write_text(SCENARIO)
    return tmp_path


def problems(path, sets=()):
    with pytest.raises(ScenarioError) as info:
        load_scenario(str(path), list(sets))
    return [str(p).replace(str(path.parent), "D") for p in info.value.problems]


def test_a_rule_path_is_relative_to_the_scenario_file(project, monkeypatch):
    monkeypatch.chdir("/")
    s = load_scenario(str(project / "s.yaml"))
    assert s.module_params["code"].init.rules == str(project / "rules" / "r.yaml")
    assert s.resolved()["agent"]["modules"]["out"]["init"]["rules"] == str(project / "rules" / "r.yaml")


def test_problems_in_the_rule_file_are_reported_at_its_lines(project):
    (project / "rules" / "r.yaml").write_text(RULES.replace("then out is outside with", "then out is outsid with"))
    assert problems(project / "s.yaml") == [
        "D/rules/r.yaml:9:43: rules[2]: unknown value 'outsid' of output 'out'; did you mean 'outside'? "
        "(a number or a term: inside, outside)"]


def test_a_missing_rule_file_and_a_mismatch_are_located_in_the_scenario(project):
    assert problems(project / "s.yaml", ["agent.modules.out.init.rules=rules/nope.yaml"]) == [
        "--set:1:30: agent.modules.out.init.rules: cannot read rule file D/rules/nope.yaml: no such file "
        "(got 'rules/nope.yaml')"]
    assert problems(project / "s.yaml", ["agent.modules.code.units=5"]) == [
        "D/s.yaml:8:7: agent.modules.code: init.rules: units is 5 but D/rules/r.yaml has 4 rules (one unit per rule)",
        "D/s.yaml:18:7: agent.modules.out: init.rules: 5 features but D/rules/r.yaml has 4 rules (the features must "
        "come from a coder seeded with the same rules: one unit per rule)"]
    assert problems(project / "s.yaml", ["agent.modules.out.init.output=value"]) == [
        "D/s.yaml:20:13: agent.modules.out.init: unknown output 'value' of D/rules/r.yaml (outputs: out)"]


def test_fuzzy_check_prints_the_rule_table(project):
    result = runner.invoke(app, ["fuzzy", "check", str(project / "rules" / "r.yaml")])
    assert result.exit_code == 0, result.output
    last = result.output.splitlines()[-1]
    assert last == f"{project / 'rules' / 'r.yaml'}: ok — 4 rules, 2 inputs (x, y), 1 output (out)"
    assert "high (0.75 ± 0.2)" in result.output and "any" in result.output


def test_fuzzy_check_of_a_broken_file_exits_2(project):
    bad = project / "bad.yaml"
    bad.write_text(RULES.replace("if x is low and y is low", "if x is low and z is low"))
    result = runner.invoke(app, ["fuzzy", "check", str(bad)])
    assert result.exit_code == 2
    assert result.output == (f"{bad}:7:21: rules[0]: unknown input 'z' (inputs: x, y)\n"
                             "1 problem found\n")


def test_fuzzy_plot_writes_a_png(project):
    out = project / "rules.png"
    result = runner.invoke(app, ["fuzzy", "plot", str(project / "rules" / "r.yaml"), "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_fuzzy_extract_reads_the_seed_back_from_a_run(project):
    result = runner.invoke(app, ["run", str(project / "s.yaml"), "--out", str(project / "runs"), "--quiet",
                                 "--no-figures", "--workers", "1"])
    assert result.exit_code == 0, result.output
    run_dir = next((project / "runs" / "seeded").iterdir())
    out = project / "back.yaml"
    result = runner.invoke(app, ["fuzzy", "extract", str(run_dir), "--module", "code", "--run", "1", "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert f"written: {out}" in result.output
    back, orig = load_rules(str(out)), load_rules(str(project / "rules" / "r.yaml"))
    assert [r.conditions for r in back.rules] == [r.conditions for r in orig.rules]
    assert back.output_names == ["critic", "out"]  # one output per layer that reads code.phi
    np.testing.assert_allclose([r.consequents["out"] for r in back.rules], [2, 2, -2, -2], rtol=1e-12)
    np.testing.assert_allclose([r.consequents["critic"] for r in back.rules], 0.5)
    np.testing.assert_allclose([r.weight for r in back.rules], [1, 1, 0.5, 1], rtol=1e-12)
    extracted = yaml.safe_load(out.read_text())["extracted"]
    assert extracted["module"] == "code" and extracted["run"] == 1
    assert [u["tilt_deg"] for u in extracted["units"]] == [0.0] * 4
    result = runner.invoke(app, ["fuzzy", "extract", str(run_dir), "--module", "cod"])
    assert result.exit_code == 2
    assert result.output == f"{run_dir}: no gbf module 'cod'; did you mean 'code'? (gbf modules: code)\n"
