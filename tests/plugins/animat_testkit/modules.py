"""Pass-through modules that misbehave on purpose: raise, lose their process, or signal it.

Each copies its input to its output, so a scenario with one gives the numbers it gives
without it. The misbehaviour is set by params (the same in every process) or, for the
alarm, armed by an environment variable in the one process that should fire it, so a
``--resume`` of the same directory runs clean.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
from pathlib import Path
from typing import ClassVar

import numpy as np
from pydantic import Field

from animat.module import In, Module, Out, Params

ALARM = "ANIMAT_TESTKIT_ALARM"  # "<signal>:<n-th step of this process>[:<folder for pid files>[:<pids to wait for>]]"


class PassParams(Params):
    fail_at: int = Field(-1, description="raise at this step of the job (-1: never)")
    die_once: str = Field("", description="marker file: the first process to reach step 5 creates it and dies")
    die_always: bool = Field(False, description="every process dies at step 5")


class Pass(Module):
    """Copies ``x`` to ``out``; raises or ends its process when its params say so."""

    Params = PassParams
    inputs: ClassVar = {"x": In(("n",))}
    outputs: ClassVar = {"out": Out(("n",))}

    def build(self, ctx):
        self.steps = 0
        alarm = os.environ.get(ALARM, "")
        self.alarm = None
        self.wait_for = None  # (folder, n): fire only once n processes have written their pid there
        if alarm:
            name, at, *rest = alarm.split(":")
            self.alarm = (getattr(signal, name), int(at))
            if rest:
                # written whole, then renamed: a worker SIGKILLed mid-write (its parent died) or
                # rewriting its file for its next job never leaves an empty file for the test to read
                tmp = Path(rest[0], f"{os.getpid()}.tmp")
                tmp.write_text(str(os.getpid()))
                os.replace(tmp, Path(rest[0], f"{os.getpid()}.pid"))
                if len(rest) > 1:
                    self.wait_for = (Path(rest[0]), int(rest[1]))

    def step(self, x, ctx):
        self.steps += 1
        _ALARM_STEPS[0] += 1
        if self.steps == self.params.fail_at:
            raise ZeroDivisionError(f"{self.name} fails at step {self.steps} on purpose")
        if self.steps == 5 and (self.params.die_always or (self.params.die_once and _first(self.params.die_once))):
            os._exit(7)
        if self.alarm and _ALARM_STEPS[0] >= self.alarm[1] and not _FIRED[0] and self._ready():
            _FIRED[0] = True
            # in a pool worker the signal goes to the parent (as `kill` would), else to this process
            target = os.getppid() if multiprocessing.parent_process() is not None else os.getpid()
            os.kill(target, self.alarm[0])
        np.copyto(self.out["out"], x["x"])
        return self.out


    def _ready(self) -> bool:
        """Every process the alarm waits for has built its job (a slow second worker on a loaded machine)."""
        if self.wait_for is None:
            return True
        folder, n = self.wait_for
        return len(list(folder.glob("*.pid"))) >= n


_ALARM_STEPS = [0]  # steps of every Pass in this process (an alarm counts across jobs)
_FIRED = [False]  # an alarm fires once per process


def _first(marker: str) -> bool:
    try:
        fd = os.open(marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
    except FileExistsError:
        return False
    os.close(fd)
    return True
