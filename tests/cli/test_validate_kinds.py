"""``animat validate`` takes every file kind the other commands take (issue 31: a tuning file of only
``name:`` and ``tune:`` was refused with "agent: required key is missing" although ``animat tune`` ran it)."""

from pathlib import Path

from typer.testing import CliRunner

from animat.cli.main import app

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()
WALK = ("name: walk\nruns: 3\nworld: {type: random_walk, states: 5}\nagent:\n  modules:\n"
        "    code: {type: onehot, inputs: {index: world.state}, size: 5}\n"
        "    critic: {type: td_critic, lr: 0.01,\n"
        "             inputs: {features: code.out, reward: world.reward, done: world.done}}\n"
        "schedule: {trials: 5}\nmetrics:\n  - {name: rms_error, rms: [critic.weights, world.ideal]}\n")


def _tuning(tmp_path, objective: str, more: str = "  settings: 4\n  runs: 2\n") -> Path:
    (tmp_path / "walk.yaml").write_text(WALK)
    tuning = tmp_path / "tuning.yaml"
    tuning.write_text("name: walk-tuning\ntune:\n  variants: [walk.yaml]\n"
                      "  space: {agent.modules.critic.lr: {log: [0.001, 0.1]}}\n"
                      f"  objective: {{metric: {objective}, direction: minimize}}\n{more}")
    return tuning


def test_a_tuning_file_of_name_and_tune_validates_as_animat_tune_reads_it(tmp_path):
    tuning = _tuning(tmp_path, "rms_error")
    res = runner.invoke(app, ["validate", str(tuning)])
    assert res.exit_code == 0, res.output
    assert res.output == (f"{tuning}: ok — tuning file: 1 variant (walk), 4 settings × 2 seeds, "
                          f"confirmed on 3 runs (run it with animat tune {tuning})\n")


def test_a_broken_tuning_file_is_located(tmp_path):
    tuning = _tuning(tmp_path, "rms_eror")
    res = runner.invoke(app, ["validate", str(tuning)])
    assert res.exit_code == 2
    assert res.output == (f"{tuning}:5:23: tune.objective.metric: 'rms_eror' is not a metric of walk (metrics: "
                          "trial_steps, trial_return, trials, rms_error)\n1 problem found\n")


def test_a_rule_file_validates_as_fuzzy_check_reads_it():
    rules = ROOT / "scenarios" / "rules" / "pole_push.yaml"
    res = runner.invoke(app, ["validate", str(rules)])
    assert res.exit_code == 0, res.output
    assert res.output == (f"{rules}: ok — rule file: 4 rules, inputs position, velocity, angle, spin, outputs push "
                          f"(animat fuzzy check {rules} prints its tables)\n")


def test_a_broken_rule_file_is_located(tmp_path):
    rules = tmp_path / "rules.yaml"
    text = (ROOT / "scenarios" / "rules" / "pole_push.yaml").read_text()
    rules.write_text(text.replace("push the cart", "push the cart", 1).replace("inputs:", "inputs:", 1)
                     .replace("angle is left", "angel is left"))
    res = runner.invoke(app, ["validate", str(rules)])
    assert res.exit_code == 2
    assert "unknown input 'angel'" in res.output and "Traceback" not in res.output


def test_a_directory_is_named_as_what_it_is(tmp_path):
    res = runner.invoke(app, ["validate", str(tmp_path)])
    assert res.exit_code == 2
    assert "a directory; validate takes a scenario, a tuning file or a rule file" in res.output
