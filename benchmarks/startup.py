"""Start-up cost: ``animat validate`` on a chapter-2 file and ``animat --help``, against
``python -c "import numpy"``.

Each command runs as a fresh subprocess, the three in turn, ``--repeats`` times. Its cost is
the CPU time (user + system) the child used, read from ``resource.getrusage(RUSAGE_CHILDREN)``
before and after, so waiting for a core on a loaded machine does not count. ``import numpy``
is the floor every animat command pays (the interpreter's start plus numpy); the ratios say
how far above it a command is.

Prints a table and ends with one ``RATIO`` line per command; never fails on a slow machine.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
from pathlib import Path

from ratios import ratio_line

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "scenarios" / "ch2_random_walk_single.yaml"
ANIMAT = Path(sys.executable).with_name("animat")
# what a user's second command gets: the bytecode the first one cached (numpy's is cached by
# pip at install; with PYTHONDONTWRITEBYTECODE set, as on this project's machines, animat's
# own modules were compiled from source on every start and cost about 50 ms more)
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def child_cpu(cmd: list[str]) -> float:
    """CPU seconds (user + system) of one run of ``cmd``; a failing command is an error."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    done = subprocess.run(cmd, cwd=ROOT, env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} exited {done.returncode}: {done.stderr.strip()[-500:]}")
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5, help="runs of each command (default 5)")
    a = ap.parse_args()
    commands = {
        "numpy": [sys.executable, "-c", "import numpy"],
        "validate": [str(ANIMAT), "validate", str(SCENARIO.relative_to(ROOT))],
        "help": [str(ANIMAT), "--help"],
    }
    for cmd in commands.values():  # warm the file cache and the bytecode
        child_cpu(cmd)
    seconds: dict[str, list[float]] = {k: [] for k in commands}
    for _ in range(a.repeats):
        for k, cmd in commands.items():
            seconds[k].append(child_cpu(cmd))
    print(f"start-up, CPU seconds of a fresh process, {a.repeats} repeats (median, min–max)")
    for k, cmd in commands.items():
        v = seconds[k]
        shown = " ".join(Path(c).name if i == 0 else c for i, c in enumerate(cmd))
        print(f"  {shown:60s} {statistics.median(v):6.3f}  ({min(v):.3f}–{max(v):.3f})")
    base = seconds["numpy"]
    for k in ("validate", "help"):
        print(ratio_line(f"startup_{k}_vs_numpy", [s / b for s, b in zip(seconds[k], base)]))


if __name__ == "__main__":
    main()
