"""Every scenario file validates and runs a tiny budget (CleanRL-style smoke test)."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

SCENARIOS = sorted((Path(__file__).resolve().parents[1] / "scenarios").glob("*.yaml"))


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.stem for p in SCENARIOS])
def test_scenario_runs_tiny(path, tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "animat.cli.main", "run", str(path), "--quick", "--quiet", "--no-figures",
         "--out", str(tmp_path), "--set", "runs=2", "--set", "schedule.trials=3", "--workers", "1"],
        capture_output=True, text=True, timeout=300)
    assert proc.returncode not in (2, 3), proc.stderr
    summary = json.loads(next(tmp_path.glob("*/*/summary.json")).read_text())
    assert summary["status"] == "complete"
    assert summary["runs"] == 2
    # the exit code is the verdict: 1 exactly when an expect failed on this tiny budget, else 0
    assert proc.returncode == expected_exit(summary), (proc.returncode, summary["expect"], proc.stderr)


def expected_exit(summary: dict) -> int:
    """1 when any expect verdict failed (a sweep's verdicts are listed at the top too), else 0."""
    return 1 if any(not v["pass"] for v in summary["expect"]) else 0
