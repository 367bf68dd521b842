"""The run directory: atomic writes, the checkpoint codec, the lock, damaged files, output errors."""

import errno
import json
import os
import subprocess
import sys
import textwrap
import zipfile
from pathlib import Path

import numpy as np
import pytest

from animat.dsl import load_scenario_text
from animat.rundir import Checkpoint, RunDir, RunDirError, atomic_write, load_npz, plan_jobs
from animat.runs import new_run_dir, run_scenario
from animat.scheduler import Simulation

SMALL = textwrap.dedent("""\
    name: small
    runs: 3
    world: {type: random_walk, states: 5}
    agent:
      modules:
        code: {type: onehot, inputs: {index: world.state}, size: 5}
        critic: {type: td_critic, inputs: {features: code.out, reward: world.reward, done: world.done}, lam: 0.5}
    schedule: {trials: 5}
    """)


def animat(*args, **kw):
    return subprocess.run([sys.executable, "-m", "animat.cli.main", *args], capture_output=True, text=True,
                          timeout=300, **kw)


def small_run(tmp_path) -> Path:
    scenario = load_scenario_text(SMALL, str(tmp_path / "s.yaml"))
    out = new_run_dir(scenario, tmp_path / "runs")
    run_scenario(scenario, {"file": str(tmp_path / "s.yaml"), "text": SMALL}, out, workers=1, progress=False,
                 figures=False)
    return out


def test_atomic_write_leaves_no_temporary_when_the_disk_is_full(tmp_path, monkeypatch):
    target = tmp_path / "summary.json"
    target.write_text("old")

    def full(*_):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "replace", full)
    with pytest.raises(OSError, match="No space left"):
        atomic_write(target, "new")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["summary.json"]
    assert target.read_text() == "old"


def test_checkpoint_round_trip_continues_exactly(tmp_path):
    scenario = load_scenario_text(SMALL)
    a = Simulation(scenario, np.arange(3))
    a.run()
    ck = a.state_dict()
    ck.set_meta("complete", [0, 1, 2], 0)
    ck.save(tmp_path / "job.npz")
    back = Checkpoint.load(tmp_path / "job.npz")
    assert (back.status, back.runs, back.cell) == ("complete", [0, 1, 2], 0)
    assert set(back.arrays) == set(ck.arrays)
    b = Simulation(scenario, np.arange(3))
    b.load_state_dict(back)
    again = b.state_dict()
    for k, v in ck.arrays.items():
        if not k.startswith("meta/"):
            np.testing.assert_array_equal(again.arrays[k], v, err_msg=k)
    cols, _ = back.records()
    assert list(cols["trial"]) == list(a.recorder.table()["trial"])


def test_run_dir_paths_and_jobs(tmp_path):
    scenario = load_scenario_text(SMALL.replace("runs: 3", "runs: 5"))
    rd = RunDir(tmp_path)
    jobs = plan_jobs(scenario, 2)
    assert [j.runs for j in jobs] == [[0, 1], [2, 3], [4]]
    assert rd.job_of(scenario, 3, batch=2).index == 1
    assert rd.checkpoint(jobs[2]) == tmp_path / "checkpoints" / "job-0002.npz"
    assert rd.part(2) == tmp_path / "parts" / "job-0002.npz"


def test_a_second_process_on_a_run_directory_is_refused(tmp_path):
    out = small_run(tmp_path)
    holder = subprocess.Popen([sys.executable, "-c", "import sys, time\nfrom animat.rundir import RunDir\n"
                               f"RunDir({str(out)!r}).lock()\nprint('locked', flush=True)\ntime.sleep(60)"],
                              stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "locked"
        proc = animat("run", "--resume", str(out), "--quiet", "--no-figures")
        assert proc.returncode == 2, proc.stderr
        assert proc.stderr.strip() == (f"{out}: another animat process (pid {holder.pid}) is running this "
                                       "directory; wait for it to finish (or stop it) before --resume")
    finally:
        holder.kill()
        holder.wait()
    proc = animat("run", "--resume", str(out), "--quiet", "--no-figures")  # the lock died with its holder
    assert proc.returncode == 0, proc.stderr


def _damage_truncated(p: Path):
    p.write_bytes(p.read_bytes()[:200])


def _damage_flipped(p: Path):
    data = bytearray(p.read_bytes())
    with zipfile.ZipFile(p) as z:
        info = z.infolist()[0]
    at = info.header_offset + 30 + len(info.filename) + len(info.extra) + 100  # inside the first array's data
    data[at] ^= 0xFF
    p.write_bytes(bytes(data))


def _damage_pickled(p: Path):
    np.savez(p, **{"meta/status": np.array([{"x": 1}], dtype=object)})  # p ends in .npz: written in place


def _damage_empty(p: Path):
    p.write_bytes(b"")


@pytest.mark.parametrize("damage, why", [
    (_damage_truncated, "not a complete .npz archive"),
    (_damage_flipped, "a bad CRC (its bytes were changed)"),
    (_damage_pickled, "holds object (pickled) data, which animat never writes nor loads"),
    (_damage_empty, "empty (0 bytes)"),
])
def test_a_damaged_checkpoint_is_named_with_what_to_do(tmp_path, damage, why):
    out = small_run(tmp_path)
    ckpt = out / "checkpoints" / "job-0000.npz"
    (out / "parts" / "job-0000.npz").unlink()  # as if interrupted: resuming reads the checkpoint
    (out / "summary.json").unlink()
    damage(ckpt)
    with pytest.raises(RunDirError) as exc:
        load_npz(ckpt)
    assert str(exc.value).startswith(f"{ckpt}: {why}")
    assert "; the file is damaged. Re-run the scenario into a new run directory" in str(exc.value)
    proc = animat("run", "--resume", str(out), "--quiet", "--no-figures")
    assert proc.returncode == 2
    assert proc.stderr.startswith(f"{ckpt}: {why}")
    assert "delete it and --resume" in proc.stderr
    assert "Traceback" not in proc.stderr and "allow_pickle" not in proc.stderr


def test_deleting_a_damaged_checkpoint_and_resuming_gives_the_same_numbers(tmp_path):
    out = small_run(tmp_path)
    before = (out / "metrics.csv").read_text()
    (out / "parts" / "job-0000.npz").unlink()
    (out / "checkpoints" / "job-0000.npz").unlink()
    (out / "summary.json").unlink()
    proc = animat("run", "--resume", str(out), "--quiet", "--no-figures")
    assert proc.returncode == 0, proc.stderr
    assert (out / "metrics.csv").read_text() == before


@pytest.mark.parametrize("text, why", [
    ("{not json", "not valid JSON"),
    ('{"file": 3}', "expected {file: str, sets: [str], quick: bool, batch: int|null}"),
    ('["a"]', "expected {file: str"),
])
def test_a_bad_run_json_is_named(tmp_path, text, why):
    out = small_run(tmp_path)
    (out / "run.json").write_text(text)
    proc = animat("run", "--resume", str(out), "--quiet")
    assert proc.returncode == 2
    assert proc.stderr.startswith(f"{out / 'run.json'}: {why}")
    assert "Traceback" not in proc.stderr


def test_a_source_yaml_that_is_not_utf8_is_named(tmp_path):
    out = small_run(tmp_path)
    (out / "source.yaml").write_bytes(b"name: \xff\xfe\n")
    proc = animat("run", "--resume", str(out), "--quiet")
    assert proc.returncode == 2
    assert proc.stderr.startswith(f"{out / 'source.yaml'}: not UTF-8 text (byte 6)")


def test_resume_of_something_that_is_not_a_run_directory(tmp_path):
    proc = animat("run", "--resume", str(tmp_path / "nowhere"), "--quiet")
    assert proc.returncode == 2
    assert proc.stderr.strip() == f"{tmp_path / 'nowhere'}: not a run directory (no such directory: " \
                                  f"{tmp_path / 'nowhere'})"


def test_out_at_an_existing_file(tmp_path):
    (tmp_path / "s.yaml").write_text(SMALL)
    (tmp_path / "afile").write_text("x")
    proc = animat("run", str(tmp_path / "s.yaml"), "--out", str(tmp_path / "afile"), "--quiet")
    assert proc.returncode == 2
    assert proc.stderr.strip() == (f"{tmp_path / 'afile'}: cannot make the run directory (a file of "
                                   "that name is in the way); choose another --out")


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_out_in_a_read_only_folder(tmp_path):
    (tmp_path / "s.yaml").write_text(SMALL)
    ro = tmp_path / "ro"
    ro.mkdir(mode=0o555)
    proc = animat("run", str(tmp_path / "s.yaml"), "--out", str(ro), "--quiet")
    assert proc.returncode == 2
    assert "cannot make the run directory (Permission denied); choose another --out" in proc.stderr
    assert list(ro.iterdir()) == []


def test_a_name_too_long_for_the_file_system(tmp_path):
    (tmp_path / "s.yaml").write_text(SMALL.replace("name: small", "name: " + "n" * 300))
    proc = animat("run", str(tmp_path / "s.yaml"), "--out", str(tmp_path / "runs"), "--quiet")
    assert proc.returncode == 2
    assert proc.stderr.endswith("cannot make the run directory (File name too long); choose another --out\n")


def test_a_full_disk_is_exit_2_and_leaves_no_temporary_file(tmp_path):
    """RLIMIT_FSIZE makes every write past 2 kB fail (EFBIG) as a full disk would (ENOSPC)."""
    (tmp_path / "s.yaml").write_text(SMALL)
    code = ("import resource, signal, sys\nsignal.signal(signal.SIGXFSZ, signal.SIG_IGN)\n"
            "resource.setrlimit(resource.RLIMIT_FSIZE, (2048, 2048))\n"
            "from animat.cli.main import main\nsys.argv = ['animat', *sys.argv[1:]]\nmain()")
    proc = subprocess.run([sys.executable, "-c", code, "run", str(tmp_path / "s.yaml"), "--out",
                           str(tmp_path / "runs"), "--quiet", "--no-figures"], capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 2, proc.stderr
    assert "cannot write (File too large); nothing was left half-written" in proc.stderr
    assert "animat run --resume" in proc.stderr and "Traceback" not in proc.stderr
    (run_dir,) = (tmp_path / "runs" / "small").iterdir()
    assert [p for p in run_dir.rglob(".*") if p.name != ".lock"] == []  # no temporary left behind
    summary = run_dir / "summary.json"
    assert not summary.exists() or json.loads(summary.read_text())  # whole or absent, never half
