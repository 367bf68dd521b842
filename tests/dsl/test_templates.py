"""use: templates (docs/scenario-language.md): expansion, renaming, parameters, exported ports, located errors."""

import textwrap
from pathlib import Path

import numpy as np
import pytest

from animat.dsl import ScenarioError, load_scenario, load_scenario_text
from animat.scheduler import Simulation

ROOT = Path(__file__).resolve().parents[2]

USE = textwrap.dedent("""\
    name: use-test
    seed: 3
    runs: 2
    world:
      type: arena
      size: [5.0, 5.0]
      layout: {random: {count: 5}}
    agent:
      modules:
        nav: {use: local_navigation, with: {cruise: 0.3}}
        bump: {type: bumper}
        reflex: {type: escape, inputs: {bump: bump.bump, side: bump.side}}
        drive: {type: priority, inputs: {cmd_1: reflex.command, active_1: reflex.active, cmd_2: nav.command}}
      commands: {drive: drive.command}
    schedule: {trials: 2, max_steps: 30}
    metrics: [{name: conf, port: nav.confidence}]
    """)


def errors(text: str, file: str = "s.yaml") -> str:
    with pytest.raises(ScenarioError) as err:
        load_scenario_text(text, file)
    return str(err.value)


def test_local_navigation_expands_to_the_chapter_6_graph():
    sc = load_scenario_text(USE, "s.yaml")
    ref = load_scenario(str(ROOT / "scenarios" / "ch6_local_navigation.yaml"))
    for name in ("eyes", "code", "critic", "actor", "steer"):
        assert sc.module_classes[f"nav_{name}"] is ref.module_classes[name]
        mine = sc.module_params[f"nav_{name}"].model_dump()
        theirs = ref.module_params[name].model_dump()
        if name == "steer":
            assert mine.pop("cruise") == 0.3 and theirs.pop("cruise") == 0.4  # the with: value
        assert mine == theirs, name
    assert sc.spec.agent.modules["nav_code"].inputs == {"x": "nav_eyes.depth"}
    assert sc.spec.agent.modules["drive"].inputs["cmd_2"] == "nav_steer.out"
    assert sc.spec.metrics[0].port == "nav_steer.confidence"
    sim = Simulation(sc, np.arange(2))
    assert sim.run()
    assert len(sim.recorder.table()["trial"]) == 4


def test_an_unknown_parameter_is_reported_where_it_was_given():
    text = USE.replace("with: {cruise: 0.3}", "with: {cruse: 0.3}")
    assert ("s.yaml:10:41: agent.modules.nav.with.cruse: 'local_navigation' has no parameter 'cruse'; "
            "did you mean 'cruise'?") in errors(text)


def test_a_bad_parameter_value_is_reported_at_the_use_site():
    text = USE.replace("with: {cruise: 0.3}", "with: {cruise: fast}")
    assert "s.yaml:10:49: agent.modules.nav_steer.cruise: Input should be a valid number" in errors(text)


def test_an_unknown_export_and_an_unknown_template():
    text = USE.replace("nav.confidence", "nav.confidance")
    assert ("s.yaml:16:30: metrics[0].port: 'nav' (local_navigation) exports no port 'confidance'; did you mean "
            "'confidence'? (exports: command, confidence, depth, value, turn)") in errors(text)
    text = USE.replace("use: local_navigation", "use: local_nav")
    assert ("s.yaml:10:16: agent.modules.nav.use: no template 'local_nav'; did you mean 'local_navigation'?"
            in errors(text))


def test_a_template_file_with_inputs_and_a_clash(tmp_path):
    (tmp_path / "reflex.yaml").write_text(textwrap.dedent("""\
        about: the escape reflex over a bumper, as a behaviour
        params:
          turn: {default: 1.5, about: turn rate}
        inputs:
          bump: {about: a collision flag}
        modules:
          esc: {type: escape, inputs: {bump: in.bump}, turn: $turn}
          late: {type: escape, inputs: {bump: prev(in.bump)}}
        exports:
          command: esc.command
          active: esc.active
        """))
    scen = tmp_path / "s.yaml"
    text = textwrap.dedent("""\
        name: t
        world: {type: arena, size: [4.0, 4.0]}
        agent:
          modules:
            touch: {type: bumper}
            r: {use: reflex.yaml, with: {turn: 2.0}, inputs: {bump: touch.bump}}
          commands: {drive: r.command}
        """)
    scen.write_text(text)
    sc = load_scenario(str(scen))
    assert sc.spec.agent.modules["r_esc"].inputs == {"bump": "touch.bump"}
    assert sc.spec.agent.modules["r_late"].inputs == {"bump": "prev(touch.bump)"}
    assert sc.module_params["r_esc"].turn == 2.0
    assert sc.spec.agent.commands == {"drive": "r_esc.command"}
    scen.write_text(text.replace(", inputs: {bump: touch.bump}", ""))
    with pytest.raises(ScenarioError) as err:
        load_scenario(str(scen))
    assert f"{scen}:6:8: agent.modules.r: the template needs input 'bump': give inputs: {{bump: ...}}" in str(err.value)
    scen.write_text(text.replace("touch: {type: bumper}", "touch: {type: bumper}\n    r_esc: {type: bumper}"))
    with pytest.raises(ScenarioError) as err:
        load_scenario(str(scen))
    assert "the template's module 'esc' becomes 'r_esc', which the scenario already names" in str(err.value)
