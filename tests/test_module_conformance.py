"""check_module over every registered module, and check_module catching a broken one."""

from typing import ClassVar

import numpy as np
import pytest

from animat.checks import ConformanceError, check_module
from animat.module import In, Module, Out
from animat.registry import MODULES


@pytest.mark.parametrize("name", sorted(MODULES))
def test_registered_module_conforms(name):
    check_module(MODULES[name])


class Leaky(Module):
    """Breaks the contract: inactive rows change, and a shared RNG couples rows."""

    inputs: ClassVar = {"x": In(())}
    outputs: ClassVar = {"y": Out(())}
    state: ClassVar = ("acc",)
    example: ClassVar = {"params": {}, "inputs": {"x": ()}}

    def build(self, ctx):
        self.acc = np.zeros(ctx.batch)

    def step(self, x, ctx):
        self.acc += x["x"]  # ignores ctx.active
        self.out["y"][:] = self.acc
        return self.out


def test_check_module_catches_inactive_rows_changing():
    with pytest.raises(ConformanceError, match="state 'acc' of an inactive row changed during step"):
        check_module(Leaky)


class Replaces(Leaky):
    def step(self, x, ctx):
        self.out = {"y": np.zeros(len(x["x"]))}
        return self.out


def test_check_module_catches_replaced_outputs():
    with pytest.raises(ConformanceError, match="output 'y' was replaced instead of written in place"):
        check_module(Replaces)
