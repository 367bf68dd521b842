"""The figure-kind contract: one pydantic model per kind, with its own ``check`` and ``draw``.

A scenario's ``figures:`` entry is ``{kind: <name>, ...}``; the kind selects the model (a
discriminated union on ``kind``, resolved by name through the ``animat.figures`` entry points,
see :mod:`animat.registry`), the model validates the entry's keys, and :meth:`Figure.check`
checks what only the validated scenario can tell (metric names, recorded ports, sweep axes,
the world's capabilities). After a run, :meth:`Figure.draw` draws it from its ``source``:

    table     the per-trial rows, merged per sweep cell (``{cell: {column: array}}``)
    summary   the summary (``summary.json``)
    probes    the recorded ports (``probes.npz``)
    run_dir   the run directory itself (a kind that rebuilds the agent)

A new kind is one file in ``animat/plots/`` (a subclass of :class:`Figure`) and one line under
``[project.entry-points."animat.figures"]`` in ``pyproject.toml`` (docs/architecture.md).
"""

from __future__ import annotations

from abc import abstractmethod
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

from pydantic import BaseModel, ConfigDict, Field, field_validator

from .errors import Problem, suggest
from .filenames import name_problem


@dataclass
class FigureContext:
    """What a figure's :meth:`Figure.check` may consult, and where it reports (``problems``)."""

    doc: Any  # the scenario's Document (locates problems)
    path: tuple  # ("figures", i)
    port: Callable[..., tuple | None]  # port(text, path, scalar=False): its shape, or None after a problem
    metric_names: list[str]
    recorded: set[str]
    axes: list[str]
    phases: list[str]
    world_type: str
    capabilities: frozenset[str]
    problems: list[Problem] = field(default_factory=list)

    def problem(self, key: tuple, message: str) -> None:
        self.problems.append(self.doc.problem(self.path + key, message))

    def metric(self, name: str | None, key: tuple) -> None:
        if name and name not in self.metric_names:
            self.problem(key, f"unknown metric '{name}'{suggest(name, self.metric_names)}")

    def axis(self, name: str | None) -> None:
        if name and name not in self.axes:
            self.problem((), f"'{name}' is not a sweep axis{suggest(name, self.axes)}")

    def recorded_port(self, port: str | None, key: tuple) -> None:
        if port and port not in self.recorded:
            self.problem(key, f"'{port}' is not recorded; add it to record:")

    def phase(self, name: str | None) -> None:
        if name and name not in self.phases:
            self.problem(("phase",), f"unknown phase '{name}'{suggest(name, self.phases)}")

    def needs(self, capability: str, kind: str) -> None:
        if capability not in self.capabilities:
            has = ", ".join(sorted(self.capabilities)) or "none"
            self.problem((), f"a {kind} figure needs a world with the capability '{capability}' "
                         f"({self.world_type} has {has})")


class Figure(BaseModel):
    """Base of every figure kind: the keys every kind takes, and the kind's hooks."""

    model_config = ConfigDict(extra="forbid")

    kind: str
    title: str = ""
    file: str | None = Field(None, description="a plain file name ending in .png, written in the run "
                             "directory's figures/ (default NN-kind-metric.png)")

    source: ClassVar[str] = "table"  # table | summary | probes | run_dir (see the module docstring)
    type_name: ClassVar[str] = ""

    @field_validator("file")
    @classmethod
    def _plain_png(cls, v: str | None) -> str | None:
        """A figure is written in figures/ and nowhere else: no folder, no ``..``, no absolute path."""
        if v is None:
            return v
        why = name_problem(v)
        if why is not None:
            raise ValueError(f"{why} (figures are written in the run directory's figures/)")
        if not v.lower().endswith(".png"):
            raise ValueError("a figure file is a PNG: its name ends in .png")
        return v

    def check(self, ctx: FigureContext) -> None:
        """Report what this figure asks for that the scenario does not have (``ctx.problem``)."""

    @abstractmethod
    def draw(self, scenario, data, path: Path) -> None:
        """Draw the figure from its ``source`` data into the PNG file ``path``."""

    def default_file(self, index: int) -> str:
        return f"{index:02d}-{self.kind}-{getattr(self, 'metric', None) or 'probes'}.png"
