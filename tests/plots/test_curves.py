"""metric_series: several scalar metrics read as one curve, one line per sweep cell."""

from types import SimpleNamespace

import matplotlib
import pytest

from animat.metrics import short_names, where_text
from animat.plots.curves import MetricSeries, metric_series

matplotlib.use("Agg")


def _m(mean, half):
    return {"mean": mean, "ci95": [mean - half, mean + half]}


def test_one_line_per_cell_at_the_given_xs(tmp_path):
    import matplotlib.pyplot as plt

    f = MetricSeries(kind="metric_series", metrics=["a", "b", "c"], xs=[0, 10, 40])
    summary = {"cells": [{"params": {"x.lr": 0.1}, "metrics": {"a": _m(0.5, 0.1), "b": _m(0.7, 0.1), "c": _m(0.9, 0)}},
                         {"params": {"x.lr": 0.2}, "metrics": {"a": _m(0.4, 0.1), "c": _m(0.8, 0.0)}}]}
    drawn = []
    real = plt.Axes.errorbar
    plt.Axes.errorbar = lambda self, x, y, **kw: drawn.append((list(x), list(y), kw["label"])) or real(
        self, x, y, **kw)
    try:
        scenario = SimpleNamespace(name="s", spec=SimpleNamespace(sweep={"x.lr": [0.1, 0.2]}))
        metric_series(scenario, summary, f, tmp_path / "m.png")
    finally:
        plt.Axes.errorbar = real
    assert drawn == [([0, 10, 40], [0.5, 0.7, 0.9], "lr=0.1"), ([0, 40], [0.4, 0.8], "lr=0.2")]
    assert (tmp_path / "m.png").read_bytes()[:4] == b"\x89PNG"


def test_needs_an_x_per_metric():
    with pytest.raises(ValueError, match=r"one x per metric \(2 metrics, 1 xs\)"):
        MetricSeries(kind="metric_series", metrics=["a", "b"], xs=[1])


def test_short_names_tell_keys_apart():
    keys = ["agent.modules.code.init.rules", "agent.modules.out.init.rules", "agent.modules.out.lr"]
    assert short_names(keys) == {"agent.modules.code.init.rules": "code.init.rules",
                                  "agent.modules.out.init.rules": "out.init.rules", "agent.modules.out.lr": "lr"}


def test_cell_label_names_a_swept_mapping_by_its_place_in_the_sweep():
    from animat.plots.curves import cell_label

    a, b = {"acode": {"units": 4}}, {"acode": {"units": 16}}
    sweep = {"agent.modules": [a, b], "agent.modules.critic.lr": [0.1, 0.2]}
    assert cell_label({"agent.modules": b, "agent.modules.critic.lr": 0.2}, sweep) == "modules[1], lr=0.2"


def test_where_text_cuts_long_values():
    assert where_text({"agent.modules": {"a": {"type": "gbf", "units": 16}}}, width=20) == (
        "modules={'a': {'type': 'gbf…")
