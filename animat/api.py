"""animat from Python (docs/python.md): :func:`run` validates and runs a scenario exactly as ``animat run``
does — the same located errors, the same run directory, the same numbers — and returns a :class:`Run`, the
run directory read back as pandas tables; :func:`load_run` reads one that ``animat run`` wrote.

pandas is imported here only, so that ``animat --help`` does not pay for it.
"""

from __future__ import annotations

import json
import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from .rundir import RunDirError


def _sets(set: Mapping[str, Any] | Sequence[str] | None, runs: int | None, seed: int | None) -> list[str]:
    """``--set`` strings: a mapping's values written as JSON (a YAML flow value), strings taken as given."""
    if set is None:
        sets: list[str] = []
    elif isinstance(set, Mapping):
        sets = [f"{k}={json.dumps(v)}" for k, v in set.items()]
    elif isinstance(set, str):
        raise TypeError("set: a mapping {path: value} or a list of 'path=value' strings, not one string")
    else:
        sets = [str(s) for s in set]
    if runs is not None:
        sets.append(f"runs={int(runs)}")
    if seed is not None:
        sets.append(f"seed={int(seed)}")
    return sets


def _source(scenario: str | Path | Mapping) -> tuple[str, str]:
    """(file, text) of a scenario given as a path, a YAML string or a mapping."""
    import yaml

    if isinstance(scenario, Mapping):
        return "<dict>", yaml.safe_dump(dict(scenario), sort_keys=False, allow_unicode=True)
    if isinstance(scenario, Path) or ("\n" not in scenario and Path(scenario).suffix in (".yaml", ".yml")):
        path = Path(scenario)
        try:
            return str(path), path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise FileNotFoundError(f"{path}: cannot read the scenario ({exc})") from None
    return "<string>", scenario


def run(scenario: str | Path | Mapping, set: Mapping[str, Any] | Sequence[str] | None = None, *,
        runs: int | None = None, seed: int | None = None, quick: bool = False, out: str | Path | None = None,
        workers: int | None = 1, figures: bool = True, progress: bool = False) -> Run:
    """Validate and run ``scenario`` (a path, a YAML string or a dict) as ``animat run`` would.

    ``set`` overrides keys as ``--set`` does (``{"agent.modules.critic.lam": 0.9}``); ``runs`` and ``seed``
    are shortcuts for two of them. ``out`` is the parent of the run directory (``animat run --out``); with
    ``out=None`` the run goes into a temporary directory that lives as long as the returned :class:`Run`.
    A scenario with problems raises :class:`animat.ScenarioError`, whose ``problems`` are the located
    problems ``animat validate`` prints."""
    from .dsl import load_scenario_text
    from .preload import check
    from .runs import new_run_dir, run_scenario

    file, text = _source(scenario)
    sets = _sets(set, runs, seed)
    spec = load_scenario_text(text, file, sets, quick=quick)
    check(spec)
    tmp = tempfile.TemporaryDirectory(prefix="animat-") if out is None else None
    parent = Path(tmp.name) if tmp is not None else Path(out)
    run_dir = new_run_dir(spec, parent)
    source = {"file": file, "text": text, "sets": sets, "quick": quick}
    run_scenario(spec, source, run_dir, workers=workers, progress=progress, figures=figures)
    return Run(run_dir, _keep=tmp)


def load_run(path: str | Path) -> Run:
    """The run directory ``path`` (written by ``animat run`` or :func:`run`) as a :class:`Run`."""
    return Run(Path(path))


class Run:
    """A run directory read back: ``metrics`` (metrics.csv as a DataFrame), ``summary`` (summary.json),
    ``verdicts`` (the ``expect:`` rules, one row each), ``cells`` (a sweep's cells with each metric's mean),
    ``probes`` (the recorded arrays by name), ``figures`` (their paths) and ``figure(name)``."""

    def __init__(self, path: Path, _keep: tempfile.TemporaryDirectory | None = None):
        self.dir = Path(path)
        self._keep = _keep  # the temporary parent of a run made with out=None: removed with this object
        try:
            self.summary: dict = json.loads((self.dir / "summary.json").read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise RunDirError(f"{self.dir}: not a finished run directory (no summary.json)") from None
        except (OSError, ValueError) as exc:
            raise RunDirError(f"{self.dir}/summary.json: unreadable ({exc})") from None
        if not isinstance(self.summary, dict) or "status" not in self.summary:
            raise RunDirError(f"{self.dir}/summary.json: not an animat summary (no status)")
        self._metrics = None
        self._probes: dict | None = None

    def __repr__(self) -> str:
        return f"Run({str(self.dir)!r}, status={self.status!r})"

    @property
    def status(self) -> str:
        """``complete``, ``interrupted`` or ``failed``."""
        return self.summary["status"]

    @property
    def metrics(self):
        """metrics.csv as a DataFrame: one row per trial of each run (and cell), the phase by name."""
        if self._metrics is None:
            import pandas as pd

            self._metrics = pd.read_csv(self.dir / "metrics.csv", dtype={"phase": str})
        return self._metrics.copy()

    @property
    def verdicts(self):
        """One row per ``expect:`` rule: metric, rule, where, versus, observed, pass (and the paired interval
        where the rule compares two cells)."""
        import pandas as pd

        rows = []
        for e in self.summary.get("expect", []):
            paired = e.get("paired") or {}
            rows.append({"metric": e.get("metric"), "rule": e.get("rule"), "where": e.get("where"),
                         "versus": e.get("versus"), "observed": e.get("observed"), "pass": e.get("pass"),
                         "delta": paired.get("mean"), "ci95": paired.get("ci95"), "thesis": e.get("thesis")})
        return pd.DataFrame(rows, columns=["metric", "rule", "where", "versus", "observed", "pass", "delta", "ci95",
                                           "thesis"])

    @property
    def cells(self):
        """One row per sweep cell (one row, no params, without a sweep): its params and each metric's mean
        over runs."""
        import pandas as pd

        cells = self.summary.get("cells") or [{"params": {}, "metrics": self.summary.get("metrics", {})}]
        rows = [{**c["params"], **{k: v.get("mean") for k, v in c["metrics"].items()}} for c in cells]
        return pd.DataFrame(rows)

    @property
    def probes(self) -> dict:
        """The recorded arrays (probes.npz) by name: ``port/value``, ``port/run``, ``port/trial``, … (a
        sweep's prefixed ``cellN/``); empty when nothing was recorded."""
        if self._probes is None:
            from .rundir import load_npz

            path = self.dir / "probes.npz"
            self._probes = load_npz(path) if path.exists() else {}
        return self._probes

    @property
    def figures(self) -> list[Path]:
        """The figure files drawn, in the scenario's order."""
        return [self.dir / "figures" / name for name in self.summary.get("figures", [])]

    def figure(self, name: str):
        """Figure file ``name`` (as listed in :attr:`figures`) in a matplotlib Figure, for a notebook."""
        import matplotlib.pyplot as plt

        path = self.dir / "figures" / name
        if not path.exists():
            raise FileNotFoundError(f"{path}: no such figure (figures: {', '.join(p.name for p in self.figures)})")
        image = plt.imread(path)
        h, w = image.shape[:2]
        fig = plt.figure(figsize=(w / 100, h / 100), dpi=100)
        ax = fig.add_axes((0, 0, 1, 1))
        ax.imshow(image)
        ax.axis("off")
        return fig
