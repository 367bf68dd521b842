"""Text that cannot be a scenario is a located problem, never a traceback (issue 16's reproducers)."""

import os
import subprocess
import sys
import textwrap
import time

import pytest
import yaml

from animat.dsl import ScenarioError, load_scenario, load_scenario_text
from animat.dsl import loader as loader_mod
from animat.dsl.loader import load_text
from animat.dsl.validate import prepare

BASE = textwrap.dedent("""\
    name: small
    runs: 3
    world: {type: random_walk, states: 5}
    agent:
      modules:
        code: {type: onehot, inputs: {index: world.state}, size: 5}
        critic: {type: td_critic, inputs: {features: code.out, reward: world.reward, done: world.done}, lam: 0.5}
    schedule: {trials: 5}
    """)


def problems(text: str, sets=()) -> list[str]:
    with pytest.raises(ScenarioError) as info:
        load_scenario_text(text, "s.yaml", list(sets))
    return [str(p) for p in info.value.problems]


@pytest.mark.parametrize("text, expected", [
    (BASE.replace("runs: 3", 'runs: 3\nabout: "a\x07b"'),
     "s.yaml:3:10: yaml: non-printable character #x07 is not allowed in YAML (inside double quotes, write it as "
     "an escape such as \\x07)"),
    (BASE.replace("runs: 3", "runs: 3\nabout: a\x1bb"),
     "s.yaml:3:9: yaml: non-printable character #x1b is not allowed in YAML (inside double quotes, write it as "
     "an escape such as \\x07)"),
    (BASE.replace("lam: 0.5", "lam: &r [*r]"),
     "s.yaml:7:106: agent.modules.critic.lam[0]: an alias refers to the anchor that contains it (a loop)"),
    (BASE.replace("runs: 3", "runs: 3\nabout: " + "[" * 500 + "]" * 500),
     "s.yaml:3:58: yaml: nested deeper than 50 levels"),
    (BASE.replace("runs: 3", "runs: 3\nseed: !!float abc"), "s.yaml:3:7: seed: 'abc' cannot be read as !!float"),
    (BASE.replace("runs: 3", "runs: 3\nseed: !!bool maybe"), "s.yaml:3:7: seed: 'maybe' cannot be read as !!bool"),
    (BASE.replace("runs: 3", "runs: !!int abc"), "s.yaml:2:7: runs: 'abc' cannot be read as !!int"),
    (BASE.replace("name: small", "name: !!timestamp small"),  # found by the fuzzer: AttributeError
     "s.yaml:1:7: name: 'small' cannot be read as !!timestamp"),
    (BASE.replace("runs: 3", "runs: !!python/name:os.system 3"),
     "s.yaml:2:7: runs: the tag !!python/name:os.system is not allowed: a scenario holds plain data (strings, "
     "numbers, booleans, null)"),
    (BASE.replace("schedule: {trials: 5}", "schedule: !!python/object:os.system {trials: 5}"),
     "s.yaml:8:11: schedule: the tag !!python/object:os.system is not allowed: a scenario holds plain data "
     "(mappings, lists, strings, numbers, booleans, null)"),
    (BASE + "record: !!python/tuple [world.state]\n",
     "s.yaml:9:9: record: the tag !!python/tuple is not allowed: a scenario holds plain data (mappings, lists, "
     "strings, numbers, booleans, null)"),
    (BASE + "record: !!set {world.state}\n",
     "s.yaml:9:9: record: the tag !!set is not allowed: a scenario holds plain data (mappings, lists, strings, "
     "numbers, booleans, null)"),
    (BASE.replace("runs: 3", "runs: !custom 3"),
     "s.yaml:2:7: runs: the tag !custom is not allowed: a scenario holds plain data (strings, numbers, booleans, "
     "null)"),
    ("? [a, b]\n: 1\n", "s.yaml:1:3: yaml: mapping keys must be plain scalars"),
])
def test_invalid_text_is_located(text, expected):
    assert problems(text) == [expected]


def test_billion_laughs_is_refused_before_it_is_expanded():
    levels = ["a: &a [x, x, x, x, x, x, x, x, x]"]
    for i, name in enumerate("bcdefgh"):
        prev = "abcdefgh"[i]
        levels.append(f"{name}: &{name} [" + ", ".join([f"*{prev}"] * 9) + "]")
    levels.append("i: [" + ", ".join(["*h"] * 9) + "]")
    t0 = time.perf_counter()
    assert problems("\n".join(levels) + "\n") == [
        "s.yaml:1:1: yaml: more than 1,000,000 values once aliases are expanded (the limit): an alias that repeats "
        "a large anchor many times?"]
    assert time.perf_counter() - t0 < 5.0


def test_a_long_list_is_refused_with_its_length():
    text = BASE + "record: [" + ", ".join(["world.state"] * 100_001) + "]\n"
    assert problems(text) == ["s.yaml:9:9: record: a list of 100,001 items; the limit is 100,000"]


def test_the_pure_python_parser_reports_deep_nesting_too(monkeypatch):
    monkeypatch.setattr(loader_mod, "FastLoader", loader_mod.SafeLoader)
    text = BASE.replace("runs: 3", "runs: 3\nabout: " + "[" * 2000 + "]" * 2000)
    assert problems(text) == ["s.yaml:3:58: yaml: nested deeper than 50 levels"]


def test_the_c_parser_is_used_and_keeps_marks():
    assert loader_mod.FastLoader is not loader_mod.SafeLoader  # PyYAML here is built with libyaml
    doc = load_text(BASE, "s.yaml")
    assert doc.where(("agent", "modules", "critic", "lam")) == ("s.yaml", 7, 106)
    assert doc.where(("world", "states"), key=True) == ("s.yaml", 3, 28)
    assert doc.data["schedule"] == {"trials": 5}
    assert load_text("lr: 1e-6\n").data == {"lr": 1e-6}  # YAML 1.2 floats, with either parser


def test_syntax_errors_keep_pyyaml_messages():
    assert problems("name: t\nworld: {type: random_walk\nagent: {}\n") == [
        "s.yaml:3:6: yaml: expected ',' or '}', but got ':' (while parsing a flow mapping at line 2, column 8)"]


def test_invalid_utf8_in_a_scenario(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_bytes(BASE.replace("runs: 3", "runs: 3\nabout: caf\xe9").encode("latin-1"))
    with pytest.raises(ScenarioError) as info:
        load_scenario(str(path))
    assert str(info.value) == (f"{path}:3:11: file: not UTF-8 text: byte 0xe9 cannot start or continue a "
                               "character (save the file as UTF-8)")


def test_invalid_utf8_in_a_use_template(tmp_path):
    (tmp_path / "t.yaml").write_bytes(b"modules:\n  a: {type: onehot, size: 5, about: \xff}\n")
    text = BASE.replace("    critic:", "    t: {use: t.yaml}\n    critic:")
    (tmp_path / "s.yaml").write_text(text)
    with pytest.raises(ScenarioError) as info:
        load_scenario(str(tmp_path / "s.yaml"))
    assert str(info.value).startswith(f"{tmp_path / 't.yaml'}:2:37: file: not UTF-8 text: byte 0xff")


def test_use_cannot_climb_out_of_its_folder(tmp_path):
    (tmp_path / "outside.yaml").write_text("modules: {}\n")
    inner = tmp_path / "inner"
    inner.mkdir()
    for use, where in (("../outside.yaml", f"the scenario's folder ({inner})"),
                       ("../../../../../../etc/passwd", None)):
        text = BASE.replace("    critic:", f"    t: {{use: {use!r}}}\n    critic:")
        (inner / "s.yaml").write_text(text)
        with pytest.raises(ScenarioError) as info:
            load_scenario(str(inner / "s.yaml"))
        msg = str(info.value)
        assert msg.startswith(f"{inner / 's.yaml'}:7:14: agent.modules.t.use: '{use}' is outside ")
        if where:
            assert f"is outside {where}; a template must be inside it" in msg
        else:
            assert "is outside the shipped templates" in msg


def test_a_symlink_loop_rule_file_is_located(tmp_path):
    os.symlink(tmp_path / "b.yaml", tmp_path / "a.yaml")
    os.symlink(tmp_path / "a.yaml", tmp_path / "b.yaml")
    text = textwrap.dedent("""\
        name: pole
        world: {type: cartpole}
        agent:
          modules:
            code: {type: gbf, inputs: {x: world.obs}, units: 4, init: {rules: a.yaml}}
        """)
    (tmp_path / "s.yaml").write_text(text)
    proc = subprocess.run([sys.executable, "-m", "animat.cli.main", "validate", str(tmp_path / "s.yaml")],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr
    assert f"{tmp_path / 's.yaml'}:5:" in proc.stderr and "a symlink loop" in proc.stderr


@pytest.mark.parametrize("sets, expected", [
    (["world.foo.bar=1"],
     "--set:1:1: world.foo: unknown key 'foo' (expected one of: states, left, right, training_set, max_walk)"),
    (["seed=!!python/object:os.system x"],
     "--set:1:6: seed: the tag !!python/object:os.system is not allowed: a scenario holds plain data (strings, "
     "numbers, booleans, null)"),
    (["runs=!!int abc"], "--set:1:6: runs: 'abc' cannot be read as !!int"),
    (["runs=.nan"], "--set:1:6: runs: Input should be a finite number (got nan)"),
])
def test_set_errors_are_reported_at_the_set(sets, expected):
    with pytest.raises(ScenarioError) as info:
        prepare(load_text(BASE, "s.yaml"), sets)
    assert [str(p) for p in info.value.problems] == [expected]


def test_parse_value_reads_plain_data_only():
    assert loader_mod.parse_value("[1, 2.5e-3, x]") == [1, 0.0025, "x"]
    with pytest.raises(yaml.YAMLError):
        loader_mod.parse_value("[1, 2")


def test_a_key_that_looks_like_a_validator_tag_is_reported():
    """Found by tests/test_fuzz.py: a key with '[' in it was taken for a pydantic tag (IndexError)."""
    assert problems("'[': null\n")[-1] == (
        "s.yaml:1:1: [: unknown key '[' (expected one of: name, about, seed, runs, world, agent, schedule, metrics, "
        "expect, sweep, plugins, record, figures, quick, tune, warnings)")
    assert problems(BASE.replace("states: 5}", "states: 5, 'a[0]': 1}")) == [
        "s.yaml:3:39: world.a[0]: unknown key 'a[0]' (expected one of: states, left, right, training_set, max_walk)"]
