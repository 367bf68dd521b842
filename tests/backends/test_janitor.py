"""The janitor ends the processes it watches (and what they started) once the driver is SIGKILLed, and
leaves them alone when the driver released it. (On a real local Ray: tests/backends/test_ray.py.)"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from animat.backends import janitor

pytestmark = pytest.mark.skipif(not janitor.supported(), reason="the janitor reads /proc (Linux)")

DRIVER = textwrap.dedent("""\
    import subprocess, sys, time
    from animat.backends import janitor
    root = subprocess.Popen(["sh", "-c", "sleep 120 & sleep 120"])  # a watched process with a child of its own
    j = janitor.start([root.pid])
    if sys.argv[1] == "release":
        janitor.release(j)
    print(root.pid, j.pid, flush=True)
    time.sleep(120)
    """)


def alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def wait_for(cond, timeout: float) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if cond():
            return True
        time.sleep(0.05)
    return cond()


@pytest.mark.parametrize("how", ["killed", "release"])
def test_the_janitor_ends_what_a_killed_driver_leaves_and_nothing_after_a_release(tmp_path, how):
    driver = subprocess.Popen([sys.executable, "-c", DRIVER, how], stdout=subprocess.PIPE, text=True)
    root, jan = map(int, driver.stdout.readline().split())
    assert wait_for(lambda: janitor.children(root), 10)
    watched = [root, *janitor.children(root)]
    try:
        time.sleep(2 * janitor.POLL_S)  # the janitor has noted the child
        driver.send_signal(signal.SIGKILL)
        driver.wait(timeout=10)
        # the watched processes are not the driver's children any more: nothing but the janitor ends them
        if how == "killed":
            assert wait_for(lambda: not any(alive(p) for p in watched), 5), [alive(p) for p in watched]
            assert wait_for(lambda: not alive(jan), 5)
        else:
            assert not alive(jan)  # released: it left before the driver died
            time.sleep(2 * janitor.POLL_S)
            assert all(alive(p) for p in watched)
    finally:
        for p in watched:
            try:
                os.kill(p, signal.SIGKILL)
            except OSError:
                pass


def test_a_reused_pid_is_never_killed():
    """A noted pid whose start time changed names another process now: the sweep leaves it alone."""
    sleeper = subprocess.Popen(["sleep", "30"])
    try:
        known = {sleeper.pid: janitor.start_time(sleeper.pid) + 1}
        assert janitor.sweep(known, os.getpid()) == []
        assert alive(sleeper.pid)
        known = {sleeper.pid: janitor.start_time(sleeper.pid)}
        assert janitor.sweep(known, os.getpid()) == [sleeper.pid]
        assert sleeper.wait(timeout=5) == -signal.SIGKILL
    finally:
        sleeper.kill()
        sleeper.wait()
