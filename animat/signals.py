"""Signals: SIGINT and SIGTERM stop a run at the end of a tick; workers die with their parent.

A run that is asked to stop (Ctrl-C, or ``kill`` / a scheduler's SIGTERM) finishes the
tick in hand, checkpoints every job in flight, writes what was measured with
``status: interrupted`` and exits 130; ``animat run --resume DIR`` goes on from there.

Worker processes of the local pool must never outlive the process that runs the
directory: after a SIGKILL of the parent they would go on writing into it while a
``--resume`` starts beside them. On Linux each worker asks the kernel for SIGKILL
when its parent dies (``prctl(PR_SET_PDEATHSIG)``); everywhere a watchdog thread
checks that the parent is still there and ends the worker if not.
"""

from __future__ import annotations

import os
import signal
import sys
import threading
from typing import Any

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)
PR_SET_PDEATHSIG = 1  # <linux/prctl.h>


def new_holder() -> dict[str, Any]:
    """What a running job looks at: ``interrupt`` (asked to stop), ``sim`` (the simulation in
    hand, told to stop at the end of its tick), ``pids`` (worker processes to pass the signal on to)."""
    return {"interrupt": False, "sim": None, "pids": [], "signal": None}


def request_stop(holder: dict[str, Any], signum: int | None = None) -> None:
    """Ask the job in ``holder`` to stop at the end of its tick."""
    holder["interrupt"] = True
    if signum is not None and holder.get("signal") is None:
        holder["signal"] = signal.Signals(signum).name
    if holder.get("sim") is not None:
        holder["sim"].interrupt = True


class Interrupts:
    """While entered, SIGINT and SIGTERM ask the jobs to stop at the end of the tick.

    The signal is passed on (as SIGINT) to the worker processes in ``holder["pids"]``; a
    terminal's Ctrl-C reaches them anyway, a ``kill`` of the parent does not."""

    def __init__(self):
        self.holder: dict[str, Any] = new_holder()
        self._old: dict[int, Any] = {}

    def __enter__(self) -> dict[str, Any]:
        def handler(signum, frame):
            request_stop(self.holder, signum)
            for pid in self.holder.get("pids", []):
                try:
                    os.kill(pid, signal.SIGINT)
                except OSError:
                    pass

        if threading.current_thread() is threading.main_thread():  # signals go to the main thread only
            for s in STOP_SIGNALS:
                self._old[s] = signal.signal(s, handler)
        return self.holder

    def __exit__(self, *exc) -> bool:
        for s, old in self._old.items():
            signal.signal(s, old)
        self._old.clear()
        return False


def worker_signals(holder: dict[str, Any]) -> None:
    """In a worker process: SIGINT and SIGTERM stop the job in ``holder`` at the end of its tick."""
    for s in STOP_SIGNALS:
        signal.signal(s, lambda signum, frame: request_stop(holder, signum))


def die_with_parent(parent_pid: int, poll_s: float = 0.5) -> None:
    """End this process (SIGKILL, no clean-up) as soon as ``parent_pid`` is no longer its parent."""
    if sys.platform.startswith("linux"):
        try:
            import ctypes

            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        except (OSError, AttributeError):  # no libc prctl: the watchdog below still ends us
            pass
    if os.getppid() != parent_pid:  # the parent died before prctl took effect
        os._exit(1)

    def watch() -> None:
        stop = threading.Event()
        while not stop.wait(poll_s):
            if os.getppid() != parent_pid:
                os.kill(os.getpid(), signal.SIGKILL)

    threading.Thread(target=watch, name="animat-parent-watchdog", daemon=True).start()
