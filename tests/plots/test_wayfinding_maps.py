"""landmark_network and goal_estimates (thesis ch. 8): what they draw is the module's memory and the recorded
queries, checked against the checkpoint and the recordings by hand, not only that a file appears."""

from pathlib import Path

import matplotlib
import numpy as np
import pytest

from animat.dsl import load_scenario
from animat.plots.wayfinding_maps import (
    estimate_segments,
    network_drawing,
    plot_estimates,
    plot_network,
    to_arena,
)
from animat.rundir import Checkpoint, RunDir, load_npz
from animat.runs import new_run_dir, run_scenario

matplotlib.use("Agg")

FRAMES = Path(__file__).resolve().parents[2] / "scenarios" / "ch8_landmark_frames.yaml"
# one run without noise; the query the network figure draws (trial 26) is located through a chain of 6
SETS = ["runs=1", "schedule.phases.2.trials=30", "sweep.agent.modules.eyes.noise_distance=[0.0, 0.05]",
        "expect=[]", "figures.2.cell=0"]


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    scenario = load_scenario(str(FRAMES), SETS)
    out = new_run_dir(scenario, tmp_path_factory.mktemp("maps"))
    source = {"file": str(FRAMES), "text": FRAMES.read_text(), "sets": SETS, "quick": False}
    outcome = run_scenario(scenario, source, out, workers=1, progress=False, figures=True)
    return scenario, out, outcome


def _state(out: Path, cell: int) -> dict:
    for path in RunDir(out).checkpoints():
        ck = Checkpoint.load(path)
        if ck.cell == cell:
            return {k: ck.get("frames", "state", k)[0] for k in ("lm_id", "unit_frame", "unit_target", "unit_beta",
                                                                 "unit_alive")}
    raise AssertionError("no checkpoint of cell 0")


def _recorded(out: Path, port: str, trial: int) -> np.ndarray:
    p = load_npz(out / "probes.npz")
    key = f"cell0/{port}"
    return p[f"{key}/value"][(p[f"{key}/trial"] == trial) & (p[f"{key}/phase"] == 2)][-1]


def test_both_figures_are_drawn_into_the_run(run):
    _, out, outcome = run
    assert {"landmark-network.png", "goal-estimates.png"} <= set(outcome.summary["figures"])
    assert all((out / "figures" / n).stat().st_size > 10_000 for n in ("landmark-network.png", "goal-estimates.png"))


def test_the_network_drawn_is_the_modules_memory(run):
    import matplotlib.pyplot as plt

    scenario, out, _ = run
    f = scenario.figures[2]
    d = network_drawing(scenario, out, f)
    s = _state(out, 0)
    alive = np.flatnonzero(s["unit_alive"])
    assert len(d.links) == 3 * len(alive) > 300  # three links per stored β-unit
    assert sorted(d.unit_ids.tolist()) == sorted(s["lm_id"][s["lm_id"] >= 0].tolist())
    # without noise β is exact in any frame, the arena's too: each link's target is Σ βᵢ × its frame's landmarks
    frames = d.links.reshape(-1, 3, 2, 2)[:, :, 0]
    targets = d.links.reshape(-1, 3, 2, 2)[:, 0, 1]
    assert np.abs(np.einsum("uk,ukd->ud", s["unit_beta"][alive], frames) - targets).max() < 1e-9
    # the goal-place unit is drawn at the place, and its β-units point there
    goal_units = s["unit_target"][alive] == len(s["lm_id"])  # node L + goal 0
    assert goal_units.sum() >= 1 and np.allclose(targets[goal_units], [3.0, 3.0], atol=1e-12)
    # the landmarks in view are where the recorded view (ego, noise 0) puts them in the arena
    pose, xy, ids = (_recorded(out, p, f.trial) for p in ("world.pose", "eyes.xy", "eyes.ids"))
    seen = to_arena(np.repeat(pose[None], (ids >= 0).sum(), 0), xy[ids >= 0])
    assert len(d.in_view) == len(seen) >= 3
    assert np.abs(np.sort(d.in_view, axis=0) - np.sort(seen, axis=0)).max() < 1e-9
    # the chain: it ends at the goal, and every frame landmark of it is in view or given by an earlier unit
    chain = d.chain_units
    assert len(chain) >= 6
    given = {int(s["unit_target"][u]) for u in chain}
    assert len(s["lm_id"]) in given
    in_view = {int(np.flatnonzero(s["lm_id"] == i)[0]) for i in ids[ids >= 0]}
    assert all(int(n) in in_view | given for u in chain for n in s["unit_frame"][u])
    assert np.abs(d.estimate - [3.0, 3.0]).max() < 1e-9  # located exactly
    # the artists hold those coordinates
    fig, ax = plt.subplots()
    art = plot_network(ax, d)
    assert np.array_equal(np.array(art["links"].get_segments()), d.links)
    assert np.array_equal(np.array(art["chain"].get_segments()), d.chain)
    assert len(d.chain) == 3 * len(chain)
    assert np.array_equal(art["units"].get_offsets().data, d.units)
    plt.close(fig)


def test_each_estimate_is_joined_to_the_truth(run):
    import matplotlib.pyplot as plt

    scenario, out, outcome = run
    f = scenario.figures[3]
    probes = load_npz(out / "probes.npz")
    for cell, noise in ((0, 0.0), (1, 0.05)):
        seg, located = estimate_segments(scenario, probes, f, cell)
        metrics = outcome.summary["cells"][cell]["metrics"]
        assert len(seg) == 30 and located.mean() == pytest.approx(metrics["located_fraction"]["values"][0])
        assert np.abs(seg[:, 1] - [3.0, 3.0]).max() < 1e-9  # the truth is the goal place, from every viewpoint
        err = np.hypot(*(seg[located, 0] - seg[located, 1]).T)
        if noise == 0.0:
            assert err.max() < 1e-9
        else:  # the lines are the errors the metric averaged
            assert err.mean() == pytest.approx(metrics["location_error"]["values"][0], rel=1e-9)
            fig, ax = plt.subplots()
            art = plot_estimates(ax, seg, located)
            assert np.array_equal(np.array(art["lines"].get_segments()), seg[located])
            plt.close(fig)
