"""Rows of one batch with their own params (animat/row_params.py): a row computes exactly what a
batch of its own computes with those values written into the scenario."""

import numpy as np
import pytest

from animat.dsl.loader import apply_overrides, load_file
from animat.dsl.validate import validate
from animat.metrics import per_run
from animat.row_params import problem
from animat.scheduler import Simulation

SHORT = ["schedule.phases.0.trials=600", "schedule.phases.1.trials=200", "record=[]", "figures=[]",
         "expect=[]", "sweep.agent.modules.code.units=[4]", "agent.modules.code.lr_centre.over=600",
         "agent.modules.code.lr_shape.over=600", "agent.modules.critic.lr.over=600",
         "agent.modules.out.lr.over=600", "agent.modules.code.scales=true"]
SETTINGS = [  # a schedule's start (lr_centre, lr_shape, lr_scale, critic, out) and plain floats
    {"agent.modules.code.lr_centre": 0.004, "agent.modules.code.lr_shape": 0.2, "agent.modules.code.lr_scale": 0.05,
     "agent.modules.code.spring": 0.3, "agent.modules.code.spring_range": 0.2, "agent.modules.code.init.width": 0.3,
     "agent.modules.critic.lr": 0.05, "agent.modules.out.lr": 1.5},
    {"agent.modules.code.lr_centre": 0.001, "agent.modules.code.lr_shape": 0.03, "agent.modules.code.lr_scale": 0.2,
     "agent.modules.code.spring": 0.0, "agent.modules.code.spring_range": 0.08, "agent.modules.code.init.width": 0.12,
     "agent.modules.critic.lr": 0.3, "agent.modules.out.lr": 0.4},
]


def _scenario(extra):
    doc = apply_overrides(load_file("scenarios/ch4_x_task.yaml"), SHORT + ["agent.modules.code.lr_scale=0.05"] + extra)
    return validate(doc).cell({"agent.modules.code.units": 4})


def _written(setting):
    sets = []
    for path, value in setting.items():
        schedule = path.endswith(("lr_centre", "lr_shape", "critic.lr", "out.lr"))
        sets.append(f"{path}.linear=[{value}, 0.0]" if schedule else f"{path}={value}")
    return sets


def _scores(sim, n):
    sim.run()
    return per_run(sim.recorder.table(), sim.scenario, n)["score"]


def test_rows_compute_what_their_own_batch_computes():
    runs = [0, 1]
    packed = Simulation(_scenario([]), np.array(runs * 2), [s for s in SETTINGS for _ in runs])
    got = _scores(packed, 4)
    for k, setting in enumerate(SETTINGS):
        alone = Simulation(_scenario(_written(setting)), np.array(runs))
        want = _scores(alone, 2)
        rows = slice(2 * k, 2 * k + 2)
        assert got[rows].tolist() == want.tolist()
        for name in ("code", "critic", "out"):  # what was learned, bit for bit
            mine, theirs = packed.modules[name].state_dict(), alone.modules[name].state_dict()
            for key, value in theirs.items():
                assert np.array_equal(mine[key][rows], value), (name, key)
    assert not np.allclose(packed.modules["code"].c[0], packed.modules["code"].c[2])  # the settings differ


def test_a_param_a_module_cannot_take_per_row_is_named():
    scenario = _scenario([])
    types = scenario.module_classes
    assert problem("agent.modules.code.units", types) == (
        "'agent.modules.code.units': gbf cannot take one value per row for 'units' (it can for: lr_centre, "
        "lr_shape, lr_scale, spring, spring_range, init.width)")
    assert problem("world.grid_points", types).startswith("'world.grid_points' is not a module param")
    assert problem("agent.modules.code.spring", types) is None


def test_rows_must_match_the_batch():
    with pytest.raises(ValueError, match="3 rows of params for a batch of 2 runs"):
        Simulation(_scenario([]), np.array([0, 1]), SETTINGS + SETTINGS[:1])


@pytest.mark.parametrize("file, settings", [
    ("scenarios/ch5_pole_boxes.yaml", [{"agent.modules.ace.lr": 0.3, "agent.modules.ase.lr": 300.0},
                                       {"agent.modules.ace.lr": 0.8, "agent.modules.ase.lr": 3000.0}]),
    ("scenarios/ch5_pole_mlp.yaml", [{"agent.modules.vnet.lr": 0.02, "agent.modules.anet.lr": 0.5,
                                      "agent.modules.critic.lr": 0.1, "agent.modules.actor.lr": 0.2},
                                     {"agent.modules.vnet.lr": 0.1, "agent.modules.anet.lr": 0.1,
                                      "agent.modules.critic.lr": 0.4, "agent.modules.actor.lr": 0.6}]),
])
def test_cart_pole_learners_take_their_rates_per_row(file, settings):
    short = ["schedule.trials=6", "schedule.max_steps=400", "record=[]", "figures=[]", "expect=[]"]
    packed = Simulation(validate(apply_overrides(load_file(file), short)), np.array([0, 1] * 2),
                        [s for s in settings for _ in range(2)])
    packed.run()
    for k, setting in enumerate(settings):
        sets = short + [f"{path}={value}" for path, value in setting.items()]
        alone = Simulation(validate(apply_overrides(load_file(file), sets)), np.array([0, 1]))
        alone.run()
        rows = slice(2 * k, 2 * k + 2)
        for name, module in alone.modules.items():
            for key, value in module.state_dict().items():
                assert np.array_equal(packed.modules[name].state_dict()[key][rows], value), (name, key)
        mine = packed.recorder.table()
        theirs = alone.recorder.table()
        keep = np.isin(mine["run"], [2 * k, 2 * k + 1])
        assert mine["trial_steps"][keep].tolist() == theirs["trial_steps"].tolist()


def _run(sets, batch, tmp, record=False):
    from animat.dsl import load_scenario
    from animat.runs import new_run_dir, run_scenario

    extra = ["record=[{port: critic.weights, runs: [0, 2], every: trial}]"] if record else []
    scenario = load_scenario("scenarios/ch2_random_walk_single.yaml", sets + extra)
    out = new_run_dir(scenario, tmp)
    outcome = run_scenario(scenario, {"file": "x", "text": ""}, out, workers=1, batch=batch, progress=False,
                           figures=False)
    return out, outcome


def test_a_sweep_over_rates_runs_its_cells_as_rows_with_the_numbers_of_separate_jobs(tmp_path):
    from animat.dsl import load_scenario
    from animat.row_params import group_jobs
    from animat.rundir import load_npz, plan_jobs

    sets = ["runs=3", "sweep.agent.modules.critic.lam=[0.0, 0.6]", "sweep.agent.modules.critic.lr=[0.05, 0.2]"]
    merged_dir, merged = _run(sets, None, tmp_path / "merged", record=True)
    apart_dir, apart = _run(sets, 3, tmp_path / "apart", record=True)  # --batch 3: one job per cell
    assert (merged_dir / "metrics.csv").read_bytes() == (apart_dir / "metrics.csv").read_bytes()
    a, b = load_npz(merged_dir / "probes.npz"), load_npz(apart_dir / "probes.npz")
    assert set(a) == set(b) and all(np.array_equal(a[k], b[k]) for k in a)
    assert merged.summary["cells"] == apart.summary["cells"]
    scenario = load_scenario("scenarios/ch2_random_walk_single.yaml", sets)
    groups = group_jobs(scenario, plan_jobs(scenario), 1024)
    assert len(groups) == 1 and [m.cell for m in groups[0].members] == [0, 1, 2, 3]
    assert sorted(p.name for p in (merged_dir / "checkpoints").iterdir()) == [
        "group-0000.npz", "job-0000.npz", "job-0001.npz", "job-0002.npz", "job-0003.npz"]


def test_a_sweep_over_other_params_keeps_one_job_per_cell():
    from animat.dsl import load_scenario
    from animat.row_params import group_jobs
    from animat.rundir import plan_jobs

    scenario = load_scenario("scenarios/ch3_initial_value_sweep.yaml")  # world.rewards.hazard is an axis
    jobs = plan_jobs(scenario)
    assert group_jobs(scenario, jobs, 1024) == jobs
