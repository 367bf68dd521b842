"""Numbers of a run's summary as table text: means, intervals, ratio rules and paired differences.

Shared by ``animat run``'s closing tables (cli/closing.py), ``animat compare`` and
``animat reproduce``.
"""

from __future__ import annotations

import math
from typing import Any

from .metrics import where_text


def interval_text(m: dict[str, Any]) -> str:
    """A summary's 95% interval for a table: ``[lo, hi]``, or ``n too small`` below 3 runs (with
    n = 2 the t quantile is 12.7 and the interval says nothing)."""
    n = m.get("n") or 0
    ci = m.get("ci95") or [None, None]
    if n < 3:
        return "n too small"
    if ci[0] is None:
        return "—"
    return f"[{ci[0]:.4g}, {ci[1]:.4g}]"


def runs_text(n: int) -> str:
    return f"{n} run{'' if n == 1 else 's'}"


def num(x: Any) -> str:
    if isinstance(x, bool):
        return str(x).lower()
    if isinstance(x, float):
        return "nan" if math.isnan(x) else f"{x:.4g}"
    if isinstance(x, list):
        return "[" + ", ".join(num(v) for v in x) + "]"
    return "—" if x is None else str(x)


def sd_text(m: dict) -> str:
    return num(m.get("sd")) if (m.get("n") or 0) >= 2 else "—"  # one run has no spread to show


def mean_pm(m: dict) -> str:
    """``mean ± half-width of the 95% interval`` (``mean (n too small)`` below 3 runs)."""
    mean = m.get("mean")
    if (m.get("n") or 0) < 3:
        return f"{num(mean)} (n too small)" if (m.get("n") or 0) else "—"
    lo, hi = m["ci95"]
    return f"{num(mean)} ± {num((hi - lo) / 2)}"


def rule_text(e: dict) -> str:
    """The rule, with what a ratio is against (``versus:`` cells or a ``versus_metric``)."""
    rule = e["rule"] + (f" along {e['along'].split('.')[-1]}" if e.get("along") else "")
    if e.get("versus_metric"):
        rule += f" vs {e['versus_metric']}"
    elif e.get("versus"):
        rule += f" vs {where_text(e['versus'])}"
    return rule


def paired_text(e: dict) -> str:
    """The paired difference (numerator − denominator, run by run: the same seeds) and its interval."""
    p = e.get("paired")
    if not p:
        return ""
    return f"Δ {num(p['mean'])} {interval_text(p)}"


def table_console(stderr: bool = False):
    """A rich console for tables: the terminal's width at a terminal (or ``COLUMNS`` where it is set);
    piped, wide enough that no cell is cut (a script or a log reads every value whole)."""
    import os

    from rich.console import Console

    piped = not Console(stderr=stderr).is_terminal and not os.environ.get("COLUMNS")
    return Console(stderr=stderr, soft_wrap=True, width=100_000 if piped else None)
