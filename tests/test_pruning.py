"""Pruning a sweep cell's unread modules (animat/pruning.py): they do not step, and no number changes."""

import numpy as np
import pytest

from animat.dsl import load_scenario
from animat.pruning import pruned, reads
from animat.scheduler import Simulation

FAST = "scenarios/ch6_local_navigation_fast.yaml"
SHORT = ["runs=2", "schedule.phases.0.trials=4", "schedule.phases.1.trials=1", "schedule.max_steps=120"]


@pytest.fixture(scope="module")
def whole():
    return load_scenario(FAST, SHORT)


def test_each_cell_prunes_what_only_other_cells_read(whole):
    cells = {p["agent.commands.drive"]: pruned(whole, whole.cell(p)) for p in whole.cells}
    learner = {"code", "critic", "actor", "steer", "learned"}
    assert cells["learned.command"] == {"wand", "random"}
    assert cells["reflex.command"] == learner | {"wand", "random", "eyes"}  # the reflex reads the bumper only
    assert cells["random.command"] == learner | {"eyes"}
    assert reads(whole.cell(whole.cells[1])) == {"reflex", "bump"}
    assert pruned(whole.cell(whole.cells[0]), whole.cell(whole.cells[0])) == frozenset()  # no sweep: none


@pytest.mark.parametrize("cell", [1, 2])
def test_a_pruned_cell_computes_the_same_numbers(whole, cell):
    scenario = whole.cell(whole.cells[cell])
    runs = np.array([0, 1])
    full, lean = Simulation(scenario, runs), Simulation(scenario, runs, prune=pruned(whole, scenario))
    full.run()
    lean.run()
    mine, theirs = lean.recorder.table(), full.recorder.table()
    assert set(mine) == set(theirs)
    for column, values in theirs.items():
        np.testing.assert_array_equal(mine[column], values, err_msg=column)
    for name in set(full.modules) - lean.pruned:
        for key, value in full.modules[name].state_dict().items():
            assert np.array_equal(lean.modules[name].state_dict()[key], value), (name, key)
    for key, value in full.world.state_dict().items():  # the robots ended where they ended
        assert np.array_equal(lean.world.state_dict()[key], value), key


def test_a_sweep_over_rates_prunes_nothing_and_validates_no_cell(monkeypatch):
    whole = load_scenario("scenarios/ch2_random_walk_single.yaml")
    cell = whole.cell(whole.cells[5])
    built = []
    monkeypatch.setattr(type(whole), "cell", lambda self, params: built.append(params))
    assert pruned(whole, cell) == frozenset() and built == []  # lam and lr cannot change what is read
