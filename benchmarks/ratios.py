"""What every benchmark here shares: a CPU clock and the closing ``RATIO`` lines.

The clock is ``time.process_time`` (this process's CPU time, user + system), not the wall
clock: on a machine shared with other work the wall clock counts the time this process
waits for a core, the CPU clock does not. Both sides of a comparison run in the same
process, alternately, so what load remains (caches, frequency) falls on both.

Each benchmark ends with one line per ratio (engine over hand-written, or one command
over another), the median over its repeats and their range::

    RATIO <name> <median> (min <min>, max <max>)
"""

from __future__ import annotations

import statistics
import time

cpu = time.process_time


def ratio_line(name: str, ratios: list[float]) -> str:
    """The closing line of one ratio over its repeats."""
    return (f"RATIO {name} {statistics.median(ratios):.2f} "
            f"(min {min(ratios):.2f}, max {max(ratios):.2f})")
