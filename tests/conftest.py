import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def scenarios_dir() -> Path:
    return ROOT / "scenarios"


TESTKIT = ROOT / "tests" / "plugins"  # animat_testkit: modules that raise, die or signal on purpose


@pytest.fixture
def testkit(monkeypatch) -> Path:
    """``plugins: [animat_testkit]`` importable here, in spawned workers and in subprocesses."""
    monkeypatch.syspath_prepend(str(TESTKIT))
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(p for p in (str(TESTKIT), os.environ.get("PYTHONPATH")) if p))
    return TESTKIT
