"""SIGINT and SIGTERM at random ticks, alone and in a sweep on 2 workers: the resumed run's
metrics.csv is byte-identical to an uninterrupted one; a SIGKILL of the parent leaves no
worker behind and the directory resumes from its last checkpoints.

The signal is a real one, sent by the kernel: the testkit's relay module (a pass-through)
sends it at its n-th step — to its own process when the jobs run there, to the parent from
a pool worker, as ``kill PID`` would — when ``ANIMAT_TESTKIT_ALARM`` arms it in that one
process. The resumed process is not armed. The step is drawn at random (seeded).
"""

import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from animat.dsl import load_scenario
from animat.dsl.schema import ExpectSpec
from animat.metrics import check
from animat.runs import finish, new_run_dir, plan_jobs, run_job, run_scenario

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
    schedule: {trials: 300}
    """)
SWEEP = KIT + "sweep:\n  agent.modules.critic.lam: [0.0, 0.5, 1.0]\n"
# about 2,700 relay steps per job: every alarm below falls inside the first job of each process
ALARM_STEPS = (20, 2000)


def write(tmp_path: Path, text: str) -> Path:
    f = tmp_path / "kit.yaml"
    f.write_text(text)
    return f


def reference(tmp_path: Path, file: Path) -> str:
    """metrics.csv of an uninterrupted run, in this process."""
    scenario = load_scenario(str(file))
    out = new_run_dir(scenario, tmp_path / "whole")
    outcome = run_scenario(scenario, {"file": str(file), "text": file.read_text()}, out, workers=1,
                           progress=False, figures=False)
    assert outcome.status == "complete"
    return (out / "metrics.csv").read_text()


def animat(args: list[str], alarm: str | None = None, timeout: float = 240) -> subprocess.CompletedProcess:
    """The CLI in a subprocess; its output goes through files, not pipes, so that a worker that
    outlived a killed parent cannot keep this call waiting."""
    env = dict(os.environ)
    env.pop("ANIMAT_TESTKIT_ALARM", None)
    if alarm:
        env["ANIMAT_TESTKIT_ALARM"] = alarm
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        proc = subprocess.run([sys.executable, "-m", "animat.cli.main", *args], stdout=out, stderr=err,
                              timeout=timeout, env=env)
        out.seek(0)
        err.seek(0)
        return subprocess.CompletedProcess(proc.args, proc.returncode, out.read(), err.read())


def run_args(file: Path, out: Path, workers: int) -> list[str]:
    return ["run", str(file), "--out", str(out), "--quiet", "--no-figures", "--workers", str(workers)]


def resume_args(run_dir: Path, workers: int) -> list[str]:
    return ["run", "--resume", str(run_dir), "--quiet", "--no-figures", "--workers", str(workers)]


def interrupt_and_resume(tmp_path: Path, text: str, sig: str, workers: int, step: int) -> None:
    file = write(tmp_path, text)
    whole = reference(tmp_path, file)
    cut = animat(run_args(file, tmp_path / "cut", workers), alarm=f"{sig}:{step}")
    assert cut.returncode == 130, cut.stderr
    (run_dir,) = (tmp_path / "cut").glob("kit/*")
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["status"] == "interrupted"
    assert any(str(np.load(c)["meta/status"]) == "interrupted" for c in (run_dir / "checkpoints").glob("*.npz"))
    assert f"animat run --resume {run_dir}" in cut.stdout
    resumed = animat(resume_args(run_dir, workers))
    assert resumed.returncode == 0, resumed.stderr
    assert json.loads((run_dir / "summary.json").read_text())["status"] == "complete"
    assert (run_dir / "metrics.csv").read_text() == whole


CASES = [("SIGINT", 1, KIT), ("SIGTERM", 1, KIT), ("SIGINT", 2, SWEEP), ("SIGTERM", 2, SWEEP)]
IDS = ["sigint-job", "sigterm-job", "sigint-sweep-2-workers", "sigterm-sweep-2-workers"]


# SIGINT on a sweep on 2 workers is also the first step of the SIGKILL test below
@pytest.mark.parametrize("sig,workers,text", [CASES[0], CASES[1], CASES[3]], ids=[IDS[0], IDS[1], IDS[3]])
def test_a_signal_at_a_random_tick_resumes_to_the_same_bytes(tmp_path, testkit, sig, workers, text):
    step = random.Random(f"{sig}-{workers}").randint(*ALARM_STEPS)
    interrupt_and_resume(tmp_path, text, sig, workers, step)


@pytest.mark.slow
@pytest.mark.parametrize("draw", range(6))
@pytest.mark.parametrize("sig,workers,text", CASES, ids=IDS)
def test_many_random_ticks(tmp_path, testkit, sig, workers, text, draw):
    step = random.Random(f"{sig}-{workers}-{draw}").randint(*ALARM_STEPS)
    interrupt_and_resume(tmp_path, text, sig, workers, step)


def _gone(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/status").read_text()
    except FileNotFoundError:
        return True
    return "\nState:\tZ" in state  # a zombie waiting for its new parent to reap it runs no more


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_sigkill_of_the_parent_leaves_no_worker_and_resumes_from_the_last_checkpoint(tmp_path, testkit):
    file = write(tmp_path, SWEEP)
    whole = reference(tmp_path, file)
    cut = animat(run_args(file, tmp_path / "cut", 2), alarm="SIGINT:700")
    assert cut.returncode == 130, cut.stderr
    (run_dir,) = (tmp_path / "cut").glob("kit/*")
    checkpoints = {p.name: p.read_bytes() for p in (run_dir / "checkpoints").glob("*.npz")}
    assert checkpoints
    pids = tmp_path / "pids"
    pids.mkdir()
    killed = animat(resume_args(run_dir, 2), alarm=f"SIGKILL:300:{pids}:2")  # once both workers run a job
    assert killed.returncode == -signal.SIGKILL
    workers = [int(p.read_text()) for p in pids.glob("*.pid")]
    assert len(workers) == 2  # both pool workers built a job before the parent died
    deadline = time.time() + 5
    while time.time() < deadline and not all(_gone(p) for p in workers):
        time.sleep(0.05)
    survivors = [p for p in workers if not _gone(p)]
    for p in survivors:  # leave nothing running when this fails
        os.kill(p, signal.SIGKILL)
    assert not survivors, "a pool worker outlived its parent"
    # nothing ran on: every checkpoint is the one the SIGINT left (the killed run wrote none)
    assert {p.name: p.read_bytes() for p in (run_dir / "checkpoints").glob("*.npz")} == checkpoints
    resumed = animat(resume_args(run_dir, 2))
    assert resumed.returncode == 0, resumed.stderr
    assert (run_dir / "metrics.csv").read_text() == whole


# --------------------------------------------------------------------------- summaries of cells with no data

SINGLE = Path(__file__).resolve().parents[1] / "scenarios" / "ch2_random_walk_single.yaml"


def test_an_interrupted_sweep_with_cells_not_started_is_summarised(tmp_path):
    """Ctrl-C on a best_over sweep: cells with no trial yet made np.nanargmin raise (exit 3)."""
    sets = ["runs=3", "sweep.agent.modules.critic.lam=[0.0, 1.0]", "sweep.agent.modules.critic.lr=[0.1, 0.2]"]
    scenario = load_scenario(str(SINGLE), sets)
    out = new_run_dir(scenario, tmp_path)
    jobs = plan_jobs(scenario)
    holder = {"interrupt": False, "sim": None}

    def progress(trials, ticks):
        if trials:
            holder["sim"].interrupt = True

    assert run_job(scenario.doc, jobs[0], out, progress=progress, holder=holder) == "interrupted"
    # a job of λ = 1 stopped at its first tick: a checkpoint, but no trial ended yet
    lam1 = next(j for j in jobs if j.params["agent.modules.critic.lam"] == 1.0)
    assert run_job(scenario.doc, lam1, out, holder={"interrupt": True, "sim": None}) == "interrupted"
    outcome = finish(scenario, jobs, out, "interrupted", figures=True)
    assert outcome.exit_code == 130
    argmin = next(e for e in outcome.summary["expect"] if e["rule"] == "argmin in (0, 1)")
    assert argmin["x"] == [0.0, 1.0] and np.isnan(argmin["curve"][1])  # λ = 1 has no number yet: a gap
    assert argmin["pass"] is None  # partial numbers judge no claim
    assert [c["status"] for c in outcome.summary["cells"]] == ["interrupted"] * 4
    assert json.loads((out / "summary.json").read_text())["status"] == "interrupted"


def test_a_group_of_nan_scores_is_a_gap_not_a_crash():
    """A finished sweep whose cells along one axis value are all NaN (a NaN axis value)."""
    e = ExpectSpec(metric="m", rule="argmin in (0, 1)", along="lam", best_over=["lr"])
    nan = np.full(3, np.nan)
    cells = [({"lam": 0.0, "lr": 0.1}, np.array([0.3, 0.3, 0.3])), ({"lam": 0.0, "lr": float("nan")}, nan),
             ({"lam": 0.5, "lr": 0.1}, np.array([0.1, 0.1, 0.1])), ({"lam": 0.5, "lr": float("nan")}, nan),
             ({"lam": 1.0, "lr": 0.1}, nan), ({"lam": 1.0, "lr": float("nan")}, nan)]
    verdict = check(e, cells=cells)
    assert verdict["observed"] == 0.5 and verdict["pass"] is True
    assert verdict["curve"][:2] == pytest.approx([0.3, 0.1]) and np.isnan(verdict["curve"][2])
    assert check(e, cells=[(p, nan) for p, _ in cells])["error"] == "no cell along the axis has a number"
