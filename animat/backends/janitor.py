"""The janitor of a local Ray: ends what is left of it when the driver dies without stopping it.

A Ray that ``ray.init`` starts in the driver dies with the driver only in part. Ray asks the
kernel to SIGKILL its own processes (the GCS server, the raylet, the monitors) when the
driver dies (``prctl(PR_SET_PDEATHSIG)``), but the raylet's two agents
(``ray::DashboardAgent``, ``ray::RuntimeEnvAgent``), which learn through a pipe that the
raylet is gone, first report the raylet's unexpected end to the GCS — dead too — and wait
out that call's 60 s timeout (``ray._private.process_watcher.report_raylet_error_logs``):
after a SIGKILL of the driver they stayed 62.6 s (docs/scaling.md).

The janitor is a small process in a session of its own (a terminal's Ctrl-C, or a signal
to the driver's process group, does not reach it) holding the read end of a pipe whose
write end only the driver has. Every second it notes the processes below Ray's own (what
the raylet started: agents, workers). When the pipe ends without the driver having said
``bye`` — the driver is gone, however it died — it SIGKILLs every noted process still
alive (the same pid with the same start time: never a newcomer that reused a pid) and
exits. :meth:`animat.backends.ray.RayBackend.close` stops Ray and says ``bye``.
Linux only (it reads ``/proc``); elsewhere no janitor is started.
"""

from __future__ import annotations

import os
import select
import signal
import subprocess
import sys
from pathlib import Path

POLL_S = 1.0
BYE = b"bye\n"


def supported() -> bool:
    return sys.platform.startswith("linux") and Path("/proc/self/stat").exists()


def start(pids: list[int]) -> subprocess.Popen | None:
    """A janitor for the processes ``pids`` (Ray's own) and everything they start."""
    if not supported() or not pids:
        return None
    return subprocess.Popen([sys.executable, "-m", "animat.backends.janitor", *map(str, pids)],
                            stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)


def release(proc: subprocess.Popen | None) -> None:
    """The driver stopped its Ray itself: the janitor leaves without killing anything."""
    if proc is None:
        return
    try:
        proc.stdin.write(BYE)
        proc.stdin.close()
    except OSError:  # already gone
        pass
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


def start_time(pid: int) -> int | None:
    """The process's start time (clock ticks since boot), or None if there is no such process."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    return int(stat[stat.rindex(")") + 2:].split()[19])  # field 22 of proc(5), after "(comm) "


def children(pid: int) -> list[int]:
    """The children of ``pid``, from every one of its threads (a child belongs to the thread that forked it)."""
    out = []
    try:
        threads = os.listdir(f"/proc/{pid}/task")
    except OSError:
        return out
    for tid in threads:
        try:
            out += [int(c) for c in Path(f"/proc/{pid}/task/{tid}/children").read_text().split()]
        except OSError:
            pass
    return out


def note(roots: list[int], known: dict[int, int]) -> None:
    """Add the roots and their living descendants to ``known`` (pid → start time)."""
    stack = [p for p in roots] + list(known)
    seen = set()
    while stack:
        pid = stack.pop()
        if pid in seen:
            continue
        seen.add(pid)
        st = start_time(pid)
        if st is None or known.setdefault(pid, st) != st:
            continue  # gone, or the pid now names another process
        stack += children(pid)


def sweep(known: dict[int, int], me: int) -> list[int]:
    """SIGKILL the known processes that are still the processes noted; returns their pids."""
    killed = []
    for pid, st in known.items():
        if pid != me and start_time(pid) == st:
            try:
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
            except OSError:
                pass
    return killed


def main(argv: list[str]) -> int:
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    roots = [int(a) for a in argv]
    known: dict[int, int] = {}
    note(roots, known)
    while True:
        ready, _, _ = select.select([sys.stdin.buffer], [], [], POLL_S)
        if ready:
            data = os.read(sys.stdin.fileno(), 64)
            if data.startswith(BYE):
                return 0
            if not data:  # the driver is gone without stopping its Ray
                sweep(known, os.getpid())
                return 0
        note(roots, known)


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
