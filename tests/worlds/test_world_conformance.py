"""check_world over every registered world, and check_world catching broken ones."""

from typing import ClassVar

import numpy as np
import pytest

from animat.checks import ConformanceError, check_world
from animat.module import Out
from animat.registry import WORLDS
from animat.worlds.base import World


@pytest.mark.parametrize("name", sorted(WORLDS))
def test_registered_world_conforms(name):
    check_world(WORLDS[name])


class Counter(World):
    """Counts up; done after three transitions."""

    outputs: ClassVar = {"x": Out(()), "reward": Out(()), "done": Out((), np.bool_)}

    def reset(self, mask):
        self.out["x"][mask] = 0.0
        self.out["done"][mask] = False

    def step(self, mask):
        self.out["x"][mask] += 1.0
        self.out["done"][mask] = self.out["x"][mask] >= 3


def test_a_good_world_passes():
    check_world(Counter)


def test_a_world_without_done_is_refused():
    class NoDone(Counter):
        outputs: ClassVar = {"x": Out(()), "reward": Out(())}

    with pytest.raises(ConformanceError, match="NoDone: publishes no 'done' output"):
        check_world(NoDone)


def test_an_event_must_be_a_bool_output():
    class BadEvent(Counter):
        events: ClassVar = ("x",)

    with pytest.raises(ConformanceError, match="event 'x' must name a bool scalar output"):
        check_world(BadEvent)


def test_a_declared_view_needs_a_view_method():
    class NoView(Counter):
        capabilities: ClassVar = frozenset({"view"})

    with pytest.raises(ConformanceError, match="declares the capability 'view' without a view"):
        check_world(NoView)
    assert NoView.contract_problems() == [
        "declares the capability 'view' without a view() method, or the other way round"]


def test_a_world_that_moves_unmasked_rows_is_caught():
    class Leaky(Counter):
        def step(self, mask):
            self.out["x"] += 1.0  # every row, masked or not

    with pytest.raises(ConformanceError, match="output 'x' of a row outside the mask changed"):
        check_world(Leaky)


def test_a_world_drawing_from_a_shared_generator_is_caught():
    shared = np.random.default_rng(0)

    class Shared(Counter):
        def step(self, mask):
            self.out["x"][mask] = shared.random(mask.sum())

    with pytest.raises(ConformanceError, match="the same seed gave different outputs"):
        check_world(Shared)
