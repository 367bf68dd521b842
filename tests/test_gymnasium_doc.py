"""docs/gymnasium.md: its table names every registered environment, its animat scenario runs and
learns the shortest path as the page says, and its SB3 code is valid Python."""

import ast
import re
from pathlib import Path

import numpy as np
import pytest

DOC = Path(__file__).resolve().parents[1] / "docs" / "gymnasium.md"


def _blocks(lang: str) -> list[str]:
    return re.findall(rf"```{lang}\n(.*?)```", DOC.read_text(), re.S)


def test_the_table_names_every_registered_environment():
    pytest.importorskip("gymnasium")
    import animat.envs

    text = DOC.read_text()
    for env_id in animat.envs.ENV_IDS:
        assert f"| `{env_id}` |" in text, env_id


def test_the_animat_agent_of_the_page_learns_the_shortest_path():
    pytest.importorskip("gymnasium")
    from animat.dsl import load_scenario_text
    from animat.metrics import per_run
    from animat.scheduler import Simulation

    (text,) = [b for b in _blocks("yaml") if "name: maze-gym" in b]
    scenario = load_scenario_text(text, "docs/gymnasium.md", sets=["runs=3"])
    sim = Simulation(scenario, np.arange(3))
    assert sim.run()
    values = per_run(sim.recorder.table(), scenario, 3)
    np.testing.assert_array_equal(values["path_length"], [10, 10, 10])  # the shortest path, as the page says
    assert np.all(values["train_steps"] < 3000)


def test_the_python_on_the_page_is_valid():
    for block in _blocks("python"):
        ast.parse(block)
