"""The search space on plain scenario data: schedules keep their shape, edges are flagged."""

import pytest

from animat.dsl.tune import ParamRange
from animat.tune.space import applicable, at_edge, lookup, write_setting


def test_a_schedule_gets_a_new_start_and_keeps_its_end_and_length():
    data = {"agent": {"modules": {"c": {"lr": {"linear": [0.1, 0.0], "over": 400}, "lam": 0.3}}}}
    write_setting(data, {"agent.modules.c.lr": 0.02, "agent.modules.c.lam": 0.9})
    assert data["agent"]["modules"]["c"] == {"lr": {"linear": [0.02, 0.0], "over": 400}, "lam": 0.9}


def test_only_the_paths_a_file_sets_apply():
    data = {"agent": {"modules": {"code": {"lr_centre": 0.1}}}, "schedule": {"phases": [{"trials": 5}]}}
    space = {"agent.modules.code.lr_centre": ParamRange(log=[0.01, 1.0]),
             "agent.modules.code.lr_scale": ParamRange(log=[0.01, 1.0]),
             "schedule.phases.0.trials": ParamRange(int=[1, 9])}
    assert list(applicable(data, space)) == ["agent.modules.code.lr_centre", "schedule.phases.0.trials"]
    assert lookup(data, "schedule.phases.0.trials") == (True, 5)
    assert lookup(data, "schedule.phases.1.trials") == (False, None)


def test_a_value_within_five_percent_of_a_range_end_is_at_the_edge():
    r = ParamRange(log=[0.001, 1.0])  # three decades: 5% is 0.15 decades
    assert at_edge(r, 0.0013) and at_edge(r, 0.75)
    assert not at_edge(r, 0.0015) and not at_edge(r, 0.03)
    assert at_edge(ParamRange(uniform=[0.0, 1.0]), 0.97) and not at_edge(ParamRange(uniform=[0.0, 1.0]), 0.5)
    assert not at_edge(ParamRange(choice=["full", "diagonal"]), "full")


@pytest.mark.parametrize("raw, message", [
    ({"log": [0.0, 1.0]}, "log: [lo, hi] needs lo > 0 (got 0.0)"),
    ({"uniform": [1.0, 0.5]}, "uniform: [lo, hi] needs lo < hi (got [1.0, 0.5])"),
    ({"uniform": [0, 1], "log": [1, 2]}, "give exactly one of uniform"),
])
def test_bad_ranges_say_what_is_expected(raw, message):
    with pytest.raises(ValueError, match=message.replace("[", r"\[").replace("(", r"\(").replace(")", r"\)")
                       .replace("]", r"\]")):
        ParamRange.model_validate(raw)
