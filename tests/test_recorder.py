"""The recorder (animat/metrics.py): typed trial-end records written into preallocated columns."""

import textwrap

import numpy as np

from animat.dsl import load_scenario_text
from animat.metrics import TrialColumns, TrialEnd
from animat.scheduler import Simulation

TEXT = textwrap.dedent("""\
    name: recorder
    runs: 3
    world: {type: random_walk, states: 5}
    agent:
      modules:
        code: {type: onehot, inputs: {index: world.state}, size: 5}
        critic: {type: td_critic, inputs: {features: code.out, reward: world.reward, done: world.done},
                 lam: 0.5, lr: 0.1, initial_value: 0.5}
    schedule: {trials: 30, max_steps: 4}
    metrics:
      - {name: v_error, rms: [critic.weights, world.ideal]}
      - {name: w, port: critic.weights}   # a vector port: columns w[0] ... w[4]
    record:
      - {port: critic.value, every: trial, runs: [0, 2]}
    """)


def test_columns_grow_past_their_capacity_and_keep_every_row():
    cols = TrialColumns(["run", "phase", "trial", "trial_steps"], capacity=2)
    for k in range(1, 6):  # 15 rows through capacities 2, 4, 8, 16
        new = cols.reserve(k)
        cols.cols["run"][new] = k
        cols.cols["trial_steps"][new] = np.arange(k) + 0.5
    t = cols.table()
    assert t["run"].tolist() == [k for k in range(1, 6) for _ in range(k)]
    assert t["trial_steps"].tolist() == [i + 0.5 for k in range(1, 6) for i in range(k)]
    assert t["run"].dtype == np.int64 and t["trial_steps"].dtype == np.float64
    assert cols.cols["trial_steps"][cols.last].tolist() == [0.5, 1.5, 2.5, 3.5, 4.5]


def test_an_empty_table_has_float_zero_length_columns():
    t = TrialColumns(["run", "trial_return"]).table()
    assert {c: (v.dtype, len(v)) for c, v in t.items()} == {"run": (np.float64, 0), "trial_return": (np.float64, 0)}


def test_a_trial_end_record_becomes_one_row_per_run_with_its_metrics():
    sim = Simulation(load_scenario_text(TEXT), np.array([4, 5, 6]))
    sim.modules["critic"].w[:] = [[0.1, 0.2, 0.3, 0.4, 0.5], [0.0] * 5, [1.0] * 5]
    rec = sim.recorder
    rec.on_trial_end(TrialEnd(rows=np.array([0, 2]), run=np.array([4, 6]), phase=0, trial=np.array([7, 3]),
                              steps=np.array([4, 2]), ret=np.array([0.0, 1.0]), truncated=np.array([True, False]),
                              events={}))
    t = rec.table()
    ideal = np.arange(1, 6) / 6  # the random walk's true values (Sutton 1988)
    assert t["run"].tolist() == [4, 6] and t["trial"].tolist() == [7, 3] and t["phase"].tolist() == [0, 0]
    assert t["trial_steps"].tolist() == [4.0, 2.0] and t["trial_steps"].dtype == np.float64
    assert t["trial_return"].tolist() == [0.0, 1.0] and t["truncated"].tolist() == [1.0, 0.0]
    np.testing.assert_allclose(t["v_error"], [np.sqrt(np.mean((np.arange(1, 6) / 10 - ideal) ** 2)),
                                              np.sqrt(np.mean((1.0 - ideal) ** 2))], rtol=0, atol=1e-15)
    assert t["w[2]"].tolist() == [0.3, 1.0] and t["w[4]"].tolist() == [0.5, 1.0]
    assert rec.last("trial_steps").tolist() == [4.0, 2.0]  # what a stop criterion judges
    probes = rec.probe_arrays()  # the trial record keeps only runs 0 and 2 (global indices): row 0 is run 4
    assert probes == {}


def test_the_table_of_a_run_follows_its_counters_and_survives_a_checkpoint():
    sc = load_scenario_text(TEXT)
    whole = Simulation(sc, np.arange(3))
    assert whole.run()
    t = whole.recorder.table()
    assert np.bincount(t["run"]).tolist() == [30, 30, 30] and t["trial"].tolist() == list(range(30)) * 3
    cut = t["truncated"] == 1.0  # ended by max_steps (4 transitions), not at an end of the walk
    assert (t["trial_steps"][cut] == 4.0).all() and (t["trial_return"][cut] == 0.0).all()
    assert cut.any() and (~cut).any() and set(t["trial_steps"][~cut].tolist()) <= {3.0, 4.0}
    probes = whole.recorder.probe_arrays()  # every trial end of runs 0 and 2
    assert probes["critic.value/run"].tolist() == [0] * 30 + [2] * 30

    first = Simulation(sc, np.arange(3))
    done = []

    def stop_after_40(trials, ticks):
        done.append(trials)
        first.interrupt = sum(done) >= 40

    first.progress = stop_after_40
    assert not first.run()
    resumed = Simulation(sc, np.arange(3))
    resumed.load_state_dict(first.state_dict())
    assert resumed.run()
    for c, v in t.items():
        got = resumed.recorder.table()[c]
        assert got.dtype == v.dtype and np.array_equal(got, v), c
    assert all(np.array_equal(resumed.recorder.probe_arrays()[k], v) for k, v in probes.items())
