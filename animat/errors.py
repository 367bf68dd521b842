"""Errors that point into the scenario file.

Every problem with a scenario is reported as ``file:line:col: path.to.key: what
was expected``. Several problems found in one pass are collected and raised
together, so a user fixes a file in one round trip.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

Path = tuple  # a tuple of mapping keys (str) and sequence indices (int)


def dotted(path: Sequence) -> str:
    """``("agent", "modules", "critic", "lr")`` -> ``agent.modules.critic.lr``; lists as ``[i]``."""
    out = ""
    for part in path:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out or "<top>"


def suggest(name: str, candidates: Iterable[str]) -> str:
    """``"; did you mean 'x'?"`` for the nearest candidate, or ``""``: the one a single edit (a letter
    added, dropped, changed, or two swapped) away where there is one (among names of two letters or
    more: any letter is one edit from any other), else difflib's closest match (a single edit of a
    two-letter name, ``lx`` for ``lr``, is below difflib's cutoff)."""
    name, pool = str(name), sorted(set(map(str, candidates)))
    one = [c for c in pool if c != name and min(len(c), len(name)) > 1 and _one_edit(name, c)]
    close = difflib.get_close_matches(name, one or pool, n=1, cutoff=0.0 if one else 0.6)
    return f"; did you mean '{close[0]}'?" if close else ""


def _one_edit(a: str, b: str) -> bool:
    """``a`` and ``b`` differ by one insertion, deletion, substitution or swap of neighbours."""
    if abs(len(a) - len(b)) > 1:
        return False
    i = next((k for k, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
    if len(a) == len(b):
        return a[i + 1:] == b[i + 1:] or (a[i + 2:] == b[i + 2:] and a[i:i + 2] == b[i:i + 2][::-1])
    longer, shorter = (a, b) if len(a) > len(b) else (b, a)
    return longer[i + 1:] == shorter[i:]


@dataclass(frozen=True)
class Problem:
    """One located problem."""

    file: str
    line: int
    col: int
    path: str
    message: str

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col}: {self.path}: {self.message}"


class ScenarioError(Exception):
    """One or more problems with a scenario; ``str()`` gives one line per problem."""

    def __init__(self, problems: Sequence[Problem]):
        self.problems = sorted(set(problems), key=lambda p: (p.file, p.line, p.col, p.message))
        super().__init__("\n".join(str(p) for p in self.problems))


class CapacityError(RuntimeError):
    """A module's fixed-capacity memory is full at run time: a capacity param is too small for what the run
    met. The message names the module, the param and a value to set; the job stops as failed (exit 1, as a
    job that raises; ``summary.json`` records it) and is printed without a traceback. A capacity that can be
    known too small from the scenario alone is a validation error instead (``Module.check_against_world``)."""
