"""concat, select and arbiters with any number of slots: values, shapes, and located errors."""

import textwrap

import numpy as np
import pytest

from animat.behaviours.arbiters import Blend, Priority
from animat.behaviours.wiring import Concat, Select
from animat.checks import check_module, standalone
from animat.dsl import ScenarioError, load_scenario_text
from animat.module import StepContext
from animat.scheduler import Simulation

POLE = textwrap.dedent("""\
    name: wiring
    world: {type: cartpole}
    agent:
      modules:
        angle: {type: select, inputs: {x: world.state}, index: 2}
        track: {type: select, inputs: {x: world.state}, index: "0:2"}
        both: {type: concat, inputs: {in_1: track.out, in_2: world.state, in_3: track.out}}
        last: {type: select, inputs: {x: both.out}, index: [-1, 0]}
        push: {type: priority, inputs: {cmd_1: last.out, active_5: world.done, cmd_5: track.out, cmd_6: both.out}}
      commands: {force: angle.out}
    schedule: {trials: 1}
    """)


def ctx(rows):
    return StepContext(True, False, np.ones(rows, bool), np.zeros(rows, np.int64), np.zeros(rows, np.int64))


def test_select_and_concat_in_a_scenario():
    sc = load_scenario_text(POLE.replace("cmd_6: both.out", "cmd_6: last.out"))
    g = sc.graph
    assert g.shapes[("angle", "out")] == () and g.shapes[("track", "out")] == (2,)
    assert g.shapes[("both", "out")] == (8,) and g.shapes[("last", "out")] == (2,)
    sim = Simulation(sc, np.arange(2))
    sim.world.reset(np.ones(2, bool))
    state = sim.world.out["state"].copy()
    state[:] = [[1.0, 2.0, 3.0, 4.0], [5.0, 6.0, 7.0, 8.0]]
    mods = {n: sim.modules[n] for n in ("angle", "track", "both", "last")}
    np.testing.assert_array_equal(mods["angle"].step({"x": state}, ctx(2))["out"], [3.0, 7.0])
    track = mods["track"].step({"x": state}, ctx(2))["out"]
    np.testing.assert_array_equal(track, [[1.0, 2.0], [5.0, 6.0]])
    both = mods["both"].step({"in_1": track, "in_2": state, "in_3": track}, ctx(2))["out"]
    np.testing.assert_array_equal(both[1], [5.0, 6.0, 5.0, 6.0, 7.0, 8.0, 5.0, 6.0])
    np.testing.assert_array_equal(mods["last"].step({"x": both}, ctx(2))["out"], [[2.0, 1.0], [6.0, 5.0]])


def test_shape_errors_are_located():
    with pytest.raises(ScenarioError) as e:
        load_scenario_text(POLE, file="w.yaml")
    assert str(e.value) == ("w.yaml:9:101: agent.modules.push.inputs.cmd_6: shape mismatch: push.cmd_6 has d=8 "
                            "from both.out but d=2 from last.out")


@pytest.mark.parametrize("index,message", [
    (7, "index: 7 is outside the input's 4 components (0..3, or −4..−1)"),
    ("[0, -5]", "index: -5 is outside the input's 4 components"),
    ('"3:1"', "index: the slice '3:1' takes nothing of the input's 4 components"),
    ('"1:2:0"', "a slice's step cannot be zero"),
    ('"a:b"', "expected an integer, a list of integers or a slice such as '0:2', got 'a:b'"),
])
def test_select_index_errors(index, message):
    text = textwrap.dedent(f"""\
        name: wiring
        world: {{type: cartpole}}
        agent:
          modules:
            angle: {{type: select, inputs: {{x: world.state}}, index: {index}}}
          commands: {{force: world.reward}}
        schedule: {{trials: 1}}
        """)
    with pytest.raises(ScenarioError) as e:
        load_scenario_text(text, file="s.yaml")
    assert "s.yaml:5:" in str(e.value) and message in str(e.value)


def test_slices_read_as_python():
    x = np.arange(10.0)[None]
    for index, want in [("::3", x[0, ::3]), ("-3:", x[0, -3:]), ("1:8:2", x[0, 1:8:2]), ([4, 4, -1], x[0, [4, 4, -1]])]:
        mod = standalone(Select, {"index": index}, {"x": (10,)})
        np.testing.assert_array_equal(mod.step({"x": x}, ctx(1))["out"][0], want)


def test_priority_takes_more_than_four_behaviours():
    mod = standalone(Priority, {}, {f"cmd_{k}": (1,) for k in range(1, 8)} | {f"active_{k}": () for k in range(1, 7)},
                     batch=2)
    x = {f"cmd_{k}": np.full((2, 1), float(k)) for k in range(1, 8)}
    x |= {f"active_{k}": np.zeros(2, bool) for k in range(1, 7)}
    x["active_6"] = np.array([True, False])
    out = mod.step(x, ctx(2))
    np.testing.assert_array_equal(out["winner"], [6, 7])  # behaviour 7 has no active_7: always active
    np.testing.assert_array_equal(out["command"][:, 0], [6.0, 7.0])


def test_blend_takes_more_than_four_behaviours():
    mod = standalone(Blend, {}, {f"cmd_{k}": (1,) for k in range(1, 7)} | {"confidence_6": ()})
    x = {f"cmd_{k}": np.full((1, 1), float(k)) for k in range(1, 7)} | {"confidence_6": np.array([5.0])}
    out = mod.step(x, ctx(1))
    assert out["command"][0, 0] == pytest.approx((1 + 2 + 3 + 4 + 5 + 6 * 5.0) / 10.0)
    assert out["confidence"][0] == 5.0


def test_an_active_slot_without_its_command_is_an_error():
    text = POLE.replace("cmd_6: both.out", "active_9: world.done")
    with pytest.raises(ScenarioError, match="active_9: connected without cmd_9"):
        load_scenario_text(text)


def test_unknown_slot_names_are_still_errors():
    for port in ("cmd_0", "cmd_x", "weight_2"):
        with pytest.raises(ScenarioError, match=f"push \\(priority\\) has no input '{port}'"):
            load_scenario_text(POLE.replace("cmd_6: both.out", f"{port}: track.out"))


def test_the_editor_schema_allows_every_slot():
    from animat.schema_export import scenario_json_schema

    schema = scenario_json_schema()
    text = str(schema)
    assert "^(cmd|active)_[1-9][0-9]*$" in text and "^(in)_[1-9][0-9]*$" in text


@pytest.mark.parametrize("cls", [Concat, Select])
def test_conforms(cls):
    check_module(cls)
