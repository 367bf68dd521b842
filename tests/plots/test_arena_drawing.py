"""The arena's drawings: a path coloured by the model in control, and a trial's landmarks as placed."""

import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.colors as mc  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from animat.dsl.validate import load_scenario_text  # noqa: E402
from animat.plots.arena import PALETTE, draw_coloured_path, trial_landmarks  # noqa: E402
from animat.scheduler import Simulation  # noqa: E402


def test_each_segment_takes_the_colour_of_its_steps_value():
    pose = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [3.0, 1.0, 0.0]])
    values = np.array([0, 2, 2, 1])
    fig, ax = plt.subplots()
    used = draw_coloured_path(ax, pose, values)
    (lines,) = ax.collections
    assert used == [0, 2]  # the last step's value starts no segment
    np.testing.assert_allclose(lines.get_segments()[2], [[2.0, 0.0], [3.0, 1.0]])
    want = [mc.to_rgba(PALETTE[k]) for k in (0, 2, 2)]
    np.testing.assert_allclose(lines.get_colors(), want)
    plt.close(fig)


def test_the_landmarks_drawn_are_those_the_world_placed_in_that_trial():
    text = textwrap.dedent("""\
        name: marks
        seed: 4
        runs: 2
        world:
          type: arena
          size: [8.0, 8.0]
          landmarks: [{id: 0, at: [1.0, 1.0]}]
          layout: {random: {count: 2}, landmarks: {count: 5, spacing: 1.0}, seed: 3, per: run}
        agent:
          modules: {go: {type: wander, cruise: 0.0, max_turn: 0.0}}
          commands: {drive: go.command}
        schedule: {trials: 1, max_steps: 2}
        """)
    sc = load_scenario_text(text)
    sim = Simulation(sc, np.arange(2))
    sim.run()
    for run in (0, 1):
        drawn = trial_landmarks(sc, run, 0, 0)
        np.testing.assert_array_equal(drawn, sim.world.landmark_xy[run])
    assert not np.array_equal(trial_landmarks(sc, 0, 0, 0), trial_landmarks(sc, 1, 0, 0))
