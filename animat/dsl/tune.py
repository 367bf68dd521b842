"""The ``tune:`` section of a scenario: a search space, an objective, a budget and the seeds.

Only the data model lives here (pydantic, no Optuna); :mod:`animat.tune` runs it. See docs/tuning.md.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


RANGE_KINDS = ("uniform", "log", "int", "choice")


class ParamRange(_Strict):
    """One searched param: ``{uniform: [lo, hi]}``, ``{log: [lo, hi]}``, ``{int: [lo, hi]}`` or
    ``{choice: [a, b, ...]}``. A path whose value is a schedule (``{linear: [start, end], over: N}``)
    searches the schedule's start value; its end and length stay as written."""

    model_config = ConfigDict(extra="forbid", populate_by_name=True)
    uniform: list[float] | None = Field(None, min_length=2, max_length=2)
    log: list[float] | None = Field(None, min_length=2, max_length=2)
    integer: list[int] | None = Field(None, min_length=2, max_length=2, alias="int")
    choice: list[str | int | float | bool | None] | None = Field(None, min_length=1)

    def _get(self, kind: str) -> Any:
        return getattr(self, "integer" if kind == "int" else kind)

    @model_validator(mode="after")
    def _one(self) -> ParamRange:
        given = [k for k in RANGE_KINDS if self._get(k) is not None]
        if len(given) != 1:
            raise ValueError("give exactly one of uniform: [lo, hi], log: [lo, hi], int: [lo, hi], choice: [...]")
        if self.kind != "choice":
            lo, hi = self._get(self.kind)
            if not lo < hi:
                raise ValueError(f"{self.kind}: [lo, hi] needs lo < hi (got [{lo}, {hi}])")
            if self.kind == "log" and lo <= 0:
                raise ValueError(f"log: [lo, hi] needs lo > 0 (got {lo})")
        return self

    @property
    def kind(self) -> str:
        return next(k for k in RANGE_KINDS if self._get(k) is not None)

    @property
    def bounds(self) -> list[Any]:
        return list(self._get(self.kind))


class ObjectiveSpec(_Strict):
    """What a setting scores: a metric of the scenario, reduced over the tuning seeds."""

    metric: str = Field(description="a metric of the scenario (one value per run)")
    summary: Literal["mean", "median", "min", "max"] = Field("mean", description="over the runs (seeds)")
    direction: Literal["maximize", "minimize"] = "maximize"
    where: dict[str, Any] = Field(default_factory=dict, description="sweep axis -> value: tune (and confirm) "
                                  "that cell only; other sweep axes are dropped while tuning")


class ConfirmSpec(_Strict):
    runs: int | None = Field(None, ge=2, description="fresh runs of the best setting (default: the scenario's runs)")
    seed: int | None = Field(None, ge=0, description="their scenario seed (default: the scenario's seed)")


class TuneSpec(_Strict):
    """A search over params with an equal budget per variant, confirmed on fresh seeds (docs/tuning.md)."""

    space: dict[str, ParamRange] = Field(description="param path -> range")
    objective: ObjectiveSpec
    settings: int = Field(ge=1, description="the budget: settings tried per variant")
    runs: int = Field(4, ge=1, description="tuning seeds per setting (batched)")
    seed: int | None = Field(None, ge=0, description="the tuning seeds' scenario seed (default: the confirmation "
                             "seed + 1); it must differ from the confirmation seed")
    packs: int = Field(1, ge=1, description="the tuning seeds in this many batches; the pruner judges a setting "
                       "after each but the last")
    batch: int = Field(1, ge=1, description="settings evaluated together, as rows of one batch (the space's "
                       "params must be ones the modules take per row; docs/tuning.md)")
    confirm: ConfirmSpec = Field(default_factory=ConfirmSpec)
    sampler: Literal["tpe", "random"] = "tpe"
    startup: int = Field(10, ge=1, description="random settings before TPE starts modelling")
    pruner: Literal["median", "none"] = "median"
    baseline: bool = Field(True, description="the first setting is the values the file already has (those "
                           "inside their ranges): the tuned setting then scores at least as well on the tuning seeds")
    variants: list[str] = Field(default_factory=list, description="scenario files (relative to this file) tuned "
                                "in its place, each with this space, budget and seeds")
    set: list[str] = Field(default_factory=list, description="path=value overrides applied to every variant (or "
                           "the scenario) for tuning and confirmation, as --set: a shorter task, say")

    @model_validator(mode="after")
    def _packs(self) -> TuneSpec:
        if self.packs > self.runs:
            raise ValueError(f"packs ({self.packs}) cannot exceed runs ({self.runs})")
        if self.batch > 1 and (self.packs > 1 or self.pruner != "none"):
            raise ValueError(f"batch: {self.batch} evaluates settings together, so none can be pruned alone: "
                             "give pruner: none and packs: 1")
        if not self.space:
            raise ValueError("space: give at least one param path")
        return self
