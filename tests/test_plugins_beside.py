"""Plug-ins next to the scenario, and the errors of a misspelt plug-in (issue 31: every command needed
``PYTHONPATH=.``; ``plugins: [mymodz]`` got an error that never named the typo; a misspelt class got a
bare ``AttributeError``)."""

import os
import subprocess
import sys
import textwrap

import pytest
from test_plugins import PLUGIN

from animat.dsl import ScenarioError
from animat.dsl.validate import load_scenario

SCENARIO = textwrap.dedent("""\
    name: beside
    runs: 2
    world: {type: random_walk}
    plugins: [mymods]
    agent:
      modules:
        code: {type: onehot, inputs: {index: world.state}, size: 5}
        double: {type: mymods.coders:Scale, inputs: {x: code.out}, by: 2.0}
    schedule: {trials: 3}
    metrics: [{name: doubled, port: double.out}]
    sweep: {agent.modules.double.by: [2.0, 3.0]}
    """)


@pytest.fixture
def folder(tmp_path):
    (tmp_path / "mymods").mkdir()
    (tmp_path / "mymods" / "__init__.py").write_text("")
    (tmp_path / "mymods" / "coders.py").write_text(PLUGIN)
    (tmp_path / "unlisted.py").write_text("raise SystemExit('imported although no scenario lists it')\n")
    (tmp_path / "beside.yaml").write_text(SCENARIO)
    yield tmp_path
    for name in [m for m in sys.modules if m == "mymods" or m.startswith("mymods.")]:
        del sys.modules[name]


def _animat(*args, cwd):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    return subprocess.run([sys.executable, "-m", "animat.cli.main", *args], capture_output=True, text=True,
                          timeout=300, cwd=cwd, env=env)


def test_a_plugin_beside_the_scenario_runs_without_pythonpath_in_spawned_workers(folder, tmp_path_factory):
    elsewhere = tmp_path_factory.mktemp("cwd")  # not the scenario's folder: nothing found through the cwd
    proc = _animat("sweep", str(folder / "beside.yaml"), "--workers", "2", "--quiet", "--no-figures", "--out",
                   str(elsewhere / "runs"), cwd=elsewhere)
    assert proc.returncode == 0, proc.stderr
    assert "imported although" not in proc.stderr + proc.stdout


def test_only_listed_plugins_are_imported(folder):
    load_scenario(str(folder / "beside.yaml"))
    assert "mymods.coders" in sys.modules and "unlisted" not in sys.modules


def test_a_misspelt_plugins_entry_is_named_with_the_package_the_types_use(folder):
    (folder / "typo.yaml").write_text(SCENARIO.replace("plugins: [mymods]", "plugins: [mymodz]"))
    with pytest.raises(ScenarioError) as err:
        load_scenario(str(folder / "typo.yaml"))
    assert str(err.value).splitlines() == [
        f"{folder}/typo.yaml:4:11: plugins[0]: no package 'mymodz' on the Python path or in the scenario's folder "
        f"({folder}); did you mean 'mymods'?",
        f"{folder}/typo.yaml:8:20: agent.modules.double.type: 'mymods.coders:Scale' is from package 'mymods', "
        "which is not listed under plugins: (plugins: lists 'mymodz': a typo?)"]


def test_a_misspelt_class_is_named_with_the_file_and_the_nearest_class(folder):
    (folder / "cls.yaml").write_text(SCENARIO.replace("mymods.coders:Scale", "mymods.coders:Scal"))
    with pytest.raises(ScenarioError) as err:
        load_scenario(str(folder / "cls.yaml"))
    assert str(err.value) == (f"{folder}/cls.yaml:8:20: agent.modules.double.type: cannot import "
                              f"'mymods.coders:Scal': {folder}/mymods/coders.py defines no 'Scal'; did you mean "
                              "'Scale'?")


def test_a_misspelt_plugin_module_is_named_with_the_package_folder(folder):
    (folder / "mod.yaml").write_text(SCENARIO.replace("mymods.coders:Scale", "mymods.coder:Scale"))
    with pytest.raises(ScenarioError) as err:
        load_scenario(str(folder / "mod.yaml"))
    assert str(err.value) == (f"{folder}/mod.yaml:8:20: agent.modules.double.type: cannot import "
                              f"'mymods.coder:Scale': package 'mymods' ({folder}/mymods) has no module 'coder'; "
                              "did you mean 'coders'?")
