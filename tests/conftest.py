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


def cpu_seconds(pid: int) -> float:
    """CPU seconds process ``pid`` has used (Linux /proc; 0 once it is gone). Progress on a loaded machine
    is measured in the child's own CPU time, never in wall time."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except (FileNotFoundError, ProcessLookupError):
        return 0.0
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")  # utime, stime (fields 14, 15)


def wait_until(cond, timeout: float = 120.0, poll: float = 0.02) -> bool:
    """Poll ``cond()`` until it is true or ``timeout`` wall seconds pass; whether it became true."""
    import time

    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if cond():
            return True
        time.sleep(poll)  # the poll interval: what is awaited is cond(), an observable event
    return bool(cond())
