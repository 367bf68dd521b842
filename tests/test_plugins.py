"""Modules from other packages: by package.module:Class when listed under plugins:, or by entry point."""

import sys
import textwrap
from importlib import metadata

import numpy as np
import pytest

from animat import registry
from animat.checks import check_module
from animat.dsl import ScenarioError, load_scenario_text
from animat.scheduler import Simulation

PLUGIN = textwrap.dedent('''\
    from typing import ClassVar

    import numpy as np
    from pydantic import Field

    from animat.module import In, Module, Out, Params


    class ScaleParams(Params):
        by: float = Field(2.0, description="factor")


    class Scale(Module):
        """Multiplies its input by a constant."""

        Params = ScaleParams
        inputs: ClassVar = {"x": In(("n",))}
        outputs: ClassVar = {"out": Out(("n",))}
        example: ClassVar = {"params": {"by": 3.0}, "inputs": {"x": (2,)}}

        def step(self, x, ctx):
            np.multiply(x["x"], self.params.by, out=self.out["out"], where=ctx.active[:, None])
            return self.out
    ''')

SCENARIO = textwrap.dedent("""\
    name: plug
    world: {type: random_walk}
    plugins: [{plugins}]
    agent:
      modules:
        code: {type: onehot, inputs: {index: world.state}, size: 5}
        double: {type: {type}, inputs: {x: code.out}, by: 2.0}
    schedule: {trials: 2}
    record: [{port: double.out, every: tick}]
    """)


@pytest.fixture
def plugin_package(tmp_path, monkeypatch):
    pkg = tmp_path / "animat_test_plugin"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "coders.py").write_text(PLUGIN)
    monkeypatch.syspath_prepend(str(tmp_path))
    yield "animat_test_plugin"
    for name in [m for m in sys.modules if m.startswith("animat_test_plugin")]:
        del sys.modules[name]


def scenario(plugins, type_):
    return SCENARIO.replace("{plugins}", plugins).replace("{type}", type_)


def test_listed_plugin_loads_and_runs(plugin_package):
    s = load_scenario_text(scenario(plugin_package, f"{plugin_package}.coders:Scale"))
    sim = Simulation(s, np.arange(1))
    assert sim.run()
    seen = sim.recorder.probe_arrays()["double.out/value"]
    assert set(np.unique(seen)) == {0.0, 2.0} and np.all(seen.sum(axis=1) <= 2.0)  # twice a one-hot code
    check_module(type(sim.modules["double"]))


def test_unlisted_plugin_is_refused_before_import(plugin_package):
    with pytest.raises(ScenarioError) as info:
        load_scenario_text(scenario("", f"{plugin_package}.coders:Scale"))
    assert str(info.value) == (
        "<string>:7:20: agent.modules.double.type: 'animat_test_plugin.coders:Scale' is from package"
        " 'animat_test_plugin', which is not listed under plugins:")
    assert "animat_test_plugin.coders" not in sys.modules  # nothing was imported


def test_plugin_that_is_not_a_module_is_refused(plugin_package):
    with pytest.raises(ScenarioError, match="'animat_test_plugin.coders:Field' is not a Module subclass"):
        load_scenario_text(scenario(plugin_package, f"{plugin_package}.coders:Field"))


def test_entry_point_group_registers_modules(plugin_package, monkeypatch):
    ep = metadata.EntryPoint(name="scale_ep", value=f"{plugin_package}.coders:Scale", group="animat.modules")
    real = metadata.entry_points
    monkeypatch.setattr(metadata, "entry_points",
                        lambda group=None: [ep] if group == "animat.modules" else real(group=group))
    registry.MODULES.refresh()
    try:
        s = load_scenario_text(scenario("", "scale_ep"))
        assert s.module_classes["double"].__name__ == "Scale"
        assert s.module_classes["double"].type_name == "scale_ep"  # named by its entry point
    finally:
        monkeypatch.undo()
        registry.MODULES.refresh()
