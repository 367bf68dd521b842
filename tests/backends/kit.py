"""Scenarios of the backend tests: a random walk whose features pass through the testkit's relay."""

import textwrap
from pathlib import Path

from animat.dsl import load_scenario
from animat.runs import new_run_dir, run_scenario

KIT = textwrap.dedent("""\
    name: kit
    seed: 7
    runs: 3
    world: {type: random_walk, states: 5}
    plugins: [animat_testkit]
    agent:
      modules:
        code: {type: onehot, inputs: {index: world.state}, size: 5}
        relay: {type: "animat_testkit.modules:Pass", inputs: {x: code.out}}
        critic: {type: td_critic, inputs: {features: relay.out, reward: world.reward, done: world.done}, lam: 0.5}
    schedule: {trials: 100}
    sweep:
      agent.modules.critic.lam: [0.0, 0.5, 1.0]
    """)


def run(tmp_path: Path, name: str, sets: list[str] | None = None, text: str = KIT, **kw):
    """Run ``text`` (with ``--set`` values ``sets``) into a new directory under ``tmp_path/name``."""
    file = tmp_path / f"{name}.yaml"
    file.write_text(text)
    scenario = load_scenario(str(file), sets or [])
    out = new_run_dir(scenario, tmp_path / name)
    source = {"file": str(file), "text": text, "sets": sets or [], "quick": False}
    return run_scenario(scenario, source, out, progress=False, figures=False, **kw)
