"""Exact error messages: file:line:col: path: what was expected (and did you mean ...?)."""

import textwrap

import pytest

from animat.dsl import ScenarioError, load_scenario

BASE = textwrap.dedent("""\
    name: t
    runs: 2
    world: {type: random_walk, states: 5}
    agent:
      modules:
        code: {type: onehot, inputs: {index: world.state}, size: 5}
        critic: {type: td_critic, inputs: {features: code.out, reward: world.reward, done: world.done}, lam: 0.5}
    schedule: {trials: 3}
    """)


def problems(tmp_path, text, sets=()):
    path = tmp_path / "s.yaml"
    path.write_text(text)
    with pytest.raises(ScenarioError) as info:
        load_scenario(str(path), list(sets))
    return [str(p).replace(str(path), "s.yaml") for p in info.value.problems]


def test_base_is_valid(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(BASE)
    s = load_scenario(str(path))
    assert s.graph.order == ["code", "critic"]
    assert s.graph.shapes[("critic", "weights")] == (5,)


def test_yaml_syntax_error(tmp_path):
    assert problems(tmp_path, "name: t\nworld: {type: random_walk\nagent: {}\n") == [
        "s.yaml:3:6: yaml: expected ',' or '}', but got ':' (while parsing a flow mapping at line 2, column 8)"]


def test_unknown_top_level_key(tmp_path):
    assert problems(tmp_path, BASE.replace("runs: 2", "runs: 2\nseeed: 3")) == [
        "s.yaml:3:1: seeed: unknown key 'seeed'; did you mean 'seed'?"]


def test_misspelt_module_type(tmp_path):
    assert problems(tmp_path, BASE.replace("type: td_critic", "type: td_critc")) == [
        "s.yaml:7:20: agent.modules.critic.type: unknown module type 'td_critc'; did you mean 'td_critic'?"]


def test_misspelt_world_type(tmp_path):
    assert problems(tmp_path, BASE.replace("type: random_walk", "type: randomwalk")) == [
        "s.yaml:3:15: world.type: unknown world type 'randomwalk'; did you mean 'random_walk'?"]


def test_unknown_type_without_a_near_name_lists_the_known_ones(tmp_path):
    from animat.registry import MODULES

    assert problems(tmp_path, BASE.replace("type: td_critic", "type: zzz")) == [
        f"s.yaml:7:20: agent.modules.critic.type: unknown module type 'zzz' (known: {', '.join(sorted(MODULES))})"]


def test_wrong_type_for_param(tmp_path):
    assert problems(tmp_path, BASE.replace("lam: 0.5", "lam: high")) == [
        "s.yaml:7:106: agent.modules.critic.lam: Input should be a valid number, unable to parse string"
        " as a number (got 'high')"]


def test_out_of_range_param(tmp_path):
    assert problems(tmp_path, BASE.replace("lam: 0.5", "lam: 1.5")) == [
        "s.yaml:7:106: agent.modules.critic.lam: Input should be less than or equal to 1 (got 1.5)"]


def test_unknown_param_key(tmp_path):
    assert problems(tmp_path, BASE.replace("lam: 0.5", "lamda: 0.5")) == [
        "s.yaml:7:101: agent.modules.critic.lamda: unknown key 'lamda'; did you mean 'lam'?"]


def test_unknown_port(tmp_path):
    assert problems(tmp_path, BASE.replace("features: code.out", "features: code.outt")) == [
        "s.yaml:7:50: agent.modules.critic.inputs.features: unknown port 'code.outt'; did you mean 'code.out'?"
        " (code outputs: out)"]


def test_unknown_module_in_ref(tmp_path):
    assert problems(tmp_path, BASE.replace("features: code.out", "features: coder.out")) == [
        "s.yaml:7:50: agent.modules.critic.inputs.features: unknown module 'coder'; did you mean 'code'?"]


def test_unconnected_required_input(tmp_path):
    assert problems(tmp_path, BASE.replace("reward: world.reward, ", "")) == [
        "s.yaml:7:39: agent.modules.critic.inputs: critic (td_critic) needs input 'reward' but it is not connected"]


def test_same_tick_cycle(tmp_path):
    text = textwrap.dedent("""\
        name: t
        world: {type: random_walk}
        agent:
          modules:
            code: {type: onehot, inputs: {index: world.state}, size: 5}
            a: {type: td_critic, inputs: {features: code.out, reward: b.value}}
            b: {type: td_critic, inputs: {features: code.out, reward: a.value}}
        """)
    assert problems(tmp_path, text) == [
        "s.yaml:6:8: agent.modules.a: same-tick cycle a -> b -> a; break it with prev(...)"]
    path = tmp_path / "ok.yaml"
    path.write_text(text.replace("reward: a.value", "reward: prev(a.value)"))
    assert load_scenario(str(path)).graph.order == ["code", "b", "a"]


def test_shape_mismatch(tmp_path):
    assert problems(tmp_path, BASE.replace("reward: world.reward", "reward: world.ideal")) == [
        "s.yaml:7:68: agent.modules.critic.inputs.reward: shape mismatch: critic.reward expects () but"
        " world.ideal gives (5,)"]


def test_plugin_not_listed(tmp_path):
    assert problems(tmp_path, BASE.replace("type: onehot", "type: mypkg.coders:Fancy")) == [
        "s.yaml:6:18: agent.modules.code.type: 'mypkg.coders:Fancy' is from package 'mypkg',"
        " which is not listed under plugins:"]


def test_several_errors_all_reported(tmp_path):
    text = BASE.replace("lam: 0.5", "lam: 1.5, gama: 0.9").replace("runs: 2", "runs: 0")
    assert problems(tmp_path, text) == [
        "s.yaml:2:7: runs: Input should be greater than or equal to 1 (got 0)",
        "s.yaml:7:106: agent.modules.critic.lam: Input should be less than or equal to 1 (got 1.5)",
        "s.yaml:7:111: agent.modules.critic.gama: unknown key 'gama'; did you mean 'gamma'?",
    ]


def test_override_errors_name_the_override(tmp_path):
    assert problems(tmp_path, BASE, sets=["agent.modules.critic.lam=2", "runs=x"]) == [
        "--set:1:26: agent.modules.critic.lam: Input should be less than or equal to 1 (got 2)",
        "--set:2:6: runs: Input should be a valid integer, unable to parse string as an integer (got 'x')",
    ]


def test_override_is_validated_and_applied(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(BASE)
    sets = ["agent.modules.critic.lam=0.9", "agent.modules.critic.lr={linear: [0.5, 0.0], over: 100}"]
    s = load_scenario(str(path), sets)
    p = s.module_params["critic"]
    assert p.lam == 0.9
    assert (p.lr.kind, p.lr.start, p.lr.end, p.lr.over) == ("linear", 0.5, 0.0, 100)


def test_bad_schedule(tmp_path):
    assert problems(tmp_path, BASE.replace("lam: 0.5", "lam: 0.5, lr: {linear: [0.5], over: 10}")) == [
        "s.yaml:7:115: agent.modules.critic.lr: expected linear: [start, end] with two numbers"]


def test_bad_sweep_value_points_into_the_sweep(tmp_path):
    text = BASE + "sweep:\n  agent.modules.critic.lam: [0.1, 2.0]\n"
    assert problems(tmp_path, text) == [
        "s.yaml:10:35: agent.modules.critic.lam: Input should be less than or equal to 1 (got 2.0)"]


def test_expect_metric_must_exist(tmp_path):
    text = BASE + "expect:\n  trial_stepz: {mean: '<= 3'}\n"
    assert problems(tmp_path, text) == [
        "s.yaml:10:3: expect[0]: unknown metric 'trial_stepz'; did you mean 'trial_steps'?"
        " (metrics: trial_steps, trial_return, trials)"]


def test_missing_required_key(tmp_path):
    assert problems(tmp_path, BASE.replace("name: t\n", "")) == ["s.yaml:1:1: name: required key is missing"]


def test_explicit_key_overrides_a_merged_one():
    from animat.dsl.loader import load_text

    doc = load_text("base: &b {lam: 0.5, gamma: 0.9}\nc: {<<: *b, lam: 0.9}\n")
    assert doc.data["c"] == {"lam": 0.9, "gamma": 0.9}
    with pytest.raises(ScenarioError, match="duplicate key 'lam'"):
        load_text("c: {lam: 0.5, lam: 0.9}\n")


def test_sweep_through_a_list_and_a_bad_list_index(tmp_path):
    text = BASE.replace("schedule: {trials: 3}", "schedule: {phases: [{name: a, trials: 2}]}")
    path = tmp_path / "s.yaml"
    path.write_text(text + "sweep:\n  schedule.phases.0.trials: [1, 2]\n")
    assert [c for c in load_scenario(str(path)).cells] == [{"schedule.phases.0.trials": 1},
                                                          {"schedule.phases.0.trials": 2}]
    assert problems(tmp_path, text + "sweep:\n  schedule.phases.3.trials: [1]\n") == [
        "s.yaml:10:3: sweep.schedule.phases.3.trials: 'schedule.phases.3' is not an item of the list"]


def test_record_every_must_be_a_positive_count(tmp_path):
    assert problems(tmp_path, BASE + "record: [{port: critic.value, every: 0}]\n") == [
        "s.yaml:9:38: record[0].every: expected trial, tick or a whole number >= 1 (got 0)"]


def test_a_phase_may_not_change_world_shapes(tmp_path):
    text = BASE.replace("schedule: {trials: 3}", "schedule: {phases: [{name: a, trials: 2, world: {states: 9}}]}")
    assert problems(tmp_path, text) == [
        "s.yaml:8:49: schedule.phases[0].world: a phase may not change the world's port shapes ({'states': 5} here)"]


def test_exponent_without_a_dot_is_a_number(tmp_path):
    # YAML 1.1 (PyYAML) reads 1e-3 as a string; the scenario loader reads it as YAML 1.2 does.
    path = tmp_path / "s.yaml"
    path.write_text(BASE.replace("lam: 0.5", "lam: 0.5, lr: 1e-3"))
    assert load_scenario(str(path)).module_params["critic"].lr.start == 0.001
    s = load_scenario(str(path), ["agent.modules.critic.lr=2E-4"])
    assert s.module_params["critic"].lr.start == 0.0002


def test_metric_series_names_unknown_metrics(tmp_path):
    text = BASE + "figures:\n  - {kind: metric_series, metrics: [trial_steps, trial_step], xs: [1, 2]}\n"
    assert problems(tmp_path, text) == [
        "s.yaml:10:50: figures[0].metrics[1]: unknown metric 'trial_step'; did you mean 'trial_steps'?"]


def test_alias_of_a_mapping_with_a_merge_key(tmp_path):
    # the alias revisits the node PyYAML has flattened in place; its keys are read once
    from animat.dsl.loader import load_text

    doc = load_text("a: &m {<<: {x: 1, y: 0}, y: 2}\nb: *m\n")
    assert doc.data == {"a": {"x": 1, "y": 2}, "b": {"x": 1, "y": 2}}
    with pytest.raises(ScenarioError) as info:
        load_text("a: {<<: {x: 1}, y: 2, y: 3}\n")
    assert [str(p) for p in info.value.problems] == ["<string>:1:23: a.y: duplicate key 'y'"]
