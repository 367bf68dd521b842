"""Sweep figures: a colour per series that never repeats, and axis labels a scenario gives."""

from types import SimpleNamespace

import numpy as np

from animat.plots import curves


def _capture(monkeypatch) -> list:
    figs = []
    monkeypatch.setattr(curves, "_save", lambda fig, path: figs.append(fig))
    return figs


def test_eleven_series_get_eleven_colours_and_the_scenarios_labels(monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    lams = [round(0.1 * i, 1) for i in range(11)]
    cells = [{"params": {"c.lr": lr, "c.lam": lam},
              "metrics": {"rms": {"mean": lr + lam, "ci95": [lr + lam - 0.01, lr + lam + 0.01],
                                  "values": [lr + lam] * 3, "n": 3}}}
             for lam in lams for lr in (0.1, 0.2)]
    f = curves.Sweep(kind="sweep", metric="rms", x="c.lr", series="c.lam", xlabel="α (learning rate)",
                   series_label="λ", ylabel="RMS error")
    figs = _capture(monkeypatch)
    curves.sweep_curve(SimpleNamespace(name="s"), {"cells": cells}, f, None)
    ax = figs[0].axes[0]
    colours = [tuple(np.round(c.lines[0].get_color(), 6)) for c in ax.containers]  # each errorbar's line
    assert len(colours) == 11 and len(set(colours)) == 11  # tab10 alone would repeat the first
    assert ax.get_xlabel() == "α (learning rate)" and ax.get_ylabel() == "RMS error"
    assert [t.get_text() for t in ax.get_legend().get_texts()] == [f"λ={v}" for v in lams]


def test_defaults_are_the_param_names(monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    cells = [{"params": {"c.lr": lr}, "metrics": {"rms": {"mean": lr, "ci95": [lr, lr], "values": [lr], "n": 1}}}
             for lr in (0.1, 0.2)]
    figs = _capture(monkeypatch)
    curves.sweep_curve(SimpleNamespace(name="s"), {"cells": cells}, curves.Sweep(kind="sweep", metric="rms", x="c.lr"),
                       None)
    assert figs[0].axes[0].get_xlabel() == "lr" and figs[0].axes[0].get_ylabel() == "rms"
    assert curves.series_colours(3) == [matplotlib.colormaps["tab10"](i) for i in range(3)]
